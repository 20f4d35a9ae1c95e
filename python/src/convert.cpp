/// \file
/// The conversions shared by the binding files (bindings.h).

#include <cstdio>

#include "bindings.h"
#include "cablenav/Errors.h"

namespace cablenav::python
{
    std::string fmt(double v)
    {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.6g", v);
        return buf;
    }

    std::string quote(const std::string &s)
    {
        return nb::cast<std::string>(nb::repr(nb::str(s.c_str(), s.size())));
    }

    RowMat63 anchors(const std::array<Vec3, 6> &a)
    {
        RowMat63 m;
        for (int i = 0; i < 6; ++i)
            m.row(i) = a[i].transpose();
        return m;
    }

    std::array<Vec3, 6> anchorsFrom(const RowMat63 &m)
    {
        std::array<Vec3, 6> a;
        for (int i = 0; i < 6; ++i)
            a[i] = m.row(i).transpose();
        return a;
    }

    RowMat62 limitPairs(const Vec6 &lo, const Vec6 &hi)
    {
        RowMat62 m;
        m.col(0) = lo;
        m.col(1) = hi;
        return m;
    }

    std::vector<Pose> poseList(const PoseArray &poses)
    {
        std::vector<Pose> out(poses.shape(0));
        const double *p = poses.data();
        for (std::size_t k = 0; k < out.size(); ++k)
            out[k] = Eigen::Map<const Vec6>(p + 6 * k);
        return out;
    }

    PoseRows poseRows(const std::vector<Pose> &poses)
    {
        PoseRows m(static_cast<Eigen::Index>(poses.size()), 6);
        for (std::size_t k = 0; k < poses.size(); ++k)
            m.row(static_cast<Eigen::Index>(k)) = poses[k].transpose();
        return m;
    }

    void ConstraintHandle::checkState(Eigen::Index size, const char *what) const
    {
        if (size != static_cast<Eigen::Index>(n()))
            throw InputError(std::string(what) + ": expected an ambient state of " + std::to_string(n()) +
                             " numbers (" + c->formulation() + " formulation), got " + std::to_string(size));
    }
}  // namespace cablenav::python
