#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace cablenav::planning
{
    /// \brief The continuation planner's fixed-radius search over chart centres: a hash grid over a few ambient
    /// coordinates, exact for any metric that is at least as long as the difference in those coordinates.
    ///
    /// The grid's coordinates are the first min(k, 3) ambient coordinates (the motion coordinates y, which
    /// parametrise the manifold: the charts spread over them). Their cells are `cell` wide; a periodic coordinate
    /// (an angle, compared by its wrapped difference) is cut into N = max(1, ⌊2π / cell⌋) equal arcs, so that its
    /// cells are at least `cell` wide and wrap around. A centre within distance r of the query differs from it by at
    /// most r in each grid coordinate (the metric is a Euclidean norm over all coordinates, periodic ones wrapped), so
    /// its cell is at most ⌈r / width⌉ cells away in each: nearestR() looks at those cells, computes the caller's
    /// distance to each centre there, and keeps the ones within r. Nothing is approximate: the result is the set the
    /// whole scan would give, sorted by (distance, id).
    ///
    /// Cells are keyed by their integer coordinates (clamped to ±2²⁰, which only merges far cells: the clamp is
    /// monotone and never increases a difference of indices, so no neighbour is lost).
    class ChartGrid
    {
    public:
        /// \brief The grid over coordinates 0..min(k, 3) - 1 of an n-dimensional ambient space; `periodic` lists the
        /// ambient indices compared by their wrapped difference; `cell` > 0 is the cell width (best: the largest radius
        /// asked for, so that a query looks at 3 cells per grid coordinate).
        void setup(unsigned int k, const std::vector<int> &periodic, double cell);

        /// \brief Adds centre `id` at ambient point x (the caller keeps x: nearestR asks for distances by id), with
        /// its reach (>= 0: e.g. the chart's radius, or a bound of it; see nearestR).
        void add(int id, const Eigen::VectorXd &x, double reach = 0);

        void clear();

        std::size_t size() const
        {
            return size_;
        }

        /// \brief The ids whose distance(id) <= r (distance(id): the caller's metric from the query point x to centre
        /// id), sorted by distance, ties by id, into `out` (cleared first). withReach: the ids whose distance(id) <=
        /// r + their reach (balls of radius r around x and of their reach around them that touch).
        template <class Distance>
        void nearestR(const Eigen::VectorXd &x, double r, Distance &&distance, std::vector<int> &out,
                      bool withReach = false) const
        {
            out.clear();
            found_.clear();
            // a centre farther than r in the grid coordinates alone is farther in the metric: its distance is not
            // asked for (the slack covers the rounding of the two sums of squares)
            double y[3];
            for (unsigned int i = 0; i < dims_; ++i)
                y[i] = x[i];
            forCells(x, withReach ? r + maxReach_ : r, [&](const std::vector<Entry> &entries) {
                for (const Entry &e : entries)
                {
                    const double re = withReach ? r + e.reach : r;
                    const double r2 = re * re * (1 + 1e-9) + 1e-300;
                    double d2 = 0;
                    for (unsigned int i = 0; i < dims_; ++i)
                    {
                        double di = e.y[i] - y[i];
                        if (arcs_[i] > 0)
                            di -= 2 * M_PI * std::nearbyint(di / (2 * M_PI));
                        d2 += di * di;
                    }
                    if (d2 > r2)
                        continue;
                    if (const double d = distance(e.id); d <= re)
                        found_.push_back({d, e.id});
                }
            });
            std::sort(found_.begin(), found_.end());
            for (const auto &f : found_)
                out.push_back(f.second);
        }

    private:
        using Key = std::uint64_t;
        struct Entry
        {
            int id;
            double reach;
            double y[3];  ///< the centre's grid coordinates
        };
        static constexpr std::int64_t indexLimit = (std::int64_t(1) << 20) - 1;
        /// the cell index of x in grid coordinate i
        std::int64_t index(unsigned int i, double v) const;
        Key key(const std::int64_t *idx) const;
        /// calls visit(entries) for every non-empty cell within r of x's cell in every grid coordinate (each cell once)
        template <class Visit>
        void forCells(const Eigen::VectorXd &x, double r, Visit &&visit) const
        {
            std::int64_t lo[3], count[3], base[3], idx[3];
            for (unsigned int i = 0; i < dims_; ++i)
            {
                // two points within r lie at most ⌊r / width⌋ + 1 cells apart; the relative 1e-12 covers the rounding
                // of their cell indices
                const double q = r / width_[i];
                const std::int64_t rings =
                    q < 4.0 * indexLimit ? static_cast<std::int64_t>(std::floor(q * (1 + 1e-12) + 1e-12)) + 1
                                         : 4 * indexLimit;
                base[i] = index(i, x[i]);
                lo[i] = -rings;
                count[i] = 2 * rings + 1;
                if (arcs_[i] > 0 && count[i] >= arcs_[i])
                {
                    // the query's cells go all the way round: every arc once
                    base[i] = 0;
                    lo[i] = 0;
                    count[i] = arcs_[i];
                }
            }
            double cells = 1;
            for (unsigned int i = 0; i < dims_; ++i)
                cells *= static_cast<double>(count[i]);
            if (cells > static_cast<double>(cells_.size()))
            {
                // a query wider than the grid is full: every cell once
                for (const auto &c : cells_)
                    visit(c.second);
                return;
            }
            std::int64_t step[3] = {0, 0, 0};
            while (true)
            {
                bool inGrid = true;  // (indices beyond the clamp hold no cell)
                for (unsigned int i = 0; i < dims_; ++i)
                {
                    std::int64_t v = base[i] + lo[i] + step[i];
                    if (arcs_[i] > 0)
                        v = ((v % arcs_[i]) + arcs_[i]) % arcs_[i];
                    inGrid = inGrid && v >= -indexLimit && v <= indexLimit;
                    idx[i] = v;
                }
                if (inGrid)
                    if (const auto it = cells_.find(key(idx)); it != cells_.end())
                        visit(it->second);
                unsigned int i = 0;
                for (; i < dims_; ++i)
                {
                    if (++step[i] < count[i])
                        break;
                    step[i] = 0;
                }
                if (i == dims_)
                    return;
            }
        }

        unsigned int dims_ = 0;
        double width_[3] = {1, 1, 1};
        std::int64_t arcs_[3] = {0, 0, 0};  ///< cells around a periodic grid coordinate, 0 if it is not periodic
        std::unordered_map<Key, std::vector<Entry>> cells_;
        std::size_t size_ = 0;
        double maxReach_ = 0;
        mutable std::vector<std::pair<double, int>> found_;
    };
}  // namespace cablenav::planning
