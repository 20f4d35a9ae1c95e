// Lazy confirmation for OMPL's planners (planning::LazyConfirmationPlanner): they search with the motion
// validator's screen, and the paths they return are made of motions that passed the whole check.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include "TestUtil.h"
#include "cablenav/Errors.h"
#include "cablenav/manifold/StagedMotionValidator.h"
#include "cablenav/planning/LazyConfirmationPlanner.h"
#include "cablenav/problem/Benchmark.h"
#include "cablenav/problem/Planning.h"

using namespace cablenav;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
    using Verdict = manifold::StagedMotionValidator::Verdict;

    /// the context's own staged validator, except that its screen lets motions through that the real screen
    /// rejects (so known to fail the whole check: screen false ⇒ whole check false) until \p refutations motions
    /// have been refuted; records every whole check it runs and every motion it let through
    class LeakyScreen : public manifold::StagedMotionValidator
    {
    public:
        LeakyScreen(const ob::SpaceInformationPtr &si, ob::MotionValidatorPtr real, std::size_t refutations)
          : manifold::StagedMotionValidator(si)
          , real_(std::move(real))
          , staged_(dynamic_cast<const manifold::StagedMotionValidator *>(real_.get()))
          , refutations_(refutations)
        {
        }
        bool screenMotion(const ob::State *a, const ob::State *b) const override
        {
            if (staged_->screenMotion(a, b))
                return true;
            if (refutedCount() >= refutations_ || !si_->isValid(b))
                return false;
            ++leaked;
            return true;
        }
        Verdict checkVerdict(const ob::State *a, const ob::State *b) const override
        {
            const Verdict v = staged_->checkVerdict(a, b);
            wholeChecks.push_back({values(a), values(b), v});
            return v;
        }
        bool midpoint(const ob::State *a, const ob::State *b, ob::State *mid) const override
        {
            return staged_->midpoint(a, b, mid);
        }
        bool checkMotion(const ob::State *a, const ob::State *b, std::pair<ob::State *, double> &last) const override
        {
            if (!screening())
                return real_->checkMotion(a, b, last);
            if (checkMotion(a, b))
                return true;
            if (last.first != nullptr)
                si_->copyState(last.first, a);
            last.second = 0;
            return false;
        }
        using manifold::StagedMotionValidator::checkMotion;

        std::vector<double> values(const ob::State *s) const
        {
            std::vector<double> v;
            si_->getStateSpace()->copyToReals(v, s);
            return v;
        }
        struct Check
        {
            std::vector<double> a, b;
            Verdict verdict;
        };
        mutable std::vector<Check> wholeChecks;
        mutable std::size_t leaked = 0;

    private:
        ob::MotionValidatorPtr real_;
        const manifold::StagedMotionValidator *staged_;
        std::size_t refutations_;
    };

    std::shared_ptr<planning::LazyConfirmationPlanner> lazyPlanner(const problem::PlanningContext &ctx)
    {
        return std::dynamic_pointer_cast<planning::LazyConfirmationPlanner>(ctx.setup()->getPlanner());
    }
}  // namespace

