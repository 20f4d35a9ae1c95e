#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "cablenav/manifold/MotionMap.h"
#include "cablenav/model/Feasibility.h"
#include "cablenav/model/SegmentCertifier.h"

namespace cablenav::manifold
{
    namespace magic
    {
        /// largest step of the segment check, in ambient units (rad, or position / position scale): an
        /// infeasible band along a det J = 0 curve is a few hundredths of a radian wide.
        constexpr double motionResolution = 0.005;
        /// smallest step, as a fraction of the resolution (bounds the work near a tangency)
        constexpr double motionMinStepFraction = 0.01;
        /// adaptive step: a margin decreasing at rate μ' may use at most this fraction of μ / |μ'|
        constexpr double motionSafetyFactor = 0.5;
        /// most derivative enclosures the bounded-step stage of one motion check may spend (then: invalid). It
        /// bounds the work near a tangency (~12 ms); 64 left the long shortcuts of 3-D smoothing undecided, which
        /// need 80-100, and 128 some of them once pieces bisect at 1/64 (docs/decisions.md, "The bounded-step
        /// walk's budget" and "Exact speed-ups")
        constexpr std::size_t motionCertifyEvaluations = 256;
        /// most samples of the bounded-step stage of one motion check (then: invalid)
        constexpr std::size_t motionCertifySamples = 4000;
        /// deepest bisection of one motion (pieces of 2⁻ᵈ of the motion)
        constexpr int motionCertifyDepth = 20;
        /// a step shorter than this fraction of its piece asks for a narrower piece (a tighter derivative bound)
        constexpr double motionCertifyMinStepFraction = 1.0 / 64;
        /// samples of the rest of a piece taken when the bounded-step stage gives up there (a violation or not)
        constexpr int motionProbeSamples = 64;
        /// relative slack on the double samples of the bounded-step stage (far above their rounding error)
        constexpr double motionSampleSlack = 1e-9;
    }  // namespace magic

    /// \brief Result of checking a motion with the closed-form margins.
    struct SegmentCheck
    {
        bool valid = true;            ///< every sample feasible (all margins above the required ones)
        double minMargin = 0;         ///< smallest raw margin over the samples (mixed units: length or N)
        int minMarginIndex = 0;       ///< which margin (0..23, model::marginName)
        double minMarginAt = 0;       ///< segment parameter t ∈ [0, 1] of the smallest margin
        Pose minMarginPose = Pose::Zero();
        double minTensionMargin = 0;  ///< smallest tension margin (N)
        double firstViolationAt = -1; ///< t of the first infeasible sample, -1 if none
        Pose firstViolationPose = Pose::Zero();
        int firstViolationIndex = -1; ///< the margin that failed first (-1: singular J)
        std::size_t samples = 0;      ///< closed-form evaluations
        std::size_t violations = 0;   ///< samples that were infeasible (the check stops at the first one unless
                                      ///< asked to scan the whole segment)
        bool certified = false;       ///< bounded-step stage passed: every point above the required margins
        std::size_t enclosures = 0;   ///< derivative enclosures spent by the bounded-step stage
        /// the bounded-step stage reached its limits (enclosures, samples, depth) and no sample of the motion
        /// showed a violation: invalid for planning, but not evidence that the motion is infeasible
        bool undecided = false;

        /// \brief Combine with the check of the next segment of a path.
        void append(const SegmentCheck &next);
    };

