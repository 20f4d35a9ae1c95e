/// \file
/// Bindings of the planning layer (include/cablenav/planning/): the continuation planner's charts and defaults.

#include <map>
#include <string>
#include <vector>

#include "bindings.h"
#include "cablenav/manifold/MotionMap.h"
#include "cablenav/planning/ContinuationPlanner.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace cablenav::python
{
    nb::dict atlasTable(const planning::ContinuationPlanner &cp, const manifold::MotionMap &motion)
    {
        const std::size_t N = cp.chartCount();
        const Eigen::Index md = motion.dimension();
        Eigen::Index n = 0;
        std::vector<planning::ContinuationPlanner::ChartInfo> infos;
        infos.reserve(N);
        for (std::size_t i = 0; i < N; ++i)
        {
            infos.push_back(cp.chartInfo(i));
            n = infos.back().centre.size();
        }
        RowMatX centres(static_cast<Eigen::Index>(N), n), ys(static_cast<Eigen::Index>(N), md);
        PoseRows poses(static_cast<Eigen::Index>(N), 6);
        Eigen::VectorXd radius(static_cast<Eigen::Index>(N));
        BoolVec open(static_cast<Eigen::Index>(N)), frontier(static_cast<Eigen::Index>(N));
        nb::list edges, polygons, polygonYs, polygonPoses;
        for (std::size_t i = 0; i < N; ++i)
        {
            const auto &c = infos[i];
            const auto r = static_cast<Eigen::Index>(i);
            centres.row(r) = c.centre.transpose();
            ys.row(r) = c.centre.head(md).transpose();
            poses.row(r) = motion.pose(c.centre.head(md)).transpose();
            radius[r] = c.radius;
            open[r] = c.open;
            frontier[r] = c.frontier;
            edges.append(nb::cast(c.edges));
            const std::vector<Eigen::VectorXd> poly = cp.chartPolygon(i);
            RowMatX py(static_cast<Eigen::Index>(poly.size()), md);
            PoseRows pq(static_cast<Eigen::Index>(poly.size()), 6);
            for (std::size_t v = 0; v < poly.size(); ++v)
            {
                py.row(static_cast<Eigen::Index>(v)) = poly[v].head(md).transpose();
                pq.row(static_cast<Eigen::Index>(v)) = motion.pose(poly[v].head(md)).transpose();
            }
            polygons.append(nb::cast(rowsOf(poly, n)));
            polygonYs.append(nb::cast(py));
            polygonPoses.append(nb::cast(pq));
        }
        nb::dict d;
        d["centres"] = nb::cast(centres);
        d["y"] = nb::cast(ys);
        d["poses"] = nb::cast(poses);
        d["radius"] = nb::cast(radius);
        d["open"] = nb::cast(open);
        d["frontier"] = nb::cast(frontier);
        d["edges"] = edges;
        d["polygons"] = polygons;
        d["polygon_y"] = polygonYs;
        d["polygon_poses"] = polygonPoses;
        return d;
    }

    void bind_planning(nb::module_ &m)
    {
        using planning::ContinuationPlanner;
        nb::class_<ContinuationPlanner::ChartInfo>(m, "ChartInfo", "One chart of the continuation planner's atlas.")
            .def_ro("centre", &ContinuationPlanner::ChartInfo::centre, "Centre x_i (ambient, periodic angles wrapped).")
            .def_ro("radius", &ContinuationPlanner::ChartInfo::radius, "r_i (ambient units).")
            .def_ro("frontier", &ContinuationPlanner::ChartInfo::frontier,
                    "Never expanded: invalid centre, or the motion from its parent failed.")
            .def_ro("open", &ContinuationPlanner::ChartInfo::open,
                    "Some polytope vertex outside the ball and not used up.")
            .def_ro("edges", &ContinuationPlanner::ChartInfo::edges, "Indices of the neighbours in the atlas graph.")
            .def_ro("parent", &ContinuationPlanner::ChartInfo::parent,
                    "The chart it was expanded from (-1: a start, goal or query chart).")
            .def_ro("initial_radius", &ContinuationPlanner::ChartInfo::initialRadius,
                    "r_i when the chart was made (it only shrinks afterwards).")
            .def("__repr__", [](const ContinuationPlanner::ChartInfo &c) {
                return "ChartInfo(centre=" + fmtVec(c.centre) + ", radius=" + fmt(c.radius) +
                       ", open=" + (c.open ? "True" : "False") + ", frontier=" + (c.frontier ? "True" : "False") +
                       ", edges=" + std::to_string(c.edges.size()) + ")";
            });
        namespace pm = planning::magic;
        m.attr("CONTINUATION_DEFAULTS") = nb::cast(std::map<std::string, double>{
            {"radius", pm::radius}, {"epsilon", pm::epsilon}, {"alpha", pm::alpha}, {"beta", pm::beta},
            {"max_charts", static_cast<double>(pm::maxCharts)}});
    }
}  // namespace cablenav::python
