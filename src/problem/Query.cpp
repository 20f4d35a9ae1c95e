#include "cablenav/problem/Query.h"

#include <cmath>
#include <string>

#include "cablenav/Errors.h"
#include "cablenav/model/PoseCost.h"

namespace cablenav::problem
{
    LiftedQuery liftQuery(const Problem &problem, const TaskSpace &task,
                          const std::shared_ptr<const manifold::NavigationConstraint> &constraint, const Pose &start,
                          const Pose &goal)
    {
        const manifold::MotionMap &motion = task.motion();
        for (const Pose *q : {&start, &goal})
            if (!q->allFinite() || (*q)[4] < 0 || (*q)[4] > M_PI)
                throw InputError(problem.file + ": " + (q == &start ? "start" : "goal") +
                                 ": expected finite numbers x y z phi theta sigma with theta in [0, pi]");
        const double taskTol = 1e-6;
        if (motion.residual(start) > taskTol)
            throw InputError(problem.file + ": start: the start pose is not on the " + toString(problem.motion) +
                             " task (residual " + std::to_string(motion.residual(start)) + ")");
        if (motion.residual(goal) > taskTol)
            throw InputError(problem.file + ": goal: the goal pose is not on the " + toString(problem.motion) +
                             " task" +
                             (problem.motion == MotionType::Slice ? " (its fixed coordinates differ from the start's)"
                                                                  : "") +
                             " (residual " + std::to_string(motion.residual(goal)) + ")");
        if (task.checker()->poseStepLength(model::poseDifference(start, goal)) < 1e-9)
            throw InputError(problem.file + ": start and goal are the same pose: nothing to plan");

        // every space plans in C_kappa: start and goal must be in it
        {
            const auto c = constraint ? constraint : task.makeConstraint();
            for (const auto &[what, q] : {std::pair<std::string, Pose>{"start", start}, {"goal", goal}})
            {
                const std::string why = c->liftFailure(q);
                if (!why.empty())
                    throw InputError(problem.file + ": " + what + ": " + why);
                if (problem.collision)
                {
                    const auto pc = problem.collision->checkPose(q);
                    if (pc.collides)
                        throw InputError(problem.file + ": " + what + ": expected a collision-free pose, but " +
                                         pc.bodyA + " and " + pc.bodyB + " are in contact");
                }
            }
        }

        const Eigen::VectorXd ys = motion.coordinates(start);
        Eigen::VectorXd ylo, yhi;
        motion.bounds(task.positionBound(), ylo, yhi);
        // goal copies: every 2π shift of the periodic coordinates that stays within the bounds
        std::vector<Eigen::VectorXd> goalYs{motion.coordinates(goal)};
        for (int j : motion.periodicCoordinates())
        {
            std::vector<Eigen::VectorXd> more;
            for (const auto &g : goalYs)
                for (int k : {-1, 1})
                {
                    Eigen::VectorXd c = g;
                    c[j] += 2 * M_PI * k;
                    if (c[j] >= ylo[j] && c[j] <= yhi[j])
                        more.push_back(c);
                }
            goalYs.insert(goalYs.end(), more.begin(), more.end());
        }

        LiftedQuery q;
        if (!constraint)
        {
            q.start = ys;
            q.goals = goalYs;
            return q;
        }
        q.start = Eigen::VectorXd(constraint->getAmbientDimension());
        constraint->lift(ys, q.start);
        for (const auto &g : goalYs)
        {
            Eigen::VectorXd x(constraint->getAmbientDimension());
            constraint->lift(g, x);
            q.goals.push_back(x);
        }
        return q;
    }
}  // namespace cablenav::problem
