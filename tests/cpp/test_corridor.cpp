// The widest corridor (issue 9.5): a bounded bisection on Robot 1 whose bracket is ordered and whose ends are
// re-checked by independent searches; the det J short cut; a timeout that is neither bound; bad options.
#include <cmath>

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "TestUtil.h"
#include "cablenav/Errors.h"
#include "cablenav/model/Feasibility.h"
#include "cablenav/problem/Corridor.h"
#include "cablenav/problem/Planning.h"

using namespace cablenav;
using namespace cablenav::problem;

namespace
{
    PlanResult planAt(Problem pb, double clearance)
    {
        pb.clearanceTension = clearance;
        PlanningContext ctx(pb, "atlas-astar", {{"precheck", "false"}});
        return solve(ctx, 60.0);
    }
}  // namespace

TEST(Corridor, BoundedBisectionOnRobot1GivesAnOrderedBracketWhoseEndsHold)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    const auto pb = test::loadPaperProblem("robot1_qs_qg");
    CorridorOptions o;
    o.maxSearches = 2;  // the problem's clearance (a path), then the middle of the bracket (no path)
    o.tolerance = 1e-3;
    const auto r = widestCorridor(pb, o);
    ASSERT_EQ(r.searches.size(), 2u) << r.stopReason;
    ASSERT_FALSE(std::isnan(r.clearanceWithPath)) << r.stopReason;
    ASSERT_FALSE(std::isnan(r.clearanceWithoutPath));
    EXPECT_LT(r.clearanceWithPath, r.clearanceWithoutPath);
    EXPECT_EQ(r.searches[0].outcome, "path");
    EXPECT_EQ(r.searches[1].outcome, "no path");
    EXPECT_EQ(r.withoutProof, "exhaustion");
    EXPECT_NE(r.stopReason.find("search limit"), std::string::npos) << r.stopReason;
    // the reference implementation: connected at 0.001 N, disconnected at 0.005 N; the bracket contains c*
    EXPECT_LE(r.clearanceWithPath, 0.004);
    EXPECT_GE(r.clearanceWithoutPath, 0.004);
    // the path at the lower end: verified, its tension margins above the clearance it was planned with
    ASSERT_FALSE(r.path.empty());
    EXPECT_TRUE(r.verification.feasible);
    EXPECT_GE(r.verification.check.minTensionMargin, r.clearanceWithPath * (1 - 1e-5));
    // independent searches: the lower end plans, the upper end is Infeasible
    const auto lo = planAt(pb, r.clearanceWithPath);
    EXPECT_TRUE(lo.solved && lo.verified) << lo.status;
    const auto hi = planAt(pb, r.clearanceWithoutPath);
    EXPECT_EQ(hi.status, "Infeasible") << hi.message;
    EXPECT_FALSE(r.atlasReused);
}

TEST(Corridor, TheDetJCertificateClosesTheBracketAtZero)
{
    const auto r = widestCorridor(test::loadPaperProblem("robot1_nopath"));
    EXPECT_TRUE(r.searches.empty());
    EXPECT_TRUE(std::isnan(r.clearanceWithPath));
    EXPECT_EQ(r.clearanceWithoutPath, 0.0);
    EXPECT_NE(r.withoutReason.find("opposite signs"), std::string::npos) << r.withoutReason;
    EXPECT_EQ(r.withoutProof, "det J certificate");
    EXPECT_EQ(r.detJStart.sign, -r.detJGoal.sign);
}

TEST(Corridor, ATimeoutIsNeitherBound)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    const auto pb = test::loadPaperProblem("robot1_qs_qg");
    CorridorOptions o;
    o.params = {{"max_charts", "50"}};  // a chart limit ends the search undecided, as a TIMEOUT does
    const auto r = widestCorridor(pb, o);
    ASSERT_EQ(r.searches.size(), 1u);
    EXPECT_EQ(r.searches[0].outcome, "undecided");
    EXPECT_TRUE(std::isnan(r.clearanceWithPath));
    EXPECT_NE(r.stopReason.find("undecided"), std::string::npos) << r.stopReason;
    // the upper end is only the start's / goal's own tension margin, never the timed-out clearance
    model::HexapodData d;
    model::computeFeasibility(*pb.model, pb.start, d);
    EXPECT_LE(r.clearanceWithoutPath, d.margins.tail<12>().minCoeff());
    EXPECT_GT(r.clearanceWithoutPath, r.searches[0].clearance);
    EXPECT_NE(r.withoutReason.find("start and goal"), std::string::npos) << r.withoutReason;
    EXPECT_EQ(r.withoutProof, "endpoint margin");
}

TEST(Corridor, BadOptionsAreInputErrors)
{
    const auto pb = test::loadPaperProblem("robot1_qs_qg");
    CorridorOptions o;
    o.planner = "rrtconnect:atlas";  // not a complete search: cannot prove the upper end
    EXPECT_THROW(widestCorridor(pb, o), InputError);
    o = CorridorOptions();
    o.tolerance = 0;
    EXPECT_THROW(widestCorridor(pb, o), InputError);
    o = CorridorOptions();
    o.maxSearches = 0;
    EXPECT_THROW(widestCorridor(pb, o), InputError);
    o = CorridorOptions();
    o.params = {{"nonsense", "1"}};
    EXPECT_THROW(widestCorridor(test::loadPaperProblem("robot1_nopath"), o), InputError);  // before the short cut
}
