#include "cablenav/model/SegmentCertifier.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <limits>

#include "cablenav/Errors.h"

namespace cablenav::model
{
    void PoseSegment::enclose(const Interval &t, std::array<Interval, 6> &q) const
    {
        for (int j = 0; j < 6; ++j)
            q[j] = t * d_[j] + a_[j];
    }

    void PoseSegment::enclose(const DualInterval &t, std::array<DualInterval, 6> &q) const
    {
        for (int j = 0; j < 6; ++j)
            q[j] = t * d_[j] + a_[j];
    }

    SegmentCertifier::SegmentCertifier(std::shared_ptr<const HexapodModel> model, const Margins &threshold,
                                       const CertifierLimits &limits)
      : model_(std::move(model)), threshold_(threshold), limits_(limits)
    {
        if (!threshold_.allFinite())
            throw InputError("certification threshold: expected finite numbers");
        if (limits_.maxDepth < 0 || limits_.maxDepth > 60 || limits_.maxEvaluations == 0)
            throw InputError("certification limits: expected a depth in 0..60 and at least one evaluation");
        if (!makeMarginEnclosureModel(*model_, enclosureModel_))
            throw InputError("load or contact shape: its inverse cannot be enclosed (numerically singular)");
    }

    namespace
    {
        struct PieceResult
        {
            Margins lower;                 // lower ends over the piece (naive ∩ mean-value form)
            std::array<Interval, 24> mid;  // enclosures at the midpoint
            bool midSolved = false;        // tension margins at the midpoint are valid
        };

        inline void raise(double &lo, double x)
        {
            if (x > lo)  // NaN never raises
                lo = x;
        }

        void evaluatePiece(const MarginEnclosureModel<Interval> &em, const PoseCurve &curve, double t0, double t1,
                           PieceResult &r)
        {
            const double inf = std::numeric_limits<double>::infinity();
            const Interval T(t0, t1);
            const double tm = 0.5 * t0 + 0.5 * t1;
            std::array<DualInterval, 6> qD;
            curve.enclose(DualInterval(T, Interval(1.0)), qD);
            std::array<DualInterval, 24> muD;
            const bool solvedD = encloseMargins(em, qD, muD);
            std::array<Interval, 6> qm;
            curve.enclose(Interval(tm), qm);
            r.midSolved = encloseMargins(em, qm, r.mid);
            const Interval dT = T - tm;
            for (int k = 0; k < 24; ++k)
            {
                double lo = -inf;
                const bool tension = k >= 12;
                if (!tension || solvedD)
                {
                    raise(lo, muD[k].v.lower());  // naive enclosure over T
                    if (!tension || r.midSolved)
                        raise(lo, (r.mid[k] + muD[k].d * dT).lower());  // mean-value form
                }
                r.lower[k] = lo;
            }
        }
    }  // namespace

    namespace
    {
        double midUpper(const PieceResult &r)
        {
            double u = std::numeric_limits<double>::infinity();
            for (int k = 0; k < (r.midSolved ? 24 : 12); ++k)
                u = std::min(u, r.mid[k].upper());
            return u;
        }
    }  // namespace

    double SegmentCertifier::lowerBounds(const PoseCurve &curve, double t0, double t1, Margins &lower) const
    {
        PieceResult r;
        evaluatePiece(enclosureModel_, curve, t0, t1, r);
        lower = r.lower;
        return midUpper(r);
    }

    bool SegmentCertifier::derivativeLowerBounds(const PoseCurve &curve, double t0, double t1, Margins &dlower) const
    {
        std::array<DualInterval, 6> q;
        curve.enclose(DualInterval(Interval(t0, t1), Interval(1.0)), q);
        std::array<DualInterval, 24> mu;
        if (!encloseMargins(enclosureModel_, q, mu))
            return false;
        for (int k = 0; k < 24; ++k)
            dlower[k] = mu[k].d.lower();
        return dlower.allFinite();
    }

