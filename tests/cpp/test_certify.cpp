// Certified segment checks (issue 9 items 1, 2): enclosure soundness, refutation, undecided, zyz, contact,
// and a motion check that cannot jump a band.
#include <gtest/gtest.h>

#include <random>

#include "TestUtil.h"
#include "cablenav/manifold/PoseMotionChecker.h"
#include "cablenav/model/Feasibility.h"
#include "cablenav/model/MarginEnclosure.h"
#include "cablenav/model/SegmentCertifier.h"
#include "cablenav/problem/Planning.h"
#include "cablenav/problem/PlanningContext.h"

using namespace cablenav;
using model::Interval;
using model::SegmentCertificate;

namespace
{
    std::shared_ptr<const model::HexapodModel> withOrientation(const model::HexapodModel &m, model::Orientation o)
    {
        return std::make_shared<model::HexapodModel>(m.base(), m.platform(), m.limits(), o, m.load(), m.loadPoint(),
                                                     m.contact());
    }

    model::WrenchEllipsoid someContact()
    {
        model::WrenchEllipsoid c;
        c.center << 0.1, 0.2, -0.3, 3, 1, -2;
        Mat6 A = Mat6::Identity() * 30;
        A(0, 3) = A(3, 0) = 2;
        A(1, 5) = A(5, 1) = -1.5;
        c.shape = A;
        return c;
    }

    /// a general hexapod that has a wrench-feasible region: Robot 1 of the paper with its anchors pulled
    /// apart (none coincide) and off the plane, a full 36-number E and the offset load point
    std::shared_ptr<const model::HexapodModel> generalRobot(const model::WrenchEllipsoid *contact = nullptr)
    {
        const auto pb = test::loadPaperProblem("robot1_qs_qg");
        const model::HexapodModel &r1 = *pb.model;
        std::array<Vec3, 6> a = r1.base(), b = r1.platform();
        for (int i = 0; i < 6; ++i)
        {
            const double s = i % 2 ? 1.0 : -1.0;
            a[i] += Vec3(6 * s, -4 * s, 3.0 * (i % 3));
            b[i] += Vec3(-3 * s, 2 * s, -2.0 * (i % 2));
        }
        model::WrenchEllipsoid load = r1.load();
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> u(-1, 1);
        Mat6 A;
        for (int r = 0; r < 6; ++r)
            for (int c = 0; c < 6; ++c)
                A(r, c) = u(rng);
        load.shape = 1e4 * Mat6::Identity() + 1e3 * A * A.transpose();
        std::optional<model::WrenchEllipsoid> c;
        if (contact)
            c = *contact;
        return std::make_shared<model::HexapodModel>(a, b, r1.limits(), r1.orientation(), load, r1.loadPoint(), c);
    }

    /// the feasible pose of largest margin among samples around Robot 1's start
    Pose generalStart(const model::HexapodModel &m)
    {
        const auto pb = test::loadPaperProblem("robot1_qs_qg");
        std::mt19937 rng(2);
        model::HexapodData d;
        Pose best = pb.start;
        double bestMargin = -1e300;
        for (int i = 0; i < 3000; ++i)
        {
            const Pose q = test::randomPoseNear(rng, pb.start, 20, 0.3);
            model::computeFeasibility(m, q, d);
            if (d.minMargin > bestMargin)
            {
                bestMargin = d.minMargin;
                best = q;
            }
        }
        return best;
    }

