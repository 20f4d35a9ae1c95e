// Planning setups for OMPL's planners on the navigation manifold (atlas, projected, tangent bundle) and on the
// pose space (pointwise baselines); query validation; the verifier on the no-path query; the continuation planner's
// cost on ambient points.
#include <cstring>
#include <random>
#include <utility>

#include <gtest/gtest.h>
#include <ompl/base/spaces/constraint/AtlasStateSpace.h>
#include <ompl/util/Console.h>

#include "TestUtil.h"
#include "cablenav/Errors.h"
#include "cablenav/manifold/PoseMotionChecker.h"
#include "cablenav/problem/Planning.h"
#include "cablenav/problem/RememberingCost.h"

using namespace cablenav;
using namespace cablenav::problem;

namespace
{
    PlanResult plan(const Problem &pb, const std::string &spec, double limit, const ParamMap &params = {})
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
        seedRandom(3);
        PlanningContext ctx(pb, spec, params);
        return solve(ctx, test::searchLimitFactor * limit);
    }

    std::string errorOf(const Problem &pb, const std::string &spec, const ParamMap &params = {})
    {
        try
        {
            PlanningContext ctx(pb, spec, params);
        }
        catch (const InputError &e)
        {
            return e.what();
        }
        return "";
    }
}  // namespace

TEST(OmplPlanners, RRTConnectOnTheAtlasSolvesRobot1AndRobot2)
{
    for (const char *name : {"robot1_qs_qg", "robot2_q2_q3"})
    {
        const auto r = plan(test::loadPaperProblem(name), "rrtconnect:atlas", 60);
        EXPECT_TRUE(r.solved) << name << ": " << r.status;
        EXPECT_TRUE(r.verified) << name << ": " << r.verification.describeViolation();
        EXPECT_GT(r.charts, 0u);
    }
}

TEST(OmplPlanners, PointwiseBaselinePathGoesThroughTheVerifier)
{
    // the verified flag is the verifier's verdict on the returned path, not the planner's word: on the no-path
    // query OMPL's discrete motion checks (pointwise-naive) return a path across the singularity, which the
    // verifier rejects with violations; on a feasible query the pose-space motion validator's path passes it
    {
        // the search itself: the det J certificate would answer this query before any motion is checked
        const auto r = plan(test::loadPaperProblem("robot1_nopath"), "rrtconnect:pointwise-naive", 5,
                            {{"precheck", "false"}});
        ASSERT_TRUE(r.solved) << r.status;
        ASSERT_GE(r.path.size(), 2u);
        EXPECT_FALSE(r.verified);
        EXPECT_GT(r.verification.check.violations, 0u);
        EXPECT_LT(r.verification.check.minMargin, 0);
    }
    {
        const auto pb = test::loadPaperProblem("robot1_qs_qg");
        const auto r = plan(pb, "rrtconnect:pointwise", 10);
        ASSERT_TRUE(r.solved) << r.status;
        EXPECT_TRUE(r.verified) << r.verification.describeViolation();
        EXPECT_EQ(r.verification.check.violations, 0u);
        EXPECT_GT(r.verification.check.minMargin, 0);
        // the path runs from the start to the goal, and its samples are the verifier's
        ASSERT_GE(r.path.size(), 2u);
        EXPECT_LT((r.path.front() - pb.start).norm(), 1e-9);
        EXPECT_LT(manifold::PoseMotionChecker::poseDifference(r.path.back(), pb.goal).norm(), 1e-6);
        EXPECT_GT(r.verification.check.samples, r.path.size() - 1);
    }
}

