#include "cablenav/manifold/NavigationValidityChecker.h"

#include <ompl/base/spaces/constraint/ConstrainedStateSpace.h>

namespace ob = ompl::base;

namespace cablenav::manifold
{
    NavigationValidityChecker::NavigationValidityChecker(const ob::SpaceInformationPtr &si,
                                                         std::shared_ptr<const NavigationConstraint> constraint,
                                                         std::shared_ptr<const PoseMotionChecker> checker,
                                                         double positionBound, bool requireOnManifold)
      : ob::StateValidityChecker(si)
      , constraint_(std::move(constraint))
      , checker_(std::move(checker))
      , coordinates_(checker_->motion().dimension(), constraint_ != nullptr)
      , positionBound_(positionBound)
      , requireOnManifold_(requireOnManifold)
    {
        constraint_ ? constraint_->ambientBounds(positionBound, lo_, hi_) : checker_->motion().bounds(positionBound, lo_, hi_);
    }

    bool NavigationValidityChecker::isValid(const ob::State *s) const
    {
        Eigen::VectorXd y;
        if (constraint_)
        {
            const auto &x = *s->as<ob::ConstrainedStateSpace::StateType>();
            if (requireOnManifold_)
            {
                if (!constraint_->isValidState(x, positionBound_))
                    return false;
            }
            // lazy tangent-bundle states are off M until projected: check bounds, branch and pose
            else if (!x.allFinite() || (x.array() < lo_.array()).any() || (x.array() > hi_.array()).any() ||
                     !constraint_->inPositiveBranch(x))
                return false;
            y = x.head(coordinates_.dimension());
        }
        else
        {
            y = coordinates_(s);
            if (!y.allFinite() || (y.array() < lo_.array()).any() || (y.array() > hi_.array()).any())
                return false;
        }
        const Pose q = checker_->motion().pose(y);
        model::computeFeasibility(checker_->model(), q, data_, model::Derivatives::None);
        // margins above the clearances (on the constrained spaces the barrier bounds say the same), and no contact
        // between platform, cables and obstacles when there is geometry
        return data_.feasible && (data_.margins - checker_->requiredMargins()).minCoeff() > 0 &&
               (!collision_ || !collision_->checkPose(q).collides);
    }
}  // namespace cablenav::manifold
