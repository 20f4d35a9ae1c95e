#include "cablenav/planning/PlannerWrapper.h"

namespace ob = ompl::base;

namespace cablenav::planning
{
    PlannerWrapper::PlannerWrapper(const ob::PlannerPtr &inner)
      : ob::Planner(inner->getSpaceInformation(), inner->getName()), inner_(inner)
    {
        specs_ = inner_->getSpecs();
        for (const auto &kv : inner_->params().getParams())
            params_.add(kv.second);
        for (const auto &[name, property] : inner_->getPlannerProgressProperties())
        {
            const auto read = property;
            plannerProgressProperties_[name] = [this, read] {
                std::lock_guard<std::mutex> lock(progressMutex_);
                return read();
            };
        }
    }

    void PlannerWrapper::clear()
    {
        ob::Planner::clear();
        inner_->clear();
        setup_ = setup_ && inner_->isSetup();
    }

    void PlannerWrapper::clearQuery()
    {
        ob::Planner::clearQuery();
        inner_->clearQuery();
    }

    void PlannerWrapper::setProblemDefinition(const ob::ProblemDefinitionPtr &pdef)
    {
        ob::Planner::setProblemDefinition(pdef);
        inner_->setProblemDefinition(pdef);
    }

    void PlannerWrapper::setup()
    {
        if (!setup_)
            ob::Planner::setup();
        if (!inner_->isSetup())
            inner_->setup();
    }

    void PlannerWrapper::checkValidity()
    {
        inner_->checkValidity();
    }

    void PlannerWrapper::getPlannerData(ob::PlannerData &data) const
    {
        inner_->getPlannerData(data);
    }
}  // namespace cablenav::planning
