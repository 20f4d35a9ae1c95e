#include "cablenav/problem/Planning.h"

#include <chrono>
#include <cmath>

#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "cablenav/model/DetJCertificate.h"
#include "cablenav/planning/ContinuationPlanner.h"

namespace cablenav::problem
{
    void seedRandom(unsigned int seed)
    {
        // OMPL logs an error when seeding after the first generator exists; the new seed still applies to
        // every generator created afterwards (each planner and sampler makes its own).
        const auto level = ompl::msg::getLogLevel();
        ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
        ompl::RNG::setSeed(seed == 0 ? 1 : seed);
        ompl::msg::setLogLevel(level);
    }

    std::vector<Pose> densify(const manifold::MotionMap &motion, const std::vector<Eigen::VectorXd> &ys, double step)
    {
        std::vector<Pose> poses;
        if (ys.empty())
            return poses;
        // unwrapped: each step is the short way round, as the motion validator checked it
        Eigen::VectorXd y = ys.front();
        poses.push_back(motion.pose(y));
        for (std::size_t k = 1; k < ys.size(); ++k)
        {
            const Eigen::VectorXd d = motion.difference(ys[k - 1], ys[k]);
            const int n = std::max(1, static_cast<int>(std::ceil(d.cwiseAbs().maxCoeff() / step)));
            for (int i = 1; i <= n; ++i)
                poses.push_back(motion.pose(y + d * (static_cast<double>(i) / n)));
            y += d;
        }
        return poses;
    }

    PlanResult solve(PlanningContext &ctx, double timeLimit)
    {
        PlanResult r;
        r.planner = ctx.spec();
        auto &ss = ctx.setup();
        if (ctx.precheck())
        {
            // the instant non-existence certificate, before any search (guarantees.md, sign of det J)
            const auto t0 = std::chrono::steady_clock::now();
            const model::DetJCertificate certificate(*ctx.problem().model, ctx.problem().start, ctx.problem().goal);
            if (certificate.provesInfeasible())
            {
                r.status = "Infeasible";
                r.message = certificate.message();
                r.certificate = true;
                r.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                r.charts = ctx.charts();
                return r;
            }
        }
        const ompl::base::PlannerStatus status = ss->solve(timeLimit);
        r.status = status.asString();
        r.time = ss->getLastPlanComputationTime();
        r.charts = ctx.charts();
        r.solved = status == ompl::base::PlannerStatus::EXACT_SOLUTION;
        if (const auto *cp = dynamic_cast<const planning::ContinuationPlanner *>(ss->getPlanner().get()))
        {
            r.message = cp->lastMessage();
            r.charts = cp->chartCount();  // frontier charts too (OMPL's atlas holds the interior ones)
            if (cp->provedInfeasible())
            {
                r.status = "Infeasible";
                if (ctx.problem().collision)
                    r.message += "; obstacles included: the searched set is also collision-free (" +
                                 std::to_string(ctx.problem().collision->pairCount()) +
                                 " pairs of bodies checked with FCL, motions by conservative advancement)";
            }
        }
        if (r.solved)
        {
            const ompl::geometric::PathGeometric &p = ss->getSolutionPath();
            std::vector<Eigen::VectorXd> ys;
            for (std::size_t k = 0; k < p.getStateCount(); ++k)
                ys.push_back(ctx.motionCoordinates(p.getState(k)));
            r.states = ys.size();
            r.path = densify(ctx.motion(), ys);
            r.verification = verifyPath(ctx.taskSpace(), r.path);
            r.verified = r.verification.feasible;
        }
        return r;
    }
}  // namespace cablenav::problem
