#pragma once

#include <mutex>

#include <ompl/base/Planner.h>

namespace cablenav::planning
{
    /// \brief An OMPL planner that runs another one (`inner()`) and does something around its solve(): for OMPL's
    /// benchmark and cablenav's runs it has the inner planner's name, specs, parameters, progress properties and
    /// planner data, and forwards clear(), clearQuery(), setProblemDefinition(), setup() and checkValidity() to it.
    /// The progress properties are read under progressMutex(), which a subclass holds while it resets the inner
    /// planner inside solve() (OMPL's benchmark reads them on a thread of its own).
    class PlannerWrapper : public ompl::base::Planner
    {
    public:
        explicit PlannerWrapper(const ompl::base::PlannerPtr &inner);

        /// \brief Clears both; this planner needs setup() again when the inner one does (BIT*).
        void clear() override;
        void clearQuery() override;
        void setProblemDefinition(const ompl::base::ProblemDefinitionPtr &pdef) override;
        void setup() override;
        void checkValidity() override;
        void getPlannerData(ompl::base::PlannerData &data) const override;

        /// \brief The planner that searches.
        const ompl::base::PlannerPtr &inner() const
        {
            return inner_;
        }

    protected:
        std::mutex &progressMutex() const
        {
            return progressMutex_;
        }

        ompl::base::PlannerPtr inner_;

    private:
        mutable std::mutex progressMutex_;
    };
}  // namespace cablenav::planning
