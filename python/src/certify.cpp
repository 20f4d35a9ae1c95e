/// \file
/// cablenav._core.certify_path: certified verification of a path of poses (model/SegmentCertifier.h), for
/// cablenav.verify_path(..., certify=True), `cablenav verify` and `cablenav plan --certify`.

#include <cmath>
#include <vector>

#include "bindings.h"

#include "cablenav/Errors.h"
#include "cablenav/model/Feasibility.h"
#include "cablenav/model/SegmentCertifier.h"
#include "cablenav/problem/ProblemFile.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace cablenav::python
{
    void bind_certify(nb::module_ &m)
    {
        using model::PathCertificate;
        nb::class_<PathCertificate>(m, "PathCertificate",
                                    "Result of certify_path(): every straight pose segment proven (interval "
                                    "enclosures with outward rounding), refuted, or undecided.")
            .def_ro("certified", &PathCertificate::certified, "Every segment certified (a proof).")
            .def_ro("certified_min_margin", &PathCertificate::certifiedMinMargin,
                    "Proven lower bound of the smallest margin over the path (NaN unless certified).")
            .def_ro("certified_min_margin_index", &PathCertificate::certifiedMinMarginIndex)
            .def_prop_ro("certified_min_margin_name",
                         [](const PathCertificate &c) { return std::string(model::marginName(c.certifiedMinMarginIndex)); })
            .def_ro("min_margin_upper_bound", &PathCertificate::minMarginUpperBound,
                    "Proven upper bound of the same minimum (if certified).")
            .def_ro("segments", &PathCertificate::segments)
            .def_ro("undecided_segments", &PathCertificate::undecidedSegments,
                    "Segments neither proven nor refuted within the bisection limits.")
            .def_ro("refuted", &PathCertificate::refuted, "A pose of some segment is proven below the threshold.")
            .def_ro("refuted_segment", &PathCertificate::refutedSegment)
            .def_ro("violation_t", &PathCertificate::violationAt, "Segment parameter of the first violation found.")
            .def_prop_ro("violation_pose", [](const PathCertificate &c) -> Vec6 { return c.violationPose; })
            .def_ro("violation_index", &PathCertificate::violationIndex)
            .def_prop_ro("violation_name",
                         [](const PathCertificate &c) {
                             return std::string(c.violationIndex >= 0 ? model::marginName(c.violationIndex) : "");
                         })
            .def_ro("violation_upper_bound", &PathCertificate::violationUpperBound,
                    "That margin is proven below this at the violation pose.")
            .def_ro("evaluations", &PathCertificate::evaluations, "Interval enclosures computed.")
            .def_ro("time", &PathCertificate::time, "s");

        using PoseArray = nb::ndarray<const double, nb::shape<-1, 6>, nb::c_contig, nb::device::cpu>;
        m.attr("CERTIFY_MAX_DEPTH") = model::magic::certifyMaxDepth;
        m.attr("CERTIFY_MAX_EVALUATIONS") = model::magic::certifyMaxEvaluations;
        m.def(
            "certify_path",
            [](const problem::Problem &pb, const PoseArray &poses, double threshold, int maxDepth,
               long maxEvaluations) {
                if (!std::isfinite(threshold))
                    throw InputError("threshold: expected a finite number");
                if (maxDepth < 0 || maxDepth > 60)
                    throw InputError("max_depth: expected 0..60, got " + std::to_string(maxDepth));
                if (maxEvaluations < 1)
                    throw InputError("max_evaluations: expected a positive number");
                std::vector<Pose> q(poses.shape(0));
                for (std::size_t k = 0; k < q.size(); ++k)
                    for (int j = 0; j < 6; ++j)
                        q[k][j] = poses(k, j);
                model::CertifierLimits lim;
                lim.maxDepth = maxDepth;
                lim.maxEvaluations = static_cast<std::size_t>(maxEvaluations);
                nb::gil_scoped_release release;
                return model::certifyPath(pb.model, q, threshold, lim);
            },
            "problem"_a, "poses"_a.noconvert(), "threshold"_a = 0.0, "max_depth"_a = model::magic::certifyMaxDepth,
            "max_evaluations"_a = static_cast<long>(model::magic::certifyMaxEvaluations),
            "Certify a path (C-contiguous float64 (K, 6) poses): prove every margin >= threshold (its unit) for "
            "every pose of every straight segment (phi, sigma the short way round), or refute it at a pose, or "
            "leave segments undecided at the bisection limits (max_depth, max_evaluations per segment).");
    }
}  // namespace cablenav::python
