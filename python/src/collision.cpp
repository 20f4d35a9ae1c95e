/// \file
/// Bindings of the collision layer (include/cablenav/collision/): the geometry of a problem for drawing, and
/// FCL checks of poses and motions. Exposed as cablenav._core.collision_*; used by cablenav.show and the tests.

#include <cmath>
#include <string>
#include <vector>

#include "bindings.h"

#include "cablenav/Errors.h"
#include "cablenav/collision/CollisionChecker.h"
#include "cablenav/problem/PathVerifier.h"
#include "cablenav/problem/ProblemFile.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace cablenav::python
{
    namespace
    {
        using RowMatX3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
        using RowMatX3i = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
        using RowMat4 = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>;

        const char *kindName(collision::Shape::Kind k)
        {
            switch (k)
            {
                case collision::Shape::Kind::Box:
                    return "box";
                case collision::Shape::Kind::Sphere:
                    return "sphere";
                case collision::Shape::Kind::Cylinder:
                    return "cylinder";
                case collision::Shape::Kind::Mesh:
                    return "mesh";
            }
            return "?";
        }

        nb::dict shapeDict(const collision::Shape &s)
        {
            nb::dict d;
            d["kind"] = kindName(s.kind);
            d["size"] = Vec3(s.size);
            d["placement"] = RowMat4(s.placement.matrix());
            if (s.mesh)
            {
                RowMatX3 v(static_cast<Eigen::Index>(s.mesh->vertices.size()), 3);
                for (std::size_t k = 0; k < s.mesh->vertices.size(); ++k)
                    v.row(static_cast<Eigen::Index>(k)) = s.mesh->vertices[k].transpose();
                RowMatX3i t(static_cast<Eigen::Index>(s.mesh->triangles.size()), 3);
                for (std::size_t k = 0; k < s.mesh->triangles.size(); ++k)
                    t.row(static_cast<Eigen::Index>(k)) = s.mesh->triangles[k].transpose();
                d["vertices"] = v;
                d["triangles"] = t;
                d["path"] = s.mesh->path;
            }
            return d;
        }

        const collision::CollisionChecker &checker(const problem::Problem &pb)
        {
            if (!pb.collision)
                throw InputError(pb.file + ": the problem has no geometry (obstacle.NAME, platform.shape, ... keys)");
            return *pb.collision;
        }

        Pose toPose(const Eigen::VectorXd &q)
        {
            if (q.size() != 6 || !q.allFinite())
                throw InputError("pose: expected 6 finite numbers x y z phi theta sigma");
            return Pose(q);
        }

        nb::dict motionDict(const collision::MotionCollision &c)
        {
            nb::dict d;
            d["valid"] = c.valid;
            d["undecided"] = c.undecided;
            d["at"] = c.at;
            d["pose"] = Vec6(c.pose);
            d["bodies"] = std::vector<std::string>{c.bodyA, c.bodyB};
            d["min_distance"] = c.minDistance;
            d["steps"] = c.steps;
            d["queries"] = c.queries;
            d["description"] = c.describe();
            return d;
        }
    }  // namespace

    void bind_collision(nb::module_ &m)
    {
        using problem::PathVerification;
        using problem::Problem;
        m.def(
            "collision_geometry",
            [](const Problem &pb) -> nb::object {
                if (!pb.geometry)
                    return nb::none();
                nb::dict d;
                nb::list obs;
                for (const auto &o : pb.geometry->obstacles)
                {
                    nb::dict od = shapeDict(o.shape);
                    od["name"] = o.name;
                    obs.append(od);
                }
                d["obstacles"] = obs;
                d["platform"] = pb.geometry->platform ? nb::object(shapeDict(*pb.geometry->platform)) : nb::none();
                d["cable_radius"] = pb.geometry->cableRadius;
                d["cable_cable"] = pb.geometry->cableCable;
                d["cable_platform"] = pb.geometry->cablePlatform;
                d["anchor_exclusion"] = pb.collision->anchorExclusion();
                d["platform_radius"] = pb.collision->platformRadius();
                d["contact_tolerance"] = pb.collision->contactTolerance();
                d["pairs"] = pb.collision->pairNames();
                return d;
            },
            "problem"_a,
            "The problem's geometry as a dict (obstacles with kind, size, placement 4x4 in the base frame, mesh vertices "
            "and triangles; platform in the platform frame; cable radius; flags), or None without geometry keys.");
        m.def(
            "collision_check_pose",
            [](const Problem &pb, const Eigen::VectorXd &q) {
                const auto r = checker(pb).checkPose(toPose(q), false);
                nb::dict d;
                d["collides"] = r.collides;
                d["distance"] = r.distance;
                d["bodies"] = std::vector<std::string>{r.bodyA, r.bodyB};
                return d;
            },
            "problem"_a, "pose"_a,
            "FCL check of one pose: collides, the smallest distance (length unit) and the pair of bodies it is between "
            "(a colliding pair if any).");
        m.def(
            "collision_pair_distances",
            [](const Problem &pb, const Eigen::VectorXd &q) {
                const auto &c = checker(pb);
                nb::dict d;
                const auto names = c.pairNames();
                const auto dist = c.pairDistances(toPose(q));
                for (std::size_t k = 0; k < names.size(); ++k)
                    d[names[k].c_str()] = dist[k];
                return d;
            },
            "problem"_a, "pose"_a, "FCL distance of every checked pair of bodies at a pose, {\"A | B\": distance}.");
        m.def(
            "collision_check_motion",
            [](const Problem &pb, const Eigen::VectorXd &q0, const Eigen::VectorXd &q1) {
                const auto &c = checker(pb);
                const Pose a = toPose(q0), b = toPose(q1);
                collision::MotionCollision r;
                {
                    nb::gil_scoped_release release;
                    r = c.checkPoses(a, b);
                }
                return motionDict(r);
            },
            "problem"_a, "q0"_a, "q1"_a,
            "Conservative advancement on the straight pose segment q0 -> q1 (phi, sigma the short way): valid (proven "
            "collision-free), or the first contact (at, pose, bodies).");
        // the verifier's collision fields, on the class core.cpp binds
        nb::object property = nb::module_::import_("builtins").attr("property");
        nb::object cls = nb::borrow(nb::type<PathVerification>());
        cls.attr("collision_checked") =
            property(nb::cpp_function([](const PathVerification &v) { return v.collisionChecked; }, nb::is_method()));
        cls.attr("collision_free") =
            property(nb::cpp_function([](const PathVerification &v) { return v.collisionFree; }, nb::is_method()));
        cls.attr("collision_segment") =
            property(nb::cpp_function([](const PathVerification &v) { return v.collisionSegment; }, nb::is_method()));
        cls.attr("min_obstacle_distance") = property(
            nb::cpp_function([](const PathVerification &v) { return v.minObstacleDistance; }, nb::is_method()));
        cls.attr("collision") =
            property(nb::cpp_function([](const PathVerification &v) { return motionDict(v.collision); }, nb::is_method()));
    }
}  // namespace cablenav::python
