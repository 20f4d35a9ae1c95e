#include "cablenav/model/SphereTask.h"

#include <algorithm>
#include <cmath>

namespace cablenav::model
{
    Pose SphereTask::pose(double a1, double a2, double sigma) const
    {
        Pose q;
        q.head<3>() = center + radius * Vec3(std::cos(a2) * std::cos(a1), std::cos(a2) * std::sin(a1), -std::sin(a2));
        q[3] = a1 - M_PI;  // Eq. 17
        q[4] = M_PI / 2 - a2;
        q[5] = torsionFree ? sigma : 0.0;
        return q;
    }

    Pose SphereTask::canonicalPose(double a1, double a2, double sigma) const
    {
        Pose q = pose(a1, a2, sigma);
        q[3] = wrapAngle(q[3]);
        q[4] = std::clamp(q[4], 0.0, M_PI);
        return q;
    }

    Eigen::Matrix<double, 6, 3> SphereTask::jacobian(double a1, double a2) const
    {
        Eigen::Matrix<double, 6, 3> D = Eigen::Matrix<double, 6, 3>::Zero();
        const double c1 = std::cos(a1), s1 = std::sin(a1), c2 = std::cos(a2), s2 = std::sin(a2);
        D.block<3, 1>(0, 0) = radius * Vec3(-c2 * s1, c2 * c1, 0);
        D.block<3, 1>(0, 1) = radius * Vec3(-s2 * c1, -s2 * s1, -c2);
        D(3, 0) = 1;
        D(4, 1) = -1;
        if (torsionFree)
            D(5, 2) = 1;
        return D;
    }

    std::array<double, 2> SphereTask::lambda(const Pose &q) const
    {
        const Vec3 n = (q.head<3>() - center) / radius;
        return {std::atan2(n.y(), n.x()), std::asin(std::clamp(-n.z(), -1.0, 1.0))};
    }

    double SphereTask::residual(const Pose &q, Orientation orientation) const
    {
        const auto lam = lambda(q);
        const Pose on = pose(lam[0], lam[1], q[5]);
        return std::abs((q.head<3>() - center).norm() - radius) +
               radius * rotationDistance(rotation(orientation, q[3], q[4], q[5]),
                                         rotation(orientation, on[3], on[4], on[5]));
    }
}  // namespace cablenav::model
