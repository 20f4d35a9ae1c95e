#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "cablenav/manifold/MotionMap.h"
#include "cablenav/model/PoseCost.h"

namespace cablenav::problem
{
    /// \brief The task's cost on points of the ambient space, cost(motion.pose(a), motion.pose(b)) to the last bit,
    /// keeping the poses (and the so3 cost's rotations) of the last few points it was asked about.
    ///
    /// The continuation planner's vertex keys (Partial Expansion) ask cost(x_c, p) and cost(p, goal) for many points p
    /// of one chart c, so x_c and the goal come back at once. A point is found again by the bits of its first
    /// motion.dimension() coordinates; the least recently used of four is replaced. Not thread-safe (one per planner).
    class RememberingCost
    {
    public:
        /// \brief Throws std::invalid_argument for more than 6 motion coordinates.
        RememberingCost(manifold::MotionMap motion, model::PoseCost cost);

        /// \brief cost(motion.pose(a.head(m)), motion.pose(b.head(m))) with m = motion.dimension().
        double operator()(const Eigen::VectorXd &a, const Eigen::VectorXd &b);

        /// \brief How many of the points asked about were computed (not found again): a work count for the tests.
        std::uint64_t computed() const
        {
            return computed_;
        }

    private:
        struct Entry
        {
            std::array<double, 6> y{};
            Pose q = Pose::Zero();
            Mat3 R = Mat3::Zero();
            std::uint64_t used = 0;  ///< when it was last asked about (0: empty)
        };

        const Entry &entry(const Eigen::VectorXd &x);

        manifold::MotionMap motion_;
        model::PoseCost cost_;
        unsigned int m_;
        std::array<Entry, 4> entries_;
        std::uint64_t clock_ = 0;
        std::uint64_t computed_ = 0;
    };
}  // namespace cablenav::problem
