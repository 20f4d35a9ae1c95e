#include "cablenav/planning/ChartGrid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cablenav::planning
{
    namespace
    {
        constexpr double twoPi = 2 * M_PI;
    }  // namespace

    void ChartGrid::setup(unsigned int k, const std::vector<int> &periodic, double cell)
    {
        if (!(cell > 0) || !std::isfinite(cell))
            throw std::invalid_argument("ChartGrid: the cell width must be a positive number, got " +
                                        std::to_string(cell));
        clear();
        dims_ = std::min(k, 3u);
        for (unsigned int i = 0; i < dims_; ++i)
        {
            arcs_[i] = 0;
            width_[i] = cell;
            if (std::find(periodic.begin(), periodic.end(), static_cast<int>(i)) != periodic.end())
            {
                arcs_[i] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor(twoPi / cell)));
                width_[i] = twoPi / static_cast<double>(arcs_[i]);
            }
        }
    }

    std::int64_t ChartGrid::index(unsigned int i, double v) const
    {
        if (!std::isfinite(v))
            return 0;  // (not a chart centre; the caller's distance decides)
        if (arcs_[i] > 0)
        {
            // the arc of the wrapped angle (any representative of it: the floor of the turns is taken off)
            const double w = v - twoPi * std::floor((v + M_PI) / twoPi) + M_PI;  // in [0, 2π] up to rounding
            const auto a = static_cast<std::int64_t>(std::floor(w / width_[i]));
            return std::clamp<std::int64_t>(a, 0, arcs_[i] - 1);
        }
        const double c = std::floor(v / width_[i]);
        if (!(c > -static_cast<double>(indexLimit)))
            return -indexLimit;
        if (!(c < static_cast<double>(indexLimit)))
            return indexLimit;
        return static_cast<std::int64_t>(c);
    }

    ChartGrid::Key ChartGrid::key(const std::int64_t *idx) const
    {
        Key k = 0;
        for (unsigned int i = 0; i < dims_; ++i)
            k = (k << 21) | static_cast<Key>(idx[i] + indexLimit);
        return k;
    }

    void ChartGrid::add(int id, const Eigen::VectorXd &x, double reach)
    {
        if (!(reach >= 0) || !std::isfinite(reach))
            throw std::invalid_argument("ChartGrid: a reach must be a number >= 0, got " + std::to_string(reach));
        maxReach_ = std::max(maxReach_, reach);
        std::int64_t idx[3];
        Entry e{id, reach, {0, 0, 0}};
        for (unsigned int i = 0; i < dims_; ++i)
        {
            idx[i] = index(i, x[i]);
            e.y[i] = x[i];
        }
        cells_[key(idx)].push_back(e);
        ++size_;
    }

    void ChartGrid::clear()
    {
        cells_.clear();
        size_ = 0;
        maxReach_ = 0;
    }
}  // namespace cablenav::planning