    /// every dense double sample of the piece lies within the enclosure: lower ≤ μ(t) and μ(t) ∈ point enclosure
    void expectEnclosuresContainSamples(const std::shared_ptr<const model::HexapodModel> &m, const Pose &a,
                                        const Pose &b, int pieces, int samples)
    {
        const model::SegmentCertifier certifier(m, Margins::Zero());
        Pose d = manifold::PoseMotionChecker::poseDifference(a, b);
        const model::PoseSegment seg(a, d);
        model::HexapodData data;
        int compared = 0;
        for (int p = 0; p < pieces; ++p)
        {
            const double t0 = static_cast<double>(p) / pieces, t1 = static_cast<double>(p + 1) / pieces;
            Margins lower;
            certifier.lowerBounds(seg, t0, t1, lower);
            for (int s = 0; s <= samples; ++s)
            {
                const double t = t0 + (t1 - t0) * s / samples;
                model::computeFeasibility(*m, seg.at(t), data);
                if (data.singular)
                    continue;
                std::array<Interval, 24> mu;
                const bool solved = certifier.pointEnclosure(seg, t, mu);
                for (int k = 0; k < 24; ++k)
                {
                    // the double oracle carries its own rounding (~1e-12 relative through the LU): allow that
                    const double tol = 1e-9 * (1 + std::abs(data.margins[k]));
                    EXPECT_LE(lower[k], data.margins[k] + tol) << "margin " << k << " piece " << p << " t " << t;
                    if (solved || k < 12)
                    {
                        EXPECT_LE(mu[k].lower(), data.margins[k] + tol) << k << " t " << t;
                        EXPECT_GE(mu[k].upper(), data.margins[k] - tol) << k << " t " << t;
                        EXPECT_LT(mu[k].upper() - mu[k].lower(), 1e-6 * (1 + std::abs(data.margins[k])))
                            << "point enclosure too wide";
                    }
                    ++compared;
                }
            }
        }
        EXPECT_GT(compared, 0);
    }
}  // namespace

TEST(Interval, OutwardRoundingEnclosesTheExactResult)
{
    // 0.1 is not a double: 0.1 + 0.2 in double is 0.30000000000000004; the enclosure must contain 3/10
    const Interval s = Interval(0.1) + Interval(0.2);
    EXPECT_LT(s.lower(), 0.30000000000000004);
    EXPECT_GT(s.upper(), 0.30000000000000004);
    EXPECT_LT(s.lower(), s.upper());
    const Interval third = Interval(1.0) / Interval(3.0);
    EXPECT_GT(third.upper(), 1.0 / 3.0);  // 1/3 lies above its nearest double
    EXPECT_LT(third.lower(), 1.0 / 3.0);
    // sin over an interval containing its maximum
    const Interval sn = sin(Interval(1.5, 1.7));
    EXPECT_EQ(sn.upper(), 1.0);
    EXPECT_LE(sn.lower(), std::sin(1.7));
    const Interval cs = cos(Interval(-0.1, 0.2));
    EXPECT_EQ(cs.upper(), 1.0);
    EXPECT_LE(cs.lower(), std::cos(0.2));
    const Interval cneg = cos(Interval(3.0, 3.3));
    EXPECT_EQ(cneg.lower(), -1.0);
    EXPECT_LE(sin(Interval(2.0)).lower(), std::sin(2.0));
    EXPECT_GE(sin(Interval(2.0)).upper(), std::sin(2.0));
}

TEST(SegmentCertifier, EnclosureContainsDenseSamplesGeneralHexapod)
{
    // both a general hexapod with a feasible region and the test suite's general hexapod (infeasible
    // everywhere: the enclosures must hold whatever the sign of the margins)
    for (const auto &m : {generalRobot(), test::generalHexapod(0.3)})
    {
        const Pose q0 = generalStart(*m);
        std::mt19937 rng(5);
        for (int rep = 0; rep < 6; ++rep)
        {
            const Pose a = test::randomPoseNear(rng, q0, 10, 0.2);
            const Pose b = test::randomPoseNear(rng, a, 10, 0.2);
            expectEnclosuresContainSamples(m, a, b, 8, 10);
        }
    }
}

TEST(SegmentCertifier, EnclosureContainsDenseSamplesZyzAndContact)
{
    const auto c = someContact();
    const auto tt = generalRobot(&c);
    const auto zyz = withOrientation(*tt, model::Orientation::ZYZ);
    const Pose q0 = generalStart(*generalRobot());
    std::mt19937 rng(7);
    for (const auto &m : {tt, zyz, withOrientation(*generalRobot(), model::Orientation::ZYZ)})
        for (int rep = 0; rep < 3; ++rep)
        {
            const Pose a = test::randomPoseNear(rng, q0, 10, 0.2);
            const Pose b = test::randomPoseNear(rng, a, 10, 0.2);
            expectEnclosuresContainSamples(m, a, b, 6, 10);
        }
}

