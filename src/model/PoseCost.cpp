#include "cablenav/model/PoseCost.h"

#include <cmath>

#include "cablenav/Errors.h"

namespace cablenav::model
{
    std::string toString(CostType c)
    {
        switch (c)
        {
            case CostType::SO3:
                return "so3";
            case CostType::Euclidean:
                return "euclidean";
            case CostType::GreatCircle:
                return "great-circle";
        }
        return "?";
    }

    Pose poseDifference(const Pose &q0, const Pose &q1)
    {
        Pose d = q1 - q0;
        for (int j = 0; j < 6; ++j)
            if (isPeriodicCoordinate(j))
                d[j] = wrapAngle(d[j]);
        return d;
    }

    PoseCost::PoseCost(CostType type, Orientation orientation, double positionScale, const SphereTask &sphere)
      : type_(type), orientation_(orientation), positionScale_(positionScale), sphere_(sphere)
    {
        if (!(positionScale > 0))
            throw InputError("position scale: expected a positive number");
        if (type == CostType::GreatCircle && !(sphere.radius > 0))
            throw InputError("cost great-circle: expected a task sphere with a positive radius");
    }

    double PoseCost::operator()(const Pose &a, const Pose &b) const
    {
        if (type_ == CostType::SO3)
            return rotationDistance(rotation(orientation_, a[3], a[4], a[5]), rotation(orientation_, b[3], b[4], b[5]));
        static const Mat3 unused = Mat3::Zero();
        return (*this)(a, unused, b, unused);
    }

    double PoseCost::operator()(const Pose &a, const Mat3 &Ra, const Pose &b, const Mat3 &Rb) const
    {
        switch (type_)
        {
            case CostType::SO3:
                return rotationDistance(Ra, Rb);
            case CostType::Euclidean:
            {
                Pose d = poseDifference(a, b);
                d.head<3>() /= positionScale_;
                return d.norm();
            }
            case CostType::GreatCircle:
            {
                const Vec3 na = a.head<3>() - sphere_.center, nb = b.head<3>() - sphere_.center;
                return sphere_.radius * std::atan2(na.cross(nb).norm(), na.dot(nb));
            }
        }
        return 0;
    }

    double PoseCost::pathLength(const std::vector<Pose> &poses) const
    {
        double len = 0;
        for (std::size_t k = 1; k < poses.size(); ++k)
            len += (*this)(poses[k - 1], poses[k]);
        return len;
    }
}  // namespace cablenav::model
