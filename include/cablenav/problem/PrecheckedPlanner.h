#pragma once

#include <memory>
#include <string>

#include <ompl/base/Planner.h>

#include "cablenav/model/HexapodModel.h"
#include "cablenav/model/Types.h"
#include "cablenav/planning/PlannerWrapper.h"

namespace cablenav::problem
{
    /// \brief A planner that first tries the det J sign certificate (model/DetJCertificate.h) on its query and,
    /// when the certificate proves that no feasible path exists, returns at once without searching; otherwise it
    /// runs the planner it wraps. For the benchmark runner: ompl::tools::Benchmark times and records this planner
    /// as it would the wrapped one (same name, parameters, progress properties, planner data: PlannerWrapper), the certificate
    /// time included. OMPL 1.5.2 has no PlannerStatus::INFEASIBLE: a proof returns ABORT with
    /// provedInfeasible() (as the continuation planner does).
    class PrecheckedPlanner : public planning::PlannerWrapper
    {
    public:
        /// \param start, goal  the query's poses (det J is the same at every 2π-shifted copy)
        PrecheckedPlanner(const ompl::base::PlannerPtr &inner, std::shared_ptr<const model::HexapodModel> model,
                          const Pose &start, const Pose &goal);

        ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
        void clear() override;
        void clearQuery() override;

        /// \brief The last solve() was answered by the certificate.
        bool provedInfeasible() const
        {
            return proved_;
        }
        /// \brief The certificate's reason (both det J enclosures), after a solve() it answered.
        const std::string &message() const
        {
            return message_;
        }

    private:
        std::shared_ptr<const model::HexapodModel> model_;
        Pose start_, goal_;
        bool proved_ = false;
        std::string message_;
    };
}  // namespace cablenav::problem
