// Distances and interference against hand-computed cases, and conservative advancement against dense sampling
// with FCL's collide (a different FCL code path from the distance queries the checker uses).
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/collision.h>

#include "TestUtil.h"
#include "cablenav/Errors.h"
#include "cablenav/collision/CollisionChecker.h"

using namespace cablenav;
using collision::CollisionChecker;
using collision::SceneGeometry;
using collision::Shape;

namespace
{
    /// Cables that are easy to compute by hand at the pose p = (0, 0, 400), R = I (theta = 0, sigma = 0):
    /// cable 1 on the z axis from (0,0,0) to (0,0,400); cable 2 from (-200,10,0) to (200,10,400), which passes
    /// 10 from cable 1 at z = 200; cables 3..6 far away (x = ±1000 .. ±1200).
    std::shared_ptr<const model::HexapodModel> handModel(double cable2y = 10.0, Vec3 a3 = Vec3(-300, 0, 0))
    {
        std::array<Vec3, 6> a, b;
        a[0] = Vec3(0, 0, 0);
        b[0] = Vec3(0, 0, 0);
        a[1] = Vec3(-200, cable2y, 0);
        b[1] = Vec3(200, cable2y, 0);
        a[2] = a3;
        b[2] = Vec3(-140, 0, 0);
        a[3] = Vec3(1000, 1000, 0);
        b[3] = Vec3(1000, 1000, 0);
        a[4] = Vec3(-1000, 1000, 0);
        b[4] = Vec3(-1000, 1050, 0);
        a[5] = Vec3(1200, -1000, 0);
        b[5] = Vec3(1200, -1050, 0);
        model::CableLimits lim;
        lim.lengthLo.setConstant(50);
        lim.lengthHi.setConstant(5000);
        lim.tensionLo.setConstant(0.1);
        lim.tensionHi.setConstant(20);
        model::WrenchEllipsoid load;
        load.center << 0, 0, 1, 0, 0, 0;
        load.shape = Mat6::Identity();
        return std::make_shared<model::HexapodModel>(a, b, lim, model::Orientation::TiltTorsion, load, Vec3::Zero());
    }

    const Pose home = (Pose() << 0, 0, 400, 0, 0, 0).finished();

    Shape box(const Vec3 &c, const Vec3 &size, const Mat3 &R = Mat3::Identity())
    {
        Shape s;
        s.kind = Shape::Kind::Box;
        s.size = size;
        s.placement.translation() = c;
        s.placement.linear() = R;
        return s;
    }

    /// distance of the pair named "A | B"
    double pairDistance(const CollisionChecker &c, const Pose &q, const std::string &name)
    {
        const auto names = c.pairNames();
        const auto d = c.pairDistances(q);
        for (std::size_t k = 0; k < names.size(); ++k)
            if (names[k] == name)
                return d[k];
        ADD_FAILURE() << "no pair " << name;
        return NAN;
    }

    SceneGeometry onlyObstacle(const Shape &s, double radius = 0)
    {
        SceneGeometry g;
        g.obstacles.push_back({"edge", s});
        g.cableRadius = radius;
        g.cableCable = false;
        return g;
    }
}  // namespace

TEST(Collision, CableCrossingAnObstacleEdge)
{
    // a 100 x 80 x 80 box turned 45° about x: its edge nearest the z axis runs along x at y = c - 40·√2, z = 200,
    // perpendicular to cable 1, whose distance to it is that y
    const Mat3 Rx = Eigen::AngleAxisd(M_PI / 4, Vec3::UnitX()).toRotationMatrix();
    for (double radius : {0.0, 5.0})
    {
        for (double c : {100.0, 65.0})
        {
            CollisionChecker chk(handModel(), onlyObstacle(box(Vec3(0, c, 200), Vec3(100, 80, 80), Rx), radius));
            const double expected = c - 40 * std::sqrt(2.0) - radius;
            EXPECT_NEAR(pairDistance(chk, home, "cable 1 | obstacle edge"), expected, 1e-6) << "c = " << c;
        }
        // the edge moved past the cable axis: contact
        CollisionChecker chk(handModel(), onlyObstacle(box(Vec3(0, 50, 200), Vec3(100, 80, 80), Rx), radius));
        const auto pc = chk.checkPose(home);
        EXPECT_TRUE(pc.collides);
        EXPECT_EQ(pc.bodyA, "cable 1");
        EXPECT_EQ(pc.bodyB, "obstacle edge");
    }
}

