#include "cablenav/manifold/CollisionMotion.h"

#include <cmath>

namespace cablenav::manifold
{
    collision::MotionCollision checkCollisionMotion(const collision::CollisionChecker &chk, const MotionMap &motion,
                                                    const Eigen::Ref<const Eigen::VectorXd> &y0,
                                                    const Eigen::Ref<const Eigen::VectorXd> &y1)
    {
        const unsigned int m = motion.dimension();
        const Eigen::VectorXd y0m = y0.head(m);
        const Eigen::VectorXd dy = motion.difference(y0m, y1.head(m));
        const Pose q0 = motion.pose(y0m);
        const auto o = chk.model().orientation();
        if (motion.kind() != MotionMap::Kind::Sphere)
        {
            // the map is affine in y: the pose segment is straight, angles unwrapped
            const Pose dq = motion.pose(y0m + dy) - q0;
            const double v = dq.head<3>().norm();
            const double w = collision::CollisionChecker::angularSpeedBound(o, dq[3], dq[4], dq[5]);
            return chk.checkCurve([&](double t) -> Pose { return q0 + t * dq; }, v, w);
        }
        // Eq. 17: p = c + r (cos a2 cos a1, cos a2 sin a1, -sin a2), phi = a1 - pi, theta = pi/2 - a2, sigma;
        // |dp/dt| = r sqrt(cos² a2 a1'² + a2'²) <= r |(a1', a2')|, and r = |∂p/∂α2| at any y
        Eigen::Matrix<double, 6, Eigen::Dynamic> D(6, m);
        motion.jacobian(y0m, D);
        const double radius = D.block<3, 1>(0, 1).norm();
        const double da1 = dy[0], da2 = dy[1], ds = m > 2 ? dy[2] : 0.0;
        const double v = radius * std::hypot(da1, da2);
        const double w = collision::CollisionChecker::angularSpeedBound(o, da1, -da2, ds);
        return chk.checkCurve([&](double t) -> Pose { return motion.pose(y0m + t * dy); }, v, w);
    }
}  // namespace cablenav::manifold