TEST(OmplLazyConfirmation, PathsAreMadeOfWholeCheckedMotionsWhateverTheScreenLetsThrough)
{
    // the screen lets every motion to a valid state through until 3 motions have been refuted: the planner's
    // first paths are made of such motions; the whole check on the returned path's motions refutes one, the
    // planner searches again, and the path finally returned is made of motions that passed the whole check
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    const auto pb = test::loadPaperProblem("robot1_qs_qg");
    for (const std::string spec : {"rrtconnect:pointwise", "rrtconnect:atlas", "rrt:projected", "kpiece1:pointwise"})
    {
        problem::seedRandom(7);
        problem::PlanningContext ctx(pb, spec, {{"precheck", "false"}});
        const auto lazy = lazyPlanner(ctx);
        ASSERT_NE(lazy, nullptr) << spec << ": lazy confirmation is the default";
        const auto si = ctx.spaceInformation();
        const auto real = si->getMotionValidator();
        const auto *staged = dynamic_cast<const manifold::StagedMotionValidator *>(real.get());
        ASSERT_NE(staged, nullptr);
        auto leaky = std::make_shared<LeakyScreen>(si, real, 3);
        si->setMotionValidator(leaky);

        const problem::PlanResult r = problem::solve(ctx, test::searchLimitFactor * 120.0);
        EXPECT_TRUE(r.solved) << spec << ": " << r.status;
        EXPECT_TRUE(r.verified) << spec;
        EXPECT_GT(leaky->leaked, 0u) << spec << ": the screen let no invalid motion through; the test is void";
        EXPECT_GE(lazy->motionsRefuted(), 3u) << spec << ": no path with a let-through motion was refuted";
        // each refuted path led to a new search, not to a returned path
        EXPECT_EQ(lazy->searches(), lazy->motionsRefuted() + 1) << spec;
        EXPECT_FALSE(staged->screening()) << spec << ": screening must be off after solve()";
        EXPECT_FALSE(leaky->screening()) << spec << ": screening must be off after solve()";
        if (!r.solved)
            continue;
        const auto pdef = ctx.setup()->getProblemDefinition();
        EXPECT_EQ(pdef->getSolutionCount(), 1u) << spec;
        const auto &path = *pdef->getSolutionPath()->as<og::PathGeometric>();
        ASSERT_GE(path.getStateCount(), 2u);
        for (std::size_t k = 0; k + 1 < path.getStateCount(); ++k)
        {
            const ob::State *a = path.getState(k), *b = path.getState(k + 1);
            // checked again by the context's own validator (whole check), and whole-checked by the planner
            EXPECT_EQ(staged->checkVerdict(a, b), Verdict::Valid)
                << spec << ": motion " << k << " of the returned path fails the whole check";
            EXPECT_TRUE(staged->screenMotion(a, b)) << spec << ": motion " << k << " was let through";
            const auto va = leaky->values(a), vb = leaky->values(b);
            bool confirmed = false;
            for (const auto &c : leaky->wholeChecks)
                confirmed = confirmed || (c.a == va && c.b == vb && c.verdict == Verdict::Valid);
            EXPECT_TRUE(confirmed) << spec << ": motion " << k << " of the returned path was never whole-checked";
        }
        // a refuted motion failed its whole check (an Undecided one: as a piece too)
        std::size_t failed = 0;
        for (const auto &c : leaky->wholeChecks)
            failed += c.verdict != Verdict::Valid;
        EXPECT_GE(failed, lazy->motionsRefuted()) << spec;
        EXPECT_EQ(leaky->wholeChecks.size(), lazy->motionConfirmations()) << spec;
        RecordProperty(spec + "_refuted", std::to_string(lazy->motionsRefuted()));
        RecordProperty(spec + "_whole_checks", std::to_string(lazy->motionConfirmations()));
    }
}

TEST(OmplLazyConfirmation, ARefutedMotionIsRejectedByTheScreenFromThenOn)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    problem::PlanningContext ctx(test::loadPaperProblem("robot1_qs_qg"), "rrtconnect:pointwise",
                                 {{"precheck", "false"}});
    const auto si = ctx.spaceInformation();
    auto *staged = dynamic_cast<manifold::StagedMotionValidator *>(si->getMotionValidator().get());
    ASSERT_NE(staged, nullptr);
    const auto pdef = ctx.setup()->getProblemDefinition();
    const ob::State *s = pdef->getStartState(0);
    ob::State *m = si->allocState();
    si->getStateSpace()->interpolate(s, pdef->getGoal()->as<ob::GoalStates>()->getState(0), 0.01, m);
    ASSERT_TRUE(staged->screenMotion(s, m));
    staged->refute(s, m);
    EXPECT_TRUE(staged->checkMotion(s, m)) << "screening off: the whole check answers";
    {
        manifold::ScreeningScope on(*staged);
        EXPECT_FALSE(staged->checkMotion(s, m));
        EXPECT_FALSE(staged->checkMotion(m, s)) << "a refuted motion, walked the other way";
        std::pair<ob::State *, double> last(si->allocState(), -1.0);
        EXPECT_FALSE(staged->checkMotion(s, m, last));
        EXPECT_EQ(last.second, 0);
        EXPECT_TRUE(si->equalStates(last.first, s));
        si->freeState(last.first);
    }
    EXPECT_FALSE(staged->screening());
    // clear() forgets the refuted motions (every benchmark run starts afresh)
    ctx.setup()->getPlanner()->clear();
    EXPECT_EQ(staged->refutedCount(), 0u);
    si->freeState(m);
}

