/// \file
/// The private module cablenav._core (nanobind), re-exported by cablenav/__init__.py.
/// One bind_<area>(m) per layer: errors (and OMPL's log level), model, manifold, planning, problem, each binding
/// the C++ API of include/cablenav/<area>/ under Python names (snake_case, numpy arrays for Eigen types).

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/array.h>
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/map.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/shared_ptr.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/vector.h>

#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>

#include "cablenav/Errors.h"
#include "cablenav/manifold/NavigationConstraint.h"
#include "cablenav/manifold/PoseMotionChecker.h"
#include "cablenav/model/Feasibility.h"
#include "cablenav/model/HexapodModel.h"
#include "cablenav/model/Pose.h"
#include "cablenav/planning/ContinuationPlanner.h"
#include "cablenav/problem/TextCheck.h"
#include "cablenav/model/Evaluate.h"
#include "cablenav/problem/PathVerifier.h"
#include "cablenav/problem/Planning.h"
#include "cablenav/problem/ProblemFile.h"
#include "cablenav/problem/PlanningContext.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace cablenav::python
{
    using model::HexapodModel;
    using model::Evaluation;
    using problem::Problem;
    using problem::SphereTask;

    using RowMat63 = Eigen::Matrix<double, 6, 3, Eigen::RowMajor>;
    using RowMat62 = Eigen::Matrix<double, 6, 2, Eigen::RowMajor>;
    using RowMat6 = Eigen::Matrix<double, 6, 6, Eigen::RowMajor>;
    using PoseArray = nb::ndarray<const double, nb::shape<-1, 6>, nb::c_contig, nb::device::cpu>;

    /// a read-only numpy view of an (n, cols) row-major block owned by the bound object that returns it
    /// (the getter's policy, reference_internal, makes that object the array's owner)
    template <int Cols, class Scalar>
    nb::ndarray<nb::numpy, const Scalar, nb::shape<-1, Cols>, nb::c_contig> view2(const Scalar *data, Eigen::Index rows)
    {
        return {data, {static_cast<size_t>(rows), static_cast<size_t>(Cols)}};
    }
    template <class Scalar>
    nb::ndarray<nb::numpy, const Scalar, nb::shape<-1>, nb::c_contig> view1(const Scalar *data, Eigen::Index n)
    {
        return {data, {static_cast<size_t>(n)}};
    }

    std::string fmt(double v)
    {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.6g", v);
        return buf;
    }
    template <class V>
    std::string fmtVec(const V &v)
    {
        std::string s = "[";
        for (Eigen::Index i = 0; i < v.size(); ++i)
            s += (i ? ", " : "") + fmt(v[i]);
        return s + "]";
    }
    std::string quote(const std::string &s)
    {
        return nb::cast<std::string>(nb::repr(nb::str(s.c_str(), s.size())));
    }

    RowMat63 anchors(const std::array<Vec3, 6> &a)
    {
        RowMat63 m;
        for (int i = 0; i < 6; ++i)
            m.row(i) = a[i].transpose();
        return m;
    }
    RowMat62 limitPairs(const Vec6 &lo, const Vec6 &hi)
    {
        RowMat62 m;
        m.col(0) = lo;
        m.col(1) = hi;
        return m;
    }
    std::array<Vec3, 6> anchorsFrom(const RowMat63 &m)
    {
        std::array<Vec3, 6> a;
        for (int i = 0; i < 6; ++i)
            a[i] = m.row(i).transpose();
        return a;
    }
    std::vector<std::string> fixedNames(const Problem &pb)
    {
        std::vector<std::string> names;
        for (int j = 0; j < 6; ++j)
            if (pb.fixed[j])
                names.push_back(model::poseCoordinateNames()[j]);
        return names;
    }

    using PoseRows = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;
    using RowMatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    using BoolVec = Eigen::Matrix<bool, Eigen::Dynamic, 1>;

    std::vector<Pose> poseList(const PoseArray &poses)
    {
        std::vector<Pose> out(poses.shape(0));
        const double *p = poses.data();
        for (std::size_t k = 0; k < out.size(); ++k)
            out[k] = Eigen::Map<const Vec6>(p + 6 * k);
        return out;
    }
    PoseRows poseRows(const std::vector<Pose> &poses)
    {
        PoseRows m(static_cast<Eigen::Index>(poses.size()), 6);
        for (std::size_t k = 0; k < poses.size(); ++k)
            m.row(static_cast<Eigen::Index>(k)) = poses[k].transpose();
        return m;
    }
    template <class V>
    RowMatX rowsOf(const std::vector<V> &vs, Eigen::Index cols)
    {
        RowMatX m(static_cast<Eigen::Index>(vs.size()), cols);
        for (std::size_t k = 0; k < vs.size(); ++k)
            m.row(static_cast<Eigen::Index>(k)) = vs[k].transpose();
        return m;
    }
    using problem::defaultPositionBound;

    // ------------------------------------------------------------------------------------------------ errors

    /// OMPL's messages in OMPL's format, all of them on stderr
    class StderrOutputHandler : public ompl::msg::OutputHandler
    {
    public:
        void log(const std::string &text, ompl::msg::LogLevel level, const char *filename, int line) override
        {
            static const char *const prefix[] = {"Debug:   ", "Info:    ", "Warning: ", "Error:   "};
            const int k = std::min(std::max(static_cast<int>(level), 0), 3);
            std::string s = std::string(prefix[k]) + text + "\n";
            if (level >= ompl::msg::LOG_WARN)
                s += "         at line " + std::to_string(line) + " in " + (filename ? filename : "?") + "\n";
            std::fputs(s.c_str(), stderr);
            std::fflush(stderr);
        }
    };


    void bind_errors(nb::module_ &m)
    {
        // Translators are tried newest first: ProblemFileError (which also carries .file and .key) before
        // InputError, before nanobind's defaults (std::invalid_argument -> ValueError, ...).
        nb::exception<InputError> inputError(m, "InputError", PyExc_ValueError);
        inputError.doc() = "Bad input (a model, a file, a key or a value of the wrong form); a ValueError.";
        static PyObject *inputErrorType = inputError.ptr();
        nb::exception<ProblemFileError> fileError(m, "ProblemFileError", inputError);
        fileError.doc() = "An error in a problem file; the message starts with \"FILE: KEY: \". Raised errors carry "
                          "the attributes .file and .key (empty when the error is about the whole file).";
        nb::register_exception_translator(
            [](const std::exception_ptr &p, void *payload) {
                try
                {
                    std::rethrow_exception(p);
                }
                catch (const ProblemFileError &e)
                {
                    const nb::handle type(static_cast<PyObject *>(payload));
                    try
                    {
                        nb::object exc = type(problem::printableText(e.what()));
                        exc.attr("file") = e.file();
                        exc.attr("key") = e.key();
                        PyErr_SetObject(type.ptr(), exc.ptr());
                    }
                    catch (nb::python_error &pe)
                    {
                        pe.restore();
                    }
                }
                catch (const InputError &e)  // valid one-line UTF-8 whatever bytes a file quoted
                {
                    PyErr_SetString(inputErrorType, problem::printableText(e.what()).c_str());
                }
            },
            fileError.ptr());
        // OMPL's own exceptions (e.g. a planner parameter value it rejects) are bad input too
        nb::register_exception_translator(
            [](const std::exception_ptr &p, void *payload) {
                try
                {
                    std::rethrow_exception(p);
                }
                catch (const ompl::Exception &e)
                {
                    PyErr_SetString(static_cast<PyObject *>(payload),
                                    problem::printableText(std::string("OMPL: ") + e.what()).c_str());
                }
            },
            inputError.ptr());

        // OMPL's console: everything on stderr (OMPL's own handler prints DEBUG / INFO on stdout, which would mix
        // with the CLI's JSON there), WARN by default (INFO lines are progress chatter). The handler is never
        // freed: OMPL may log during static destruction.
        ompl::msg::useOutputHandler(new StderrOutputHandler());
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        m.def(
            "set_log_level",
            [](const std::string &level) {
                static const std::map<std::string, ompl::msg::LogLevel> levels = {{"debug", ompl::msg::LOG_DEBUG},
                                                                                  {"info", ompl::msg::LOG_INFO},
                                                                                  {"warn", ompl::msg::LOG_WARN},
                                                                                  {"error", ompl::msg::LOG_ERROR},
                                                                                  {"none", ompl::msg::LOG_NONE}};
                const auto it = levels.find(level);
                if (it == levels.end())
                    throw InputError("log level: expected debug, info, warn, error or none, got " + quote(level));
                ompl::msg::setLogLevel(it->second);
            },
            "level"_a,
            "Set the level of OMPL's console messages (C++ OMPL 1.5.2, on stderr): \"debug\", \"info\", \"warn\" "
            "(the default), \"error\" or \"none\".");
        m.def(
            "get_log_level",
            [] {
                switch (ompl::msg::getLogLevel())
                {
                    case ompl::msg::LOG_DEV2:
                    case ompl::msg::LOG_DEV1:
                    case ompl::msg::LOG_DEBUG:
                        return std::string("debug");
                    case ompl::msg::LOG_INFO:
                        return std::string("info");
                    case ompl::msg::LOG_WARN:
                        return std::string("warn");
                    case ompl::msg::LOG_ERROR:
                        return std::string("error");
                    default:
                        return std::string("none");
                }
            },
            "The level of OMPL's console messages.");
    }

    // ------------------------------------------------------------------------------------------------- model

    void bind_model(nb::module_ &m)
    {
        m.def(
            "pose_coordinate_names",
            [] {
                const auto &n = model::poseCoordinateNames();
                return std::vector<std::string>(n.begin(), n.end());
            },
            "The six pose coordinate names, in pose order: x y z phi theta sigma.");
        m.def(
            "margin_names",
            [] {
                std::vector<std::string> names;
                for (int k = 0; k < numMargins; ++k)
                    names.emplace_back(model::marginName(k));
                return names;
            },
            "The 24 margin names, in the column order of Evaluation.margins: l_i - l_lo (6), l_hi - l_i (6), "
            "fmin_i - f_lo (6), f_hi - fmax_i (6).");
        m.def("wrap_angle", &model::wrapAngle, "a"_a, "Wrap an angle (rad) to [-pi, pi).");
        m.def(
            "rotation",
            [](double phi, double theta, double sigma, const std::string &orientation) {
                const Mat3 R = model::rotation(model::orientationFromString(orientation), phi, theta, sigma);
                return Eigen::Matrix<double, 3, 3, Eigen::RowMajor>(R);
            },
            "phi"_a, "theta"_a, "sigma"_a, "orientation"_a = "tilt-torsion",
            "base_R_platform for the three angles (rad); orientation \"tilt-torsion\" (R = Rz(phi) Ry(theta) "
            "Rz(sigma - phi)) or \"zyz\".");

        nb::class_<HexapodModel>(m, "HexapodModel",
                                 "Immutable cable hexapod and its task load. Lengths in the user's unit (mm or m), "
                                 "forces in N, moments in N·(length unit).")
            .def(
                "__init__",
                [](HexapodModel *self, const RowMat63 &base, const RowMat63 &platform, const RowMat62 &lengthLimits,
                   const RowMat62 &tensionLimits, const Vec6 &loadWrench, const RowMat6 &loadShape,
                   const Vec3 &loadPoint, const std::string &orientation, const std::optional<Vec6> &contactWrench,
                   const std::optional<RowMat6> &contactShape) {
                    model::CableLimits limits;
                    limits.lengthLo = lengthLimits.col(0);
                    limits.lengthHi = lengthLimits.col(1);
                    limits.tensionLo = tensionLimits.col(0);
                    limits.tensionHi = tensionLimits.col(1);
                    model::WrenchEllipsoid load;
                    load.center = loadWrench;
                    load.shape = loadShape;
                    std::optional<model::WrenchEllipsoid> contact;
                    if (contactWrench.has_value() != contactShape.has_value())
                        throw InputError("HexapodModel: expected both contact_wrench and contact_shape, or neither");
                    if (contactWrench)
                        contact = model::WrenchEllipsoid{*contactWrench, *contactShape};
                    new (self) HexapodModel(anchorsFrom(base), anchorsFrom(platform), limits,
                                            model::orientationFromString(orientation), load, loadPoint, contact);
                },
                "base_anchors"_a, "platform_anchors"_a, "length_limits"_a, "tension_limits"_a, "load_wrench"_a,
                "load_shape"_a, "load_point"_a = Vec3::Zero().eval(), "orientation"_a = "tilt-torsion",
                "contact_wrench"_a = nb::none(), "contact_shape"_a = nb::none(),
                "Build a model: anchors (6, 3) in F1 / F2, limits (6, 2) as (lo, hi) rows, the load wrench "
                "ellipsoid (centre (6,), shape (6, 6) SPD) in a frame parallel to F1 at load_point (F2), an "
                "optional contact ellipsoid in F1. Raises InputError on bad values.")
            .def_prop_ro("base_anchors", [](const HexapodModel &md) { return anchors(md.base()); },
                         "a_i, base anchors in F1, (6, 3).")
            .def_prop_ro("platform_anchors", [](const HexapodModel &md) { return anchors(md.platform()); },
                         "b_i, platform anchors in F2, (6, 3).")
            .def_prop_ro("length_limits",
                         [](const HexapodModel &md) { return limitPairs(md.limits().lengthLo, md.limits().lengthHi); },
                         "(lo, hi) cable length limits per cable, (6, 2); open intervals.")
            .def_prop_ro(
                "tension_limits",
                [](const HexapodModel &md) { return limitPairs(md.limits().tensionLo, md.limits().tensionHi); },
                "(lo, hi) cable tension limits per cable (N), (6, 2); open intervals.")
            .def_prop_ro("orientation", [](const HexapodModel &md) { return model::toString(md.orientation()); },
                         "Orientation parametrization: \"tilt-torsion\" or \"zyz\".")
            .def_prop_ro("load_wrench", [](const HexapodModel &md) -> Vec6 { return md.load().center; },
                         "Centre of the load wrench ellipsoid (force N, moment N·length), frame F3, (6,).")
            .def_prop_ro("load_shape", [](const HexapodModel &md) -> RowMat6 { return md.load().shape; },
                         "Shape E of the load wrench ellipsoid, frame F3, (6, 6).")
            .def_prop_ro("load_point", [](const HexapodModel &md) -> Vec3 { return md.loadPoint(); },
                         "g, the platform point where the load acts, in F2, (3,).")
            .def_prop_ro(
                "contact_wrench",
                [](const HexapodModel &md) -> std::optional<Vec6> {
                    if (!md.contact())
                        return std::nullopt;
                    return md.contact()->center;
                },
                "Centre of the contact wrench ellipsoid in F1, (6,), or None.")
            .def_prop_ro(
                "contact_shape",
                [](const HexapodModel &md) -> std::optional<RowMat6> {
                    if (!md.contact())
                        return std::nullopt;
                    return RowMat6(md.contact()->shape);
                },
                "Shape of the contact wrench ellipsoid in F1, (6, 6), or None.")
            .def_prop_ro("characteristic_length", &HexapodModel::characteristicLength,
                         "Largest anchor distance from the frame origins (length unit), the moment-arm scale.")
            .def("__repr__", [](const HexapodModel &md) {
                return "HexapodModel(orientation=" + quote(model::toString(md.orientation())) +
                       ", length_limits=" + fmtVec(md.limits().lengthLo) + "..." + fmtVec(md.limits().lengthHi) +
                       ", tension_limits=" + fmtVec(md.limits().tensionLo) + "..." + fmtVec(md.limits().tensionHi) +
                       ", load_wrench=" + fmtVec(md.load().center) + ", load_point=" + fmtVec(md.loadPoint()) +
                       (md.contact() ? ", contact" : "") + ")";
            });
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

        nb::class_<Evaluation>(m, "Evaluation",
                               "Closed-form wrench-feasibility evaluation of N poses (navigation-manifold.md §3), one "
                               "row per pose; the arrays are read-only views that keep this object alive.")
            .def_prop_ro(
                "lengths", [](const Evaluation &e) { return view2<6>(e.lengths.data(), e.lengths.rows()); },
                nb::rv_policy::reference_internal, "Cable lengths l_i (length unit), (N, 6).")
            .def_prop_ro(
                "f0", [](const Evaluation &e) { return view2<6>(e.f0.data(), e.f0.rows()); },
                nb::rv_policy::reference_internal, "Tensions balancing the ellipsoid centre, J⁻¹ w0 (N), (N, 6).")
            .def_prop_ro(
                "fmin", [](const Evaluation &e) { return view2<6>(e.fmin.data(), e.fmin.rows()); },
                nb::rv_policy::reference_internal, "Smallest tension over the wrench set, f0 - v (N), (N, 6).")
            .def_prop_ro(
                "fmax", [](const Evaluation &e) { return view2<6>(e.fmax.data(), e.fmax.rows()); },
                nb::rv_policy::reference_internal, "Largest tension over the wrench set, f0 + v (N), (N, 6).")
            .def_prop_ro(
                "margins", [](const Evaluation &e) { return view2<24>(e.margins.data(), e.margins.rows()); },
                nb::rv_policy::reference_internal,
                "The 24 margins (see margin_names()), all > 0 exactly on the feasible C-space, (N, 24). Singular J: "
                "tension margins -inf.")
            .def_prop_ro(
                "min_margin", [](const Evaluation &e) { return view1(e.minMargin.data(), e.minMargin.size()); },
                nb::rv_policy::reference_internal, "Smallest margin per pose (mixed units), (N,).")
            .def_prop_ro(
                "feasible", [](const Evaluation &e) { return view1(e.feasible.data(), e.feasible.size()); },
                nb::rv_policy::reference_internal, "Wrench-feasible (all margins > 0, J not singular), (N,) bool.")
            .def_prop_ro(
                "det_j", [](const Evaluation &e) { return view1(e.detJ.data(), e.detJ.size()); },
                nb::rv_policy::reference_internal, "det J (user units), (N,).")
            .def("__len__", [](const Evaluation &e) { return e.detJ.size(); })
            .def("__repr__", [](const Evaluation &e) {
                return "Evaluation(n=" + std::to_string(e.detJ.size()) +
                       ", feasible=" + std::to_string(e.feasible.count()) + ")";
            });

        m.def(
            "evaluate_poses",
            [](const HexapodModel &md, const PoseArray &poses) {
                using Rows = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;
                const Eigen::Map<const Rows> q(poses.data(), static_cast<Eigen::Index>(poses.shape(0)), 6);
                nb::gil_scoped_release release;
                return model::evaluatePoses(md, q);
            },
            "model"_a, "poses"_a.noconvert(),
            "Evaluate every row (x, y, z, phi, theta, sigma) of a C-contiguous float64 (N, 6) array, in C++, one "
            "thread. cablenav.evaluate() is the friendly front end (shape checks, conversions).");
    }

    // ---------------------------------------------------------------------------------------------- manifold

    /// The navigation constraint of a problem (or of a planning context) and the position bound of its ambient
    /// box; Python's cablenav.Constraint.
    struct ConstraintHandle
    {
        std::shared_ptr<manifold::NavigationConstraint> c;
        double positionBound = 0;

        unsigned int n() const
        {
            return c->getAmbientDimension();
        }
        unsigned int co() const
        {
            return c->getCoDimension();
        }
        void checkState(Eigen::Index size, const char *what) const
        {
            if (size != static_cast<Eigen::Index>(n()))
                throw InputError(std::string(what) + ": expected an ambient state of " + std::to_string(n()) +
                                 " numbers (" + c->formulation() + " formulation), got " + std::to_string(size));
        }
    };

    using VecRef = Eigen::Ref<Eigen::VectorXd>;
    using ConstVecRef = Eigen::Ref<const Eigen::VectorXd>;
    using MatRef = Eigen::Ref<Eigen::MatrixXd>;

    ConstraintHandle makeConstraint(const Problem &pb, const std::optional<std::string> &formulation,
                                    const std::optional<double> &positionScale, const std::optional<double> &positionBound)
    {
        const double scale = positionScale ? *positionScale : problem::defaultPositionScale(pb);
        if (!(scale > 0) || !std::isfinite(scale))
            throw InputError("position_scale: expected a positive number, got " + fmt(scale));
        const double bound = positionBound ? *positionBound : defaultPositionBound(pb);
        if (!(bound > 0) || !std::isfinite(bound))
            throw InputError("position_bound: expected a positive number, got " + fmt(bound));
        ConstraintHandle h;
        h.c = manifold::makeNavigationConstraint(formulation ? *formulation : pb.manifold, pb.model,
                                                 problem::makeMotionMap(pb, scale), problem::makeClearance(pb));
        h.positionBound = bound;
        return h;
    }

    /// seconds per call of one constraint operation, looped in C++ (for benchmarks/bench_constraint.py)
    double timeConstraint(const ConstraintHandle &h, const Eigen::VectorXd &x, std::size_t calls, const std::string &what)
    {
        h.checkState(x.size(), "x");
        if (calls == 0)
            throw InputError("calls: expected a positive number");
        enum Op { Function, Jacobian, Both, Project } op;
        if (what == "function")
            op = Function;
        else if (what == "jacobian")
            op = Jacobian;
        else if (what == "function+jacobian")
            op = Both;
        else if (what == "project")
            op = Project;
        else
            throw InputError("what: expected function, jacobian, function+jacobian or project, got " + quote(what));
        Eigen::VectorXd f(h.co()), y(h.n());
        Eigen::MatrixXd J(h.co(), h.n());
        volatile double sink = 0;
        nb::gil_scoped_release release;
        const auto t0 = std::chrono::steady_clock::now();
        for (std::size_t k = 0; k < calls; ++k)
        {
            switch (op)
            {
                case Function:
                    h.c->function(x, f);
                    sink = sink + f[0];
                    break;
                case Jacobian:
                    h.c->jacobian(x, J);
                    sink = sink + J(0, 0);
                    break;
                case Both:
                    h.c->function(x, f);
                    h.c->jacobian(x, J);
                    sink = sink + f[0] + J(0, 0);
                    break;
                case Project:
                    y = x;
                    sink = sink + (h.c->project(y) ? y[0] : 0.0);
                    break;
            }
        }
        const auto t1 = std::chrono::steady_clock::now();
        return std::chrono::duration<double>(t1 - t0).count() / static_cast<double>(calls);
    }

    void bind_manifold(nb::module_ &m)
    {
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

        m.def("_time_constraint", &timeConstraint, "constraint"_a, "x"_a, "calls"_a,
              "what"_a = "function+jacobian",
              "Seconds per call of one constraint operation at x, looped `calls` times in C++ (GIL released): "
              "\"function\", \"jacobian\", \"function+jacobian\" or \"project\" (from a copy of x each time).");
    }

    // ---------------------------------------------------------------------------------------------- planning

    /// the atlas of a continuation planner as arrays (one row per chart) and lists (edges, polygons)
    nb::dict atlasTable(const planning::ContinuationPlanner &cp, const manifold::MotionMap &motion)
    {
        const std::size_t N = cp.chartCount();
        const Eigen::Index md = motion.dimension();
        Eigen::Index n = 0;
        std::vector<planning::ContinuationPlanner::ChartInfo> infos;
        infos.reserve(N);
        for (std::size_t i = 0; i < N; ++i)
        {
            infos.push_back(cp.chartInfo(i));
            n = infos.back().centre.size();
        }
        RowMatX centres(static_cast<Eigen::Index>(N), n), ys(static_cast<Eigen::Index>(N), md);
        PoseRows poses(static_cast<Eigen::Index>(N), 6);
        Eigen::VectorXd radius(static_cast<Eigen::Index>(N));
        BoolVec open(static_cast<Eigen::Index>(N)), frontier(static_cast<Eigen::Index>(N));
        nb::list edges, polygons, polygonYs, polygonPoses;
        for (std::size_t i = 0; i < N; ++i)
        {
            const auto &c = infos[i];
            const auto r = static_cast<Eigen::Index>(i);
            centres.row(r) = c.centre.transpose();
            ys.row(r) = c.centre.head(md).transpose();
            poses.row(r) = motion.pose(c.centre.head(md)).transpose();
            radius[r] = c.radius;
            open[r] = c.open;
            frontier[r] = c.frontier;
            edges.append(nb::cast(c.edges));
            const std::vector<Eigen::VectorXd> poly = cp.chartPolygon(i);
            RowMatX py(static_cast<Eigen::Index>(poly.size()), md);
            PoseRows pq(static_cast<Eigen::Index>(poly.size()), 6);
            for (std::size_t v = 0; v < poly.size(); ++v)
            {
                py.row(static_cast<Eigen::Index>(v)) = poly[v].head(md).transpose();
                pq.row(static_cast<Eigen::Index>(v)) = motion.pose(poly[v].head(md)).transpose();
            }
            polygons.append(nb::cast(rowsOf(poly, n)));
            polygonYs.append(nb::cast(py));
            polygonPoses.append(nb::cast(pq));
        }
        nb::dict d;
        d["centres"] = nb::cast(centres);
        d["y"] = nb::cast(ys);
        d["poses"] = nb::cast(poses);
        d["radius"] = nb::cast(radius);
        d["open"] = nb::cast(open);
        d["frontier"] = nb::cast(frontier);
        d["edges"] = edges;
        d["polygons"] = polygons;
        d["polygon_y"] = polygonYs;
        d["polygon_poses"] = polygonPoses;
        return d;
    }

    void bind_planning(nb::module_ &m)
    {
        using planning::ContinuationPlanner;
        nb::class_<ContinuationPlanner::ChartInfo>(m, "ChartInfo", "One chart of the continuation planner's atlas.")
            .def_ro("centre", &ContinuationPlanner::ChartInfo::centre, "Centre x_i (ambient, periodic angles wrapped).")
            .def_ro("radius", &ContinuationPlanner::ChartInfo::radius, "r_i (ambient units).")
            .def_ro("frontier", &ContinuationPlanner::ChartInfo::frontier,
                    "Never expanded: invalid centre, or the motion from its parent failed.")
            .def_ro("open", &ContinuationPlanner::ChartInfo::open,
                    "Some polytope vertex outside the ball and not used up.")
            .def_ro("edges", &ContinuationPlanner::ChartInfo::edges, "Indices of the neighbours in the atlas graph.")
            .def("__repr__", [](const ContinuationPlanner::ChartInfo &c) {
                return "ChartInfo(centre=" + fmtVec(c.centre) + ", radius=" + fmt(c.radius) +
                       ", open=" + (c.open ? "True" : "False") + ", frontier=" + (c.frontier ? "True" : "False") +
                       ", edges=" + std::to_string(c.edges.size()) + ")";
            });
        namespace pm = planning::magic;
        m.attr("CONTINUATION_DEFAULTS") = nb::cast(std::map<std::string, double>{
            {"radius", pm::radius}, {"epsilon", pm::epsilon}, {"alpha", pm::alpha}, {"beta", pm::beta},
            {"max_charts", static_cast<double>(pm::maxCharts)}});
    }

    // ----------------------------------------------------------------------------------------------- problem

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
                const std::vector<Pose> q = poseList(poses);
                const model::PoseCost cost = problem::TaskSpace(pb).cost();
                Eigen::VectorXd c(static_cast<Eigen::Index>(q.empty() ? 0 : q.size() - 1));
                for (std::size_t k = 1; k < q.size(); ++k)
                    c[static_cast<Eigen::Index>(k - 1)] = cost(q[k - 1], q[k]);
                return c;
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
        m.def("seed_random", &problem::seedRandom, "seed"_a,
              "Seed OMPL's random number generators (those created afterwards: call before building a context).");
        m.def("default_position_scale", &problem::defaultPositionScale, "problem"_a,
              "Length unit per ambient unit of the position coordinates (half the characteristic length).");
        m.def("default_position_bound", &defaultPositionBound, "problem"_a,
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
                [](PlanningContext *self, const Problem &pb, const std::string &spec, const problem::ParamMap &params) {
                    new (self) PlanningContext(pb, spec, params);  // errors: InputError (and ompl::Exception, translated)
                },
                "problem"_a, "spec"_a, "params"_a = problem::ParamMap{},
                 "Validate and build; raises InputError naming what is wrong (planner, space, parameter, start or "
                 "goal).")
            .def_prop_ro("spec", &PlanningContext::spec)
            .def_prop_ro("planner_name", &PlanningContext::plannerName)
            .def_prop_ro("space", [](const PlanningContext &c) { return problem::toString(c.spaceKind()); })
            .def_prop_ro("constrained", &PlanningContext::constrained)
            .def_prop_ro("position_bound", &PlanningContext::positionBound)
            .def_prop_ro("charts", &PlanningContext::charts, "Charts of the atlas (0 for other spaces).")
            .def_prop_ro("problem", [](const PlanningContext &c) { return c.problem(); },
                         "A copy of the context's problem (start and goal of the current query).")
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

namespace cablenav::python
{
    void bind_benchmark(nb::module_ &m);  // benchmark.cpp
}

NB_MODULE(_core, m)
{
    m.doc() = "cablenav's C++ core (private: use the cablenav package).";
    cablenav::python::bind_errors(m);
    cablenav::python::bind_model(m);
    cablenav::python::bind_manifold(m);
    cablenav::python::bind_planning(m);
    cablenav::python::bind_problem(m);
    cablenav::python::bind_benchmark(m);
}
