// libompl keeps its own Eigen: no Eigen template instance of cablenav's static libraries is exported from a
// cablenav binary (libompl, built against Eigen 3.3, would bind to our Eigen 3.4 instances of another layout: the
// crash inside libompl during bitstar:atlas benchmark runs, an invalid free under AddressSanitizer).
#include <dlfcn.h>

#include <string>

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "TestUtil.h"
#include "cablenav/problem/Planning.h"

using namespace cablenav;

TEST(LibraryBoundary, LibomplBindsToItsOwnEigenInstances)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    // links the continuation planner and the constraint code, which instantiate the same decompositions
    const auto pb = test::loadPaperProblem("robot1_qs2_qg");
    problem::PlanningContext ctx(pb, "atlas-gbf");
    for (const char *symbol : {"_ZN5Eigen12PartialPivLUINS_6MatrixIdLin1ELin1ELi0ELin1ELin1EEEE7computeEv",
                               "_ZN5Eigen19ColPivHouseholderQRINS_6MatrixIdLin1ELin1ELi0ELin1ELin1EEEE14computeInPlaceEv"})
    {
        void *address = dlsym(RTLD_DEFAULT, symbol);
        if (address == nullptr)
            continue;  // nobody exports it
        Dl_info info{};
        ASSERT_NE(dladdr(address, &info), 0);
        EXPECT_NE(std::string(info.dli_fname).find("libompl"), std::string::npos)
            << symbol << " resolves to " << info.dli_fname << ", not libompl";
    }
}

TEST(LibraryBoundary, BitstarOnTheAtlasSurvivesConsecutiveRuns)
{
    // BIT*'s setup builds libompl's ProlateHyperspheroid (PartialPivLU<MatrixXd>): under the sanitizers this
    // reported an invalid free at the first setup before the fix; a reused context runs it again and again
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    problem::seedRandom(5);
    const auto pb = test::loadPaperProblem("robot1_qs2_qg");
    problem::PlanningContext ctx(pb, "bitstar:atlas");
    for (int run = 0; run < 3; ++run)
    {
        ctx.setup()->getPlanner()->clear();
        const auto r = problem::solve(ctx, 0.3);
        EXPECT_TRUE(r.status == "Exact solution" || r.status == "Approximate solution" || r.status == "Timeout")
            << r.status;
        if (r.solved)
        {
            EXPECT_TRUE(r.verified) << r.verification.describeViolation();
        }
    }
}