TEST(OmplPlanners, NoPlannerOnAnySpaceReturnsAVerifiedPathAcrossTheSingularity)
{
    const auto nopath = test::loadPaperProblem("robot1_nopath");
    for (const char *spec : {"rrtconnect:atlas", "rrtconnect:projected", "rrtconnect:tangent-bundle",
                             "rrtconnect:pointwise", "rrtconnect:pointwise-naive", "kpiece1:atlas", "rrt:atlas"})
    {
        // the search itself: the det J certificate would answer this query before any motion is checked
        const auto r = plan(nopath, spec, 2.0, {{"precheck", "false"}});
        EXPECT_FALSE(r.certificate) << spec;
        EXPECT_FALSE(r.verified) << spec;
        if (std::string(spec).find("naive") == std::string::npos)
        {
            EXPECT_FALSE(r.solved) << spec << ": the pose-space motion validator must reject every crossing";
        }
        // the same planner with the same budget does solve a query without a singularity in the way: so the
        // above is the motion validator at work, not a planner that never solves
        const auto ok = plan(test::loadPaperProblem(std::string(spec) == "kpiece1:atlas" ? "robot1_qs1_qg"
                                                                                          : "robot1_qs2_qg"),
                             spec, 20.0);
        EXPECT_TRUE(ok.solved && ok.verified) << spec << ": " << ok.status;
    }
}

TEST(OmplPlanners, EveryPlannerNameBuildsAndRuns)
{
    const auto pb = test::loadPaperProblem("robot1_qs2_qg");
    std::size_t solved = 0, runs = 0;
    bool rrtconnectPointwiseSolved = false;
    for (const auto &name : plannerNames())
    {
        if (name.rfind("atlas-", 0) == 0)
            continue;
        for (const char *space : {":atlas", ":pointwise"})
        {
            const auto r = plan(pb, name + space, 0.2);
            ++runs;
            EXPECT_EQ(r.planner, name + space);
            EXPECT_TRUE(r.status == "Exact solution" || r.status == "Approximate solution" || r.status == "Timeout")
                << name << space << ": " << r.status;
            EXPECT_GT(r.time, 0) << name << space;
            // a solved run has a path from the start to the goal; an unsolved one none
            EXPECT_EQ(r.solved, !r.path.empty()) << name << space;
            if (name + space == "rrtconnect:pointwise")
                rrtconnectPointwiseSolved = r.solved && r.verified;
            if (r.solved)
            {
                ++solved;
                EXPECT_LT((r.path.front() - pb.start).norm(), 1e-9) << name << space;
                EXPECT_LT(manifold::PoseMotionChecker::poseDifference(r.path.back(), pb.goal).norm(), 1e-6)
                    << name << space;
            }
            // planners that do not check their motions through the motion validator (PDST propagates by
            // interpolation) can return paths the verifier rejects: then it must have found a violation
            if (r.solved && !r.verified)
            {
                EXPECT_GT(r.verification.check.violations, 0u) << name << space;
                RecordProperty(name + space, "solved, rejected by the verifier");
            }
        }
    }
    RecordProperty("solved", std::to_string(solved) + " of " + std::to_string(runs));
    // robot1_qs2_qg is the easy row: RRTConnect in pose space solves it (in a few hundredths of a second with
    // the sampled motion check; the bounded-step check may need more than the 0.2 s above on a loaded machine)
    if (!rrtconnectPointwiseSolved)
    {
        const auto control = plan(pb, "rrtconnect:pointwise", 20);
        rrtconnectPointwiseSolved = control.solved && control.verified;
    }
    EXPECT_TRUE(rrtconnectPointwiseSolved);
    EXPECT_GE(solved, 1u);
}

TEST(OmplPlanners, ParametersFromFileAndCall)
{
    auto pb = test::loadPaperProblem("robot1_qs2_qg");
    pb.sections["space.rho"] = "0.3";
    pb.sections["space.epsilon"] = "0.2";
    pb.sections["planner.rrtconnect.range"] = "0.25";
    PlanningContext ctx(pb, "rrtconnect:atlas", {{"epsilon", "0.05"}});
    std::string v;
    EXPECT_TRUE(ctx.setup()->getPlanner()->params().getParam("range", v));
    EXPECT_EQ(std::stod(v), 0.25);
    // the space parameters reach the atlas: rho from the file, epsilon from the call (which overrides the file)
    const auto *atlas = ctx.setup()->getStateSpace()->as<ompl::base::AtlasStateSpace>();
    EXPECT_DOUBLE_EQ(atlas->getRho(), 0.3);
    EXPECT_DOUBLE_EQ(atlas->getEpsilon(), 0.05);
    PlanningContext fileOnly(pb, "rrtconnect:atlas");
    EXPECT_DOUBLE_EQ(fileOnly.setup()->getStateSpace()->as<ompl::base::AtlasStateSpace>()->getEpsilon(), 0.2);
    EXPECT_NE(errorOf(pb, "rrtconnect:atlas", {{"no_such_param", "1"}}).find("unknown parameter"), std::string::npos);
    EXPECT_NE(errorOf(pb, "rrtconnect:pointwise", {{"rho", "0.2"}}).find("atlas"), std::string::npos);
}

