// Planning setups for OMPL's planners on the navigation manifold (atlas, projected, tangent bundle) and on the
// pose space (pointwise baselines); query validation; the verifier on the no-path query.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "TestUtil.h"
#include "cablenav/Errors.h"
#include "cablenav/problem/Planning.h"

using namespace cablenav;
using namespace cablenav::problem;

namespace
{
    PlanResult plan(const Problem &pb, const std::string &spec, double limit, const ParamMap &params = {})
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
        seedRandom(3);
        PlanningContext ctx(pb, spec, params);
        return solve(ctx, limit);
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
    const auto pb = test::loadPaperProblem("robot1_qs_qg");
    for (const char *spec : {"rrtconnect:pointwise", "rrtconnect:pointwise-naive"})
    {
        const auto r = plan(pb, spec, 10);
        RecordProperty(std::string(spec) + "_solved", r.solved ? "true" : "false");
        RecordProperty(std::string(spec) + "_verified", r.verified ? "true" : "false");
        if (r.solved)
        {
            // whatever it is, the verifier re-checks the same path from scratch and agrees
            const auto v = verifyPath(pb, r.path);
            EXPECT_EQ(v.feasible, r.verified);
        }
    }
}

TEST(OmplPlanners, NoPlannerOnAnySpaceReturnsAVerifiedPathAcrossTheSingularity)
{
    const auto pb = test::loadPaperProblem("robot1_nopath");
    for (const char *spec : {"rrtconnect:atlas", "rrtconnect:projected", "rrtconnect:tangent-bundle",
                             "rrtconnect:pointwise", "rrtconnect:pointwise-naive", "kpiece1:atlas", "rrt:atlas"})
    {
        // the search itself: the det J certificate would answer this query before any motion is checked
        const auto r = plan(pb, spec, 2.0, {{"precheck", "false"}});
        EXPECT_FALSE(r.certificate) << spec;
        EXPECT_FALSE(r.verified) << spec;
        if (std::string(spec).find("naive") == std::string::npos)
        {
            EXPECT_FALSE(r.solved) << spec << ": the pose-space motion validator must reject every crossing";
        }
    }
}

TEST(OmplPlanners, EveryPlannerNameBuildsAndRuns)
{
    const auto pb = test::loadPaperProblem("robot1_qs2_qg");
    for (const auto &name : plannerNames())
    {
        if (name.rfind("atlas-", 0) == 0)
            continue;
        for (const char *space : {":atlas", ":pointwise"})
        {
            const auto r = plan(pb, name + space, 0.2);
            // planners that do not check their motions through the motion validator (PDST propagates by
            // interpolation) can return paths the verifier rejects: then it must have found a violation
            if (r.solved && !r.verified)
            {
                EXPECT_GT(r.verification.check.violations, 0u) << name << space;
                RecordProperty(name + space, "solved, rejected by the verifier");
            }
        }
    }
}

TEST(OmplPlanners, ParametersFromFileAndCall)
{
    auto pb = test::loadPaperProblem("robot1_qs2_qg");
    pb.sections["space.rho"] = "0.3";
    pb.sections["planner.rrtconnect.range"] = "0.25";
    PlanningContext ctx(pb, "rrtconnect:atlas", {{"epsilon", "0.05"}});
    std::string v;
    EXPECT_TRUE(ctx.setup()->getPlanner()->params().getParam("range", v));
    EXPECT_EQ(std::stod(v), 0.25);
    EXPECT_NE(errorOf(pb, "rrtconnect:atlas", {{"no_such_param", "1"}}).find("unknown parameter"), std::string::npos);
    EXPECT_NE(errorOf(pb, "rrtconnect:pointwise", {{"rho", "0.2"}}).find("atlas"), std::string::npos);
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
