#include "cablenav/problem/RememberingCost.h"

#include <cstring>
#include <stdexcept>
#include <utility>

#include "cablenav/model/Pose.h"

namespace cablenav::problem
{
    RememberingCost::RememberingCost(manifold::MotionMap motion, model::PoseCost cost)
      : motion_(std::move(motion)), cost_(std::move(cost)), m_(motion_.dimension())
    {
        if (m_ > 6)
            throw std::invalid_argument("RememberingCost: more than 6 motion coordinates");
    }

    double RememberingCost::operator()(const Eigen::VectorXd &a, const Eigen::VectorXd &b)
    {
        const Entry &ea = entry(a);  // the most recently used entry: entry(b) does not replace it
        const Entry &eb = entry(b);
        return cost_(ea.q, ea.R, eb.q, eb.R);
    }

    const RememberingCost::Entry &RememberingCost::entry(const Eigen::VectorXd &x)
    {
        Entry *oldest = &entries_[0];
        for (Entry &e : entries_)
        {
            if (e.used != 0 && std::memcmp(e.y.data(), x.data(), m_ * sizeof(double)) == 0)
            {
                e.used = ++clock_;
                return e;
            }
            if (e.used < oldest->used)
                oldest = &e;
        }
        Entry &e = *oldest;
        std::memcpy(e.y.data(), x.data(), m_ * sizeof(double));
        e.q = motion_.pose(x.head(m_));
        if (cost_.readsRotation())
            e.R = model::rotation(cost_.orientation(), e.q[3], e.q[4], e.q[5]);
        e.used = ++clock_;
        ++computed_;
        return e;
    }
}  // namespace cablenav::problem