TEST(Collision, TwoCablesCrossing)
{
    SceneGeometry g;
    g.cableCable = true;
    for (double radius : {0.0, 2.0})
    {
        g.cableRadius = radius;
        // the lines (0,0,z) and (-200+400u, 10, 400u) have the common perpendicular along y, of length 10
        CollisionChecker chk(handModel(10.0), g);
        EXPECT_NEAR(pairDistance(chk, home, "cable 1 | cable 2"), 10.0 - 2 * radius, 1e-6);
        EXPECT_FALSE(chk.checkPose(home).collides);
        // cable 2 moved onto the plane y = 0: the cables cross at (0, 0, 200)
        CollisionChecker crossing(handModel(0.0), g);
        const auto pc = crossing.checkPose(home);
        EXPECT_TRUE(pc.collides);
        EXPECT_EQ(pc.bodyA + " | " + pc.bodyB, "cable 1 | cable 2");
    }
}

TEST(Collision, CableThroughThePlatform)
{
    // platform: a 300 x 300 x 20 plate below the anchors' plane (z from 400 to 420 at the home pose); cable 3 ends
    // at b3 = (-140, 0, 0) on its top face
    SceneGeometry g;
    Shape plate;
    plate.kind = Shape::Kind::Box;
    plate.size = Vec3(300, 300, 20);
    plate.placement.translation() = Vec3(0, 0, 10);
    g.platform = plate;
    g.cableCable = false;
    g.cablePlatform = true;
    // cable 3 rising from its anchor to (-300, 0, 0): away from the plate; the closest point of the checked piece
    // is where the anchor exclusion δ cuts it, δ·cos(angle to the vertical) above the top face
    {
        CollisionChecker chk(handModel(10.0, Vec3(-300, 0, 0)), g);
        const double delta = chk.anchorExclusion();
        const Vec3 u = Vec3(-160, 0, -400).normalized();
        EXPECT_NEAR(pairDistance(chk, home, "cable 3 | platform"), delta * -u.z(), 1e-6);
        EXPECT_FALSE(chk.checkPose(home).collides);
    }
    // cable 3 coming from (100, 0, 800), below the plate: it passes through the plate body
    {
        CollisionChecker chk(handModel(10.0, Vec3(100, 0, 800)), g);
        const auto pc = chk.checkPose(home, false);
        EXPECT_TRUE(pc.collides);
        EXPECT_LE(pairDistance(chk, home, "cable 3 | platform"), 0.0);
    }
    // the check can be switched off
    g.cablePlatform = false;
    CollisionChecker off(handModel(10.0, Vec3(100, 0, 800)), g);
    EXPECT_FALSE(off.checkPose(home).collides);
}

