#include "cablenav/manifold/PoseMotionChecker.h"

#include <algorithm>
#include <cmath>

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
        valid = valid && next.valid;
        samples += next.samples;
        violations += next.violations;
    }

    PoseMotionChecker::PoseMotionChecker(std::shared_ptr<const model::HexapodModel> model, MotionMap motion,
                                         double resolution)
      : model_(std::move(model)), motion_(std::move(motion))
    {
        setResolution(resolution);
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
    }

    Pose PoseMotionChecker::poseDifference(const Pose &q0, const Pose &q1)
    {
        return model::poseDifference(q0, q1);
    }

    double PoseMotionChecker::poseStepLength(const Pose &dq) const
    {
        return std::max(dq.head<3>().cwiseAbs().maxCoeff() / motion_.positionScale(), dq.tail<3>().cwiseAbs().maxCoeff());
    }

    template <class Segment>
    SegmentCheck PoseMotionChecker::run(const Segment &segment, double length, bool scanAll) const
    {
        SegmentCheck r;
        model::HexapodData d;
        Pose q, dq;
        const double maxDt = length > 0 ? resolution_ / length : 1.0;
        const double minDt = maxDt * magic::motionMinStepFraction;
        double t = 0;
        while (true)
        {
            segment(t, q, dq);
            model::computeFeasibility(*model_, q, d);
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
            else if (length > 0)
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
            if (t >= 1.0)
                break;
            t = std::min(1.0, t + dt);
        }
        return r;
    }

    SegmentCheck PoseMotionChecker::checkMotion(const Eigen::Ref<const Eigen::VectorXd> &y0,
                                                const Eigen::Ref<const Eigen::VectorXd> &y1, bool scanAll) const
    {
        const unsigned int m = motion_.dimension();
        const Eigen::VectorXd dy = motion_.difference(y0, y1);  // the short way round
        Eigen::VectorXd y(m);
        Eigen::Matrix<double, 6, Eigen::Dynamic> D(6, m);
        auto segment = [&](double t, Pose &q, Pose &dq) {
            y = y0.head(m) + t * dy;
            q = motion_.pose(y);
            motion_.jacobian(y, D);
            dq = D * dy;
        };
        return run(segment, dy.cwiseAbs().maxCoeff(), scanAll);
    }

    SegmentCheck PoseMotionChecker::checkPoses(const Pose &q0, const Pose &q1, bool scanAll) const
    {
        const Pose dq01 = poseDifference(q0, q1);
        auto segment = [&](double t, Pose &q, Pose &dq) {
            q = q0 + t * dq01;
            dq = dq01;
        };
        return run(segment, poseStepLength(dq01), scanAll);
    }
}  // namespace cablenav::manifold
