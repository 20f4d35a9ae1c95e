#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include "cablenav/model/Dual.h"
#include "cablenav/model/HexapodModel.h"
#include "cablenav/model/Interval.h"
#include "cablenav/model/MarginEnclosure.h"
#include "cablenav/model/Types.h"

namespace cablenav::model
{
    namespace magic
    {
        /// deepest bisection of a segment's parameter interval: pieces no narrower than 2⁻ᵈ of the segment
        constexpr int certifyMaxDepth = 40;
        /// most enclosures per segment before the rest is left undecided
        constexpr std::size_t certifyMaxEvaluations = 20000;
        /// enclosures spent narrowing down the first violation of a refuted segment
        constexpr std::size_t certifyRefineEvaluations = 48;
        /// enclosures a path may spend tightening its certified minimum margin (branch and bound on the pieces
        /// of smallest lower bound) ...
        constexpr std::size_t certifyBoundEvaluations = 2000;
        /// ... until it is within this fraction of the best proven upper bound (a sampled minimum)
        constexpr double certifyBoundTolerance = 0.01;
    }  // namespace magic

    using DualInterval = Dual<Interval>;

    /// \brief A curve of poses q(t), t ∈ [0, 1], evaluated over intervals of t (with and without its derivative).
    class PoseCurve
    {
    public:
        virtual ~PoseCurve() = default;
        /// \brief Enclosure of q(T).
        virtual void enclose(const Interval &t, std::array<Interval, 6> &q) const = 0;
        /// \brief Enclosure of q(T) and dq/dt(T).
        virtual void enclose(const DualInterval &t, std::array<DualInterval, 6> &q) const = 0;
        /// \brief q(t) in double (for reports).
        virtual Pose at(double t) const = 0;
    };

    /// \brief The straight pose segment q(t) = a + t·d (d with φ, σ already the short way round).
    class PoseSegment : public PoseCurve
    {
    public:
        PoseSegment(const Pose &a, const Pose &d) : a_(a), d_(d)
        {
        }
        void enclose(const Interval &t, std::array<Interval, 6> &q) const override;
        void enclose(const DualInterval &t, std::array<DualInterval, 6> &q) const override;
        Pose at(double t) const override
        {
            return a_ + t * d_;
        }

    private:
        Pose a_, d_;
    };

    /// \brief Limits of the bisection.
    struct CertifierLimits
    {
        int maxDepth = magic::certifyMaxDepth;                         ///< smallest piece: 2⁻ᵈ of [0, 1]
        std::size_t maxEvaluations = magic::certifyMaxEvaluations;     ///< per segment
        /// stop at the first undecided piece (a motion check: undecided is invalid anyway) instead of going on
        /// looking for a refutation further along the segment
        bool stopAtUndecided = false;
    };

    /// \brief Outcome of certifying one segment (guarantees.md, "certified").
    struct SegmentCertificate
    {
        enum class Outcome
        {
            Certified,  ///< every margin ≥ its threshold for every t ∈ [0, 1] (proved)
            Refuted,    ///< a t whose margin enclosure lies entirely below the threshold (proved)
            Undecided   ///< neither within the limits: never to be taken as certified
        };
        Outcome outcome = Outcome::Undecided;
        /// smallest lower end of the margin enclosures over all pieces (Certified: a proven lower bound of
        /// min_k μ_k over the segment, in the margin's unit), and which margin (0..23)
        double minLowerBound = 0;
        int minLowerBoundIndex = 0;
        /// the segment is proven above the threshold on [0, certifiedUpTo] (1 when certified)
        double certifiedUpTo = 0;
        double violationAt = -1;  ///< Refuted: the earliest refuting t found
        Pose violationPose = Pose::Zero();
        int violationIndex = -1;       ///< Refuted: the margin below its threshold
        double violationUpperBound = 0;  ///< Refuted: upper end of that margin's enclosure at violationAt
        std::size_t pieces = 0;          ///< pieces decided
        std::size_t undecidedPieces = 0;
        std::size_t evaluations = 0;     ///< margin enclosures computed
        /// smallest upper end of the midpoint enclosures: a proven upper bound of min_k μ_k on the segment
        double minUpperBound = 0;
    };

