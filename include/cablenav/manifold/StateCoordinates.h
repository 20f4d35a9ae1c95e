#pragma once

#include <Eigen/Core>
#include <ompl/base/State.h>

namespace cablenav::manifold
{
    /// \brief Reads the motion coordinates y (the first dimension() entries) out of an OMPL state: the ambient
    /// vector of a constrained space (ConstrainedStateSpace::StateType), or a RealVectorStateSpace state.
    class StateCoordinates
    {
    public:
        StateCoordinates(unsigned int dimension, bool constrained) : dim_(dimension), constrained_(constrained)
        {
        }

        unsigned int dimension() const
        {
            return dim_;
        }
        bool constrained() const
        {
            return constrained_;
        }
        /// \brief y of a state.
        Eigen::VectorXd operator()(const ompl::base::State *s) const;
        /// \brief The whole ambient vector of a constrained-space state (y for the pose spaces).
        Eigen::VectorXd ambient(const ompl::base::State *s, unsigned int ambientDimension) const;

    private:
        unsigned int dim_;
        bool constrained_;
    };
}  // namespace cablenav::manifold
