#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "cablenav/manifold/NavigationConstraint.h"
#include "cablenav/problem/ProblemFile.h"
#include "cablenav/problem/TaskSpace.h"

namespace cablenav::problem
{
    /// \brief A query in the planner's coordinates: the start and every 2π-shifted copy of the goal within the
    /// bounds, lifted onto M⁺ on the constrained spaces (motion coordinates on the pose spaces).
    struct LiftedQuery
    {
        Eigen::VectorXd start;
        std::vector<Eigen::VectorXd> goals;   ///< goals[0] is the goal as given
    };

    /// \brief Validate a query and lift it: start and goal on the motion task, distinct, inside 𝒞 with the
    /// task's clearance (every space plans there). \p constraint: lift onto it (null: motion coordinates).
    /// Throws InputError naming the problem file, the end and what is wrong.
    LiftedQuery liftQuery(const Problem &problem, const TaskSpace &task,
                          const std::shared_ptr<const manifold::NavigationConstraint> &constraint, const Pose &start,
                          const Pose &goal);
}  // namespace cablenav::problem
