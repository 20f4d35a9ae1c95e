#include "cablenav/manifold/PoseMotionChecker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "cablenav/Errors.h"
#include "cablenav/model/Pose.h"
#include "cablenav/model/PoseCost.h"

namespace cablenav::manifold
{
    void SegmentCheck::append(const SegmentCheck &next)
    {
        if (samples == 0 || next.minMargin < minMargin)
        {
            minMargin = next.minMargin;
            minMarginIndex = next.minMarginIndex;
            minMarginPose = next.minMarginPose;
            minMarginAt = next.minMarginAt;
        }
        minTensionMargin = samples == 0 ? next.minTensionMargin : std::min(minTensionMargin, next.minTensionMargin);
        if (valid && !next.valid)
        {
            firstViolationAt = next.firstViolationAt;
            firstViolationPose = next.firstViolationPose;
            firstViolationIndex = next.firstViolationIndex;
        }
        certified = (samples == 0 || certified) && next.certified;
        enclosures += next.enclosures;
        valid = valid && next.valid;
        samples += next.samples;
        violations += next.violations;
    }

    PoseMotionChecker::PoseMotionChecker(std::shared_ptr<const model::HexapodModel> model, MotionMap motion,
                                         double resolution)
      : model_(std::move(model)), motion_(std::move(motion))
    {
        setResolution(resolution);
        setRequiredMargins(Margins::Zero());
        const auto &lim = model_->limits();
        for (int i = 0; i < 6; ++i)
        {
            const double lr = lim.lengthHi[i] - lim.lengthLo[i], tr = lim.tensionHi[i] - lim.tensionLo[i];
            inverseRange_[i] = inverseRange_[6 + i] = 1.0 / lr;
            inverseRange_[12 + i] = inverseRange_[18 + i] = 1.0 / tr;
        }
    }

    void PoseMotionChecker::setResolution(double r)
    {
        if (!(r > 0) || !std::isfinite(r))
            throw InputError("motion resolution: expected a positive number, got " + std::to_string(r));
        resolution_ = r;
    }

    void PoseMotionChecker::setRequiredMargins(const Margins &required)
    {
        if (!required.allFinite() || (required.array() < 0).any())
            throw InputError("required margins: expected finite numbers >= 0");
        required_ = required;
        certifier_ = std::make_shared<model::SegmentCertifier>(model_, required_);
    }

    namespace
    {
        using model::DualInterval;
        using model::Interval;

        /// the sphere task's motion λ(t) = λ0 + t·dλ mapped to poses (Eq. 17) over intervals
        class SphereCurve : public model::PoseCurve
        {
        public:
            SphereCurve(const MotionMap &m, const Eigen::VectorXd &y0, const Eigen::VectorXd &dy)
              : m_(m), y0_(y0), dy_(dy), radius_(m.positionScale())
            {
                // the centre from the public map: λ = 0 is the point centre + r (1, 0, 0)
                center_ = m.pose(Eigen::VectorXd::Zero(m.dimension())).head<3>() - Vec3(radius_, 0, 0);
            }
            void enclose(const Interval &t, std::array<Interval, 6> &q) const override
            {
                evaluate(t, q);
            }
            void enclose(const DualInterval &t, std::array<DualInterval, 6> &q) const override
            {
                evaluate(t, q);
            }
            Pose at(double t) const override
            {
                return m_.pose(y0_ + t * dy_);
            }

        private:
            template <class S>
            void evaluate(const S &t, std::array<S, 6> &q) const
            {
                using std::cos;
                using std::sin;
                const S a1 = t * dy_[0] + y0_[0], a2 = t * dy_[1] + y0_[1];
                const S c2 = cos(a2);
                q[0] = (radius_ * (c2 * cos(a1))) + center_[0];
                q[1] = (radius_ * (c2 * sin(a1))) + center_[1];
                q[2] = center_[2] - radius_ * sin(a2);
                const Interval pi = boost::numeric::interval_lib::pi<Interval>();
                q[3] = a1 - pi;
                q[4] = pi * 0.5 - a2;
                q[5] = m_.dimension() == 3 ? t * dy_[2] + y0_[2] : S(0.0);
            }
            const MotionMap &m_;
            Eigen::VectorXd y0_, dy_;
            double radius_;
            Vec3 center_;
        };
    }  // namespace

    Pose PoseMotionChecker::poseDifference(const Pose &q0, const Pose &q1)
    {
        return model::poseDifference(q0, q1);
    }

