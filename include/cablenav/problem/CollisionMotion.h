#pragma once

#include <Eigen/Core>

#include "cablenav/collision/CollisionChecker.h"
#include "cablenav/manifold/MotionMap.h"
#include "cablenav/problem/ProblemFile.h"

namespace cablenav::problem
{
    /// \brief Conservative-advancement check of the motion the planners execute between motion coordinates y0 and
    /// y1 (the straight y segment, periodic coordinates the short way round, mapped to poses by \p motion).
    /// Free and slice motions are straight pose segments; on the sphere task of Eq. 17 the origin moves at most
    /// radius·|(Δα1, Δα2)| and the rotation turns at most |Δα1| + |Δα2| + |Δσ − Δα1| per unit of the segment
    /// parameter. Valid when the problem has no geometry.
    collision::MotionCollision checkCollisionMotion(const Problem &problem, const manifold::MotionMap &motion,
                                                    const Eigen::Ref<const Eigen::VectorXd> &y0,
                                                    const Eigen::Ref<const Eigen::VectorXd> &y1);

    /// \brief Whether a pose is collision-free (true when the problem has no geometry).
    bool collisionFree(const Problem &problem, const Pose &q);
}  // namespace cablenav::problem
