// Certified verification and certified motion checks (issue 9 items 1 and 2), measured in one run:
//   A. the arithmetic: Boost.Interval (outward-rounding policy) against Arb balls, on the same templated
//      margin enclosure: time per enclosure and width of the tension margin bounds;
//   B. the Robot 1 A* path of `make demo` planned and certified at threshold 0; planning with the certified
//      motion check against the sampled check alone; cost per motion check (chart-like edges 0.1 rad long);
//   C. every shipped problem: the continuation planner's path certified.
// Usage: bench_certify [SOURCE_DIR] [--quick]   (timings are of this machine, this run)
#include <chrono>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "ArbBall.h"
#include "cablenav/manifold/PoseMotionChecker.h"
#include "cablenav/model/Feasibility.h"
#include "cablenav/model/SegmentCertifier.h"
#include "cablenav/problem/Planning.h"
#include "cablenav/problem/PlanningContext.h"
#include "cablenav/problem/ProblemFile.h"

using namespace cablenav;
using Clock = std::chrono::steady_clock;

namespace
{
    double seconds(Clock::time_point a)
    {
        return std::chrono::duration<double>(Clock::now() - a).count();
    }

    /// time one enclosure over a piece (with derivative) and one at a point, and the mean gap between the
    /// lower bound of the tension margins over the piece and their sampled minimum
    template <class S, class FromRange>
    void measureArithmetic(const char *name, const model::HexapodModel &m, const std::vector<Pose> &a,
                           const std::vector<Pose> &d, double width, FromRange fromRange)
    {
        model::MarginEnclosureModel<S> em;
        if (!model::makeMarginEnclosureModel(m, em))
        {
            std::printf("%s: E inverse failed\n", name);
            return;
        }
        using D = model::Dual<S>;
        const int reps = 3;
        double gap = 0;
        int gaps = 0, failed = 0;
        model::HexapodData data;
        auto t0 = Clock::now();
        std::size_t evals = 0;
        for (int r = 0; r < reps; ++r)
            for (std::size_t s = 0; s < a.size(); ++s)
            {
                std::array<D, 6> q;
                const S T = fromRange(0.0, width);
                for (int j = 0; j < 6; ++j)
                    q[j] = D(T * d[s][j] + a[s][j], S(d[s][j]));
                std::array<D, 24> mu;
                const bool ok = model::encloseMargins(em, q, mu);
                ++evals;
                if (r == 0)
                {
                    if (!ok)
                    {
                        ++failed;
                        continue;
                    }
                    double sampled = 1e300, lo = 1e300;
                    for (int k = 0; k <= 20; ++k)
                    {
                        model::computeFeasibility(m, a[s] + d[s] * (width * k / 20.0), data);
                        sampled = std::min(sampled, data.margins.tail<12>().minCoeff());
                    }
                    for (int k = 12; k < 24; ++k)
                        lo = std::min(lo, lowerBound(mu[k]));
                    gap += sampled - lo;
                    ++gaps;
                }
            }
        const double tDual = seconds(t0) / evals;
        t0 = Clock::now();
        evals = 0;
        for (int r = 0; r < reps; ++r)
            for (std::size_t s = 0; s < a.size(); ++s)
            {
                std::array<S, 6> q;
                for (int j = 0; j < 6; ++j)
                    q[j] = S(a[s][j]);
                std::array<S, 24> mu;
                model::encloseMargins(em, q, mu);
                ++evals;
            }
        const double tPoint = seconds(t0) / evals;
        std::printf("%-16s point enclosure %7.1f us, piece enclosure with derivative %7.1f us, "
                    "naive tension bound below the samples by %.4g N on average (piece width %g, %d solves failed)\n",
                    name, 1e6 * tPoint, 1e6 * tDual, gaps ? gap / gaps : 0.0, width, failed);
    }

    struct Planned
    {
        problem::PlanResult result;
        double time = 0;
    };

    Planned plan(const problem::Problem &pb, const std::string &planner, bool certify, double limit,
                 const problem::ParamMap &params = {})
    {
        problem::seedRandom(1);
        problem::PlanningContext ctx(pb, planner, params);
        ctx.checker()->setCertify(certify);
        Planned p;
        const auto t0 = Clock::now();
        p.result = problem::solve(ctx, limit);
        p.time = seconds(t0);
        return p;
    }
}  // namespace

