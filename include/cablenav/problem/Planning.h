#pragma once

#include <string>
#include <vector>

#include "cablenav/problem/PathVerifier.h"
#include "cablenav/problem/PlanningContext.h"

namespace cablenav::problem
{
    /// \brief What one planning run produced, verified.
    struct PlanResult
    {
        std::string planner;        ///< the "planner:space" spec
        std::string status;         ///< OMPL's PlannerStatus as a string ("Exact solution", "Timeout", ...)
        std::string message;        ///< the planner's own explanation (e.g. "no path at resolution r, N charts")
        bool solved = false;        ///< an exact solution was returned
        bool certificate = false;   ///< "Infeasible" by the det J sign certificate, before any search (precheck)
        bool verified = false;      ///< solved and the returned path passed the verifier
        double time = 0;            ///< planning time, s (SimpleSetup::getLastPlanComputationTime)
        std::size_t states = 0;     ///< states of the planner's raw path
        std::size_t charts = 0;     ///< charts of the atlas after planning (0 for other spaces)
        std::vector<Pose> path;     ///< the path as poses, consecutive poses at most magic::outputStep apart
        PathVerification verification;  ///< of `path`
    };

    /// \brief Solve with a time limit (s), densify the path along the straight motion-coordinate segments the
    /// motion validator checked, and verify it. With context.precheck() (the default) the det J sign certificate
    /// (model/DetJCertificate.h) is tried first: when it proves that no feasible path exists, the result is
    /// "Infeasible" with the reason in message, certificate = true, and no planner runs.
    PlanResult solve(PlanningContext &context, double timeLimit);

    /// \brief Seed OMPL's random number generators (before any planner samples), quietly.
    void seedRandom(unsigned int seed);

    /// \brief Poses along the straight segments between consecutive motion-coordinate vectors, at most
    /// magic::outputStep apart.
    std::vector<Pose> densify(const manifold::MotionMap &motion, const std::vector<Eigen::VectorXd> &ys,
                              double step = magic::outputStep);
}  // namespace cablenav::problem
