// bench_collision: the cost of the collision check of one motion (conservative advancement with FCL distances)
// beside the cost of the wrench-feasibility check of the same motion (PoseMotionChecker), in one run, one thread.
// Motions: random straight pose segments of the problem's motion (slice / sphere) starting at random feasible
// poses near the start-goal line, of length up to 0.1 ambient units.
// Usage: bench_collision [PROBLEM_DIR]
#include <chrono>
#include <cstdio>
#include <random>
#include <string>

#include "cablenav/manifold/PoseMotionChecker.h"
#include "cablenav/model/Feasibility.h"
#include "cablenav/problem/CollisionMotion.h"
#include "cablenav/problem/PlanningContext.h"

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
            if (!d.feasible || !problem::collisionFree(pb, motion.pose(y0)))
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
            const auto c = problem::checkCollisionMotion(pb, motion, a, b);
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
    return 0;
}
