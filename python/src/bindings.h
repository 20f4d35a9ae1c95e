/// \file
/// Shared declarations of the binding files of cablenav._core. Each layer has its own file python/src/<area>.cpp
/// defining `void bind_<area>(nanobind::module_ &m)`, listed once in module.cpp. Bindings are glue: they convert
/// between Eigen / std types and Python and call the C++ libraries, which hold every computation.

#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
// every binding file sees the same type casters (a std type converted in one file and not another breaks at run
// time, e.g. std::bad_cast from nb::cast<std::string>)
#include <nanobind/stl/array.h>
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/function.h>
#include <nanobind/stl/map.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/shared_ptr.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include "cablenav/manifold/NavigationConstraint.h"
#include "cablenav/model/Types.h"

namespace cablenav::manifold
{
    class MotionMap;
}
namespace cablenav::planning
{
    class ContinuationPlanner;
}

namespace cablenav::python
{
    namespace nb = nanobind;

    using RowMat63 = Eigen::Matrix<double, 6, 3, Eigen::RowMajor>;
    using RowMat62 = Eigen::Matrix<double, 6, 2, Eigen::RowMajor>;
    using RowMat6 = Eigen::Matrix<double, 6, 6, Eigen::RowMajor>;
    using PoseRows = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;
    using RowMatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    using BoolVec = Eigen::Matrix<bool, Eigen::Dynamic, 1>;
    /// a C-contiguous float64 (K, 6) array of poses, as the bindings take them (no conversion: noconvert())
    using PoseArray = nb::ndarray<const double, nb::shape<-1, 6>, nb::c_contig, nb::device::cpu>;
    using VecRef = Eigen::Ref<Eigen::VectorXd>;
    using ConstVecRef = Eigen::Ref<const Eigen::VectorXd>;
    using MatRef = Eigen::Ref<Eigen::MatrixXd>;

    /// a read-only numpy view of an (n, cols) row-major block owned by the bound object that returns it
    /// (the getter's policy, reference_internal, makes that object the array's owner)
    template <int Cols, class Scalar>
    nb::ndarray<nb::numpy, const Scalar, nb::shape<-1, Cols>, nb::c_contig> view2(const Scalar *data, Eigen::Index rows)
    {
        return {data, {static_cast<size_t>(rows), static_cast<size_t>(Cols)}};
    }
    /// a read-only numpy view of n values owned by the bound object that returns it
    template <class Scalar>
    nb::ndarray<nb::numpy, const Scalar, nb::shape<-1>, nb::c_contig> view1(const Scalar *data, Eigen::Index n)
    {
        return {data, {static_cast<size_t>(n)}};
    }

    /// a number as in repr() and error messages (%.6g)
    std::string fmt(double v);
    /// a vector as "[a, b, ...]"
    template <class V>
    std::string fmtVec(const V &v)
    {
        std::string s = "[";
        for (Eigen::Index i = 0; i < v.size(); ++i)
            s += (i ? ", " : "") + fmt(v[i]);
        return s + "]";
    }
    /// Python's repr() of a string
    std::string quote(const std::string &s);

    /// six anchors as a (6, 3) array, and back
    RowMat63 anchors(const std::array<Vec3, 6> &a);
    std::array<Vec3, 6> anchorsFrom(const RowMat63 &m);
    /// (lo, hi) limits as a (6, 2) array
    RowMat62 limitPairs(const Vec6 &lo, const Vec6 &hi);
    /// poses from a (K, 6) array, and back
    std::vector<Pose> poseList(const PoseArray &poses);
    PoseRows poseRows(const std::vector<Pose> &poses);
    /// vectors of equal length cols as the rows of a matrix
    template <class V>
    RowMatX rowsOf(const std::vector<V> &vs, Eigen::Index cols)
    {
        RowMatX m(static_cast<Eigen::Index>(vs.size()), cols);
        for (std::size_t k = 0; k < vs.size(); ++k)
            m.row(static_cast<Eigen::Index>(k)) = vs[k].transpose();
        return m;
    }

    /// The navigation constraint of a problem (or of a planning context) and the position bound of its ambient
    /// box; Python's cablenav.Constraint (bound in manifold.cpp, returned by PlanningContext.constraint).
    struct ConstraintHandle
    {
        std::shared_ptr<manifold::NavigationConstraint> c;
        double positionBound = 0;

        unsigned int n() const
        {
            return c->getAmbientDimension();
        }
        unsigned int co() const
        {
            return c->getCoDimension();
        }
        /// throws InputError unless size is the ambient dimension
        void checkState(Eigen::Index size, const char *what) const;
    };

    /// the atlas of a continuation planner as arrays (one row per chart) and lists (edges, polygons); planning.cpp
    nb::dict atlasTable(const planning::ContinuationPlanner &cp, const manifold::MotionMap &motion);
}  // namespace cablenav::python
