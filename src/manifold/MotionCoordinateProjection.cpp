#include "cablenav/manifold/MotionCoordinateProjection.h"

#include <algorithm>

namespace cablenav::manifold
{
    MotionCoordinateProjection::MotionCoordinateProjection(const ompl::base::StateSpace *space, const MotionMap &motion,
                                                           double positionBound, bool constrained)
      : ompl::base::ProjectionEvaluator(space)
      , coordinates_(motion.dimension(), constrained)
      , dim_(std::min(3u, motion.dimension()))
    {
        Eigen::VectorXd lo, hi;
        motion.bounds(positionBound, lo, hi);
        cellSizes_.resize(dim_);
        for (unsigned int j = 0; j < dim_; ++j)
            cellSizes_[j] = (hi[j] - lo[j]) / 20.0;
    }

    void MotionCoordinateProjection::project(const ompl::base::State *state, Eigen::Ref<Eigen::VectorXd> projection) const
    {
        projection = coordinates_(state).head(dim_);
    }
}  // namespace cablenav::manifold
