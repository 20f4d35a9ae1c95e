#pragma once

#include <Eigen/Core>

#include "cablenav/collision/CollisionChecker.h"
#include "cablenav/manifold/MotionMap.h"

namespace cablenav::manifold
{
    /// \brief Conservative-advancement check of the motion the planners execute between motion coordinates y0 and
    /// y1 (the straight y segment, periodic coordinates the short way round, mapped to poses by \p motion).
    /// Free and slice motions are straight pose segments; on the sphere task of Eq. 17 the origin moves at most
    /// r_s·|(Δα1, Δα2)| (r_s the sphere's radius, |∂p/∂α2| = r_s) and the rotation turns at most
    /// |Δα1| + |Δα2| + |Δσ − Δα1| per unit of the segment parameter.
    collision::MotionCollision checkCollisionMotion(const collision::CollisionChecker &checker, const MotionMap &motion,
                                                    const Eigen::Ref<const Eigen::VectorXd> &y0,
                                                    const Eigen::Ref<const Eigen::VectorXd> &y1);
}  // namespace cablenav::manifold
