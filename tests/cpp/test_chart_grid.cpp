// ChartGrid, the continuation planner's fixed-radius search over chart centres: against the brute force over the
// same metric (Euclidean, periodic coordinates by their wrapped difference), with angles given by any
// representative, points on the seam φ = ±π, queries wider than the grid, queries by overlapping reaches and
// coordinates beyond its clamp.
#include "cablenav/planning/ChartGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

using cablenav::planning::ChartGrid;

namespace
{
    struct Space
    {
        std::vector<int> periodic;
        double distance(const Eigen::VectorXd &a, const Eigen::VectorXd &b) const
        {
            Eigen::VectorXd d = b - a;
            for (int j : periodic)
                d[j] -= 2 * M_PI * std::nearbyint(d[j] / (2 * M_PI));
            return d.norm();
        }
    };

    /// the ids within r of x (with reaches: within r + reach[id]), nearest first, ties by id
    std::vector<int> bruteForce(const Space &sp, const std::vector<Eigen::VectorXd> &pts, const Eigen::VectorXd &x,
                                double r, const std::vector<double> *reach = nullptr)
    {
        std::vector<std::pair<double, int>> f;
        for (std::size_t i = 0; i < pts.size(); ++i)
            if (const double d = sp.distance(x, pts[i]); d <= r + (reach ? (*reach)[i] : 0.0))
                f.push_back({d, static_cast<int>(i)});
        std::sort(f.begin(), f.end());
        std::vector<int> out;
        for (const auto &p : f)
            out.push_back(p.second);
        return out;
    }

    /// n ambient coordinates, the grid over the first min(k, 3); angles at `periodic`, drawn from [-3π, 3π] (any
    /// representative), a fifth of the points on the seam or next to it; the others uniform in [-2, 2]
    void compareOnRandomPoints(unsigned int k, unsigned int n, std::vector<int> periodic, double cell,
                               unsigned int seed)
    {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> u(-2, 2), angle(-3 * M_PI, 3 * M_PI), unit(0, 1);
        Space sp{periodic};
        auto draw = [&] {
            Eigen::VectorXd x(n);
            for (unsigned int j = 0; j < n; ++j)
            {
                const bool per = std::find(periodic.begin(), periodic.end(), static_cast<int>(j)) != periodic.end();
                if (!per)
                    x[j] = u(rng);
                else if (unit(rng) < 0.2)
                    x[j] = (unit(rng) < 0.5 ? M_PI : -M_PI) + (unit(rng) - 0.5) * 1e-3 * (unit(rng) < 0.3 ? 0 : 1);
                else
                    x[j] = angle(rng);
            }
            return x;
        };
        ChartGrid grid;
        grid.setup(k, periodic, cell);
        std::vector<Eigen::VectorXd> pts;
        std::vector<double> reach;  // for the queries by overlap: up to a cell, a tenth of them 0
        for (int i = 0; i < 600; ++i)
        {
            pts.push_back(draw());
            reach.push_back(unit(rng) < 0.1 ? 0.0 : cell * unit(rng));
            grid.add(i, pts.back(), reach.back());
        }
        ASSERT_EQ(grid.size(), pts.size());
        std::vector<int> got;
        std::size_t nonEmpty = 0;
        for (int q = 0; q < 200; ++q)
        {
            // a query at a drawn point or at a centre itself (distance 0), radii below, at and above the cell width
            const Eigen::VectorXd x = q % 4 == 0 ? pts[static_cast<std::size_t>(q)] : draw();
            for (const double r : {0.0, 0.3 * cell, cell, 1.7 * cell, 3.2 * cell, 50.0})
            {
                grid.nearestR(x, r, [&](int id) { return sp.distance(x, pts[static_cast<std::size_t>(id)]); }, got);
                const std::vector<int> want = bruteForce(sp, pts, x, r);
                ASSERT_EQ(got, want) << "k " << k << ", query " << q << ", r " << r;
                nonEmpty += want.empty() ? 0 : 1;
                grid.nearestR(
                    x, r, [&](int id) { return sp.distance(x, pts[static_cast<std::size_t>(id)]); }, got, true);
                ASSERT_EQ(got, bruteForce(sp, pts, x, r, &reach)) << "k " << k << ", query " << q << ", r " << r
                                                                  << " with reaches";
            }
        }
        EXPECT_GT(nonEmpty, 400u);  // the comparison is not between empty sets (a third of the 1,200 at least)
    }
}  // namespace