namespace
{
    /// the general robot with a diagonal load shape (6 different numbers) and, if asked, a diagonal contact
    std::shared_ptr<const model::HexapodModel> diagonalShapes(bool contact, double uniform = 0)
    {
        const auto g = generalRobot();
        model::WrenchEllipsoid load = g->load();
        Vec6 diag;
        diag << 9e3, 1.2e4, 1.1e4, 2e6, 3e6, 2.5e6;
        load.shape = uniform > 0 ? Mat6(uniform * Mat6::Identity()) : Mat6(diag.asDiagonal());
        std::optional<model::WrenchEllipsoid> c;
        if (contact)
        {
            c = someContact();
            Vec6 cd;
            cd << 30, 25, 40, 35, 30, 28;
            c->shape = cd.asDiagonal();
        }
        return std::make_shared<model::HexapodModel>(g->base(), g->platform(), g->limits(), g->orientation(), load,
                                                     g->loadPoint(), c);
    }
}  // namespace

TEST(SegmentCertifier, EnclosureContainsDenseSamplesDiagonalShapes)
{
    // shapes given as 1 or 6 numbers take the diagonal quadratic form: the enclosures still hold every sample
    const Pose q0 = generalStart(*generalRobot());
    std::mt19937 rng(13);
    for (const auto &m : {diagonalShapes(false), diagonalShapes(true), diagonalShapes(false, 1e4),
                          withOrientation(*diagonalShapes(true), model::Orientation::ZYZ)})
        for (int rep = 0; rep < 3; ++rep)
        {
            const Pose a = test::randomPoseNear(rng, q0, 10, 0.2);
            const Pose b = test::randomPoseNear(rng, a, 10, 0.2);
            expectEnclosuresContainSamples(m, a, b, 6, 10);
        }
}

TEST(MarginEnclosure, ADiagonalShapeGivesTheEnclosuresOfTheFullSolveWithoutItsZeroProducts)
{
    // a diagonal E (and Ec) is inverted exactly and its quadratic forms have only their squares; the full
    // interval solve and all 36 products, on the same model, enclose the same margins: the bounds agree to
    // rounding, and the diagonal ones are never the looser by more than that
    for (const bool contact : {false, true})
    {
        const auto m = diagonalShapes(contact);
        model::MarginEnclosureModel<Interval> diag;
        ASSERT_TRUE(model::makeMarginEnclosureModel(*m, diag));
        EXPECT_TRUE(diag.loadShapeDiagonal);
        EXPECT_TRUE(diag.contactShapeDiagonal);
        model::MarginEnclosureModel<Interval> full = diag;
        full.loadShapeDiagonal = full.contactShapeDiagonal = false;
        std::array<Interval, 36> E;
        for (int k = 0; k < 36; ++k)
            E[k] = Interval(m->load().shape(k / 6, k % 6));
        ASSERT_TRUE(model::encloseInverse(E, full.loadShapeInverse));
        if (contact)
        {
            for (int k = 0; k < 36; ++k)
                E[k] = Interval(m->contact()->shape(k / 6, k % 6));
            ASSERT_TRUE(model::encloseInverse(E, full.contactShapeInverse));
        }
        const Pose q0 = generalStart(*generalRobot());
        std::mt19937 rng(17);
        int compared = 0;
        for (int rep = 0; rep < 20; ++rep)
        {
            const Pose a = test::randomPoseNear(rng, q0, 10, 0.2);
            const Pose d = test::randomPoseNear(rng, a, 10, 0.2) - a;
            const model::PoseSegment seg(a, d);
            std::array<model::DualInterval, 6> q;
            seg.enclose(model::DualInterval(Interval(0.25, 0.26), Interval(1.0)), q);
            std::array<model::DualInterval, 24> muDiag, muFull;
            const bool solved = model::encloseMargins(diag, q, muDiag);
            ASSERT_EQ(solved, model::encloseMargins(full, q, muFull));
            if (!solved)
                continue;
            for (int k = 12; k < 24; ++k)
            {
                const Interval *pd[2] = {&muDiag[k].v, &muDiag[k].d}, *pf[2] = {&muFull[k].v, &muFull[k].d};
                for (int part = 0; part < 2; ++part)
                {
                    const bool finite = std::isfinite(pf[part]->lower()) && std::isfinite(pf[part]->upper());
                    EXPECT_EQ(finite, std::isfinite(pd[part]->lower()) && std::isfinite(pd[part]->upper()));
                    if (!finite)
                        continue;
                    const double tol = 1e-10 * (1 + std::abs(pf[part]->lower()) + std::abs(pf[part]->upper()));
                    EXPECT_NEAR(pd[part]->lower(), pf[part]->lower(), tol) << "margin " << k << " part " << part;
                    EXPECT_NEAR(pd[part]->upper(), pf[part]->upper(), tol) << "margin " << k << " part " << part;
                    EXPECT_GE(pd[part]->lower(), pf[part]->lower() - tol);
                    EXPECT_LE(pd[part]->upper(), pf[part]->upper() + tol);
                    ++compared;
                }
            }
        }
        EXPECT_GT(compared, 200);
    }
    // a full E keeps the full solve and every product
    model::MarginEnclosureModel<Interval> general;
    ASSERT_TRUE(model::makeMarginEnclosureModel(*generalRobot(), general));
    EXPECT_FALSE(general.loadShapeDiagonal);
}