    double PoseMotionChecker::poseStepLength(const Pose &dq) const
    {
        return std::max(dq.head<3>().cwiseAbs().maxCoeff() / motion_.positionScale(), dq.tail<3>().cwiseAbs().maxCoeff());
    }

    void PoseMotionChecker::boundedSteps(const model::PoseCurve &curve, SegmentCheck &r) const
    {
        struct Piece
        {
            double t0, t1;
            int depth;
        };
        std::vector<Piece> stack{{0.0, 1.0, 0}};
        model::HexapodData d;
        Margins dlo;
        std::size_t samples = 0;
        auto fail = [&](double t, int index) {
            r.valid = false;
            r.certified = false;
            ++r.violations;
            r.firstViolationAt = t;
            r.firstViolationPose = curve.at(t);
            r.firstViolationIndex = index;
        };
        // a limit was reached at t in the piece [t, t1]: invalid; a violation if a sample of the rest of the piece
        // shows one (a margin walked towards its bound from above makes the steps shrink geometrically), else
        // undecided
        auto giveUp = [&](double t, double t1) {
            for (int j = 1; j <= magic::motionProbeSamples; ++j)
            {
                const double tj = t + (t1 - t) * j / magic::motionProbeSamples;
                model::computeFeasibility(*model_, curve.at(tj), d, model::Derivatives::None);
                if (d.singular)
                    return fail(tj, -1);
                for (int k = 0; k < 24; ++k)
                    if (!(d.margins[k] - required_[k] > 0))
                        return fail(tj, k);
            }
            fail(t, -1);
            r.undecided = true;
        };
        // the width of the last piece walked to its end: a piece more than twice as wide is split before its
        // enclosure is computed. Along one motion the widths that work change slowly, and a wider piece's
        // enclosure tends to fail (an interval solve with J) or to be too loose to step with: a long motion is then
        // not paid for with the inner nodes of a bisection tree.
        double settled = 1.0;
        while (!stack.empty())
        {
            const Piece p = stack.back();
            stack.pop_back();
            if (p.t1 - p.t0 > 2 * settled && p.depth < magic::motionCertifyDepth)
            {
                const double tm = 0.5 * p.t0 + 0.5 * p.t1;
                stack.push_back({tm, p.t1, p.depth + 1});
                stack.push_back({p.t0, tm, p.depth + 1});
                continue;
            }
            if (r.enclosures >= magic::motionCertifyEvaluations)
                return giveUp(p.t0, p.t1);
            ++r.enclosures;
            if (!certifier_->derivativeLowerBounds(curve, p.t0, p.t1, dlo))
            {
                if (p.depth >= magic::motionCertifyDepth)
                    return giveUp(p.t0, p.t1);
                const double tm = 0.5 * p.t0 + 0.5 * p.t1;
                stack.push_back({tm, p.t1, p.depth + 1});
                stack.push_back({p.t0, tm, p.depth + 1});
                continue;
            }
            const double minStep = magic::motionCertifyMinStepFraction * (p.t1 - p.t0);
            double t = p.t0;
            while (true)
            {
                if (++samples > magic::motionCertifySamples)
                    return giveUp(t, p.t1);
                model::computeFeasibility(*model_, curve.at(t), d, model::Derivatives::None);
                if (d.singular)
                    return fail(t, -1);
                double step = std::numeric_limits<double>::infinity();
                for (int k = 0; k < 24; ++k)
                {
                    const double excess = d.margins[k] - required_[k] -
                                          magic::motionSampleSlack * (1 + std::abs(d.margins[k]));
                    if (!(excess > 0))
                        return fail(t, k);
                    if (dlo[k] < 0)
                        step = std::min(step, excess / -dlo[k]);
                }
                if (t + step >= p.t1)
                {
                    settled = p.t1 - p.t0;
                    break;
                }
                if (step < minStep)
                {
                    // the bound of this piece is too loose for the margin left: narrower pieces from t on
                    if (p.depth >= magic::motionCertifyDepth)
                        return giveUp(t, p.t1);
                    const double tm = 0.5 * t + 0.5 * p.t1;
                    stack.push_back({tm, p.t1, p.depth + 1});
                    stack.push_back({t, tm, p.depth + 1});
                    break;
                }
                t += step;
            }
        }
        r.certified = true;
    }

