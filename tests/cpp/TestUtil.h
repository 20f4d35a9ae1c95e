#pragma once

#include <random>
#include <string>

#include "cablenav/problem/ProblemFile.h"

namespace cablenav::test
{
    inline std::string problemPath(const std::string &name)
    {
        return std::string(CABLENAV_SOURCE_DIR) + "/benchmarks/problems/" + name + ".cfg";
    }

    inline problem::Problem loadPaperProblem(const std::string &name)
    {
        return problem::loadProblem(problemPath(name));
    }

    /// random pose near q (positions ± dp, angles ± da)
    inline Pose randomPoseNear(std::mt19937 &rng, const Pose &q, double dp, double da)
    {
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        Pose r = q;
        for (int j = 0; j < 3; ++j)
            r[j] += dp * u(rng);
        for (int j = 3; j < 6; ++j)
            r[j] += da * u(rng);
        return r;
    }
}  // namespace cablenav::test