TEST(SegmentCertifier, CertifiedSegmentsAgreeWithDenseSamplesAndRefutationsAreReal)
{
    // random segments of the general hexapod, zyz and tilt-torsion: a certified one has every dense sample
    // above the threshold with at least the certified minimum; a refuted one has a truly infeasible pose
    const auto base = generalRobot();
    std::mt19937 rng(9);
    int certified = 0, refuted = 0;
    for (auto o : {model::Orientation::TiltTorsion, model::Orientation::ZYZ})
    {
        const auto m = withOrientation(*base, o);
        const Pose q0 = generalStart(*m);
        const model::SegmentCertifier certifier(m, Margins::Zero());
        model::HexapodData data;
        for (int rep = 0; rep < 25; ++rep)
        {
            const Pose a = test::randomPoseNear(rng, q0, 5, 0.05);
            const Pose b = test::randomPoseNear(rng, a, 20, 0.3);
            const SegmentCertificate s = certifier.certifyPoses(a, b);
            if (s.outcome == SegmentCertificate::Outcome::Certified)
            {
                ++certified;
                for (int k = 0; k <= 400; ++k)
                {
                    model::computeFeasibility(*m, a + (b - a) * (k / 400.0), data);
                    EXPECT_FALSE(data.singular);
                    EXPECT_GE(data.minMargin, s.minLowerBound - 1e-9);
                }
            }
            else if (s.outcome == SegmentCertificate::Outcome::Refuted)
            {
                ++refuted;
                model::computeFeasibility(*m, s.violationPose, data);
                EXPECT_TRUE(data.singular || data.margins[s.violationIndex] < 0);
                EXPECT_GE(s.violationAt, s.certifiedUpTo);
            }
        }
    }
    EXPECT_GT(certified, 5) << refuted << " refuted";
    EXPECT_GT(refuted, 2) << certified << " certified";
}

