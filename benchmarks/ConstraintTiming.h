#pragma once

#include <cstddef>
#include <string>

#include <Eigen/Core>

namespace ompl::base
{
    class Constraint;
}

namespace cablenav::benchmarks
{
    /// \brief One operation of an ompl::base::Constraint whose cost is measured.
    enum class ConstraintOperation
    {
        Function,          ///< F(x)
        Jacobian,          ///< dF/dx
        FunctionJacobian,  ///< F(x), then dF/dx
        Project            ///< project a copy of x
    };

    /// \brief The operation named "function", "jacobian", "function+jacobian" or "project"; throws InputError
    /// ("what: expected ...") otherwise.
    ConstraintOperation constraintOperationFromString(const std::string &what);

    /// \brief Seconds per call of one constraint operation at x, looped \p calls times (one thread, no allocation
    /// in the loop). \p x must have the constraint's ambient dimension; \p calls > 0 (InputError otherwise).
    double timeConstraint(const ompl::base::Constraint &constraint, const Eigen::VectorXd &x, std::size_t calls,
                          ConstraintOperation op);
}  // namespace cablenav::benchmarks