    /// \brief Checks motions as the robot executes them: the straight segment between two states in motion
    /// coordinates y (for a slice or a free motion: the pose segment with unwrapped angles; for the sphere
    /// task: the λ segment), or between two poses (angles wrapped to the shorter way).
    ///
    /// Two stages. (1) A sampled pre-filter that rejects fast: samples placed adaptively, the step the smaller
    /// of the resolution and safetyFactor · μ / |μ'| over the decreasing normalised margins — a first-order
    /// rule, never less than minStepFraction · resolution; alone, it can jump a thin band between two samples.
    /// (2) In bounded-step mode (the default), a motion the samples accept is walked again with steps that
    /// hold: on a piece T of the motion, forward-mode differentiation on intervals (model::SegmentCertifier)
    /// encloses dμ_k/dt over all of T; from a sample t with margins μ_k(t) above the required c_k, no margin
    /// can reach c_k before t + min_k (μ_k(t) − c_k) / max(0, −min dμ_k/dt(T)). Steps too short for their
    /// piece bisect it (tighter bounds); a failed interval solve (J possibly singular in T) bisects too; the
    /// limits reached mean invalid (SegmentCheck::undecided unless a sample of the rest of the piece shows a
    /// violation). So no band can be jumped at any resolution: the resolution only sets how
    /// fast the pre-filter rejects. The samples are double evaluations of the closed form, required above
    /// c_k by a relative slack of motionSampleSlack (their rounding error is orders of magnitude smaller); the
    /// proof without that caveat is model::certifyPath.
    /// The path verifier turns the bounded-step stage off: "verified at resolution ρ" is the sampled test alone.
    class PoseMotionChecker
    {
    public:
        PoseMotionChecker(std::shared_ptr<const model::HexapodModel> model, MotionMap motion,
                          double resolution = magic::motionResolution);

        const MotionMap &motion() const
        {
            return motion_;
        }
        const model::HexapodModel &model() const
        {
            return *model_;
        }
        double resolution() const
        {
            return resolution_;
        }
        void setResolution(double r);

        /// \brief Margins a sample must exceed to count as valid (default 0: wrench feasibility). Planning
        /// contexts set the clearances here, so that motions stay in 𝒞_κ = {all margins ≥ clearance} like the
        /// states do; the verifier keeps 0 and reports the smallest margin.
        void setRequiredMargins(const Margins &required);
        const Margins &requiredMargins() const
        {
            return required_;
        }

        /// \brief Run the bounded-step stage on every motion the samples accept (default true); false: the
        /// sampled test alone.
        void setCertify(bool certify)
        {
            certify_ = certify;
        }
        bool certify() const
        {
            return certify_;
        }

        /// \brief Check the straight segment y0 → y1 in motion coordinates (periodic ones the short way round). \p scanAll: do not stop at the first
        /// violation (counts every infeasible sample).
        SegmentCheck checkMotion(const Eigen::Ref<const Eigen::VectorXd> &y0, const Eigen::Ref<const Eigen::VectorXd> &y1,
                                 bool scanAll = false) const;

        /// \brief The sampled stage of checkMotion() alone, whatever certify() says: a motion it rejects is rejected
        /// by checkMotion() too (same samples); one it accepts may still fail the bounded-step stage. The
        /// continuation planner screens graph edges with it and runs checkMotion() on the edges of a path.
        SegmentCheck screenMotion(const Eigen::Ref<const Eigen::VectorXd> &y0,
                                  const Eigen::Ref<const Eigen::VectorXd> &y1) const;

        /// \brief Check the straight pose segment q0 → q1 (φ, σ the shorter way round).
        SegmentCheck checkPoses(const Pose &q0, const Pose &q1, bool scanAll = false) const;

        /// \brief Pose segment difference q1 − q0 with φ and σ wrapped to [-π, π).
        static Pose poseDifference(const Pose &q0, const Pose &q1);

        /// \brief Length of a pose step in ambient units (max over coordinates; positions / motion().positionScale()).
        double poseStepLength(const Pose &dq) const;

    private:
        /// the bounded-step stage on a motion the samples accepted
        void boundedSteps(const model::PoseCurve &curve, SegmentCheck &r) const;

        template <class Segment>
        SegmentCheck run(const Segment &segment, double length, bool scanAll, bool bounded,
                         const model::PoseCurve &curve) const;
        SegmentCheck motion(const Eigen::Ref<const Eigen::VectorXd> &y0, const Eigen::Ref<const Eigen::VectorXd> &y1,
                            bool scanAll, bool bounded) const;

        std::shared_ptr<const model::HexapodModel> model_;
        MotionMap motion_;
        double resolution_;
        Margins inverseRange_;
        Margins required_ = Margins::Zero();
        bool certify_ = true;
        std::shared_ptr<const model::SegmentCertifier> certifier_;
    };
}  // namespace cablenav::manifold
