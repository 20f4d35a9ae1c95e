#pragma once

#include <ompl/base/ProjectionEvaluator.h>

#include "cablenav/manifold/MotionMap.h"
#include "cablenav/manifold/StateCoordinates.h"

namespace cablenav::manifold
{
    /// \brief Projection onto the motion coordinates (at most the first three), for KPIECE, SBL, ProjEST, PDST,
    /// ... OMPL 1.5.2's default projection of a small RealVectorStateSpace aborts inside libompl (an Eigen
    /// resize assertion), and on the constrained spaces a random projection of the barrier variables says
    /// little. Cells: a twentieth of the bounds.
    class MotionCoordinateProjection : public ompl::base::ProjectionEvaluator
    {
    public:
        MotionCoordinateProjection(const ompl::base::StateSpace *space, const MotionMap &motion, double positionBound,
                                   bool constrained);

        unsigned int getDimension() const override
        {
            return dim_;
        }
        void defaultCellSizes() override
        {
        }
        void project(const ompl::base::State *state, Eigen::Ref<Eigen::VectorXd> projection) const override;

    private:
        StateCoordinates coordinates_;
        unsigned int dim_;
    };
}  // namespace cablenav::manifold
