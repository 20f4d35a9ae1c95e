/// \file
/// The private module cablenav._core (nanobind), re-exported by cablenav/__init__.py.
/// One bind_<area>(m) per layer: errors, model, problem (later: manifold, planning), each binding the
/// C++ API of include/cablenav/<area>/ under Python names (snake_case, numpy arrays for Eigen types).

#include <array>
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
#include <nanobind/stl/vector.h>

#include "cablenav/Errors.h"
#include "cablenav/model/Feasibility.h"
#include "cablenav/model/HexapodModel.h"
#include "cablenav/model/Pose.h"
#include "cablenav/problem/Evaluate.h"
#include "cablenav/problem/ProblemFile.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace cablenav::python
{
    using model::HexapodModel;
    using problem::Evaluation;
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

    // ------------------------------------------------------------------------------------------------ errors

    void bind_errors(nb::module_ &m)
    {
        // Translators are tried newest first: ProblemFileError (which also carries .file and .key) before
        // InputError, before nanobind's defaults (std::invalid_argument -> ValueError, ...).
        nb::exception<InputError> inputError(m, "InputError", PyExc_ValueError);
        inputError.doc() = "Bad input (a model, a file, a key or a value of the wrong form); a ValueError.";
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
                        nb::object exc = type(e.what());
                        exc.attr("file") = e.file();
                        exc.attr("key") = e.key();
                        PyErr_SetObject(type.ptr(), exc.ptr());
                    }
                    catch (nb::python_error &pe)
                    {
                        pe.restore();
                    }
                }
            },
            fileError.ptr());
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

    void bind_problem(nb::module_ &m)
    {
        nb::class_<SphereTask>(m, "SphereTask",
                               "The sphere task of Eq. 17: p = center + radius (cos a2 cos a1, cos a2 sin a1, "
                               "-sin a2), phi = a1 - pi, theta = pi/2 - a2, sigma = 0 (or free).")
            .def_prop_ro("center", [](const SphereTask &s) -> Vec3 { return s.center; }, "r_c, (3,).")
            .def_ro("radius", &SphereTask::radius, "r_s (length unit).")
            .def_ro("torsion_free", &SphereTask::torsionFree, "Whether sigma is a free coordinate (else 0).")
            .def("pose", &SphereTask::pose, "a1"_a, "a2"_a, "sigma"_a = 0.0,
                 "Pose (6,) for lambda = (a1, a2) and torsion sigma (ignored unless torsion_free).")
            .def("lambda_of", &SphereTask::lambda, "q"_a, "lambda = (a1, a2) of a pose, from its position.")
            .def("residual", &SphereTask::residual, "q"_a, "Distance of a pose from the task; 0 on it.")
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
                return problem::evaluatePoses(md, q);
            },
            "model"_a, "poses"_a.noconvert(),
            "Evaluate every row (x, y, z, phi, theta, sigma) of a C-contiguous float64 (N, 6) array, in C++, one "
            "thread. cablenav.evaluate() is the friendly front end (shape checks, conversions).");
    }
}  // namespace cablenav::python

NB_MODULE(_core, m)
{
    m.doc() = "cablenav's C++ core (private: use the cablenav package).";
    cablenav::python::bind_errors(m);
    cablenav::python::bind_model(m);
    cablenav::python::bind_problem(m);
}