TEST(Collision, SharedAnchorInterferenceIsTheAngleAtTheAnchor)
{
    // cables 1 and 2 share the base anchor (0,0,0); cable 2 ends at (x, 0, 400): the angle between them is
    // atan(x/400). Pieces beyond the exclusion δ touch when 2 δ sin(angle/2) < 2 r (closest at the cut points)
    SceneGeometry g;
    g.cableCable = true;
    g.cableRadius = 1.0;
    g.anchorExclusion = 20.0;
    for (double x : {3.0, 200.0})
    {
        std::array<Vec3, 6> a, b;
        for (int i = 0; i < 6; ++i)
        {
            const double ang = 2 * M_PI * i / 6;
            a[i] = Vec3(1500 * std::cos(ang), 1500 * std::sin(ang), 0);
            b[i] = Vec3(60 * std::cos(ang), 60 * std::sin(ang), 0);
        }
        a[0] = a[1] = Vec3::Zero();
        b[0] = Vec3::Zero();
        b[1] = Vec3(x, 0, 0);
        model::CableLimits lim;
        lim.lengthLo.setConstant(50);
        lim.lengthHi.setConstant(5000);
        model::WrenchEllipsoid load;
        load.center << 0, 0, 1, 0, 0, 0;
        load.shape = Mat6::Identity();
        auto m = std::make_shared<model::HexapodModel>(a, b, lim, model::Orientation::TiltTorsion, load, Vec3::Zero());
        CollisionChecker chk(m, g);
        const double angle = std::atan2(x, 400);
        const double expected = 2 * 20.0 * std::sin(angle / 2) - 2.0;
        EXPECT_NEAR(pairDistance(chk, home, "cable 1 | cable 2"), expected, 1e-3) << "x = " << x;
        EXPECT_EQ(chk.checkPose(home).collides, expected <= 0) << "x = " << x;
    }
}

TEST(Collision, Robot1OctahedralAnchorsDoNotInterfereAtItsStart)
{
    // Robot 1's anchors coincide in pairs: the pairs that share one are checked away from it
    auto pb = test::loadPaperProblem("robot1_qs_qg");
    SceneGeometry g;
    g.cableCable = true;
    CollisionChecker chk(pb.model, g);
    EXPECT_EQ(chk.pairCount(), 15u);
    const auto pc = chk.checkPose(pb.start, false);
    EXPECT_FALSE(pc.collides) << pc.bodyA << " | " << pc.bodyB;
    EXPECT_GT(pc.distance, 0.0);
}

namespace
{
    /// independent dense check of the hand model's cable 1 against the wall with FCL's collide (boolean,
    /// another code path than the distances of the checker)
    bool denseCableHitsBox(const CollisionChecker &chk, const Pose &q0, const Pose &q1, const Shape &wall, double radius,
                           int samples, double *firstT = nullptr)
    {
        fcl::Boxd boxGeom(wall.size[0], wall.size[1], wall.size[2]);
        fcl::Transform3d tb = fcl::Transform3d::Identity();
        tb.linear() = wall.placement.linear();
        tb.translation() = wall.placement.translation();
        for (int s = 0; s <= samples; ++s)
        {
            const double t = static_cast<double>(s) / samples;
            const Pose q = q0 + t * (q1 - q0);
            for (int i = 0; i < 6; ++i)
            {
                Vec3 a, e;
                chk.cableEnds(q, i, a, e);
                const double len = (e - a).norm();
                fcl::Capsuled cap(std::max(radius, 1e-9), len);
                fcl::Transform3d tc = fcl::Transform3d::Identity();
                tc.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), (e - a) / len).toRotationMatrix();
                tc.translation() = 0.5 * (a + e);
                fcl::CollisionRequestd req;
                fcl::CollisionResultd res;
                if (fcl::collide(&cap, tc, &boxGeom, tb, req, res) > 0)
                {
                    if (firstT)
                        *firstT = t;
                    return true;
                }
            }
        }
        return false;
    }
}  // namespace

TEST(Collision, ConservativeAdvancementFindsAThinWallBetweenFreeEndPoints)
{
    // a 2 mm thin wall at x = 50 .. 52 crossed by cable 1 when the platform moves from x = 0 to x = 200; both
    // end poses are free (the cable tilts over the wall's top at the end: the wall spans z 150 .. 250 and
    // y -60 .. 5; cable 2 runs at y = 10)
    const Shape wall = box(Vec3(51, -27.5, 200), Vec3(2, 65, 100));
    for (double radius : {0.0, 3.0})
    {
        CollisionChecker chk(handModel(), onlyObstacle(wall, radius));
        const Pose q0 = home;
        Pose q1 = home;
        q1[0] = 200;
        ASSERT_FALSE(chk.checkPose(q0).collides);
        ASSERT_FALSE(chk.checkPose(q1).collides);
        const auto mc = chk.checkPoses(q0, q1);
        EXPECT_FALSE(mc.valid);
        EXPECT_FALSE(mc.undecided);
        EXPECT_EQ(mc.bodyA, "cable 1");
        EXPECT_EQ(mc.bodyB, "obstacle edge");
        double tDense = -1;
        ASSERT_TRUE(denseCableHitsBox(chk, q0, q1, wall, radius, 2000, &tDense));
        // the contact it names is the first one, up to the contact tolerance
        EXPECT_LE(mc.at, tDense + 1e-3);
        EXPECT_TRUE(chk.checkPose(mc.pose).collides || mc.minDistance <= chk.contactTolerance());
        // a motion that stays before the wall is proven free
        Pose q2 = home;
        q2[0] = 45;
        const auto ok = chk.checkPoses(q0, q2);
        EXPECT_TRUE(ok.valid) << ok.describe();
        EXPECT_GT(ok.steps, 1u);
    }
}

