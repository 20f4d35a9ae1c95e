// bench_collision: the cost of the collision check of one motion (conservative advancement with FCL distances)
// beside the cost of the wrench-feasibility check of the same motion (PoseMotionChecker), in one run, one thread.
// Motions: random straight pose segments of the problem's motion (slice / sphere) starting at random feasible
// poses near the start-goal line, of length up to 0.1 ambient units.
// Then the planning time of Robot 1 qs -> qg with one box that does not block the path (robot1_box_clear) beside
// the obstacle-free problem (robot1_qs_qg), atlas-astar, alternating runs in this one process.
// Usage: bench_collision [PROBLEM_DIR] [RUNS]
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <random>
#include <string>

#include "cablenav/manifold/PoseMotionChecker.h"
#include "cablenav/model/Feasibility.h"
#include "cablenav/manifold/CollisionMotion.h"
#include "cablenav/problem/Planning.h"
#include "cablenav/problem/TaskSpace.h"

using namespace cablenav;
using Clock = std::chrono::steady_clock;

int main(int argc, char **argv)
{
    const std::string dir = argc > 1 ? argv[1] : "benchmarks/problems";
    std::printf("%-26s %6s %6s %16s %16s %7s %12s %10s\n", "case", "pairs", "motions", "wrench (us/mot)",
                "collision (us/mot)", "ratio", "FCL q./mot", "poses/mot");
    for (const char *name : {"robot1_box_clear", "robot1_box_blocked", "robot1_cable_interference", "robot2_box_blocked"})
    {
        const auto pb = problem::loadProblem(dir + "/" + name + ".cfg");
        if (!pb.collision)
        {
            std::printf("%-26s has no geometry\n", name);
            continue;
        }
        const auto motion = problem::makeMotionMap(pb, problem::defaultPositionScale(pb));
        manifold::PoseMotionChecker wrench(pb.model, motion);
        std::mt19937 rng(3);
        std::uniform_real_distribution<double> u(-1, 1), s(0, 1);
        const Eigen::VectorXd ys = motion.coordinates(pb.start), yg = motion.coordinates(pb.goal);
        const Eigen::VectorXd dsg = motion.difference(ys, yg);
        std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> motions;
        model::HexapodData d;
        while (motions.size() < 1000)
        {
            Eigen::VectorXd y0 = ys + s(rng) * dsg;
            for (int k = 0; k < y0.size(); ++k)
                y0[k] += 0.3 * u(rng);
            model::computeFeasibility(*pb.model, motion.pose(y0), d);
            if (!d.feasible || pb.collision->checkPose(motion.pose(y0)).collides)
                continue;
            Eigen::VectorXd y1 = y0;
            for (int k = 0; k < y1.size(); ++k)
                y1[k] += 0.1 / std::sqrt(static_cast<double>(y1.size())) * u(rng);
            motions.emplace_back(y0, y1);
        }
        std::size_t okW = 0, okC = 0, queries = 0, steps = 0;
        auto t0 = Clock::now();
        for (const auto &[a, b] : motions)
            okW += wrench.checkMotion(a, b).valid;
        auto t1 = Clock::now();
        for (const auto &[a, b] : motions)
        {
            const auto c = manifold::checkCollisionMotion(*pb.collision, motion, a, b);
            okC += c.valid;
            queries += c.queries;
            steps += c.steps;
        }
        auto t2 = Clock::now();
        const double n = static_cast<double>(motions.size());
        const double w = std::chrono::duration<double, std::micro>(t1 - t0).count() / n;
        const double c = std::chrono::duration<double, std::micro>(t2 - t1).count() / n;
        std::printf("%-26s %6zu %6zu %16.1f %16.1f %7.2f %12.1f %10.1f   (valid: wrench %zu, collision %zu)\n", name,
                    pb.collision->pairCount(), motions.size(), w, c, c / w, queries / n, steps / n, okW, okC);
    }
    const int runs = argc > 2 ? std::atoi(argv[2]) : 3;
    const auto freePb = problem::loadProblem(dir + "/robot1_qs_qg.cfg");
    const auto boxPb = problem::loadProblem(dir + "/robot1_box_clear.cfg");
    std::vector<double> tf, tb;
    std::size_t cf = 0, cb = 0;
    for (int k = 0; k < runs; ++k)
        for (int which = 0; which < 2; ++which)
        {
            problem::seedRandom(1 + k);
            problem::PlanningContext ctx(which == 0 ? freePb : boxPb, "atlas-astar");
            const auto r = problem::solve(ctx, 60.0);
            (which == 0 ? tf : tb).push_back(r.time);
            (which == 0 ? cf : cb) = r.charts;
            if (!r.verified)
                std::printf("run %d %s: %s (not verified)\n", k, which == 0 ? "free" : "box", r.status.c_str());
        }
    std::sort(tf.begin(), tf.end());
    std::sort(tb.begin(), tb.end());
    const double mf = tf[tf.size() / 2], mb = tb[tb.size() / 2];
    std::printf("\nplanning robot1 qs->qg, atlas-astar, %d runs each (median): obstacle-free %.3f s (%zu charts), one "
                "non-blocking box %.3f s (%zu charts): ratio %.2f\n",
                runs, mf, cf, mb, cb, mb / mf);
    return 0;
}
