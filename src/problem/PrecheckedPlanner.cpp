#include "cablenav/problem/PrecheckedPlanner.h"

#include "cablenav/model/DetJCertificate.h"

namespace ob = ompl::base;

namespace cablenav::problem
{
    PrecheckedPlanner::PrecheckedPlanner(const ob::PlannerPtr &inner, std::shared_ptr<const model::HexapodModel> model,
                                         const Pose &start, const Pose &goal)
      : ob::Planner(inner->getSpaceInformation(), inner->getName())
      , inner_(inner)
      , model_(std::move(model))
      , start_(start)
      , goal_(goal)
    {
        specs_ = inner_->getSpecs();
        for (const auto &kv : inner_->params().getParams())
            params_.add(kv.second);
        plannerProgressProperties_ = inner_->getPlannerProgressProperties();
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
        ob::Planner::clear();
        inner_->clear();
        proved_ = false;
    }

    void PrecheckedPlanner::clearQuery()
    {
        ob::Planner::clearQuery();
        inner_->clearQuery();
        proved_ = false;
    }

    void PrecheckedPlanner::setProblemDefinition(const ob::ProblemDefinitionPtr &pdef)
    {
        ob::Planner::setProblemDefinition(pdef);
        inner_->setProblemDefinition(pdef);
    }

    void PrecheckedPlanner::setup()
    {
        ob::Planner::setup();
        if (!inner_->isSetup())
            inner_->setup();
    }

    void PrecheckedPlanner::checkValidity()
    {
        inner_->checkValidity();
    }

    void PrecheckedPlanner::getPlannerData(ob::PlannerData &data) const
    {
        inner_->getPlannerData(data);
    }
}  // namespace cablenav::problem