    bool SegmentCertifier::pointEnclosure(const PoseCurve &curve, double t, std::array<Interval, 24> &mu) const
    {
        std::array<Interval, 6> q;
        curve.enclose(Interval(t), q);
        return encloseMargins(enclosureModel_, q, mu);
    }

    SegmentCertificate SegmentCertifier::certify(const PoseCurve &curve, std::vector<CertifiedPiece> *pieces) const
    {
        struct Piece
        {
            double t0, t1;
            int depth;
        };
        SegmentCertificate r;
        r.minLowerBound = std::numeric_limits<double>::infinity();
        r.minUpperBound = std::numeric_limits<double>::infinity();
        std::vector<Piece> stack{{0.0, 1.0, 0}};
        bool refining = false;
        std::size_t refineEnd = 0;
        PieceResult pr;
        while (!stack.empty())
        {
            if (refining && r.evaluations >= refineEnd)
                break;
            if (!refining && r.evaluations >= limits_.maxEvaluations)
            {
                r.undecidedPieces += stack.size();
                break;
            }
            const Piece p = stack.back();
            stack.pop_back();
            evaluatePiece(enclosureModel_, curve, p.t0, p.t1, pr);
            ++r.evaluations;
            r.minUpperBound = std::min(r.minUpperBound, midUpper(pr));
            int worst = 0;
            bool certified = true;
            for (int k = 0; k < 24; ++k)
            {
                if (!(pr.lower[k] >= threshold_[k]))
                    certified = false;
                if (pr.lower[k] < pr.lower[worst])
                    worst = k;
            }
            if (certified)
            {
                ++r.pieces;
                if (pr.lower[worst] < r.minLowerBound)
                {
                    r.minLowerBound = pr.lower[worst];
                    r.minLowerBoundIndex = worst;
                }
                if (p.t0 <= r.certifiedUpTo)
                    r.certifiedUpTo = std::max(r.certifiedUpTo, p.t1);
                if (pieces && !refining)
                    pieces->push_back({p.t0, p.t1, p.depth, pr.lower[worst], worst});
                continue;
            }
            // refutation at the midpoint: an enclosure entirely below the threshold
            const double tm = 0.5 * p.t0 + 0.5 * p.t1;
            int refutedBy = -1;
            double excess = 0;
            for (int k = 0; k < (pr.midSolved ? 24 : 12); ++k)
            {
                const double e = pr.mid[k].upper() - threshold_[k];
                if (e < 0 && (refutedBy < 0 || e < excess))
                {
                    refutedBy = k;
                    excess = e;
                }
            }
            if (refutedBy >= 0)
            {
                r.outcome = SegmentCertificate::Outcome::Refuted;
                if (r.violationAt < 0 || tm < r.violationAt)
                {
                    r.violationAt = tm;
                    r.violationPose = curve.at(tm);
                    r.violationIndex = refutedBy;
                    r.violationUpperBound = pr.mid[refutedBy].upper();
                }
                if (!refining)
                {
                    refining = true;
                    refineEnd = r.evaluations + magic::certifyRefineEvaluations;
                }
                // the first violation lies in (t0, tm]: look for an earlier one there only
                stack.clear();
                if (p.depth < limits_.maxDepth)
                    stack.push_back({p.t0, tm, p.depth + 1});
                continue;
            }
            if (p.depth >= limits_.maxDepth)
            {
                if (!refining)
                {
                    ++r.undecidedPieces;
                    if (limits_.stopAtUndecided)
                        break;
                }
                continue;
            }
            stack.push_back({tm, p.t1, p.depth + 1});
            stack.push_back({p.t0, tm, p.depth + 1});
        }
        if (r.outcome != SegmentCertificate::Outcome::Refuted)
            r.outcome = r.undecidedPieces > 0 ? SegmentCertificate::Outcome::Undecided
                                              : SegmentCertificate::Outcome::Certified;
        if (r.outcome == SegmentCertificate::Outcome::Certified)
            r.certifiedUpTo = 1.0;
        return r;
    }

