#include "cablenav/problem/Corridor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "cablenav/Errors.h"
#include "cablenav/model/Feasibility.h"
#include "cablenav/problem/Planning.h"

namespace cablenav::problem
{
    namespace
    {
        std::string number(double v)
        {
            char buf[40];
            std::snprintf(buf, sizeof buf, "%.6g", v);
            return buf;
        }

        /// smallest tension margin (N) at q
        double tensionMargin(const Problem &problem, const Pose &q)
        {
            model::HexapodData d;
            model::computeFeasibility(*problem.model, q, d);
            return d.margins.tail<12>().minCoeff();
        }
    }  // namespace

    CorridorResult widestCorridor(const Problem &problem, const CorridorOptions &options)
    {
        if (options.planner != "atlas-astar" && options.planner != "atlas-gbf")
            throw InputError("corridor: planner: expected atlas-astar or atlas-gbf (a complete search, whose "
                             "exhaustion proves Infeasible), got \"" + options.planner + "\"");
        if (!(options.tolerance > 0) || !std::isfinite(options.tolerance))
            throw InputError("corridor: tolerance: expected a positive number (N)");
        if (options.maxSearches < 1)
            throw InputError("corridor: searches: expected at least 1");
        if (!(options.timeLimit > 0))
            throw InputError("corridor: time limit: expected a positive number of seconds");

        ParamMap params = options.params;
        params["precheck"] = "false";  // the certificate is tried once, below
        {
            // bad parameters (or a bad query) are an InputError before any work
            const PlanningContext check(problem, options.planner, params);
        }

        const auto t0 = std::chrono::steady_clock::now();
        auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
        CorridorResult r;

        const model::DetJCertificate certificate(*problem.model, problem.start, problem.goal);
        r.detJStart = certificate.start();
        r.detJGoal = certificate.goal();
        if (certificate.provesInfeasible())
        {
            r.clearanceWithoutPath = 0;
            r.withoutProof = "det J certificate";
            r.withoutReason = certificate.message();
            r.stopReason = "the det J sign certificate: no path at any clearance";
            r.time = elapsed();
            return r;
        }

        // no pose of a path can have more clearance than its start and goal (and the constraint wants less than
        // half of every tension range)
        const auto &lim = problem.model->limits();
        const double startGoal = std::min(tensionMargin(problem, problem.start), tensionMargin(problem, problem.goal));
        const double halfRange = 0.5 * (lim.tensionHi - lim.tensionLo).minCoeff();
        double hi = std::min(startGoal, halfRange);
        if (startGoal <= halfRange)
            r.withoutReason = "above the smallest tension margin of start and goal (" + number(startGoal) + " N)";
        else
            r.withoutReason = "the clearance must stay below half the smallest tension range (" + number(halfRange) + " N)";
        if (!(hi > 0))
        {
            r.clearanceWithoutPath = 0;
            r.stopReason = "start or goal is not wrench-feasible";
            r.time = elapsed();
            return r;
        }
        r.clearanceWithoutPath = hi;
        r.withoutProof = "endpoint margin";
        double lo = 0;  // a path is known at lo only once a search found one

        double probe = makeClearance(problem).tension;
        if (!(probe > 0 && probe < hi))
            probe = 0.5 * hi;
        while (true)
        {
            if (r.searches.size() >= options.maxSearches)
            {
                r.stopReason = "search limit reached (" + std::to_string(options.maxSearches) + " searches)";
                break;
            }
            Problem pb = problem;
            pb.clearanceTension = probe;
            CorridorSearch s;
            s.clearance = probe;
            PlanResult pr;
            {
                PlanningContext ctx(pb, options.planner, params);
                pr = solve(ctx, options.timeLimit);
            }
            s.status = pr.status;
            s.message = pr.message;
            s.time = pr.time;
            s.charts = pr.charts;
            if (pr.solved && pr.verified)
            {
                s.outcome = "path";
                lo = probe;
                r.clearanceWithPath = probe;
                r.path = pr.path;
                r.verification = pr.verification;
            }
            else if (pr.status == "Infeasible")
            {
                s.outcome = "no path";
                hi = probe;
                r.clearanceWithoutPath = probe;
                r.withoutProof = "exhaustion";
                r.withoutReason = options.planner + " proved Infeasible: " + pr.message;
            }
            else
            {
                s.outcome = "undecided";
                r.searches.push_back(s);
                r.stopReason = "the search at " + number(probe) + " N ended undecided (" + pr.status +
                               (pr.solved ? ", path rejected by the verifier" : "") + "): neither bound";
                break;
            }
            r.searches.push_back(s);
            if (hi - lo < options.tolerance && !std::isnan(r.clearanceWithPath))
            {
                r.stopReason = "bracket narrower than the tolerance (" + number(options.tolerance) + " N)";
                break;
            }
            probe = 0.5 * (lo + hi);
        }
        r.time = elapsed();
        return r;
    }
}  // namespace cablenav::problem
