#pragma once

#include <array>
#include <cmath>
#include <utility>

#include "cablenav/model/Types.h"

/// \file
/// The LU factorization with partial pivoting of a 6 × 6 matrix, for the closed form's J (one per pose evaluated).
/// It performs the operations of Eigen's `PartialPivLU<Matrix<double, 6, 6>>` in the same order (pivot: the first
/// entry of largest magnitude; the column below the pivot divided by it; the rank-one update of the trailing block),
/// so its factors, permutation and determinant are Eigen's to the last bit (tests/cpp/test_feasibility.cpp), in loops
/// of fixed length and without Eigen's dynamic-block kernels, its transposition-to-permutation conversion and its
/// 1-norm of the input, which cost more than the arithmetic at this size.

namespace cablenav::model
{
    struct Lu6
    {
        Mat6 lu;                  ///< L below the diagonal (unit diagonal not stored), U on and above it
        std::array<int, 6> perm;  ///< row i of P A is row perm[i] of A
        double detP = 1;          ///< det P: ±1
        /// P A = L U of a
        void compute(const Mat6 &a)
        {
            lu = a;
            for (int i = 0; i < 6; ++i)
                perm[static_cast<std::size_t>(i)] = i;
            int swaps = 0;
            for (int k = 0; k < 5; ++k)
            {
                int p = k;
                double biggest = std::abs(lu(k, k));
                for (int i = k + 1; i < 6; ++i)
                {
                    const double s = std::abs(lu(i, k));
                    if (s > biggest)
                    {
                        biggest = s;
                        p = i;
                    }
                }
                if (biggest != 0)
                {
                    if (p != k)
                    {
                        for (int j = 0; j < 6; ++j)
                            std::swap(lu(k, j), lu(p, j));
                        std::swap(perm[static_cast<std::size_t>(k)], perm[static_cast<std::size_t>(p)]);
                        ++swaps;
                    }
                    const double pivot = lu(k, k);
                    for (int i = k + 1; i < 6; ++i)
                        lu(i, k) /= pivot;
                }
                for (int j = k + 1; j < 6; ++j)
                {
                    const double ukj = lu(k, j);
                    for (int i = k + 1; i < 6; ++i)
                        lu(i, j) -= ukj * lu(i, k);
                }
            }
            detP = swaps % 2 ? -1.0 : 1.0;
        }
        /// det A, with the diagonal's product in Eigen's order
        double determinant() const
        {
            return detP * ((lu(0, 0) * (lu(1, 1) * lu(2, 2))) * (lu(3, 3) * (lu(4, 4) * lu(5, 5))));
        }
        /// A⁻¹ by substitution with L and U. Every entry sees the operations of a column-by-column substitution in
        /// the same order (the same bits), done a row of all six columns at a time: contiguous, so vectorized
        Mat6 inverse() const
        {
            double x[6][6] = {};
            for (int i = 0; i < 6; ++i)
                x[i][perm[static_cast<std::size_t>(i)]] = 1;
            for (int i = 1; i < 6; ++i)  // L (unit diagonal)
                for (int k = 0; k < i; ++k)
                {
                    const double f = lu(i, k);
                    for (int j = 0; j < 6; ++j)
                        x[i][j] -= f * x[k][j];
                }
            for (int i = 5; i >= 0; --i)  // U
            {
                for (int k = i + 1; k < 6; ++k)
                {
                    const double f = lu(i, k);
                    for (int j = 0; j < 6; ++j)
                        x[i][j] -= f * x[k][j];
                }
                const double d = lu(i, i);
                for (int j = 0; j < 6; ++j)
                    x[i][j] /= d;
            }
            Mat6 out;
            for (int i = 0; i < 6; ++i)
                for (int j = 0; j < 6; ++j)
                    out(i, j) = x[i][j];
            return out;
        }
    };
}  // namespace cablenav::model
