#pragma once
// Helpers shared by the polytope tests (test_polytope, test_polytope_differential, test_polytope_degenerate).

#include <cstddef>
#include <random>
#include <vector>

#include <Eigen/Core>

namespace cablenav::test
{
    /// \brief A random unit vector of R^k (normal samples, normalised).
    inline Eigen::VectorXd randomUnit(std::mt19937 &rng, unsigned int k)
    {
        std::normal_distribution<double> g(0.0, 1.0);
        Eigen::VectorXd v(k);
        for (unsigned int i = 0; i < k; ++i)
            v[i] = g(rng);
        return v.normalized();
    }

    /// \brief Advances the sorted k-subset c of {0, ..., n-1} to the next one in lexicographic order; false after the
    /// last one (c is then unchanged).
    inline bool nextCombination(std::vector<std::size_t> &c, std::size_t n)
    {
        const std::size_t k = c.size();
        std::size_t i = k;
        while (i > 0 && c[i - 1] == n - k + i - 1)
            --i;
        if (i == 0)
            return false;
        ++c[i - 1];
        for (std::size_t j = i; j < k; ++j)
            c[j] = c[j - 1] + 1;
        return true;
    }
}  // namespace cablenav::test