TEST(OmplLazyConfirmation, TheNoPathQueryAtACoarseResolutionGivesNoPath)
{
    // robot1_nopath has no path (det J has opposite signs at start and goal). At motion_resolution = 0.5 the
    // screen alone jumps the singularity band (README: with the samples alone both RRTConnects returned paths the
    // certifier refutes): every path the planner finds is refuted by the whole check and searched again; after
    // 3 refutations the termination condition ends the run with no path. Bounded by refutations, not by time
    // (the timer is a safety net only).
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    const auto pb = test::loadPaperProblem("robot1_nopath");
    for (const std::string spec : {"rrtconnect:pointwise", "rrtconnect:atlas", "kpiece1:pointwise"})
    {
        problem::seedRandom(3);
        problem::PlanningContext ctx(pb, spec, {{"precheck", "false"}, {"motion_resolution", "0.5"}});
        const auto lazy = lazyPlanner(ctx);
        ASSERT_NE(lazy, nullptr);
        const auto ptc = ob::plannerOrTerminationCondition(
            ob::PlannerTerminationCondition([&] { return lazy->motionsRefuted() >= 3; }),
            ob::timedPlannerTerminationCondition(test::searchLimitFactor * 300.0));
        const ob::PlannerStatus status = ctx.setup()->solve(ptc);
        EXPECT_EQ(status, ob::PlannerStatus::TIMEOUT) << spec << ": " << status.asString();
        EXPECT_EQ(ctx.setup()->getProblemDefinition()->getSolutionCount(), 0u) << spec << ": a path was returned";
        EXPECT_GE(lazy->motionsRefuted(), 3u) << spec << ": the screen let no crossing through; the test is void";
        EXPECT_EQ(lazy->searches(), lazy->motionsRefuted()) << spec << ": the last refutation ends the run";
    }
}

TEST(OmplLazyConfirmation, TheParameterSwitchesItAndItIsForOmplPlannersOnly)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    const auto pb = test::loadPaperProblem("robot1_qs2_qg");
    for (const std::string spec : {"rrtconnect:atlas", "bitstar:projected", "prm:tangent-bundle", "rrt:pointwise"})
    {
        problem::PlanningContext on(pb, spec);
        EXPECT_TRUE(on.lazyConfirmation()) << spec;
        const auto lazy = lazyPlanner(on);
        ASSERT_NE(lazy, nullptr) << spec;
        // the wrapper is the planner for OMPL's benchmark: same name, parameters, progress properties
        EXPECT_EQ(lazy->getName(), spec);
        EXPECT_EQ(lazy->params().getParams().size(), lazy->inner()->params().getParams().size()) << spec;
        EXPECT_EQ(lazy->getPlannerProgressProperties().size(), lazy->inner()->getPlannerProgressProperties().size())
            << spec;
        problem::PlanningContext off(pb, spec, {{"lazy_confirmation", "false"}});
        EXPECT_FALSE(off.lazyConfirmation()) << spec;
        EXPECT_EQ(lazyPlanner(off), nullptr) << spec;
        problem::PlanningContext qualified(pb, spec, {{"space.lazy_confirmation", "0"}});
        EXPECT_EQ(lazyPlanner(qualified), nullptr) << spec;
    }
    // the naive baseline keeps OMPL's discrete checks; the continuation planner has its own parameter
    EXPECT_EQ(lazyPlanner(problem::PlanningContext(pb, "rrtconnect:pointwise-naive")), nullptr);
    EXPECT_THROW(problem::PlanningContext(pb, "rrtconnect:pointwise-naive", {{"lazy_confirmation", "true"}}),
                 InputError);
    EXPECT_THROW(problem::PlanningContext(pb, "atlas-astar", {{"space.lazy_confirmation", "true"}}), InputError);
    problem::PlanningContext astar(pb, "atlas-astar", {{"lazy_confirmation", "false"}});  // continuation's
    EXPECT_FALSE(astar.lazyConfirmation());
    EXPECT_EQ(astar.parameters().text("continuation.lazy_confirmation"), "false");
    EXPECT_THROW(problem::PlanningContext(pb, "rrtconnect:atlas", {{"lazy_confirmation", "maybe"}}), InputError);
}

TEST(OmplLazyConfirmation, TheBenchmarkRecordsTheConfirmationsOfVerifiedRuns)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    problem::seedRandom(5);
    auto pb = test::loadPaperProblem("robot1_qs2_qg");
    problem::BenchmarkRequest req;
    req.timeLimit = test::searchLimitFactor * 3;
    req.runCount = 2;
    req.planners = {"rrtconnect:pointwise", "bitstar:pointwise"};
    req.output = ::testing::TempDir() + "/cablenav_lazy_bench";
    std::vector<std::string> lines;
    const auto logs = problem::runBenchmark(pb, req, [&](const std::string &l) { lines.push_back(l); });
    ASSERT_EQ(lines.size(), 4u);
    for (const auto &l : lines)
    {
        if (l.find("rrtconnect") != std::string::npos)
        {
            EXPECT_NE(l.find("Exact solution, verified"), std::string::npos) << l;
        }
        EXPECT_EQ(l.find("REJECTED"), std::string::npos) << l;
        if (l.find("Exact solution") != std::string::npos)
        {
            EXPECT_NE(l.find("path motions whole-checked"), std::string::npos) << l;
        }
    }
    std::ifstream in(logs.at(0));
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("motion confirmations INTEGER"), std::string::npos);
    EXPECT_NE(text.str().find("motions refuted INTEGER"), std::string::npos);
}

