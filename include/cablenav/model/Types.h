#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

/// \file
/// Fixed-size types and the one place that fixes the wrench ordering: a wrench is
/// (force, moment) — force first, then the moment about the frame's origin. Twists likewise.

namespace cablenav
{
    using Vec3 = Eigen::Vector3d;
    using Mat3 = Eigen::Matrix3d;
    using Vec6 = Eigen::Matrix<double, 6, 1>;
    using Mat6 = Eigen::Matrix<double, 6, 6>;
    using Mat36 = Eigen::Matrix<double, 3, 6>;
    using Margins = Eigen::Matrix<double, 24, 1>;

    /// Pose q = (x, y, z, phi, theta, sigma): position of the platform origin P in the base frame
    /// and three angles of the chosen orientation parametrization.
    using Pose = Vec6;

    /// number of cables of a hexapod
    constexpr int numCables = 6;
    /// number of margins: l - l_lo (6), l_hi - l (6), fmin - f_lo (6), f_hi - fmax (6)
    constexpr int numMargins = 24;
}  // namespace cablenav
