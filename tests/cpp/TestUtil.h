#pragma once

#include <random>
#include <string>

#include <memory>
#include <optional>

#include "cablenav/model/HexapodModel.h"
#include "cablenav/problem/ProblemFile.h"

namespace cablenav::test
{
    /// \brief Factor on the time limits (s) of searches a test expects to end by themselves (a solution, a proof):
    /// limits that bound the work, not measured times. Under AddressSanitizer (`make test-sanitize`: -O1,
    /// instrumented) those searches ran 5-15 times slower than in the RelWithDebInfo build (README: Reliability),
    /// and a bound that the normal build leaves unused was reached; 8 was not enough for two of them on the shared,
    /// loaded machine (the limits are wall-clock time).
#if defined(__SANITIZE_ADDRESS__)
    constexpr double searchLimitFactor = 20;
#else
    constexpr double searchLimitFactor = 1;
#endif

    inline std::string problemPath(const std::string &name)
    {
        return std::string(CABLENAV_SOURCE_DIR) + "/benchmarks/problems/" + name + ".cfg";
    }

    inline problem::Problem loadPaperProblem(const std::string &name)
    {
        return problem::loadProblem(problemPath(name));
    }

    /// a general hexapod: anchors do not coincide, base anchors not planar, full 36-number E, offset load point;
    /// platform anchors spread ±platformSpread rad around their base anchors' directions
    inline std::shared_ptr<const model::HexapodModel> generalHexapod(double platformSpread,
                                                                     const model::WrenchEllipsoid *contact = nullptr)
    {
        std::array<Vec3, 6> a, b;
        for (int i = 0; i < 6; ++i)
        {
            const double ang = 2 * M_PI * i / 6 + (i % 2 ? 0.25 : -0.25);
            a[i] = Vec3(300 * std::cos(ang), 300 * std::sin(ang), 20.0 * (i % 3));
            const double angb = 2 * M_PI * i / 6 + (i % 2 ? platformSpread : -platformSpread) + 0.1;
            b[i] = Vec3(90 * std::cos(angb), 90 * std::sin(angb), -5.0 * (i % 2));
        }
        model::CableLimits lim;
        lim.lengthLo.setConstant(50);
        lim.lengthHi.setConstant(900);
        lim.tensionLo.setConstant(0.1);
        lim.tensionHi.setConstant(20);
        model::WrenchEllipsoid load;
        load.center << 0.3, -0.2, 4.0, 10, -5, 2;
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> u(-1, 1);
        Mat6 A;
        for (int r = 0; r < 6; ++r)
            for (int c = 0; c < 6; ++c)
                A(r, c) = u(rng);
        load.shape = A * A.transpose() + 10 * Mat6::Identity();
        std::optional<model::WrenchEllipsoid> c;
        if (contact)
            c = *contact;
        return std::make_shared<model::HexapodModel>(a, b, lim, model::Orientation::TiltTorsion, load, Vec3(12, -7, -30), c);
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