    /// \brief A piece [t0, t1] of a segment and the lower bound of its smallest margin.
    struct CertifiedPiece
    {
        double t0, t1;
        int depth;
        double lower;
        int index;
    };

    /// \brief Proves or refutes min_k (μ_k(q(t)) − c_k) ≥ 0 for all t of a pose curve, with interval enclosures
    /// (outward rounding in every operation, see Interval.h) over pieces of [0, 1], adaptive bisection, and
    /// per piece the tighter of the naive enclosure and the mean-value form μ(t_m) + μ'(T)·(T − t_m), μ' by
    /// forward-mode differentiation on intervals. Pieces are decided left to right, so a refutation comes
    /// with the segment proven feasible before it.
    class SegmentCertifier
    {
    public:
        /// \param threshold  c_k per margin (a clearance, or 0), in the margin's unit
        SegmentCertifier(std::shared_ptr<const HexapodModel> model, const Margins &threshold,
                         const CertifierLimits &limits = CertifierLimits());

        /// \param pieces  if given, receives the certified pieces (to tighten the minimum later)
        SegmentCertificate certify(const PoseCurve &curve, std::vector<CertifiedPiece> *pieces = nullptr) const;
        /// \brief The straight pose segment a → b, φ and σ the short way round.
        SegmentCertificate certifyPoses(const Pose &a, const Pose &b) const;

        /// \brief Lower ends of the 24 margin enclosures over the piece [t0, t1] (−∞ for the tension margins if
        /// the interval solve fails there). Exposed for the tests.
        /// Returns the smallest upper end of the enclosures at the midpoint (an upper bound of the minimum).
        double lowerBounds(const PoseCurve &curve, double t0, double t1, Margins &lower) const;
        /// \brief Lower ends of the enclosures of dμ_k/dt over [t0, t1] (forward-mode differentiation on
        /// intervals); false if the interval solve with J fails there.
        bool derivativeLowerBounds(const PoseCurve &curve, double t0, double t1, Margins &dlower) const;
        /// \brief Margin enclosures at the single parameter t; false if the solve failed.
        bool pointEnclosure(const PoseCurve &curve, double t, std::array<Interval, 24> &mu) const;

        const Margins &threshold() const
        {
            return threshold_;
        }
        const CertifierLimits &limits() const
        {
            return limits_;
        }
        const HexapodModel &model() const
        {
            return *model_;
        }

    private:
        std::shared_ptr<const HexapodModel> model_;
        MarginEnclosureModel<Interval> enclosureModel_;
        Margins threshold_;
        CertifierLimits limits_;
    };

    /// \brief Result of certifying a path (every segment between consecutive poses).
    struct PathCertificate
    {
        bool certified = false;             ///< every segment certified
        double certifiedMinMargin = 0;      ///< proven lower bound of the smallest margin over the path (if certified)
        int certifiedMinMarginIndex = 0;    ///< its margin (marginName)
        double minMarginUpperBound = 0;     ///< a proven upper bound of the same minimum (midpoint enclosures)
        std::size_t segments = 0;
        std::size_t undecidedSegments = 0;
        bool refuted = false;
        std::size_t refutedSegment = 0;     ///< index of the first refuted segment
        double violationAt = -1;            ///< t within it
        Pose violationPose = Pose::Zero();
        int violationIndex = -1;
        double violationUpperBound = 0;     ///< that margin is below this at violationPose (proved)
        std::size_t evaluations = 0;
        double time = 0;                    ///< s
    };

    /// \brief Certify the straight pose segments between consecutive poses against min margin ≥ threshold
    /// (every margin, in its unit). Stops at the first refuted segment; undecided ones are counted.
    PathCertificate certifyPath(std::shared_ptr<const HexapodModel> model, const std::vector<Pose> &poses,
                                double threshold = 0, const CertifierLimits &limits = CertifierLimits());
}  // namespace cablenav::model
