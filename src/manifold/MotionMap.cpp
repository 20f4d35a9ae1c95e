#include "cablenav/manifold/MotionMap.h"

#include <algorithm>
#include <cmath>

#include "cablenav/Errors.h"
#include "cablenav/model/Pose.h"

namespace cablenav::manifold
{
    MotionMap MotionMap::free(double positionScale)
    {
        return slice(Pose::Zero(), {}, positionScale);
    }

    MotionMap MotionMap::slice(const Pose &base, const std::array<bool, 6> &fixed, double positionScale)
    {
        if (!(positionScale > 0))
            throw InputError("position scale: expected a positive number");
        MotionMap m;
        m.base_ = base;
        m.positionScale_ = positionScale;
        bool anyFixed = false;
        for (int j = 0; j < 6; ++j)
        {
            if (fixed[j])
            {
                anyFixed = true;
                continue;
            }
            if (model::isPeriodicCoordinate(j))
                m.periodic_.push_back(static_cast<int>(m.free_.size()));
            m.names_.push_back(j < 3 ? model::poseCoordinateNames()[j] + "/L" : model::poseCoordinateNames()[j]);
            m.free_.push_back(j);
        }
        if (m.free_.empty())
            throw InputError("slice: every pose coordinate is fixed, nothing can move");
        m.kind_ = anyFixed ? Kind::Slice : Kind::Free;
        m.dim_ = static_cast<unsigned int>(m.free_.size());
        return m;
    }

    MotionMap MotionMap::sphere(const model::SphereTask &task, model::Orientation orientation)
    {
        if (!(task.radius > 0))
            throw InputError("sphere.radius: expected a positive radius");
        MotionMap m;
        m.kind_ = Kind::Sphere;
        m.sphere_ = task;
        m.orientation_ = orientation;
        m.positionScale_ = task.radius;
        m.dim_ = task.torsionFree ? 3 : 2;
        m.names_ = {"alpha1", "alpha2"};
        m.periodic_ = {0};
        if (task.torsionFree)
        {
            m.names_.push_back("sigma");
            m.periodic_.push_back(2);
        }
        return m;
    }

    Pose MotionMap::pose(const Eigen::Ref<const Eigen::VectorXd> &y) const
    {
        Pose q;
        if (kind_ == Kind::Sphere)
            return sphere_.pose(y[0], y[1], dim_ == 3 ? y[2] : 0.0);
        q = base_;
        for (unsigned int k = 0; k < dim_; ++k)
        {
            const int j = free_[k];
            q[j] = j < 3 ? positionScale_ * y[k] : y[k];
        }
        return q;
    }

    void MotionMap::jacobian(const Eigen::Ref<const Eigen::VectorXd> &y,
                             Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> D) const
    {
        D.setZero();
        if (kind_ == Kind::Sphere)
        {
            D = sphere_.jacobian(y[0], y[1]).leftCols(dim_);
            return;
        }
        for (unsigned int k = 0; k < dim_; ++k)
        {
            const int j = free_[k];
            D(j, k) = j < 3 ? positionScale_ : 1.0;
        }
    }

    Eigen::VectorXd MotionMap::coordinates(const Pose &q) const
    {
        Eigen::VectorXd y(dim_);
        if (kind_ == Kind::Sphere)
        {
            y[0] = model::wrapAngle(q[3] + M_PI);
            // theta in [0, pi] <=> alpha2 in [-pi/2, pi/2]; clamp rounding at the poles
            y[1] = std::clamp(M_PI / 2 - q[4], -M_PI / 2, M_PI / 2);
            if (dim_ == 3)
                y[2] = q[5];
            return y;
        }
        for (unsigned int k = 0; k < dim_; ++k)
        {
            const int j = free_[k];
            y[k] = j < 3 ? q[j] / positionScale_ : (j == 4 ? std::clamp(q[j], 0.0, M_PI) : q[j]);
        }
        return y;
    }

    MotionMap::Coordinates MotionMap::difference(const Eigen::Ref<const Eigen::VectorXd> &y0,
                                                 const Eigen::Ref<const Eigen::VectorXd> &y1) const
    {
        Coordinates d = y1.head(dim_) - y0.head(dim_);
        for (int j : periodic_)
            d[j] = model::wrapAngle(d[j]);
        return d;
    }

    double MotionMap::residual(const Pose &q) const
    {
        if (kind_ == Kind::Sphere)
            return sphere_.residual(q, orientation_) / positionScale_;
        const Pose on = pose(coordinates(q));
        double r = (on.head<3>() - q.head<3>()).norm() / positionScale_;
        for (int j = 3; j < 6; ++j)
            r += std::abs(model::wrapAngle(on[j] - q[j]));
        return r;
    }

    void MotionMap::bounds(double positionBound, Eigen::VectorXd &lo, Eigen::VectorXd &hi) const
    {
        lo.resize(dim_);
        hi.resize(dim_);
        if (kind_ == Kind::Sphere)
        {
            lo[0] = -3 * M_PI;
            hi[0] = 3 * M_PI;
            lo[1] = -M_PI / 2;
            hi[1] = M_PI / 2;
            if (dim_ == 3)
            {
                lo[2] = -3 * M_PI;
                hi[2] = 3 * M_PI;
            }
            return;
        }
        for (unsigned int k = 0; k < dim_; ++k)
        {
            const int j = free_[k];
            if (j < 3)
            {
                lo[k] = -positionBound / positionScale_;
                hi[k] = positionBound / positionScale_;
            }
            else if (j == 4)
            {
                lo[k] = 0;
                hi[k] = M_PI;
            }
            else
            {
                lo[k] = -3 * M_PI;
                hi[k] = 3 * M_PI;
            }
        }
    }
}  // namespace cablenav::manifold