TEST(Collision, ConservativeAdvancementAgreesWithDenseSampling)
{
    // random motions of the general hexapod near three boxes: a motion proven free has no contact at 400 dense
    // samples (FCL collide); a refuted one has a contact at the pose it names
    auto m = test::generalHexapod(0.3);
    SceneGeometry g;
    g.cableCable = true;
    g.cableRadius = 2.0;
    g.obstacles.push_back({"a", box(Vec3(120, 40, 250), Vec3(60, 40, 80))});
    g.obstacles.push_back({"b", box(Vec3(-80, -100, 200), Vec3(30, 30, 200),
                                    Eigen::AngleAxisd(0.7, Vec3(1, 1, 0).normalized()).toRotationMatrix())});
    g.obstacles.push_back({"c", box(Vec3(0, 150, 120), Vec3(200, 10, 10))});
    CollisionChecker chk(m, g);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int proven = 0, refuted = 0;
    for (int trial = 0; trial < 60; ++trial)
    {
        Pose q0, q1;
        q0 << 40 * u(rng), 40 * u(rng), 380 + 40 * u(rng), 0.5 * u(rng), 0.3 + 0.2 * u(rng), 0.2 * u(rng);
        q1 = q0;
        // every other motion a pure rotation (the angular part of the bound alone), else both
        if (trial % 2 == 0)
            q1.head<3>() += Vec3(150 * u(rng), 150 * u(rng), 60 * u(rng));
        q1.tail<3>() += Vec3(0.6 * u(rng), 0.3 * u(rng), 0.4 * u(rng));
        if (chk.checkPose(q0).collides)
            continue;
        const auto mc = chk.checkPoses(q0, q1);
        ASSERT_FALSE(mc.undecided) << "trial " << trial << " steps " << mc.steps << " at " << mc.at << " min distance "
                                   << mc.minDistance << " " << chk.checkPose(mc.pose).bodyA << " | "
                                   << chk.checkPose(mc.pose).bodyB << " d " << chk.checkPose(mc.pose).distance;
        if (mc.valid)
        {
            ++proven;
            for (int s = 0; s <= 400; ++s)
            {
                const Pose q = q0 + (s / 400.0) * (q1 - q0);
                const auto pc = chk.checkPose(q);
                ASSERT_FALSE(pc.collides) << "trial " << trial << " t = " << s / 400.0 << ": " << pc.bodyA << " | "
                                          << pc.bodyB;
            }
            // and independently of the checker's distances: cables against the boxes with FCL collide
            for (const auto &o : g.obstacles)
                ASSERT_FALSE(denseCableHitsBox(chk, q0, q1, o.shape, g.cableRadius, 400)) << "trial " << trial;
        }
        else
        {
            ++refuted;
            const auto pc = chk.checkPose(mc.pose, false);
            EXPECT_TRUE(pc.collides || pc.distance <= chk.contactTolerance()) << "trial " << trial;
        }
    }
    // the sample must contain both kinds for the test to mean something
    EXPECT_GT(proven, 5);
    EXPECT_GT(refuted, 5);
}

