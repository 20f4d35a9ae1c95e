#pragma once

#include <array>

#include "cablenav/model/Pose.h"
#include "cablenav/model/Types.h"

namespace cablenav::model
{
    /// \brief The sphere task of the paper's Eq. 17, the one implementation of it: with λ = (α1, α2),
    ///   p = center + radius (cos α2 cos α1, cos α2 sin α1, −sin α2),  φ = α1 − π,  θ = π/2 − α2,
    ///   σ = 0 (or free: torsionFree adds σ as a third task coordinate).
    /// The three angles are the pose's own (tilt-and-torsion by the paper's definition; with another
    /// orientation parametrization they are read in that one).
    struct SphereTask
    {
        Vec3 center = Vec3::Zero();
        double radius = 0;
        bool torsionFree = false;

        /// \brief Pose for λ = (a1, a2) and torsion sigma (ignored unless torsionFree); angles not wrapped.
        Pose pose(double a1, double a2, double sigma = 0.0) const;
        /// \brief The same pose with φ wrapped to [-π, π) and θ clamped to [0, π] (rounding of a2 = ±π/2
        /// given in decimals): the pose as a problem file or a user states it.
        Pose canonicalPose(double a1, double a2, double sigma = 0.0) const;
        /// \brief d pose / d (a1, a2, sigma), 6 × 3 (the third column is zero unless torsionFree).
        Eigen::Matrix<double, 6, 3> jacobian(double a1, double a2) const;
        /// \brief λ = (a1, a2) of a pose from its position (a1 in [-π, π), a2 in [-π/2, π/2]).
        std::array<double, 2> lambda(const Pose &q) const;
        /// \brief Distance of a pose from the task, in length units: the position's distance from the sphere
        /// plus radius × the rotation angle between the pose's orientation and Eq. 17's (0 on the task; θ = 0
        /// with any φ is handled by comparing rotations).
        double residual(const Pose &q, Orientation orientation) const;
    };
}  // namespace cablenav::model
