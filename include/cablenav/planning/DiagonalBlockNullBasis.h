#pragma once

#include <cmath>
#include <limits>

#include <Eigen/Core>

namespace cablenav::planning
{
    /// \brief An orthonormal basis of the null space of J = [A | D] (m × n, A of m × k, D an m × m diagonal block,
    /// n = m + k): the last k columns of Q of the Householder QR of Jᵀ, i.e. the basis Eigen's HouseholderQR gives
    /// (same reflections, same sign conventions), up to rounding.
    ///
    /// At step i of the factorisation, column i of the reduced Jᵀ is nonzero only in rows i..i+k (Aᵀ's k dense
    /// rows, pushed down one row per step, and D's entry in row k + i), so each reflection has k + 1 nonzeros and
    /// touches k + 1 rows of the later columns: O(m² k) work instead of the dense QR's O(n m²). Used by the
    /// continuation planner for the reduced navigation constraint (ContinuationPlanner::setDiagonalAuxiliaryBlock).
    class DiagonalBlockNullBasis
    {
    public:
        /// the rank test of the tangent basis, dense or banded: a diagonal entry of R at or below this fraction of
        /// the largest means J is not of full row rank
        static constexpr double rankTolerance = 1e-10;

        /// \brief basis (n × k) of null(J); false if J is not of full row rank m (rankTolerance) or not finite. Only the structure of J is assumed: the
        /// entries of its last m columns off the diagonal are not read.
        bool compute(const Eigen::MatrixXd &J, Eigen::MatrixXd &basis)
        {
            // the band's width as a constant where it is small (the loops over it unrolled; the same operations in
            // the same order, so the same basis to the last bit)
            switch (J.cols() - J.rows())
            {
                case 2:
                    return computeBand<2>(J, basis);
                case 3:
                    return computeBand<3>(J, basis);
                default:
                    return computeBand<0>(J, basis);
            }
        }

    private:
        /// compute() with k = K (K = 0: k = n - m at run time)
        template <int K>
        bool computeBand(const Eigen::MatrixXd &J, Eigen::MatrixXd &basis)
        {
            const Eigen::Index m = J.rows(), n = J.cols(), k = K > 0 ? K : n - m;
            if (k <= 0)
                return false;
            M_ = J.transpose();
            V_.resize(k, m);
            tau_.resize(m);
            double largest = 0, smallest = std::numeric_limits<double>::infinity();
            for (Eigen::Index i = 0; i < m; ++i)
            {
                // the Householder reflection of rows i..i+k of column i (Eigen's makeHouseholder)
                const double c0 = M_(i, i);
                double tail = 0;
                for (Eigen::Index t = 1; t <= k; ++t)
                    tail += M_(i + t, i) * M_(i + t, i);
                double beta, tau;
                if (tail <= std::numeric_limits<double>::min())
                {
                    tau = 0;
                    beta = c0;
                    V_.col(i).setZero();
                }
                else
                {
                    beta = std::sqrt(c0 * c0 + tail);
                    if (c0 >= 0)
                        beta = -beta;
                    for (Eigen::Index t = 1; t <= k; ++t)
                        V_(t - 1, i) = M_(i + t, i) / (c0 - beta);
                    tau = (beta - c0) / beta;
                }
                tau_[i] = tau;
                if (!std::isfinite(beta))
                    return false;
                largest = std::max(largest, std::abs(beta));
                smallest = std::min(smallest, std::abs(beta));
                if (tau == 0)
                    continue;
                // applied to the later columns: rows i..i+k
                for (Eigen::Index j = i + 1; j < m; ++j)
                    reflect<K>(i, k, M_.col(j));
            }
            if (!(smallest > rankTolerance * largest))
                return false;
            // Q [0; I_k] = H_0 H_1 ... H_{m-1} [0; I_k]: the last reflection first
            basis.setZero(n, k);
            basis.bottomRows(k).setIdentity();
            for (Eigen::Index i = m - 1; i >= 0; --i)
            {
                if (tau_[i] == 0)
                    continue;
                for (Eigen::Index c = 0; c < k; ++c)
                    reflect<K>(i, k, basis.col(c));
            }
            return true;
        }

        /// reflection i (I - τ_i v vᵀ, v = (1, V_.col(i)) on rows i..i+k) applied to a column
        template <int K, class Column>
        void reflect(Eigen::Index i, Eigen::Index kRun, Column x) const
        {
            const Eigen::Index k = K > 0 ? K : kRun;
            const double tau = tau_[i];
            double tmp = x[i];
            for (Eigen::Index t = 1; t <= k; ++t)
                tmp += V_(t - 1, i) * x[i + t];
            x[i] -= tau * tmp;
            for (Eigen::Index t = 1; t <= k; ++t)
                x[i + t] -= tau * V_(t - 1, i) * tmp;
        }

        Eigen::MatrixXd M_;    ///< n × m: Jᵀ, reduced in place (its band)
        Eigen::MatrixXd V_;    ///< k × m: the essential parts of the reflections
        Eigen::VectorXd tau_;  ///< the reflections' coefficients
    };
}  // namespace cablenav::planning