TEST(OmplPlanners, ParameterValuesOutOfRangeAreInputErrors)
{
    // found by the fuzzer (tests/python/test_fuzz_inputs.py): OMPL's own conversions accepted these silently
    const auto pb = test::loadPaperProblem("robot1_qs2_qg");
    EXPECT_NE(errorOf(pb, "rrtconnect:atlas", {{"range", "-1"}}).find("expected a number >= 0"), std::string::npos);
    EXPECT_NE(errorOf(pb, "rrt:atlas", {{"goal_bias", "2"}}).find("[0, 1]"), std::string::npos);
    EXPECT_NE(errorOf(pb, "rrtconnect:atlas", {{"intermediate_states", "maybe"}}).find("0 or 1"), std::string::npos);
    EXPECT_NE(errorOf(pb, "atlas-astar", {{"max_charts", "1e308"}}).find("max_charts"), std::string::npos);
    EXPECT_NE(errorOf(pb, "atlas-astar", {{"max_charts", "-5"}}).find("max_charts"), std::string::npos);
    EXPECT_NE(errorOf(pb, "atlas-astar", {{"smoothing", "nan"}}).find("smoothing"), std::string::npos);
    EXPECT_NE(errorOf(pb, "rrtconnect:atlas", {{"exploration", "-1"}}).find("exploration"), std::string::npos);
    EXPECT_NE(errorOf(pb, "rrtconnect:atlas", {{"max_charts_per_extension", "3.5"}}).find("max_charts_per_extension"),
              std::string::npos);
    EXPECT_NE(errorOf(pb, "rrtconnect:atlas", {{"motion_resolution", "1e-320"}}).find("motion_resolution"),
              std::string::npos);
    EXPECT_NE(errorOf(pb, "rrtconnect:atlas", {{"position_bound", "-1"}}).find("position_bound"), std::string::npos);
    EXPECT_NE(errorOf(pb, "rrtconnect:atlas", {{"rho", std::string("0.1\0x", 5)}}).find("expected a number"),
              std::string::npos);
    // in range: accepted
    EXPECT_EQ(errorOf(pb, "rrtconnect:atlas", {{"range", "0.3"}, {"intermediate_states", "true"}}), "");
    EXPECT_EQ(errorOf(pb, "atlas-astar", {{"max_charts", "50"}, {"smoothing", "0"}}), "");
}

TEST(OmplPlanners, ChartLimitGivesTimeoutAndALargerLimitSolves)
{
    // max_charts reaches the continuation planner through the context: a tiny limit stops it (Timeout, no path),
    // the default one solves; a planner that never solves, or ignores max_charts, fails one of the two
    const auto pb = test::loadPaperProblem("robot1_qs2_qg");
    const auto small = plan(pb, "atlas-astar", 60, {{"max_charts", "5"}});
    EXPECT_EQ(small.status, "Timeout") << small.message;
    EXPECT_FALSE(small.solved);
    EXPECT_TRUE(small.path.empty());
    EXPECT_LE(small.charts, 5u) << small.message;
    EXPECT_NE(small.message.find("max_charts = 5"), std::string::npos) << small.message;
    const auto large = plan(pb, "atlas-astar", 60, {{"max_charts", "200000"}});
    EXPECT_TRUE(large.solved && large.verified) << large.status << ": " << large.message;
    EXPECT_GT(large.charts, 5u);
}

