#include "cablenav/manifold/StateCoordinates.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/constraint/ConstrainedStateSpace.h>

namespace ob = ompl::base;

namespace cablenav::manifold
{
    Eigen::VectorXd StateCoordinates::operator()(const ob::State *s) const
    {
        return ambient(s, dim_).head(dim_);
    }

    Eigen::VectorXd StateCoordinates::ambient(const ob::State *s, unsigned int ambientDimension) const
    {
        if (constrained_)
            return *s->as<ob::ConstrainedStateSpace::StateType>();
        const auto *rv = s->as<ob::RealVectorStateSpace::StateType>();
        Eigen::VectorXd y(ambientDimension);
        for (unsigned int j = 0; j < ambientDimension; ++j)
            y[j] = rv->values[j];
        return y;
    }
}  // namespace cablenav::manifold