int main(int argc, char **argv)
{
    std::string src = argc > 1 && argv[1][0] != '-' ? argv[1] : ".";
    bool quick = false;
    for (int i = 1; i < argc; ++i)
        quick = quick || std::string(argv[i]) == "--quick";
    const std::string dir = src + "/benchmarks/problems/";
    const problem::Problem r1 = problem::loadProblem(dir + "robot1_qs_qg.cfg");

    // --- B: the demo path
    const Planned sampled = plan(r1, "atlas-astar", false, 60);
    const Planned certified = plan(r1, "atlas-astar", true, 120);
    std::printf("B. robot1_qs_qg atlas-astar seed 1: %s in %.3f s with certified motion checks (%zu charts), "
                "%s in %.3f s with the sampled check alone (%zu charts): ratio %.2f\n",
                certified.result.status.c_str(), certified.time, certified.result.charts,
                sampled.result.status.c_str(), sampled.time, sampled.result.charts,
                certified.time / std::max(1e-9, sampled.time));
    // the demo path: `cablenav plan robot1_qs_qg.cfg --planner atlas-astar --seed 1`
    const std::vector<Pose> &path = certified.result.solved ? certified.result.path : sampled.result.path;
    const model::PathCertificate pc = model::certifyPath(r1.model, path, 0.0);
    std::printf("   path of %zu poses certified at threshold 0: %s, certified min margin %.6g (%s, upper bound "
                "%.6g), %zu undecided, %zu enclosures, %.3f s\n",
                path.size(), pc.certified ? "certified" : (pc.refuted ? "refuted" : "undecided"),
                pc.certifiedMinMargin, model::marginName(pc.certifiedMinMarginIndex), pc.minMarginUpperBound,
                pc.undecidedSegments, pc.evaluations, pc.time);
    {
        const auto v = problem::verifyPath(r1, path);
        std::printf("   sampled verifier (resolution %g): min margin %.6g\n", manifold::magic::motionResolution,
                    v.check.minMargin);
    }

    // cost per motion check: chart-like edges (0.1 rad) between feasible poses around the path
    {
        const auto motion = problem::makeMotionMap(r1, problem::defaultPositionScale(r1));
        manifold::PoseMotionChecker checker(r1.model, motion);
        std::mt19937 rng(4);
        std::uniform_real_distribution<double> u(-1, 1);
        std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> edges;
        model::HexapodData d;
        for (std::size_t k = 0; k < path.size() && edges.size() < 400; k += 1)
        {
            for (int rep = 0; rep < 4; ++rep)
            {
                const Eigen::VectorXd y0 = motion.coordinates(path[k]);
                Eigen::VectorXd dy(y0.size());
                for (int j = 0; j < dy.size(); ++j)
                    dy[j] = u(rng);
                const Eigen::VectorXd y1 = y0 + 0.1 * dy / dy.cwiseAbs().maxCoeff();
                model::computeFeasibility(*r1.model, motion.pose(y1), d);
                if (d.feasible)
                    edges.emplace_back(y0, y1);
            }
        }
        for (bool certify : {false, true})
        {
            checker.setCertify(certify);
            std::size_t valid = 0, enclosures = 0;
            const auto t0 = Clock::now();
            for (const auto &[y0, y1] : edges)
            {
                const auto c = checker.checkMotion(y0, y1);
                valid += c.valid;
                enclosures += c.enclosures;
            }
            const double t = seconds(t0);
            std::printf("   motion check, %s: %.1f us per 0.1-rad edge (%zu edges, %zu valid, %.1f enclosures per "
                        "edge)\n",
                        certify ? "sampled + certified" : "sampled alone", 1e6 * t / edges.size(), edges.size(),
                        valid, static_cast<double>(enclosures) / edges.size());
        }
    }

    // --- A: the arithmetic, on 0.01-long pieces of 0.1-long segments around the path
    {
        std::vector<Pose> a, dd;
        std::mt19937 rng(6);
        std::uniform_real_distribution<double> u(-1, 1);
        for (std::size_t k = 0; k < path.size() && a.size() < 200; ++k)
        {
            Pose dq = Pose::Zero();
            dq[3] = 0.1 * u(rng);
            dq[4] = 0.1 * u(rng);
            a.push_back(path[k]);
            dd.push_back(dq);
        }
        std::printf("A. arithmetic, %zu pieces:\n", a.size());
        for (double w : {0.1, 0.01})
        {
            measureArithmetic<model::Interval>("Boost.Interval", *r1.model, a, dd, w,
                                               [](double lo, double hi) { return model::Interval(lo, hi); });
            measureArithmetic<bench::Ball>("Arb (53 bits)", *r1.model, a, dd, w, bench::fromRange);
        }
    }

    // --- C: every shipped problem's continuation path
    std::printf("C. continuation paths (seed 1, bounded-step motion checks, 60 s limit), certified at threshold 0:\n");
    std::vector<std::string> names = {"robot1_qs_qg", "robot1_qs1_qg", "robot1_qs2_qg", "robot1_nopath",
                                      "robot2_q1_q2", "robot2_q2_q3",  "robot2_q2_q3_sigma_free", "robot2_q2_q3_free"};
    if (quick)
        names.clear();
    for (const std::string &n : names)
        for (const std::string planner : {"atlas-astar", "atlas-gbf"})
        {
            const problem::Problem pb = problem::loadProblem(dir + n + ".cfg");
            const Planned p = plan(pb, planner, true, 60);
            if (!p.result.solved)
            {
                std::printf("   %-26s %-11s %s in %.2f s (%zu charts): no path to certify\n", n.c_str(), planner.c_str(),
                            p.result.status.c_str(), p.time, p.result.charts);
                continue;
            }
            const model::PathCertificate c = model::certifyPath(pb.model, p.result.path, 0.0);
            std::printf("   %-26s %-11s planned in %.2f s (%zu charts); %zu poses: %s, min margin >= %.6g (%s), "
                        "%zu undecided, certify %.3f s\n",
                        n.c_str(), planner.c_str(), p.time, p.result.charts, p.result.path.size(),
                        c.certified ? "certified" : (c.refuted ? "REFUTED" : "undecided"), c.certifiedMinMargin,
                        model::marginName(c.certifiedMinMarginIndex), c.undecidedSegments, c.time);
            std::fflush(stdout);
        }
    return 0;
}