TEST(ChartGrid, FindsExactlyTheCentresWithinTheRadiusNearestFirst)
{
    compareOnRandomPoints(2, 8, {}, 0.25, 1);
    compareOnRandomPoints(2, 8, {1}, 0.25, 2);        // a slice (x, φ): φ wraps
    compareOnRandomPoints(3, 9, {0, 2, 5}, 0.4, 3);   // two grid angles and one outside the grid coordinates
    compareOnRandomPoints(6, 10, {3, 4, 5}, 0.6, 4);  // free-flying: the grid over the positions only
    compareOnRandomPoints(1, 3, {0}, 0.3, 5);
    compareOnRandomPoints(2, 4, {0, 1}, 2 * M_PI, 6);  // one arc per angle: every query goes all the way round
    compareOnRandomPoints(2, 4, {0}, 4.0, 7);         // cells wider than the angle's range
}

TEST(ChartGrid, CoordinatesBeyondTheClampAreStillFound)
{
    // cells of width 0.1: indices beyond ±2²⁰ are clamped, which merges far cells but loses nothing
    ChartGrid grid;
    grid.setup(2, {}, 0.1);
    Space sp;
    std::vector<Eigen::VectorXd> pts;
    for (const auto &[a, b] : std::vector<std::pair<double, double>>{
             {1e7, 0}, {1e7 + 0.05, 0.01}, {1e7 + 5, 0}, {-3e9, 2}, {-3e9, 2.05}, {0, 1e12}, {0.05, 1e12}, {0, 0}})
    {
        pts.push_back(Eigen::Vector2d(a, b));
        grid.add(static_cast<int>(pts.size()) - 1, pts.back());
    }
    std::vector<int> got;
    for (std::size_t q = 0; q < pts.size(); ++q)
        for (const double r : {0.0, 0.08, 0.2, 10.0})
        {
            const Eigen::VectorXd x = pts[q];
            grid.nearestR(x, r, [&](int id) { return sp.distance(x, pts[static_cast<std::size_t>(id)]); }, got);
            EXPECT_EQ(got, bruteForce(sp, pts, x, r)) << "point " << q << ", r " << r;
        }
    grid.nearestR(pts[0], 0.08, [&](int id) { return sp.distance(pts[0], pts[static_cast<std::size_t>(id)]); }, got);
    EXPECT_EQ(got, (std::vector<int>{0, 1}));
}

TEST(ChartGrid, ClearEmptiesAndABadCellWidthIsRefused)
{
    ChartGrid grid;
    grid.setup(2, {}, 0.5);
    grid.add(0, Eigen::Vector2d(0, 0));
    std::vector<int> got;
    grid.nearestR(Eigen::Vector2d(0.1, 0), 1.0, [](int) { return 0.1; }, got);
    EXPECT_EQ(got, std::vector<int>{0});
    grid.clear();
    EXPECT_EQ(grid.size(), 0u);
    grid.nearestR(Eigen::Vector2d(0.1, 0), 1.0, [](int) { return 0.1; }, got);
    EXPECT_TRUE(got.empty());
    for (const double bad : {0.0, -1.0, std::nan(""), HUGE_VAL})
        EXPECT_THROW(grid.setup(2, {}, bad), std::invalid_argument) << bad;
    for (const double bad : {-0.5, std::nan(""), HUGE_VAL})
        EXPECT_THROW(grid.add(1, Eigen::Vector2d(0, 0), bad), std::invalid_argument) << bad;
}
