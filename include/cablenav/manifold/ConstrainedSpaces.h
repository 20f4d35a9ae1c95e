#pragma once

#include <limits>
#include <string>

#include <Eigen/Core>
#include <ompl/base/Constraint.h>
#include <ompl/base/spaces/constraint/ConstrainedStateSpace.h>
#include <ompl/tools/config/MagicConstants.h>

namespace cablenav::manifold
{
    /// \brief The worst entry of the analytic Jacobian at x against central differences: max over (i, j) of
    /// min over the steps h = 1e-3 ... 1e-8 (times max(1, |x_j|)) of |J_ij − D_ij(h)| / (1 + |D_ij(h)|).
    /// \param where  set to "row i, column j" of that entry, with both values
    double jacobianDeviation(const ompl::base::Constraint &constraint, const Eigen::Ref<const Eigen::VectorXd> &x,
                             std::string *where = nullptr);

    /// \brief The bound jacobianDeviation must keep at every sampled state of a space's sanity check. On the
    /// paper's robots the best step leaves about 1e-7 of an entry, also at the bounds of the space next to a
    /// singularity (|F| ≈ 7e6); a wrong entry is off by its own size.
    constexpr double jacobianCheckTolerance = 1e-5;

    /// \brief Throws ompl::Exception naming the state, the entry and the deviation if the constraint's Jacobian is
    /// off by more than jacobianCheckTolerance at one of \a count states sampled uniformly from \a space.
    void checkJacobianOnSamples(const ompl::base::ConstrainedStateSpace &space, unsigned int count);

    /// \brief An OMPL constrained state space (Atlas, Projected, TangentBundle) whose sanityChecks() tests the
    /// Jacobian relative to its entries. OMPL 1.5.2's own test compares the Frobenius norm of the difference with
    /// the projection tolerance (1e-8), which no difference quotient of a Jacobian of norm 1,400 can meet: every
    /// benchmark log said "SANITY CHECKS ... DID NOT PASS" for a correct Jacobian, and the checks after it never
    /// ran. Everything else is OMPL's: its other constrained checks and StateSpace::sanityChecks with the flags
    /// and tolerances of ConstrainedStateSpace::sanityChecks.
    template <class Space>
    class SanityCheckedSpace : public Space
    {
    public:
        using Space::Space;

        void sanityChecks() const override
        {
            using CSS = ompl::base::ConstrainedStateSpace;
            checkJacobianOnSamples(*this, ompl::magic::TEST_STATE_COUNT);
            this->constrainedSanityChecks(~0u & ~static_cast<unsigned int>(CSS::CONSTRAINED_STATESPACE_JACOBIAN));
            const double eps = std::numeric_limits<double>::epsilon();
            this->ompl::base::StateSpace::sanityChecks(
                eps, eps,
                ompl::base::StateSpace::STATESPACE_DISTANCE_DIFFERENT_STATES |
                    ompl::base::StateSpace::STATESPACE_DISTANCE_SYMMETRIC |
                    ompl::base::StateSpace::STATESPACE_DISTANCE_BOUND |
                    ompl::base::StateSpace::STATESPACE_RESPECT_BOUNDS |
                    ompl::base::StateSpace::STATESPACE_ENFORCE_BOUNDS_NO_OP);
        }
    };
}  // namespace cablenav::manifold
