#pragma once

#include <string>
#include <vector>

#include "cablenav/model/Pose.h"
#include "cablenav/model/SphereTask.h"
#include "cablenav/model/Types.h"

namespace cablenav::model
{
    /// \brief Path cost metric.
    enum class CostType
    {
        SO3,         ///< geodesic angle |log(Raᵀ Rb)| (rad), in the problem's orientation parametrization
        Euclidean,   ///< Euclidean norm of the pose step (positions / position scale, angles wrapped)
        GreatCircle  ///< great-circle distance on the task sphere (length unit)
    };

    std::string toString(CostType c);

    /// \brief Pose difference q1 − q0 with the periodic angles φ and σ wrapped to [-π, π): the step the
    /// robot executes.
    Pose poseDifference(const Pose &q0, const Pose &q1);

    /// \brief The one implementation of the path costs (the continuation planner's g and h, the verifier's and
    /// every reported path length, Python's): the cost of a step between two poses.
    class PoseCost
    {
    public:
        /// \param positionScale length unit per ambient unit (Euclidean cost only)
        /// \param sphere the task sphere (great-circle cost only)
        PoseCost(CostType type, Orientation orientation, double positionScale, const SphereTask &sphere = {});

        CostType type() const
        {
            return type_;
        }
        /// \brief Cost of the straight step a → b (so3: rad, euclidean: ambient units, great-circle: length).
        double operator()(const Pose &a, const Pose &b) const;
        /// \brief The same value as operator()(a, b) to the last bit, with the ends' rotations given (Ra, Rb:
        /// rotation(orientation(), angles of the pose)), for a caller that keeps the rotations of poses it asks about
        /// often. Only the so3 cost reads them (readsRotation()).
        double operator()(const Pose &a, const Mat3 &Ra, const Pose &b, const Mat3 &Rb) const;
        bool readsRotation() const
        {
            return type_ == CostType::SO3;
        }
        Orientation orientation() const
        {
            return orientation_;
        }
        /// \brief Sum of the step costs along a pose path.
        double pathLength(const std::vector<Pose> &poses) const;

    private:
        CostType type_;
        Orientation orientation_;
        double positionScale_;
        SphereTask sphere_;
    };
}  // namespace cablenav::model
