/// \file
/// Bindings of the problem layer (include/cablenav/problem/): problem files, path verification and I/O,
/// planning contexts and solve().

#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bindings.h"
#include "cablenav/Errors.h"
#include "cablenav/manifold/PoseMotionChecker.h"
#include "cablenav/model/Pose.h"
#include "cablenav/planning/ContinuationPlanner.h"
#include "cablenav/problem/Parameters.h"
#include "cablenav/problem/PathVerifier.h"
#include "cablenav/problem/Planning.h"
#include "cablenav/problem/PlanningContext.h"
#include "cablenav/problem/ProblemFile.h"
#include "cablenav/problem/TaskSpace.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace cablenav::python
{
    using problem::Problem;
    using problem::SphereTask;

    std::vector<std::string> fixedNames(const Problem &pb)
    {
        std::vector<std::string> names;
        for (int j = 0; j < 6; ++j)
            if (pb.fixed[j])
                names.push_back(model::poseCoordinateNames()[j]);
        return names;
    }

    // ----------------------------------------------------------------------------------------------- problem

    void bind_problem_files(nb::module_ &m)
    {
        nb::class_<SphereTask>(m, "SphereTask",
                               "The sphere task of Eq. 17: p = center + radius (cos a2 cos a1, cos a2 sin a1, "
                               "-sin a2), phi = a1 - pi, theta = pi/2 - a2, sigma = 0 (or free).")
            .def_prop_ro("center", [](const SphereTask &s) -> Vec3 { return s.center; }, "r_c, (3,).")
            .def_ro("radius", &SphereTask::radius, "r_s (length unit).")
            .def_ro("torsion_free", &SphereTask::torsionFree, "Whether sigma is a free coordinate (else 0).")
            .def("pose", &SphereTask::canonicalPose, "a1"_a, "a2"_a, "sigma"_a = 0.0,
                 "Pose (6,) for lambda = (a1, a2) and torsion sigma (ignored unless torsion_free).")
            .def("lambda_of", &SphereTask::lambda, "q"_a, "lambda = (a1, a2) of a pose, from its position.")
            .def(
                "residual",
                [](const SphereTask &s, const Vec6 &q, const std::string &orientation) {
                    return s.residual(q, model::orientationFromString(orientation));
                },
                "q"_a, "orientation"_a = "tilt-torsion",
                "Distance of a pose from the task (length unit), its angles read in `orientation`; 0 on it.")
            .def("__repr__", [](const SphereTask &s) {
                return "SphereTask(center=" + fmtVec(s.center) + ", radius=" + fmt(s.radius) +
                       ", torsion_free=" + (s.torsionFree ? "True" : "False") + ")";
            });

        auto sphereOf = [](const Problem &pb) -> const SphereTask * {
            return pb.motion == problem::MotionType::Sphere ? &pb.sphere : nullptr;
        };
        auto sphereCopy = [sphereOf](const Problem &pb) -> std::optional<SphereTask> {
            if (const SphereTask *s = sphereOf(pb))
                return *s;
            return std::nullopt;
        };

        nb::class_<Problem>(m, "Problem",
                            "Everything a problem file says: robot, load, limits, motion constraint, start and goal. "
                            "Read-only; made by load_problem() or parse_problem().")
            .def_ro("name", &Problem::name)
            .def_ro("file", &Problem::file, "Path the problem was read from.")
            .def_ro("units", &Problem::units, "Length unit of every length: \"mm\" or \"m\".")
            .def_prop_ro("orientation", [](const Problem &pb) { return model::toString(pb.model->orientation()); },
                         "\"tilt-torsion\" or \"zyz\".")
            .def_prop_ro("motion", [](const Problem &pb) { return problem::toString(pb.motion); },
                         "\"free\", \"slice\" or \"sphere\".")
            .def_prop_ro("fixed", &fixedNames, "Pose coordinates a slice holds at the start's values, in pose order.")
            .def_prop_ro("cost", [](const Problem &pb) { return problem::toString(pb.cost); },
                         "\"so3\", \"euclidean\" or \"great-circle\".")
            .def_prop_ro("start", [](const Problem &pb) -> Vec6 { return pb.start; }, "Start pose, (6,).")
            .def_prop_ro("goal", [](const Problem &pb) -> Vec6 { return pb.goal; }, "Goal pose, (6,).")
            .def_prop_ro("motion_dimension", &Problem::motionDimension,
                         "Number of free pose coordinates (6, 6 - len(fixed), 2 or 3 on the sphere).")
            .def_prop_ro("model", [](const Problem &pb) { return pb.model; }, "The robot and its load.")
            .def_prop_ro("base_anchors", [](const Problem &pb) { return anchors(pb.model->base()); },
                         "a_i in F1, (6, 3).")
            .def_prop_ro("platform_anchors", [](const Problem &pb) { return anchors(pb.model->platform()); },
                         "b_i in F2, (6, 3).")
            .def_prop_ro(
                "length_limits",
                [](const Problem &pb) { return limitPairs(pb.model->limits().lengthLo, pb.model->limits().lengthHi); },
                "(lo, hi) per cable, (6, 2).")
            .def_prop_ro("tension_limits",
                         [](const Problem &pb) {
                             return limitPairs(pb.model->limits().tensionLo, pb.model->limits().tensionHi);
                         },
                         "(lo, hi) per cable (N), (6, 2).")
            .def_prop_ro("load_wrench", [](const Problem &pb) -> Vec6 { return pb.model->load().center; },
                         "load.wrench, (6,).")
            .def_prop_ro("load_point", [](const Problem &pb) -> Vec3 { return pb.model->loadPoint(); },
                         "load.point in F2, (3,).")
            .def_prop_ro("load_shape", [](const Problem &pb) -> RowMat6 { return pb.model->load().shape; },
                         "load.shape as a (6, 6) matrix.")
            .def_prop_ro("contact_wrench",
                         [](const Problem &pb) -> std::optional<Vec6> {
                             if (!pb.model->contact())
                                 return std::nullopt;
                             return pb.model->contact()->center;
                         },
                         "contact.wrench (6,), or None.")
            .def_prop_ro("contact_shape",
                         [](const Problem &pb) -> std::optional<RowMat6> {
                             if (!pb.model->contact())
                                 return std::nullopt;
                             return RowMat6(pb.model->contact()->shape);
                         },
                         "contact.shape (6, 6), or None.")
            .def_prop_ro("sphere", sphereCopy,
                         "The sphere task (motion = sphere), or None.")
            .def_prop_ro("sphere_center",
                         [sphereOf](const Problem &pb) -> std::optional<Vec3> {
                             if (const SphereTask *s = sphereOf(pb))
                                 return s->center;
                             return std::nullopt;
                         },
                         "sphere.center (3,) (motion = sphere), or None.")
            .def_prop_ro("sphere_radius",
                         [sphereOf](const Problem &pb) -> std::optional<double> {
                             if (const SphereTask *s = sphereOf(pb))
                                 return s->radius;
                             return std::nullopt;
                         },
                         "sphere.radius (motion = sphere), or None.")
            .def_prop_ro("sphere_torsion_free",
                         [sphereOf](const Problem &pb) -> std::optional<bool> {
                             if (const SphereTask *s = sphereOf(pb))
                                 return s->torsionFree;
                             return std::nullopt;
                         },
                         "sphere.torsion = free (motion = sphere), or None.")
            .def_ro("manifold", &Problem::manifold, "\"full\", \"reduced\" or \"\" (the manifold layer's default).")
            .def_prop_ro("clearance_tension",
                         [](const Problem &pb) -> std::optional<double> {
                             if (pb.clearanceTension < 0)
                                 return std::nullopt;
                             return pb.clearanceTension;
                         },
                         "clearance.tension (N), or None for the default.")
            .def_prop_ro("clearance_length",
                         [](const Problem &pb) -> std::optional<double> {
                             if (pb.clearanceLength < 0)
                                 return std::nullopt;
                             return pb.clearanceLength;
                         },
                         "clearance.length (length unit), or None for the default.")
            .def_ro("sections", &Problem::sections,
                    "Keys of the other sections ([planner], [benchmark], ...) as \"section.key\" -> value.")
            .def_ro("keys", &Problem::keys, "Every [problem] key as given in the file.")
            .def("__repr__", [](const Problem &pb) {
                std::string fixed;
                for (const auto &n : fixedNames(pb))
                    fixed += (fixed.empty() ? "" : ", ") + quote(n);
                std::string s = "Problem(name=" + quote(pb.name) + ", file=" + quote(pb.file) +
                                ", units=" + quote(pb.units) +
                                ", orientation=" + quote(model::toString(pb.model->orientation())) +
                                ", motion=" + quote(problem::toString(pb.motion));
                if (pb.motion == problem::MotionType::Slice)
                    s += ", fixed=[" + fixed + "]";
                if (pb.motion == problem::MotionType::Sphere)
                    s += ", sphere=(center=" + fmtVec(pb.sphere.center) + ", radius=" + fmt(pb.sphere.radius) +
                         (pb.sphere.torsionFree ? ", torsion free)" : ")");
                s += ", dimension=" + std::to_string(pb.motionDimension()) + ", cost=" +
                     quote(problem::toString(pb.cost)) + ", start=" + fmtVec(pb.start) + ", goal=" + fmtVec(pb.goal) +
                     ")";
                return s;
            });

        m.def(
            "load_problem", [](const std::filesystem::path &path) { return problem::loadProblem(path.string()); },
            "path"_a,
            "Read a problem file (OMPL.app-style INI, section [problem]). Raises ProblemFileError naming the file, "
            "the key and the expected form; a missing or unreadable file is a ProblemFileError too.");
        m.def(
            "parse_problem",
            [](const std::string &text, const std::string &name) {
                std::istringstream in(text);
                return problem::parseProblem(in, name);
            },
            "text"_a, "name"_a = "<string>", "Parse problem text; name stands for the file name in error messages.");
        m.def("problem_keys", &problem::problemKeys, "The keys recognised in [problem].");
    }

    void bind_problem_verify(nb::module_ &m)
    {
        using manifold::SegmentCheck;
        using problem::PathVerification;
        nb::class_<SegmentCheck>(m, "SegmentCheck",
                                 "Result of checking motions with the closed-form margins (margins in mixed units: "
                                 "length unit for lengths, N for tensions).")
            .def_ro("valid", &SegmentCheck::valid, "Every sample wrench-feasible.")
            .def_ro("min_margin", &SegmentCheck::minMargin, "Smallest raw margin over the samples.")
            .def_ro("min_margin_index", &SegmentCheck::minMarginIndex, "Which margin (0..23, see margin_names()).")
            .def_prop_ro("min_margin_name", [](const SegmentCheck &c) { return std::string(model::marginName(c.minMarginIndex)); })
            .def_ro("min_margin_at", &SegmentCheck::minMarginAt, "Segment parameter t in [0, 1] of the smallest margin.")
            .def_prop_ro("min_margin_pose", [](const SegmentCheck &c) -> Vec6 { return c.minMarginPose; })
            .def_ro("min_tension_margin", &SegmentCheck::minTensionMargin, "Smallest tension margin (N).")
            .def_ro("first_violation_at", &SegmentCheck::firstViolationAt, "t of the first infeasible sample, -1 if none.")
            .def_prop_ro("first_violation_pose", [](const SegmentCheck &c) -> Vec6 { return c.firstViolationPose; })
            .def_ro("first_violation_index", &SegmentCheck::firstViolationIndex,
                    "The margin that failed first (-1: singular J, or no violation).")
            .def_ro("samples", &SegmentCheck::samples, "Closed-form evaluations.")
            .def_ro("violations", &SegmentCheck::violations, "Infeasible samples.");

        nb::class_<PathVerification>(m, "PathVerification", "Result of verify_path().")
            .def_ro("feasible", &PathVerification::feasible)
            .def_ro("check", &PathVerification::check)
            .def_ro("poses", &PathVerification::poses)
            .def_ro("first_violation_segment", &PathVerification::firstViolationSegment)
            .def_ro("resolution", &PathVerification::resolution,
                    "Resolution of the check (ambient units): the largest step between samples.")
            .def_ro("min_margin_segment", &PathVerification::minMarginSegment,
                    "Segment of the smallest margin (check.min_margin_at is its parameter t).")
            .def_ro("length", &PathVerification::length, "Path length in the problem's cost metric.")
            .def_ro("motion_residual", &PathVerification::motionResidual,
                    "Largest distance of a pose from the motion constraint.")
            .def("describe_violation", &PathVerification::describeViolation,
                 "One-line description of the first violation (\"\" if none).");

        m.attr("MOTION_RESOLUTION") = manifold::magic::motionResolution;
        m.attr("OUTPUT_STEP") = problem::magic::outputStep;
        m.def(
            "verify_path",
            [](const Problem &pb, const PoseArray &poses, std::optional<double> resolution, bool scanAll) {
                if (resolution && (!(*resolution > 0) || !std::isfinite(*resolution)))
                    throw InputError("resolution: expected a positive number, got " + fmt(*resolution));
                std::vector<Pose> q = poseList(poses);
                nb::gil_scoped_release release;
                return problem::verifyPath(pb, q, resolution, scanAll);
            },
            "problem"_a, "poses"_a.noconvert(), "resolution"_a = nb::none(),
            "scan_all"_a = true,
            "Verify a path (C-contiguous float64 (K, 6) poses): every straight pose segment between consecutive "
            "poses (phi, sigma the short way round) checked with the closed-form margins, adaptive steps of at most "
            "`resolution` ambient units. cablenav.verify_path() is the friendly front end.");
        m.def(
            "path_length", [](const Problem &pb, const PoseArray &poses) { return problem::pathLength(pb, poseList(poses)); },
            "problem"_a, "poses"_a.noconvert(), "Length of a pose path in the problem's cost metric.");
        m.def(
            "step_costs",
            [](const Problem &pb, const PoseArray &poses) {
                const std::vector<double> c = problem::stepCosts(pb, poseList(poses));
                return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(c.data(), static_cast<Eigen::Index>(c.size())));
            },
            "problem"_a, "poses"_a.noconvert(), "Cost of each step of a pose path, (K - 1,); their sum is path_length.");
        m.def(
            "read_path_csv", [](const std::filesystem::path &file) { return poseRows(problem::readPathCsv(file.string())); },
            "file"_a, "Read a path file (header x,y,z,phi,theta,sigma, extra columns ignored) as (K, 6).");
        m.def(
            "write_path_csv",
            [](const std::filesystem::path &file, const PoseArray &poses) {
                problem::writePathCsv(file.string(), poseList(poses));
            },
            "file"_a, "poses"_a.noconvert(), "Write poses with the header x,y,z,phi,theta,sigma (full precision), angles wrapped.");
    }

    void bind_problem_planning(nb::module_ &m)
    {
        using problem::PlanningContext;
        using problem::PlanResult;

        m.def("planner_names", &problem::plannerNames,
              "Planner names: atlas-astar, atlas-gbf (the continuation planner) and OMPL's geometric planners.");
        m.def("space_names", &problem::spaceNames, "Space names accepted after \"planner:\".");
        auto infos = [](const std::vector<problem::ParameterInfo> &table) {
            std::vector<std::map<std::string, std::string>> out;
            for (const auto &p : table)
                out.push_back({{"owner", p.owner},
                               {"name", p.name},
                               {"qualified_name", p.qualifiedName()},
                               {"type", problem::toString(p.type)},
                               {"default", p.defaultValue},
                               {"range", p.range},
                               {"doc", p.doc}});
            return out;
        };
        m.def(
            "parameters_for", [infos](const std::string &spec) { return infos(problem::parametersFor(spec)); },
            "spec"_a,
            "The parameters that apply to a planner on a space (dicts: owner, name, qualified_name, type, default, "
            "range, doc), OMPL planner parameters included.");
        m.def(
            "declared_parameters", [infos]() { return infos(problem::declaredParameters()); },
            "cablenav's own declared parameters (owners problem, space, continuation).");
        m.def("seed_random", &problem::seedRandom, "seed"_a,
              "Seed OMPL's random number generators (those created afterwards: call before building a context).");
        m.def("default_position_scale", &problem::defaultPositionScale, "problem"_a,
              "Length unit per ambient unit of the position coordinates (half the characteristic length).");
        m.def(
            "motion_map",
            [](const Problem &pb, const std::optional<double> &positionScale) {
                const double scale = positionScale ? *positionScale : problem::defaultPositionScale(pb);
                if (!(scale > 0) || !std::isfinite(scale))
                    throw InputError("position_scale: expected a positive number, got " + fmt(scale));
                return problem::makeMotionMap(pb, scale);
            },
            "problem"_a, "position_scale"_a = nb::none(),
            "The motion map of a problem (slice at the start, sphere task, or free); position_scale defaults to "
            "default_position_scale(problem).");
        m.def("default_position_bound", &problem::defaultPositionBound, "problem"_a,
              "Default bound of the position coordinates (length unit).");

        nb::class_<PlanResult>(m, "PlanResult", "What one planning run produced, verified (see cablenav.plan()).")
            .def_ro("planner", &PlanResult::planner)
            .def_ro("status", &PlanResult::status)
            .def_ro("message", &PlanResult::message)
            .def_ro("solved", &PlanResult::solved)
            .def_ro("verified", &PlanResult::verified)
            .def_ro("time", &PlanResult::time)
            .def_ro("states", &PlanResult::states)
            .def_ro("charts", &PlanResult::charts)
            .def_prop_ro("path", [](const PlanResult &r) { return poseRows(r.path); }, "The densified path, (K, 6).")
            .def_ro("verification", &PlanResult::verification);

        nb::class_<PlanningContext>(m, "PlanningContext",
                                    "A problem with one (planner, space): OMPL space, setup, validity checker and "
                                    "pose-space motion validator. Reusable: set_query() keeps the atlas.")
            .def(
                "__init__",
                [](PlanningContext *self, const Problem &pb, const std::string &spec, const problem::ParamMap &params,
                   const std::optional<std::string> &manifold) {
                    if (!manifold)
                    {
                        new (self) PlanningContext(pb, spec, params);  // errors: InputError (and ompl::Exception)
                        return;
                    }
                    Problem other = pb;
                    other.manifold = *manifold;
                    new (self) PlanningContext(other, spec, params);
                },
                "problem"_a, "spec"_a, "params"_a = problem::ParamMap{}, "manifold"_a = nb::none(),
                "Validate and build; raises InputError naming what is wrong (planner, space, parameter, start or "
                "goal). manifold: \"reduced\" or \"full\" instead of the problem's manifold key.")
            .def_prop_ro("spec", &PlanningContext::spec)
            .def_prop_ro("planner_name", &PlanningContext::plannerName)
            .def_prop_ro("space", [](const PlanningContext &c) { return problem::toString(c.spaceKind()); })
            .def_prop_ro("constrained", &PlanningContext::constrained)
            .def_prop_ro("position_bound", &PlanningContext::positionBound)
            .def_prop_ro("motion_resolution", [](const PlanningContext &c) { return c.checker()->resolution(); },
                         "Resolution of the context's pose-space motion checker (ambient units), the one solve() "
                         "verifies its path with.")
            .def_prop_ro("charts", &PlanningContext::charts, "Charts of the atlas (0 for other spaces).")
            .def_prop_ro("problem", [](const PlanningContext &c) { return c.problem(); },
                         "A copy of the context's problem (start and goal of the current query).")
            .def_prop_ro("motion", [](const PlanningContext &c) { return c.motion(); },
                         "The context's motion map (a copy).")
            .def_prop_ro("motion_dimension", [](const PlanningContext &c) { return c.motion().dimension(); })
            .def_prop_ro("motion_names", [](const PlanningContext &c) { return c.motion().names(); })
            .def(
                "motion_pose",
                [](const PlanningContext &c, const Eigen::VectorXd &y) -> Vec6 {
                    if (y.size() != static_cast<Eigen::Index>(c.motion().dimension()))
                        throw InputError("motion_pose: expected " + std::to_string(c.motion().dimension()) +
                                         " motion coordinates");
                    return c.motion().pose(y);
                },
                "y"_a, "Pose of motion coordinates y.")
            .def(
                "motion_coordinates", [](const PlanningContext &c, const Vec6 &q) { return c.motion().coordinates(q); },
                "pose"_a, "Motion coordinates y of a pose.")
            .def_prop_ro("start_vector", [](const PlanningContext &c) { return c.startVector(); },
                         "Lifted start (ambient, or motion coordinates on the pointwise spaces).")
            .def_prop_ro("goal_vectors", [](const PlanningContext &c) { return c.goalVectors(); },
                         "Lifted goal copies (2 pi shifts).")
            .def_prop_ro(
                "constraint",
                [](const PlanningContext &c) -> std::optional<ConstraintHandle> {
                    if (!c.constraint())
                        return std::nullopt;
                    return ConstraintHandle{c.constraint(), c.positionBound()};
                },
                "The navigation constraint (None on the pointwise spaces).")
            .def("set_query", &PlanningContext::setQuery, "start"_a, "goal"_a,
                 "A new query on the same problem (validated as at construction); the atlas is kept.")
            .def_prop_ro("has_continuation", [](const PlanningContext &c) { return c.continuation() != nullptr; },
                         "Whether the planner is the continuation planner (atlas-astar / atlas-gbf).")
            .def_prop_ro(
                "last_message",
                [](const PlanningContext &c) { return c.continuation() ? c.continuation()->lastMessage() : std::string(); },
                "The continuation planner's explanation of its last solve (\"\" for other planners).")
            .def_prop_ro(
                "proved_infeasible",
                [](const PlanningContext &c) { return c.continuation() != nullptr && c.continuation()->provedInfeasible(); })
            .def_prop_ro(
                "chart_count",
                [](const PlanningContext &c) -> std::size_t { return c.continuation() ? c.continuation()->chartCount() : 0; },
                "Charts of the continuation planner's atlas (0 for other planners).")
            .def(
                "chart_info",
                [](const PlanningContext &c, std::size_t i) {
                    const auto *cp = c.continuation();
                    if (!cp)
                        throw InputError("chart_info: " + c.spec() + " is not the continuation planner");
                    if (i >= cp->chartCount())
                        throw InputError("chart_info: chart " + std::to_string(i) + " out of range (" +
                                         std::to_string(cp->chartCount()) + " charts)");
                    return cp->chartInfo(i);
                },
                "i"_a)
            .def(
                "audit_covering",
                [](const PlanningContext &c, unsigned int samples) {
                    const auto *cp = c.continuation();
                    if (!cp)
                        throw InputError("audit_covering: " + c.spec() + " is not the continuation planner");
                    if (samples == 0)
                        throw InputError("audit_covering: samples_per_chart must be positive");
                    const auto a = cp->auditCovering(samples);
                    nb::dict d;
                    d["charts"] = a.charts;
                    d["points"] = a.points;
                    d["uncovered"] = a.uncovered;
                    d["charts_with_uncovered"] = a.chartsWithUncovered;
                    return d;
                },
                "samples_per_chart"_a = 64,
                "The covering that \"no path\" rests on: points psi(0.999 r u) sampled on the balls of the closed charts "
                "(valid states only), and how many lie in no other chart (its ball and its psi). A dict: charts, points, "
                "uncovered, charts_with_uncovered.")
            .def(
                "chart_polygon",
                [](const PlanningContext &c, std::size_t i) {
                    const auto *cp = c.continuation();
                    if (!cp)
                        throw InputError("chart_polygon: " + c.spec() + " is not the continuation planner");
                    if (i >= cp->chartCount())
                        throw InputError("chart_polygon: chart " + std::to_string(i) + " out of range");
                    const auto poly = cp->chartPolygon(i);
                    return rowsOf(poly, cp->chartInfo(i).centre.size());
                },
                "i"_a, "Vertices of chart i's polytope mapped to the ambient space (unordered), (V, n).")
            .def(
                "atlas_table",
                [](const PlanningContext &c) {
                    const auto *cp = c.continuation();
                    if (!cp)
                        throw InputError("atlas: " + c.spec() + " is not the continuation planner (atlas-astar or atlas-gbf)");
                    return atlasTable(*cp, c.motion());
                },
                "The atlas as a dict: centres (N, n), y (N, m), poses (N, 6), radius, open, frontier (N,), and lists "
                "edges, polygons (V, n), polygon_y (V, m), polygon_poses (V, 6) per chart.")
            .def("__repr__", [](const PlanningContext &c) {
                return "PlanningContext(spec=" + quote(c.spec()) + ", problem=" + quote(c.problem().name) +
                       ", charts=" + std::to_string(c.charts()) + ")";
            });

        m.def(
            "solve",
            [](PlanningContext &c, double timeLimit) {
                if (!(timeLimit > 0) || !std::isfinite(timeLimit))
                    throw InputError("time limit: expected a positive number of seconds, got " + fmt(timeLimit));
                nb::gil_scoped_release release;
                return problem::solve(c, timeLimit);
            },
            "context"_a, "time_limit"_a,
            "Solve the context's query within time_limit seconds (GIL released), densify and verify the path.");
    }

    void bind_problem(nb::module_ &m)
    {
        bind_problem_files(m);
        bind_problem_verify(m);
        bind_problem_planning(m);
    }
}  // namespace cablenav::python