TEST(SegmentCertifier, RefutesTheBandOfRobot1NoPath)
{
    // the segment of issue 9: starts and ends feasible, crosses det J = 0 around t = 0.5-0.6
    const auto pb = test::loadPaperProblem("robot1_nopath");
    Pose a = pb.start, b = pb.start;
    a[3] = -1.99996;
    a[4] = 1.41003;
    b[3] = -1.84728;
    b[4] = 1.47127;
    model::HexapodData d;
    model::computeFeasibility(*pb.model, a, d);
    ASSERT_TRUE(d.feasible);
    model::computeFeasibility(*pb.model, b, d);
    ASSERT_TRUE(d.feasible);
    const model::SegmentCertifier certifier(pb.model, Margins::Zero());
    const SegmentCertificate s = certifier.certifyPoses(a, b);
    ASSERT_EQ(s.outcome, SegmentCertificate::Outcome::Refuted);
    EXPECT_GT(s.violationAt, 0.3);
    EXPECT_LT(s.violationAt, 0.7);
    EXPECT_GE(s.violationAt, s.certifiedUpTo);
    EXPECT_LT(s.violationUpperBound, 0);
    model::computeFeasibility(*pb.model, s.violationPose, d);
    EXPECT_FALSE(d.feasible);

    const model::PathCertificate pc = model::certifyPath(pb.model, {pb.start, a, b});
    EXPECT_FALSE(pc.certified);
    EXPECT_TRUE(pc.refuted);
    EXPECT_EQ(pc.refutedSegment, 1u);
}

TEST(SegmentCertifier, CertifiesAShortFeasibleSegmentWithAPositiveBound)
{
    const auto pb = test::loadPaperProblem("robot1_qs_qg");
    Pose b = pb.start;
    b[3] += 0.05;
    const model::PathCertificate pc = model::certifyPath(pb.model, {pb.start, b});
    ASSERT_TRUE(pc.certified);
    EXPECT_EQ(pc.undecidedSegments, 0u);
    model::HexapodData d;
    double sampledMin = 1e300;
    for (int k = 0; k <= 1000; ++k)
    {
        model::computeFeasibility(*pb.model, pb.start + (b - pb.start) * (k / 1000.0), d);
        sampledMin = std::min(sampledMin, d.minMargin);
    }
    EXPECT_GT(pc.certifiedMinMargin, 0);
    EXPECT_LE(pc.certifiedMinMargin, sampledMin);
    EXPECT_GT(pc.certifiedMinMargin, sampledMin - 0.05 * std::abs(sampledMin)) << "bound far from the samples";
    // a threshold above the sampled minimum cannot be certified
    const model::PathCertificate high = model::certifyPath(pb.model, {pb.start, b}, sampledMin + 1e-3);
    EXPECT_FALSE(high.certified);
}

TEST(SegmentCertifier, UndecidedIsCountedNeverCertified)
{
    // a segment whose smallest margin touches the threshold: with the threshold at the sampled minimum and a
    // shallow bisection it can be neither proved nor refuted
    const auto pb = test::loadPaperProblem("robot1_qs_qg");
    Pose b = pb.start;
    b[3] += 0.2;
    b[4] += 0.1;
    model::HexapodData d;
    double sampledMin = 1e300;
    for (int k = 0; k <= 2000; ++k)
    {
        model::computeFeasibility(*pb.model, pb.start + (b - pb.start) * (k / 2000.0), d);
        sampledMin = std::min(sampledMin, d.minMargin);
    }
    model::CertifierLimits lim;
    lim.maxDepth = 3;
    const model::PathCertificate pc = model::certifyPath(pb.model, {pb.start, b}, sampledMin - 1e-12, lim);
    EXPECT_FALSE(pc.certified);
    EXPECT_FALSE(pc.refuted);
    EXPECT_EQ(pc.undecidedSegments, 1u);
    EXPECT_TRUE(std::isnan(pc.certifiedMinMargin));
}

