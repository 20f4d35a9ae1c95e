#include "cablenav/manifold/ConstrainedSpaces.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <ompl/util/Exception.h>

namespace cablenav::manifold
{
    double jacobianDeviation(const ompl::base::Constraint &constraint, const Eigen::Ref<const Eigen::VectorXd> &x,
                             std::string *where)
    {
        const unsigned int m = constraint.getCoDimension(), n = constraint.getAmbientDimension();
        Eigen::MatrixXd analytic(m, n);
        constraint.jacobian(x, analytic);
        // per entry the best of central differences with steps 1e-3 ... 1e-8 (relative to |x_j| >= 1): F's own
        // rounding grows with the condition of the cable Jacobian, so near a singularity only the larger steps are
        // accurate, while where F is strongly curved only the smaller ones are; a wrong entry matches none of them.
        // Next to a singularity F curves so strongly (μ ≈ a − c/s) that even the smallest step's quotient is off by
        // its O(h²) term, so each step's Richardson extrapolation with the previous step's quotient, O(h⁴), is
        // compared too
        Eigen::MatrixXd best = Eigen::MatrixXd::Constant(m, n, std::numeric_limits<double>::infinity());
        Eigen::MatrixXd numeric = Eigen::MatrixXd::Zero(m, n);
        Eigen::VectorXd y = x, fp(m), fm(m), previous(m);
        for (unsigned int j = 0; j < n; ++j)
        {
            const double scale = std::max(1.0, std::abs(x[j]));
            double previousWidth = 0;
            for (double step = 1e-3; step > 0.5e-8; step *= 0.1)
            {
                y[j] = x[j] + step * scale;
                constraint.function(y, fp);
                const double up = y[j];
                y[j] = x[j] - step * scale;
                constraint.function(y, fm);
                const double down = y[j];
                y[j] = x[j];
                const double width = up - down;
                // the quotients' O(h²) terms in the ratio of the squared widths (the steps as rounded)
                const double ratio = previousWidth > 0 ? (previousWidth / width) * (previousWidth / width) : 0;
                for (unsigned int i = 0; i < m; ++i)
                {
                    auto compare = [&](double q) {
                        const double e = std::abs(analytic(i, j) - q) / (1.0 + std::abs(q));
                        if (e < best(i, j))
                            best(i, j) = e, numeric(i, j) = q;
                    };
                    const double d = (fp[i] - fm[i]) / width;
                    compare(d);
                    if (ratio > 0)  // previous[i] holds the previous step's quotient
                        compare((ratio * d - previous[i]) / (ratio - 1.0));
                    previous[i] = d;
                }
                previousWidth = width;
            }
        }
        Eigen::Index i = 0, j = 0;
        const double worst = best.maxCoeff(&i, &j);
        if (where != nullptr)
            *where = "row " + std::to_string(i) + ", column " + std::to_string(j) + " (analytic " +
                     std::to_string(analytic(i, j)) + ", nearest difference quotient or extrapolation " +
                     std::to_string(numeric(i, j)) + ")";
        return worst;
    }

    void checkJacobianOnSamples(const ompl::base::ConstrainedStateSpace &space, unsigned int count)
    {
        const auto &constraint = *space.getConstraint();
        auto sampler = space.allocStateSampler();
        ompl::base::State *s = space.allocState();
        double worst = 0;
        Eigen::VectorXd at;
        for (unsigned int k = 0; k < count; ++k)
        {
            sampler->sampleUniform(s);
            const Eigen::VectorXd x = *s->as<ompl::base::ConstrainedStateSpace::StateType>();
            if (const double d = jacobianDeviation(constraint, x); d > worst)
                worst = d, at = x;
        }
        space.freeState(s);
        if (worst > jacobianCheckTolerance)
        {
            std::string where;  // the worst state's entry, described once
            jacobianDeviation(constraint, at, &where);
            std::ostringstream msg;
            msg << "Constraint Jacobian deviates from numerical approximation: |J - N| / (1 + |N|) = " << worst
                << " > " << jacobianCheckTolerance << " at " << where << ", state [" << at.transpose() << "]";
            throw ompl::Exception(msg.str());
        }
    }
}  // namespace cablenav::manifold