    SegmentCertificate SegmentCertifier::certifyPoses(const Pose &a, const Pose &b) const
    {
        Pose d = b - a;
        d[3] = wrapAngle(d[3]);
        d[5] = wrapAngle(d[5]);
        return certify(PoseSegment(a, d));
    }

    PathCertificate certifyPath(std::shared_ptr<const HexapodModel> model, const std::vector<Pose> &poses,
                                double threshold, const CertifierLimits &limits)
    {
        const auto start = std::chrono::steady_clock::now();
        PathCertificate pc;
        const SegmentCertifier certifier(std::move(model), Margins::Constant(threshold), limits);
        const std::size_t n = poses.size();
        std::vector<PoseSegment> curves;
        struct Item
        {
            double lower;
            std::size_t segment;
            CertifiedPiece piece;
            bool operator>(const Item &o) const
            {
                return lower > o.lower;
            }
        };
        std::vector<Item> heap;
        std::vector<CertifiedPiece> pieces;
        double upper = std::numeric_limits<double>::infinity();
        for (std::size_t k = (n > 1 ? 1 : 0); k < n; ++k)
        {
            const Pose &a = poses[k == 0 ? 0 : k - 1];
            Pose d = poses[k] - a;
            d[3] = wrapAngle(d[3]);
            d[5] = wrapAngle(d[5]);
            curves.emplace_back(a, d);
            pieces.clear();
            const SegmentCertificate s = certifier.certify(curves.back(), &pieces);
            ++pc.segments;
            pc.evaluations += s.evaluations;
            upper = std::min(upper, s.minUpperBound);
            for (const CertifiedPiece &p : pieces)
                heap.push_back({p.lower, curves.size() - 1, p});
            if (s.outcome == SegmentCertificate::Outcome::Undecided)
                ++pc.undecidedSegments;
            if (s.outcome == SegmentCertificate::Outcome::Refuted)
            {
                pc.refuted = true;
                pc.refutedSegment = k == 0 ? 0 : k - 1;
                pc.violationAt = s.violationAt;
                pc.violationPose = s.violationPose;
                pc.violationIndex = s.violationIndex;
                pc.violationUpperBound = s.violationUpperBound;
                break;
            }
        }
        pc.certified = n > 0 && !pc.refuted && pc.undecidedSegments == 0;
        pc.certifiedMinMargin = std::numeric_limits<double>::quiet_NaN();
        if (pc.certified && !heap.empty())
        {
            // branch and bound: split the piece of smallest lower bound until that bound is within the
            // tolerance of the best upper bound (midpoint enclosures), or the budget is spent
            std::make_heap(heap.begin(), heap.end(), std::greater<Item>());
            Margins lower;
            for (std::size_t spent = 0; spent + 2 <= magic::certifyBoundEvaluations;)
            {
                const Item worst = heap.front();
                if (upper - worst.lower <= magic::certifyBoundTolerance * std::abs(upper) ||
                    worst.piece.depth >= limits.maxDepth)
                    break;
                std::pop_heap(heap.begin(), heap.end(), std::greater<Item>());
                heap.pop_back();
                const CertifiedPiece &p = worst.piece;
                const double tm = 0.5 * p.t0 + 0.5 * p.t1;
                for (const auto &[t0, t1] : {std::pair<double, double>{p.t0, tm}, {tm, p.t1}})
                {
                    upper = std::min(upper, certifier.lowerBounds(curves[worst.segment], t0, t1, lower));
                    ++spent;
                    ++pc.evaluations;
                    int idx = 0;
                    lower.minCoeff(&idx);
                    // the parent's bound holds on the child too
                    const double lo = std::max(lower[idx], p.lower);
                    heap.push_back({lo, worst.segment, {t0, t1, p.depth + 1, lo, lo == p.lower ? p.index : idx}});
                    std::push_heap(heap.begin(), heap.end(), std::greater<Item>());
                }
            }
            pc.certifiedMinMargin = heap.front().lower;
            pc.certifiedMinMarginIndex = heap.front().piece.index;
            pc.minMarginUpperBound = upper;
        }
        pc.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return pc;
    }
}  // namespace cablenav::model
