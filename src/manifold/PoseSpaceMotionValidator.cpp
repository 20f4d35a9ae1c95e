#include "cablenav/manifold/PoseSpaceMotionValidator.h"
#include "cablenav/manifold/CollisionMotion.h"

#include <algorithm>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/constraint/ConstrainedStateSpace.h>

namespace ob = ompl::base;

namespace cablenav::manifold
{
    PoseSpaceMotionValidator::PoseSpaceMotionValidator(const ob::SpaceInformationPtr &si,
                                                       std::shared_ptr<const PoseMotionChecker> checker,
                                                       bool constrained)
      : StagedMotionValidator(si), checker_(std::move(checker)), coordinates_(checker_->motion().dimension(), constrained)
    {
    }

    SegmentCheck PoseSpaceMotionValidator::check(const Eigen::VectorXd &y1, const Eigen::VectorXd &y2,
                                                 bool screen) const
    {
        SegmentCheck r = screen ? checker_->screenMotion(y1, y2) : checker_->checkMotion(y1, y2);
        if (collision_ && r.valid)
        {
            const auto c = checkCollisionMotion(*collision_, checker_->motion(), y1, y2);
            if (!c.valid)
            {
                r.valid = false;
                r.firstViolationAt = c.at;
                r.firstViolationPose = c.pose;
            }
        }
        return r;
    }

    bool PoseSpaceMotionValidator::screenMotion(const ob::State *s1, const ob::State *s2) const
    {
        return si_->isValid(s2) && check(coordinates_(s1), coordinates_(s2), true).valid;
    }

    bool PoseSpaceMotionValidator::screenMotionBetweenValid(const ob::State *s1, const ob::State *s2) const
    {
        return check(coordinates_(s1), coordinates_(s2), true).valid;
    }

    StagedMotionValidator::Verdict PoseSpaceMotionValidator::checkVerdict(const ob::State *s1,
                                                                          const ob::State *s2) const
    {
        if (!si_->isValid(s2))
        {
            ++invalid_;
            return Verdict::Invalid;
        }
        const SegmentCheck r = check(coordinates_(s1), coordinates_(s2));
        r.valid ? ++valid_ : ++invalid_;
        return r.valid ? Verdict::Valid : r.undecided ? Verdict::Undecided : Verdict::Invalid;
    }

    bool PoseSpaceMotionValidator::midpoint(const ob::State *s1, const ob::State *s2, ob::State *mid) const
    {
        const Eigen::VectorXd y1 = coordinates_(s1);
        const Eigen::VectorXd y = y1 + 0.5 * checker_->motion().difference(y1, coordinates_(s2));
        if (!coordinates_.constrained())
        {
            auto *rv = mid->as<ob::RealVectorStateSpace::StateType>();
            for (Eigen::Index j = 0; j < y.size(); ++j)
                rv->values[j] = y[j];
            return true;
        }
        if (!constraint_)
            return false;
        Eigen::VectorXd x = coordinates_.ambient(s1, constraint_->getAmbientDimension());
        x.head(y.size()) = y;
        if (!constraint_->project(x))
            return false;
        mid->as<ob::ConstrainedStateSpace::StateType>()->copy(x);
        return true;
    }

    bool PoseSpaceMotionValidator::checkMotion(const ob::State *s1, const ob::State *s2,
                                               std::pair<ob::State *, double> &lastValid) const
    {
        const bool screen = screening();
        if (screen && refuted(s1, s2))
        {
            ++invalid_;
            if (lastValid.first != nullptr)
                si_->copyState(lastValid.first, s1);
            lastValid.second = 0;
            return false;
        }
        const auto r = check(coordinates_(s1), coordinates_(s2), screen);
        if (r.valid && si_->isValid(s2))
        {
            ++valid_;
            return true;
        }
        ++invalid_;
        // back off from the first violation and keep the state only if it and its motion are valid
        const double backoff = r.valid ? 0.9 : std::max(0.0, r.firstViolationAt - 0.05);
        if (lastValid.first != nullptr)
        {
            double t = backoff;
            si_->getStateSpace()->interpolate(s1, s2, t, lastValid.first);
            if (t <= 0 || !si_->isValid(lastValid.first) ||
                !check(coordinates_(s1), coordinates_(lastValid.first), screen).valid)
            {
                si_->copyState(lastValid.first, s1);
                t = 0;
            }
            lastValid.second = t;
        }
        else
            lastValid.second = backoff;
        return false;
    }
}  // namespace cablenav::manifold