TEST(PoseMotionChecker, RejectsTheBandOfRobot1NoPathAtEveryResolution)
{
    const auto pb = test::loadPaperProblem("robot1_nopath");
    const auto motion = problem::makeMotionMap(pb, problem::defaultPositionScale(pb));
    Pose a = pb.start, b = pb.start;
    a[3] = -1.99996;
    a[4] = 1.41003;
    b[3] = -1.84728;
    b[4] = 1.47127;
    for (double res : {0.005, 0.05, 0.2, 0.5})
    {
        manifold::PoseMotionChecker checker(pb.model, motion, res);
        EXPECT_FALSE(checker.checkPoses(a, b).valid) << "pose segment, resolution " << res;
        EXPECT_FALSE(checker.checkMotion(motion.coordinates(a), motion.coordinates(b)).valid)
            << "motion segment, resolution " << res;
    }
}

TEST(PoseMotionChecker, BandJumpFromWellInside)
{
    // on the line qs -> (-1.2, 2.0) det J changes sign once; the feasible pose of largest tension margin on
    // either side (both well inside 𝒞, margins ~0.06 N of a 0.45 N range) are joined by a motion that
    // crosses the band: rejected whatever the resolution
    const auto pb = test::loadPaperProblem("robot1_nopath");
    const auto motion = problem::makeMotionMap(pb, problem::defaultPositionScale(pb));
    model::HexapodData d;
    double prevDet = 0, bestA = -1, bestB = -1;
    Pose A = pb.start, B = pb.goal;
    bool crossed = false;
    for (int k = 0; k <= 4000; ++k)
    {
        const Pose q = pb.start + (pb.goal - pb.start) * (k / 4000.0);
        model::computeFeasibility(*pb.model, q, d);
        crossed = crossed || (k > 0 && prevDet * d.detJ < 0);
        prevDet = d.detJ;
        if (!d.feasible)
            continue;
        const double mt = d.margins.tail<12>().minCoeff();
        (crossed ? bestB : bestA) = std::max(crossed ? bestB : bestA, mt);
        if (mt == (crossed ? bestB : bestA))
            (crossed ? B : A) = q;
    }
    ASSERT_TRUE(crossed);
    ASSERT_GT(bestA, 0.04);
    ASSERT_GT(bestB, 0.04);
    for (double res : {0.005, 0.05, 0.2, 0.5, 2.0})
    {
        manifold::PoseMotionChecker checker(pb.model, motion, res);
        const auto c = checker.checkPoses(A, B);
        EXPECT_FALSE(c.valid) << "band jumped at resolution " << res;
        EXPECT_FALSE(c.certified);
        // the sampled test alone (the verifier's) is what a coarse resolution could fool
        checker.setCertify(false);
        const auto s = checker.checkPoses(A, B);
        if (s.valid)
            std::cout << "[ note ] sampled test alone accepts the band crossing at resolution " << res << "\n";
    }
}

TEST(PoseMotionChecker, PlannersAtCoarseResolutionReturnNoRefutablePath)
{
    // robot1_nopath has no path (det J has opposite signs at start and goal). With motion_resolution = 0.5 the
    // sampled test alone let rrtconnect:pointwise answer "Exact solution"; with the bounded-step stage no
    // planner may return a path the certifier refutes. Seeded; bounded by time (RRT) or charts (A*).
    const auto pb = test::loadPaperProblem("robot1_nopath");
    const std::vector<std::pair<std::string, problem::ParamMap>> runs = {
        {"rrtconnect:pointwise", {{"motion_resolution", "0.5"}}},
        {"rrtconnect:atlas", {{"motion_resolution", "0.5"}}},
        {"atlas-astar", {{"motion_resolution", "0.5"}, {"max_charts", "300"}}}};
    for (const auto &[spec, params] : runs)
    {
        problem::seedRandom(3);
        problem::PlanningContext ctx(pb, spec, params);
        ASSERT_TRUE(ctx.checker()->certify());
        const problem::PlanResult r = problem::solve(ctx, spec == "atlas-astar" ? 60.0 : 1.5);
        EXPECT_FALSE(r.solved) << spec << ": " << r.status;
        if (r.solved)
        {
            const model::PathCertificate c = model::certifyPath(pb.model, r.path);
            EXPECT_FALSE(c.refuted) << spec << " returned a path refuted at segment " << c.refutedSegment;
        }
    }
}

