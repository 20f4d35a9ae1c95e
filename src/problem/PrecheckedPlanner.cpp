#include "cablenav/problem/PrecheckedPlanner.h"

#include "cablenav/model/DetJCertificate.h"

namespace ob = ompl::base;

namespace cablenav::problem
{
    PrecheckedPlanner::PrecheckedPlanner(const ob::PlannerPtr &inner, std::shared_ptr<const model::HexapodModel> model,
                                         const Pose &start, const Pose &goal)
      : planning::PlannerWrapper(inner), model_(std::move(model)), start_(start), goal_(goal)
    {
    }

    ob::PlannerStatus PrecheckedPlanner::solve(const ob::PlannerTerminationCondition &ptc)
    {
        proved_ = false;
        message_.clear();
        const model::DetJCertificate certificate(*model_, start_, goal_);
        if (certificate.provesInfeasible())
        {
            proved_ = true;
            message_ = certificate.message();
            return ob::PlannerStatus::ABORT;
        }
        return inner_->solve(ptc);
    }

    void PrecheckedPlanner::clear()
    {
        PlannerWrapper::clear();
        proved_ = false;
    }

    void PrecheckedPlanner::clearQuery()
    {
        PlannerWrapper::clearQuery();
        proved_ = false;
    }
}  // namespace cablenav::problem