    template <class Segment>
    SegmentCheck PoseMotionChecker::run(const Segment &segment, double length, bool scanAll, bool bounded,
                                        const model::PoseCurve &curve) const
    {
        SegmentCheck r;
        model::HexapodData d;
        Pose q, dq;
        const double maxDt = length > 0 ? resolution_ / length : 1.0;
        const double minDt = maxDt * magic::motionMinStepFraction;
        double t = 0;
        while (true)
        {
            // the last sample needs no rate (no step follows it): nor the rotation's derivatives and E⁻¹ it is made of
            const bool last = t >= 1.0;
            segment(t, q, dq);
            model::computeFeasibility(*model_, q, d, last ? model::Derivatives::None : model::Derivatives::Rotation);
            ++r.samples;
            const double tensionMin = d.margins.tail<12>().minCoeff();
            if (r.samples == 1 || d.minMargin < r.minMargin)
            {
                r.minMargin = d.minMargin;
                r.minMarginIndex = d.argMinMargin;
                r.minMarginAt = t;
                r.minMarginPose = q;
            }
            r.minTensionMargin = r.samples == 1 ? tensionMin : std::min(r.minTensionMargin, tensionMin);
            double dt = maxDt;
            const bool ok = d.feasible && (d.margins - required_).minCoeff() > 0;
            if (!ok)
            {
                ++r.violations;
                if (r.valid)
                {
                    r.valid = false;
                    r.firstViolationAt = t;
                    r.firstViolationPose = q;
                    r.firstViolationIndex = d.singular ? -1 : d.argMinMargin;
                }
                if (!scanAll)
                    return r;
            }
            else if (length > 0 && !last)
            {
                Margins rate;
                model::computeMarginRate(*model_, d, dq, rate);
                rate = rate.cwiseProduct(inverseRange_);
                const Margins mu = (d.margins - required_).cwiseProduct(inverseRange_);
                for (int k = 0; k < 24; ++k)
                    if (rate[k] < 0)
                        dt = std::min(dt, magic::motionSafetyFactor * mu[k] / -rate[k]);
                dt = std::max(dt, minDt);
            }
            if (last)
                break;
            t = std::min(1.0, t + dt);
        }
        if (r.valid && bounded)
            boundedSteps(curve, r);
        return r;
    }

    SegmentCheck PoseMotionChecker::checkMotion(const Eigen::Ref<const Eigen::VectorXd> &y0,
                                                const Eigen::Ref<const Eigen::VectorXd> &y1, bool scanAll) const
    {
        return motion(y0, y1, scanAll, certify_);
    }

    SegmentCheck PoseMotionChecker::screenMotion(const Eigen::Ref<const Eigen::VectorXd> &y0,
                                                 const Eigen::Ref<const Eigen::VectorXd> &y1) const
    {
        return motion(y0, y1, false, false);
    }

    SegmentCheck PoseMotionChecker::motion(const Eigen::Ref<const Eigen::VectorXd> &y0,
                                           const Eigen::Ref<const Eigen::VectorXd> &y1, bool scanAll, bool bounded) const
    {
        const unsigned int m = motion_.dimension();
        // at most 6 motion coordinates: fixed-capacity storage, no heap per motion
        const MotionMap::Coordinates dy = motion_.difference(y0, y1);  // the short way round
        MotionMap::Coordinates y(m);
        Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6> D(6, m);
        auto segment = [&](double t, Pose &q, Pose &dq) {
            y = y0.head(m) + t * dy;
            q = motion_.pose(y);
            motion_.jacobian(y, D);
            dq = D * dy;
        };
        if (motion_.kind() == MotionMap::Kind::Sphere)
            return run(segment, dy.cwiseAbs().maxCoeff(), scanAll, bounded, SphereCurve(motion_, y0.head(m), dy));
        // slices and free motions: q(y) is affine, q(t) = q(y0) + t · (dq/dy) dy
        motion_.jacobian(y0.head(m), D);
        const Pose dq = D * dy;
        return run(segment, dy.cwiseAbs().maxCoeff(), scanAll, bounded, model::PoseSegment(motion_.pose(y0.head(m)), dq));
    }

    SegmentCheck PoseMotionChecker::checkPoses(const Pose &q0, const Pose &q1, bool scanAll) const
    {
        const Pose dq01 = poseDifference(q0, q1);
        auto segment = [&](double t, Pose &q, Pose &dq) {
            q = q0 + t * dq01;
            dq = dq01;
        };
        return run(segment, poseStepLength(dq01), scanAll, certify_, model::PoseSegment(q0, dq01));
    }
}  // namespace cablenav::manifold
