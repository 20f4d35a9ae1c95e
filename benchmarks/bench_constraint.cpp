// bench_constraint: the cost of one constraint evaluation + Jacobian and of one projection, for the full and the
// reduced navigation constraint, measured in one run (one thread). Usage: bench_constraint [PROBLEM_DIR]
#include <chrono>
#include <cstdio>
#include <random>
#include <string>

#include "ConstraintTiming.h"
#include "cablenav/manifold/NavigationConstraint.h"
#include "cablenav/problem/PlanningContext.h"

using namespace cablenav;
using Clock = std::chrono::steady_clock;

namespace
{
    double seconds(Clock::time_point a, Clock::time_point b)
    {
        return std::chrono::duration<double>(b - a).count();
    }
}  // namespace

int main(int argc, char **argv)
{
    const std::string dir = argc > 1 ? argv[1] : "benchmarks/problems";
    std::printf("%-20s %-8s %4s %4s %14s %16s %9s %18s %9s\n", "case", "form", "n", "co", "F+J (us/call)",
                "project (us)", "proj. ok", "Newton proj. (us)", "ok");
    for (const char *name : {"robot1_qs_qg", "robot2_q2_q3", "robot2_q2_q3_free"})
    {
        const auto pb = problem::loadProblem(dir + "/" + name + ".cfg");
        const auto motion = problem::makeMotionMap(pb, problem::defaultPositionScale(pb));
        double fj[2] = {0, 0}, pr[2] = {0, 0}, nw[2] = {0, 0};
        int k = 0;
        for (const char *form : {"reduced", "full"})
        {
            const auto c = manifold::makeNavigationConstraint(form, pb.model, motion, problem::makeClearance(pb));
            const Eigen::VectorXd x0 = c->liftPose(pb.start);
            fj[k] = benchmarks::timeConstraint(*c, x0, 5000, benchmarks::ConstraintOperation::FunctionJacobian) * 1e6;
            // projections of the same perturbed states: ours (closed form) and OMPL's generic Newton iteration
            std::mt19937 rng(1);
            std::normal_distribution<double> g(0, 1);
            const int m = 200;
            int ok = 0, okNewton = 0;
            double total = 0, totalNewton = 0;
            for (int i = 0; i < m; ++i)
            {
                Eigen::VectorXd x = x0;
                for (unsigned int j = 0; j < c->getAmbientDimension(); ++j)
                    x[j] += 0.02 * g(rng) * (j < motion.dimension() ? 1.0 : std::abs(x0[j]));
                Eigen::VectorXd xn = x;
                auto ta = Clock::now();
                ok += c->project(x);
                auto tb = Clock::now();
                okNewton += c->ompl::base::Constraint::project(xn);
                auto te = Clock::now();
                total += seconds(ta, tb);
                totalNewton += seconds(tb, te);
            }
            pr[k] = total / m * 1e6;
            nw[k] = totalNewton / m * 1e6;
            std::printf("%-20s %-8s %4u %4u %14.2f %16.2f %8.1f%% %18.1f %8.1f%%\n", name, form,
                        c->getAmbientDimension(), c->getCoDimension(), fj[k], pr[k], 100.0 * ok / m, nw[k],
                        100.0 * okNewton / m);
            ++k;
        }
        std::printf("%-20s full / reduced: F+J %.1fx, closed-form projection %.1fx, Newton projection %.1fx\n", name,
                    fj[1] / fj[0], pr[1] / pr[0], nw[1] / nw[0]);
    }
    return 0;
}
