#include "ConstraintTiming.h"

#include <chrono>

#include <ompl/base/Constraint.h>

#include "cablenav/Errors.h"

namespace cablenav::benchmarks
{
    ConstraintOperation constraintOperationFromString(const std::string &what)
    {
        if (what == "function")
            return ConstraintOperation::Function;
        if (what == "jacobian")
            return ConstraintOperation::Jacobian;
        if (what == "function+jacobian")
            return ConstraintOperation::FunctionJacobian;
        if (what == "project")
            return ConstraintOperation::Project;
        throw InputError("what: expected function, jacobian, function+jacobian or project, got '" + what + "'");
    }

    double timeConstraint(const ompl::base::Constraint &constraint, const Eigen::VectorXd &x, std::size_t calls,
                          ConstraintOperation op)
    {
        const unsigned int n = constraint.getAmbientDimension(), co = constraint.getCoDimension();
        if (x.size() != static_cast<Eigen::Index>(n))
            throw InputError("x: expected an ambient state of " + std::to_string(n) + " numbers, got " +
                             std::to_string(x.size()));
        if (calls == 0)
            throw InputError("calls: expected a positive number");
        Eigen::VectorXd f(co), y(n);
        Eigen::MatrixXd J(co, n);
        volatile double sink = 0;  // keeps the calls from being optimised away
        const auto t0 = std::chrono::steady_clock::now();
        for (std::size_t k = 0; k < calls; ++k)
        {
            switch (op)
            {
                case ConstraintOperation::Function:
                    constraint.function(x, f);
                    sink = sink + f[0];
                    break;
                case ConstraintOperation::Jacobian:
                    constraint.jacobian(x, J);
                    sink = sink + J(0, 0);
                    break;
                case ConstraintOperation::FunctionJacobian:
                    constraint.function(x, f);
                    constraint.jacobian(x, J);
                    sink = sink + f[0] + J(0, 0);
                    break;
                case ConstraintOperation::Project:
                    y = x;
                    sink = sink + (constraint.project(y) ? y[0] : 0.0);
                    break;
            }
        }
        const auto t1 = std::chrono::steady_clock::now();
        return std::chrono::duration<double>(t1 - t0).count() / static_cast<double>(calls);
    }
}  // namespace cablenav::benchmarks