TEST(QueryValidation, BadInputIsAnInputErrorNamingTheProblem)
{
    const auto pb = test::loadPaperProblem("robot1_qs_qg");
    EXPECT_NE(errorOf(pb, "nosuchplanner:atlas").find("unknown planner"), std::string::npos);
    EXPECT_NE(errorOf(pb, "rrt:nosuchspace").find("unknown space"), std::string::npos);
    EXPECT_NE(errorOf(pb, "atlas-astar:projected").find("atlas space only"), std::string::npos);

    Problem bad = pb;
    bad.start = 0.5 * (pb.start + pb.goal);  // on the straight segment: infeasible
    const std::string e = errorOf(bad, "rrtconnect:atlas");
    EXPECT_NE(e.find("start"), std::string::npos) << e;
    EXPECT_NE(e.find("fmin"), std::string::npos) << e;

    Problem same = pb;
    same.goal = pb.start;
    EXPECT_NE(errorOf(same, "atlas-astar").find("same pose"), std::string::npos);

    Problem offSlice = pb;
    offSlice.goal[2] += 10;  // z is fixed by the slice
    EXPECT_NE(errorOf(offSlice, "atlas-astar").find("not on the slice"), std::string::npos);

    auto sphere = test::loadPaperProblem("robot2_q2_q3");
    sphere.start[0] += 5;  // off the sphere
    EXPECT_NE(errorOf(sphere, "atlas-gbf").find("not on the sphere"), std::string::npos);
}

TEST(RememberingCost, GivesTheTaskCostToTheLastBitAndFindsPointsAgain)
{
    using cablenav::model::CostType;
    using cablenav::model::Orientation;
    const cablenav::model::SphereTask sphere{cablenav::Vec3(10, -20, 300), 350, true};
    struct Case
    {
        cablenav::manifold::MotionMap motion;
        cablenav::model::PoseCost cost;
    };
    std::vector<Case> cases;
    for (Orientation o : {Orientation::TiltTorsion, Orientation::ZYZ})
    {
        cases.push_back({cablenav::manifold::MotionMap::sphere(sphere, o), {CostType::SO3, o, 1.0}});
        cases.push_back({cablenav::manifold::MotionMap::free(100.0), {CostType::SO3, o, 100.0}});
    }
    cases.push_back({cablenav::manifold::MotionMap::free(100.0), {CostType::Euclidean, Orientation::TiltTorsion, 100.0}});
    cases.push_back({cablenav::manifold::MotionMap::sphere(sphere), {CostType::GreatCircle, Orientation::TiltTorsion, 1.0,
                                                                     sphere}});
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-3.5, 3.5);
    for (std::size_t c = 0; c < cases.size(); ++c)
    {
        const auto &motion = cases[c].motion;
        const auto &cost = cases[c].cost;
        const unsigned int m = motion.dimension();
        auto point = [&] {
            Eigen::VectorXd x(m + 24);  // ambient points: the motion coordinates, then what the cost does not read
            for (Eigen::Index j = 0; j < x.size(); ++j)
                x[j] = u(rng);
            return x;
        };
        cablenav::problem::RememberingCost remembering(motion, cost);
        auto direct = [&](const Eigen::VectorXd &a, const Eigen::VectorXd &b) {
            return cost(motion.pose(a.head(m)), motion.pose(b.head(m)));
        };
        // the vertex keys' pattern: a centre and a goal, and many points p with cost(centre, p), cost(p, goal)
        const Eigen::VectorXd centre = point(), goal = point();
        std::vector<Eigen::VectorXd> seen{centre, goal};
        for (int k = 0; k < 50; ++k)
        {
            Eigen::VectorXd q = point();
            if (k % 10 == 9)
                q.head(m - 1) = centre.head(m - 1);  // agrees with the centre but in its last motion coordinate
            const Eigen::VectorXd &p = q;
            for (const auto &[a, b] : {std::pair{&centre, &p}, std::pair{&p, &goal}})
            {
                const double want = direct(*a, *b), got = remembering(*a, *b);
                EXPECT_EQ(std::memcmp(&want, &got, sizeof(double)), 0) << c << " " << k << ": " << want << " " << got;
            }
            seen.push_back(p);
        }
        EXPECT_EQ(remembering.computed(), 52u) << c;  // the centre and the goal once, each p once
        // points seen long ago, in any order: still the same values
        std::uniform_int_distribution<std::size_t> pick(0, seen.size() - 1);
        for (int k = 0; k < 200; ++k)
        {
            const auto &a = seen[pick(rng)], &b = seen[pick(rng)];
            const double want = direct(a, b), got = remembering(a, b);
            EXPECT_EQ(std::memcmp(&want, &got, sizeof(double)), 0) << c << " revisit " << k;
        }
    }
}
