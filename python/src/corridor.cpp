/// \file
/// cablenav._core.det_j_certificate and cablenav._core.widest_corridor (issue 9.4, 9.5): the det J sign
/// certificate (model/DetJCertificate.h) and the widest-corridor bisection (problem/Corridor.h).

#include <cmath>

#include "bindings.h"

#include "cablenav/model/DetJCertificate.h"
#include "cablenav/problem/Corridor.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace cablenav::python
{
    namespace
    {
        nb::dict enclosure(const model::DetJCertificate::Enclosure &e)
        {
            nb::dict d;
            d["lower"] = e.lower;
            d["upper"] = e.upper;
            d["mid"] = e.mid;
            d["sign"] = e.sign;
            d["precision"] = e.precision;
            return d;
        }

        nb::list poses(const std::vector<Pose> &path)
        {
            nb::list out;
            for (const auto &q : path)
            {
                nb::list row;
                for (int j = 0; j < 6; ++j)
                    row.append(q[j]);
                out.append(row);
            }
            return out;
        }
    }  // namespace

    void bind_corridor(nb::module_ &m)
    {
        m.def(
            "det_j_certificate",
            [](const problem::Problem &pb) {
                const model::DetJCertificate c(*pb.model, pb.start, pb.goal);
                nb::dict d;
                d["proves_infeasible"] = c.provesInfeasible();
                d["start"] = enclosure(c.start());
                d["goal"] = enclosure(c.goal());
                d["message"] = c.message();
                return d;
            },
            "problem"_a,
            "The det J sign certificate of the problem's query: Arb enclosures of det J at start and goal; "
            "proves_infeasible when they exclude 0 with opposite signs.");
        m.def(
            "widest_corridor",
            [](const problem::Problem &pb, const std::string &planner, double tolerance, unsigned int maxSearches,
               double timeLimit, const problem::ParamMap &params) {
                problem::CorridorOptions o;
                o.planner = planner;
                o.tolerance = tolerance;
                o.maxSearches = maxSearches;
                o.timeLimit = timeLimit;
                o.params = params;
                problem::CorridorResult r;
                {
                    nb::gil_scoped_release release;
                    r = problem::widestCorridor(pb, o);
                }
                nb::dict d;
                d["clearance_with_path"] = r.clearanceWithPath;
                d["clearance_without_path"] = r.clearanceWithoutPath;
                d["without_proof"] = r.withoutProof;
                d["without_reason"] = r.withoutReason;
                d["stop_reason"] = r.stopReason;
                d["time"] = r.time;
                d["atlas_reused"] = r.atlasReused;
                nb::list searches;
                for (const auto &s : r.searches)
                {
                    nb::dict e;
                    e["clearance"] = s.clearance;
                    e["outcome"] = s.outcome;
                    e["status"] = s.status;
                    e["message"] = s.message;
                    e["time"] = s.time;
                    e["charts"] = s.charts;
                    searches.append(e);
                }
                d["searches"] = searches;
                d["path"] = poses(r.path);
                d["path_verified"] = !r.path.empty() && r.verification.feasible;
                d["path_min_tension_margin"] = r.path.empty() ? std::nan("") : r.verification.check.minTensionMargin;
                d["det_j_start"] = enclosure(r.detJStart);
                d["det_j_goal"] = enclosure(r.detJGoal);
                return d;
            },
            "problem"_a, "planner"_a = "atlas-astar", "tolerance"_a = problem::magic::corridorTolerance,
            "max_searches"_a = problem::magic::corridorMaxSearches, "time_limit"_a = problem::magic::corridorTimeLimit,
            "params"_a = problem::ParamMap{},
            "The widest corridor: bisection on clearance.tension with a complete search (problem/Corridor.h).");
    }
}  // namespace cablenav::python
