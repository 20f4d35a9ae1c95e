/// \file
/// Bindings of the manifold layer (include/cablenav/manifold/): the navigation constraint of a problem.

#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "ConstraintTiming.h"
#include "bindings.h"
#include "cablenav/Errors.h"
#include "cablenav/manifold/MotionMap.h"
#include "cablenav/manifold/NavigationConstraint.h"
#include "cablenav/problem/PlanningContext.h"
#include "cablenav/problem/ProblemFile.h"
#include "cablenav/problem/TaskSpace.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace cablenav::python
{
    using problem::Problem;

    ConstraintHandle makeConstraint(const Problem &pb, const std::optional<std::string> &formulation,
                                    const std::optional<double> &positionScale, const std::optional<double> &positionBound)
    {
        const double scale = positionScale ? *positionScale : problem::defaultPositionScale(pb);
        if (!(scale > 0) || !std::isfinite(scale))
            throw InputError("position_scale: expected a positive number, got " + fmt(scale));
        const double bound = positionBound ? *positionBound : problem::defaultPositionBound(pb);
        if (!(bound > 0) || !std::isfinite(bound))
            throw InputError("position_bound: expected a positive number, got " + fmt(bound));
        ConstraintHandle h;
        h.c = manifold::makeNavigationConstraint(formulation ? *formulation : pb.manifold, pb.model,
                                                 problem::makeMotionMap(pb, scale), problem::makeClearance(pb));
        h.positionBound = bound;
        return h;
    }

    /// throws InputError unless n is the motion map's dimension
    void checkMotionCoordinates(const manifold::MotionMap &mm, Eigen::Index n, const char *what)
    {
        if (n != static_cast<Eigen::Index>(mm.dimension()))
            throw InputError(std::string(what) + ": expected " + std::to_string(mm.dimension()) +
                             " motion coordinates, got " + std::to_string(n));
    }

    void bind_manifold(nb::module_ &m)
    {
        using manifold::MotionMap;
        nb::class_<MotionMap>(m, "MotionMap",
                              "The motion constraint as a map y -> q(y) from the motion coordinates y to poses (a slice "
                              "keeps the free pose coordinates, positions divided by position_scale; the sphere task is "
                              "Eq. 17; a free motion keeps all six). Made by motion_map(problem) or "
                              "PlanningContext.motion.")
            .def_prop_ro("kind",
                         [](const MotionMap &mm) {
                             switch (mm.kind())
                             {
                                 case MotionMap::Kind::Slice:
                                     return std::string("slice");
                                 case MotionMap::Kind::Sphere:
                                     return std::string("sphere");
                                 default:
                                     return std::string("free");
                             }
                         },
                         "\"free\", \"slice\" or \"sphere\".")
            .def_prop_ro("dimension", &MotionMap::dimension, "Number of motion coordinates m.")
            .def_prop_ro("position_scale", &MotionMap::positionScale, "Length unit per ambient unit of positions.")
            .def_prop_ro("names", [](const MotionMap &mm) { return mm.names(); }, "Names of the motion coordinates.")
            .def_prop_ro("periodic", [](const MotionMap &mm) { return mm.periodicCoordinates(); },
                         "Indices of y that are angles of period 2*pi.")
            .def(
                "pose",
                [](const MotionMap &mm, const Eigen::VectorXd &y) -> Vec6 {
                    checkMotionCoordinates(mm, y.size(), "pose: y");
                    return mm.pose(y);
                },
                "y"_a, "q(y), (6,); angles not wrapped.")
            .def(
                "poses",
                [](const MotionMap &mm, const RowMatX &ys) {
                    checkMotionCoordinates(mm, ys.cols(), "poses: y");
                    PoseRows q(ys.rows(), 6);
                    for (Eigen::Index k = 0; k < ys.rows(); ++k)
                        q.row(k) = mm.pose(ys.row(k).transpose()).transpose();
                    return q;
                },
                "y"_a, "q(y) of every row of an (N, m) array, (N, 6); angles not wrapped.")
            .def("coordinates", [](const MotionMap &mm, const Vec6 &q) { return mm.coordinates(q); }, "pose"_a,
                 "y of a pose on the motion constraint, (m,).")
            .def(
                "coordinates_of",
                [](const MotionMap &mm, const PoseArray &poses) {
                    const std::vector<Pose> q = poseList(poses);
                    RowMatX y(static_cast<Eigen::Index>(q.size()), mm.dimension());
                    for (std::size_t k = 0; k < q.size(); ++k)
                        y.row(static_cast<Eigen::Index>(k)) = mm.coordinates(q[k]).transpose();
                    return y;
                },
                "poses"_a.noconvert(), "y of every row of a C-contiguous float64 (N, 6) array of poses, (N, m).")
            .def("residual", &MotionMap::residual, "pose"_a, "Distance of a pose from the motion constraint (0 on it).")
            .def("__repr__", [](const MotionMap &mm) {
                std::string names;
                for (const auto &n : mm.names())
                    names += (names.empty() ? "" : ", ") + quote(n);
                return "MotionMap(names=[" + names + "], position_scale=" + fmt(mm.positionScale()) + ")";
            });

        nb::class_<ConstraintHandle>(
            m, "Constraint",
            "The navigation constraint F(x) = 0 of a problem (an ompl::base::Constraint in C++): x starts with the "
            "motion coordinates y (positions divided by position_scale, angles unwrapped) followed by the "
            "formulation's auxiliary variables (barriers; in the full formulation also cable vectors, lengths, "
            "tensions). Numpy in, numpy out; the *_into / project_in_place variants write into given float64 arrays "
            "without allocating (as OMPL's own calls do).")
            .def(
                "__init__",
                [](ConstraintHandle *self, const Problem &pb, const std::optional<std::string> &manifold,
                   const std::optional<double> &positionScale, const std::optional<double> &positionBound) {
                    new (self) ConstraintHandle(makeConstraint(pb, manifold, positionScale, positionBound));
                },
                "problem"_a, "manifold"_a = nb::none(), "position_scale"_a = nb::none(), "position_bound"_a = nb::none(),
                "The constraint of a problem: manifold \"reduced\" or \"full\" (None: the problem's manifold key, "
                "else reduced); position_scale (length unit per ambient unit) and position_bound (length unit) "
                "default to the planning contexts' defaults.")
            .def_prop_ro("formulation", [](const ConstraintHandle &h) { return h.c->formulation(); },
                         "\"reduced\" or \"full\".")
            .def_prop_ro("ambient_dimension", &ConstraintHandle::n, "n, the length of x.")
            .def_prop_ro("co_dimension", &ConstraintHandle::co, "Number of equations.")
            .def_prop_ro("manifold_dimension", [](const ConstraintHandle &h) { return h.c->getManifoldDimension(); },
                         "n - co_dimension = motion_dimension.")
            .def_prop_ro("motion_dimension", [](const ConstraintHandle &h) { return h.c->motion().dimension(); },
                         "Number of motion coordinates y (the first entries of x).")
            .def_prop_ro("motion", [](const ConstraintHandle &h) { return h.c->motion(); },
                         "The motion map of the constraint (a copy).")
            .def_prop_ro("motion_names", [](const ConstraintHandle &h) { return h.c->motion().names(); },
                         "Names of the motion coordinates, e.g. [\"phi\", \"theta\"] or [\"alpha1\", \"alpha2\"].")
            .def_prop_ro("periodic", [](const ConstraintHandle &h) { return h.c->motion().periodicCoordinates(); },
                         "Indices of x that are angles of period 2*pi.")
            .def_prop_ro("position_scale", [](const ConstraintHandle &h) { return h.c->motion().positionScale(); },
                         "Length unit per ambient unit of the position coordinates.")
            .def_ro("position_bound", &ConstraintHandle::positionBound,
                    "Bound of the position coordinates (length unit) used by bounds() and is_valid().")
            .def_prop_ro("tolerance", [](const ConstraintHandle &h) { return h.c->getTolerance(); },
                         "Projection tolerance on |F(x)|.")
            .def_prop_ro("max_iterations", [](const ConstraintHandle &h) { return h.c->getMaxIterations(); },
                         "Newton iterations of a projection.")
            .def(
                "function",
                [](const ConstraintHandle &h, const Eigen::VectorXd &x) {
                    h.checkState(x.size(), "function: x");
                    Eigen::VectorXd out(h.co());
                    h.c->function(x, out);
                    return out;
                },
                "x"_a, "F(x), (co_dimension,).")
            .def(
                "jacobian",
                [](const ConstraintHandle &h, const Eigen::VectorXd &x) {
                    h.checkState(x.size(), "jacobian: x");
                    Eigen::MatrixXd out(h.co(), h.n());
                    h.c->jacobian(x, out);
                    return out;
                },
                "x"_a, "dF/dx (analytic), (co_dimension, ambient_dimension).")
            .def(
                "function_into",
                [](const ConstraintHandle &h, const ConstVecRef &x, VecRef out) {
                    h.checkState(x.size(), "function_into: x");
                    if (out.size() != static_cast<Eigen::Index>(h.co()))
                        throw InputError("function_into: out: expected " + std::to_string(h.co()) + " numbers");
                    h.c->function(x, out);
                },
                "x"_a, "out"_a.noconvert(), "F(x) written into out, a writable float64 (co_dimension,) array.")
            .def(
                "jacobian_into",
                [](const ConstraintHandle &h, const ConstVecRef &x, MatRef out) {
                    h.checkState(x.size(), "jacobian_into: x");
                    if (out.rows() != static_cast<Eigen::Index>(h.co()) || out.cols() != static_cast<Eigen::Index>(h.n()))
                        throw InputError("jacobian_into: out: expected a (" + std::to_string(h.co()) + ", " +
                                         std::to_string(h.n()) + ") array");
                    h.c->jacobian(x, out);
                },
                "x"_a, "out"_a.noconvert(),
                "dF/dx written into out, a writable float64 (co_dimension, ambient_dimension) array in Fortran order "
                "(as OMPL passes it).")
            .def(
                "project",
                [](const ConstraintHandle &h, const Eigen::VectorXd &x) {
                    h.checkState(x.size(), "project: x");
                    Eigen::VectorXd y = x;
                    const bool ok = h.c->project(y);
                    return std::make_pair(ok, y);
                },
                "x"_a,
                "Projection of x onto M+ (NavigationConstraint::project: the motion coordinates kept, the auxiliary "
                "variables lifted in closed form): (ok, x projected); ok is false when the pose of x is not "
                "wrench-feasible.")
            .def(
                "project_in_place",
                [](const ConstraintHandle &h, VecRef x) {
                    h.checkState(x.size(), "project_in_place: x");
                    return h.c->project(x);
                },
                "x"_a.noconvert(), "Project a writable float64 array in place; returns whether it converged.")
            .def(
                "distance", [](const ConstraintHandle &h, const Eigen::VectorXd &x) {
                    h.checkState(x.size(), "distance: x");
                    return h.c->distance(x);
                },
                "x"_a, "|F(x)|.")
            .def(
                "is_satisfied", [](const ConstraintHandle &h, const Eigen::VectorXd &x) {
                    h.checkState(x.size(), "is_satisfied: x");
                    return h.c->isSatisfied(x);
                },
                "x"_a, "|F(x)| <= tolerance.")
            .def(
                "lift",
                [](const ConstraintHandle &h, const Vec6 &q) {
                    const double residual = h.c->motion().residual(q);
                    if (!(residual <= 1e-6))
                        throw InputError("lift: the pose " + fmtVec(q) + " is not on the motion constraint (residual " +
                                         fmt(residual) + ")");
                    return h.c->liftPose(q);
                },
                "pose"_a,
                "Lift a wrench-feasible pose on the motion constraint onto M+ (x with y = the pose's motion "
                "coordinates). Raises InputError naming the violated margins otherwise.")
            .def(
                "lift_failure", [](const ConstraintHandle &h, const Vec6 &q) { return h.c->liftFailure(q); }, "pose"_a,
                "Why a pose cannot be lifted (the violated margins or clearances), or \"\".")
            .def(
                "pose",
                [](const ConstraintHandle &h, const Eigen::VectorXd &x) -> Vec6 {
                    if (x.size() < static_cast<Eigen::Index>(h.c->motion().dimension()))
                        throw InputError("pose: expected at least the " + std::to_string(h.c->motion().dimension()) +
                                         " motion coordinates");
                    return h.c->motion().pose(x.head(h.c->motion().dimension()));
                },
                "x"_a, "The pose (6,) of a state (angles not wrapped); only the motion coordinates are read.")
            .def(
                "bounds",
                [](const ConstraintHandle &h) {
                    Eigen::VectorXd lo, hi;
                    h.c->ambientBounds(h.positionBound, lo, hi);
                    return std::make_pair(lo, hi);
                },
                "Ambient bounds (lo, hi) of x: motion coordinates (periodic angles within +-3 pi, theta in [0, pi], "
                "positions within +-position_bound / position_scale), barriers in (0, 1].")
            .def(
                "in_positive_branch", [](const ConstraintHandle &h, const Eigen::VectorXd &x) {
                    h.checkState(x.size(), "in_positive_branch: x");
                    return h.c->inPositiveBranch(x);
                },
                "x"_a, "Barrier variables (and v_ii) positive: the branch M+.")
            .def(
                "is_valid", [](const ConstraintHandle &h, const ConstVecRef &x) {
                    h.checkState(x.size(), "is_valid: x");
                    return h.c->isValidState(x, h.positionBound);
                },
                "x"_a,
                "The planners' state validity: on M (|F| <= tolerance), in M+, within bounds() and wrench-feasible "
                "by the closed form.")
            .def("__repr__", [](const ConstraintHandle &h) {
                std::string names;
                for (const auto &n : h.c->motion().names())
                    names += (names.empty() ? "" : ", ") + quote(n);
                return "Constraint(formulation=" + quote(h.c->formulation()) + ", ambient_dimension=" +
                       std::to_string(h.n()) + ", co_dimension=" + std::to_string(h.co()) + ", motion=[" + names +
                       "])";
            });

        m.def(
            "_time_constraint",
            [](const ConstraintHandle &h, const Eigen::VectorXd &x, std::size_t calls, const std::string &what) {
                h.checkState(x.size(), "x");
                const auto op = benchmarks::constraintOperationFromString(what);
                nb::gil_scoped_release release;
                return benchmarks::timeConstraint(*h.c, x, calls, op);
            },
            "constraint"_a, "x"_a, "calls"_a, "what"_a = "function+jacobian",
            "Seconds per call of one constraint operation at x, looped `calls` times in C++ (GIL released): "
            "\"function\", \"jacobian\", \"function+jacobian\" or \"project\" (from a copy of x each time).");
    }
}  // namespace cablenav::python