TEST(Collision, MeshObstacleFromAFile)
{
    // a tetrahedron in OBJ format: vertices (0,0,0), (100,0,0), (0,100,0), (0,0,100), shifted by (0, 20, 150)
    const std::string path = ::testing::TempDir() + "/cablenav_tetra.obj";
    {
        std::ofstream f(path);
        f << "v 0 20 150\nv 100 20 150\nv 0 120 150\nv 0 20 250\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    }
    const auto mesh = collision::TriangleMesh::load(path, 1.0);
    EXPECT_EQ(mesh.triangles.size(), 4u);
    Shape s;
    s.kind = Shape::Kind::Mesh;
    s.mesh = std::make_shared<collision::TriangleMesh>(mesh);
    CollisionChecker chk(handModel(), onlyObstacle(s));
    // cable 1 is the z axis; the tetrahedron's edge (0,20,150)-(0,20,250) is 20 from it
    EXPECT_NEAR(pairDistance(chk, home, "cable 1 | obstacle edge"), 20.0, 1e-6);
    EXPECT_THROW(collision::TriangleMesh::load(::testing::TempDir() + "/no_such_mesh.obj"), InputError);
}

TEST(Collision, PlatformRadiusBoundsTheBody)
{
    Shape s = box(Vec3(0, 0, 10), Vec3(300, 300, 20));
    EXPECT_NEAR(s.maxDistanceFromOrigin(), std::sqrt(150.0 * 150 * 2 + 20.0 * 20), 1e-9);
    Shape sph;
    sph.kind = Shape::Kind::Sphere;
    sph.size[0] = 5;
    sph.placement.translation() = Vec3(3, 4, 0);
    EXPECT_NEAR(sph.maxDistanceFromOrigin(), 10.0, 1e-12);
    EXPECT_NEAR(CollisionChecker::angularSpeedBound(model::Orientation::TiltTorsion, 0.1, -0.2, 0.3), 0.1 + 0.2 + 0.2, 1e-15);
}

namespace
{
    std::string robot1Text(const std::string &extra)
    {
        std::ifstream in(test::problemPath("robot1_qs_qg"));
        std::stringstream s;
        s << in.rdbuf() << extra;
        return s.str();
    }

    std::string parseError(const std::string &extra)
    {
        std::istringstream in(robot1Text(extra));
        try
        {
            problem::parseProblem(in, "case.cfg");
        }
        catch (const ProblemFileError &e)
        {
            return e.what();
        }
        return "";
    }
}  // namespace

TEST(GeometryKeys, ParsedIntoTheProblem)
{
    std::istringstream in(robot1Text("obstacle.wall = box 0 0 200 10 20 30 0 0 0.5\nobstacle.ball = sphere 1 2 3 4\n"
                                     "obstacle.post = cylinder 0 0 0 5 10\nplatform.shape = cylinder 120 5\n"
                                     "platform.offset = 0 0 3\ncable.radius = 0.5\ncollision.cable_platform = false\n"));
    const auto pb = problem::parseProblem(in, "case.cfg");
    ASSERT_TRUE(pb.geometry);
    ASSERT_TRUE(pb.collision);
    ASSERT_EQ(pb.geometry->obstacles.size(), 3u);
    EXPECT_EQ(pb.geometry->obstacles[2].name, "wall");  // by name
    EXPECT_EQ(pb.geometry->obstacles[2].shape.kind, Shape::Kind::Box);
    EXPECT_NEAR(pb.geometry->obstacles[2].shape.size[2], 30, 0);
    EXPECT_NEAR(Vec3(pb.geometry->obstacles[2].shape.placement.translation()).z(), 200, 0);
    ASSERT_TRUE(pb.geometry->platform);
    EXPECT_EQ(pb.geometry->platform->kind, Shape::Kind::Cylinder);
    EXPECT_DOUBLE_EQ(pb.geometry->cableRadius, 0.5);
    EXPECT_TRUE(pb.geometry->cableCable);  // default once geometry is given
    EXPECT_FALSE(pb.geometry->cablePlatform);
    // 3 obstacles x 7 bodies + 15 cable pairs
    EXPECT_EQ(pb.collision->pairCount(), 3u * 7u + 15u);
    // without geometry keys: nothing to check
    EXPECT_FALSE(test::loadPaperProblem("robot1_qs_qg").collision);
}

TEST(GeometryKeys, BadInputNamesFileKeyAndExpectedForm)
{
    EXPECT_EQ(parseError("obstacle.w = cone 1 2 3\n").rfind("case.cfg: obstacle.w: expected one of box", 0), 0u)
        << parseError("obstacle.w = cone 1 2 3\n");
    EXPECT_EQ(parseError("obstacle.w = box 1 2 3 4 5\n").rfind("case.cfg: obstacle.w: expected \"box CX CY CZ SX SY SZ", 0), 0u);
    EXPECT_EQ(parseError("obstacle.w = box 1 2 3 4 0 5\n").rfind("case.cfg: obstacle.w: expected positive sizes", 0), 0u);
    EXPECT_EQ(parseError("obstacle.w = sphere 1 2 3 -1\n").rfind("case.cfg: obstacle.w: expected positive sizes", 0), 0u);
    EXPECT_EQ(parseError("obstacle.w = mesh no_such.stl\n").rfind("case.cfg: obstacle.w: expected a readable mesh file", 0), 0u);
    EXPECT_EQ(parseError("platform.offset = 0 0 1\n").rfind("case.cfg: platform.offset: expected together with platform.shape", 0), 0u);
    EXPECT_EQ(parseError("platform.shape = box 1 2\n").rfind("case.cfg: platform.shape: expected \"box SX SY SZ\"", 0), 0u);
    EXPECT_EQ(parseError("cable.radius = -1\n").rfind("case.cfg: cable.radius: expected 1 number >= 0", 0), 0u);
    EXPECT_EQ(parseError("collision.cables = yes\n").rfind("case.cfg: collision.cables: expected true | false", 0), 0u);
    EXPECT_EQ(parseError("collision.anchor_exclusion = 60\n").rfind("case.cfg: collision.anchor_exclusion: expected less than half", 0), 0u)
        << parseError("collision.anchor_exclusion = 60\n");
    EXPECT_EQ(parseError("obstacles.w = box 0 0 0 1 1 1\n").rfind("case.cfg: obstacles.w: unknown key", 0), 0u);
}

TEST(Collision, SharedAnchorMotionsAgreeWithDenseSampling)
{
    // Robot 1 (anchors coincide in pairs) with thick cables: the pairs sharing an anchor use the angle rate bound;
    // a motion proven free has no interference at 400 dense poses, a refuted one names a pose in contact
    auto pb = test::loadPaperProblem("robot1_qs_qg");
    SceneGeometry g;
    g.cableCable = true;
    g.cableRadius = 1.0;
    g.anchorExclusion = 10.0;
    CollisionChecker chk(pb.model, g);
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int proven = 0, refuted = 0;
    for (int trial = 0; trial < 80; ++trial)
    {
        Pose q0 = pb.start, q1;
        q0[3] = M_PI * u(rng);
        q0[4] = 1.2 + 0.5 * u(rng);
        q1 = q0;
        q1[3] += 0.6 * u(rng);
        q1[4] += 0.4 * u(rng);
        if (chk.checkPose(q0).collides)
            continue;
        const auto mc = chk.checkPoses(q0, q1);
        ASSERT_FALSE(mc.undecided);
        if (mc.valid)
        {
            ++proven;
            for (int s = 0; s <= 400; ++s)
                ASSERT_FALSE(chk.checkPose(q0 + (s / 400.0) * (q1 - q0)).collides) << "trial " << trial;
        }
        else
        {
            ++refuted;
            const auto pc = chk.checkPose(mc.pose, false);
            EXPECT_TRUE(pc.collides || pc.distance <= chk.contactTolerance()) << "trial " << trial;
        }
    }
    EXPECT_GT(proven, 5);
    EXPECT_GT(refuted, 5);
}
