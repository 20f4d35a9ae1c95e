#include "cablenav/problem/CollisionMotion.h"

#include <cmath>

namespace cablenav::problem
{
    collision::MotionCollision checkCollisionMotion(const Problem &problem, const manifold::MotionMap &motion,
                                                    const Eigen::Ref<const Eigen::VectorXd> &y0,
                                                    const Eigen::Ref<const Eigen::VectorXd> &y1)
    {
        if (!problem.collision)
            return {};
        const unsigned int m = motion.dimension();
        const Eigen::VectorXd y0m = y0.head(m);
        const Eigen::VectorXd dy = motion.difference(y0m, y1.head(m));
        const Pose q0 = motion.pose(y0m);
        const auto &chk = *problem.collision;
        if (motion.kind() != manifold::MotionMap::Kind::Sphere)
        {
            // the map is affine in y: the pose segment is straight, angles unwrapped
            const Pose dq = motion.pose(y0m + dy) - q0;
            const double v = dq.head<3>().norm();
            const double w = collision::CollisionChecker::angularSpeedBound(chk.model().orientation(), dq[3], dq[4], dq[5]);
            return chk.checkCurve([&](double t) -> Pose { return q0 + t * (dq); }, v, w);
        }
        // Eq. 17: p = c + r (cos a2 cos a1, cos a2 sin a1, -sin a2), phi = a1 - pi, theta = pi/2 - a2, sigma
        const double da1 = dy[0], da2 = dy[1], ds = m > 2 ? dy[2] : 0.0;
        const double v = problem.sphere.radius * std::hypot(da1, da2);
        const double w = collision::CollisionChecker::angularSpeedBound(chk.model().orientation(), da1, -da2, ds);
        return chk.checkCurve([&](double t) -> Pose { return motion.pose(y0m + t * dy); }, v, w);
    }

    bool collisionFree(const Problem &problem, const Pose &q)
    {
        return !problem.collision || !problem.collision->checkPose(q).collides;
    }
}  // namespace cablenav::problem
