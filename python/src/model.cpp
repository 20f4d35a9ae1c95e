/// \file
/// Bindings of the model layer (include/cablenav/model/): pose conventions, HexapodModel, the closed-form
/// evaluation of poses.

#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "cablenav/Errors.h"
#include "cablenav/model/Evaluate.h"
#include "cablenav/model/Feasibility.h"
#include "cablenav/model/HexapodModel.h"
#include "cablenav/model/Pose.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace cablenav::python
{
    using model::Evaluation;
    using model::HexapodModel;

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
            "wrap_angles", [](const Eigen::VectorXd &a) -> Eigen::VectorXd { return a.unaryExpr(&model::wrapAngle); },
            "a"_a, "wrap_angle() of every entry of a vector (rad), (N,).");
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
}  // namespace cablenav::python
