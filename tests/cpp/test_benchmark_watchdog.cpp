// The benchmark's watchdog for runs that overrun their time limit (problem/RunWatchdog.h), and the log record of
// an abandoned run (BenchmarkLog::addRun), which --resume counts as a finished run.
#include <atomic>
#include <chrono>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "cablenav/problem/BenchmarkLog.h"
#include "cablenav/problem/RunWatchdog.h"

using namespace cablenav::problem;

namespace
{
    /// waits (up to 60 s, polling) for \p flag; a loaded machine may start the watchdog's thread late
    bool eventually(const std::atomic<int> &flag)
    {
        for (int k = 0; k < 6000 && flag.load() == 0; ++k)
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        return flag.load() != 0;
    }

    const char *const twoRunLog =
        "OMPL version 1.5.2+cablenav.0.1.0\n"
        "Experiment row [atlas]\n"
        "0 experiment properties\n"
        "Running on host\n"
        "Starting at 2026-12-18 08:00:00\n"
        "<<<|\n"
        "|>>>\n"
        "0 is the random seed\n"
        "20 seconds per run\n"
        "8192 MB per run\n"
        "10 runs per planner\n"
        "0.5 seconds spent to collect the data\n"
        "0 enum types\n"
        "1 planners\n"
        "geometric_bitstar:atlas\n"
        "0 common properties\n"
        "3 properties for each run\n"
        "planner status STRING\n"
        "solved BOOLEAN\n"
        "time REAL\n"
        "2 runs\n"
        "Exact solution; 1; 0.25; \n"
        "Timeout; 0; 20.01; \n"
        ".\n";
}  // namespace

TEST(RunWatchdog, FiresOnceWhenTheGuardedRunOverrunsAndSaysSoOnDisarm)
{
    std::atomic<int> fired{0};
    std::atomic<double> elapsed{0};
    RunWatchdog w([&](double s) {
        elapsed = s;
        ++fired;
    });
    w.arm(0.05);
    ASSERT_TRUE(eventually(fired));
    EXPECT_GE(elapsed.load(), 0.05);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    EXPECT_EQ(fired.load(), 1) << "one overrun, one call";
    EXPECT_FALSE(w.disarm()) << "disarm must report that the callback fired for this run";
}

TEST(RunWatchdog, StaysQuietForRunsThatEndInTimeAndWhenNotArmed)
{
    std::atomic<int> fired{0};
    {
        RunWatchdog w([&](double) { ++fired; });
        for (int run = 0; run < 50; ++run)
        {
            w.arm(30.0);
            EXPECT_TRUE(w.disarm());
        }
        w.arm(0.1);  // disarmed before its deadline (while the watchdog waits for it): the deadline passes in silence
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        EXPECT_TRUE(w.disarm());
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        w.arm(0.0);  // 0: no deadline
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        EXPECT_TRUE(w.disarm());
        // re-arming replaces the deadline: a short one, then a long one before it passes
        w.arm(0.02);
        w.arm(30.0);
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        EXPECT_TRUE(w.disarm());
        w.arm(30.0);  // destroyed while armed: the thread ends without firing
    }
    EXPECT_EQ(fired.load(), 0);
}

TEST(BenchmarkLogAddRun, AnAbandonedRunIsOneMoreRunOfItsPlannerWithTheOtherPropertiesEmpty)
{
    std::istringstream in(twoRunLog);
    BenchmarkLog log = BenchmarkLog::parse(in, "row_atlas.log");
    ASSERT_EQ(log.runCount("geometric_bitstar:atlas"), 2u);
    log.addRun("geometric_bitstar:atlas", {{"time REAL", "140.5"},
                                           {"solved BOOLEAN", "0"},
                                           {"planner status STRING", "Overrun"},
                                           {"overrun BOOLEAN", "1"}});
    log.addRun("geometric_rrt:atlas", {{"time REAL", "150"}, {"overrun BOOLEAN", "1"}});

    std::ostringstream out;
    log.write(out);
    std::istringstream again(out.str());
    const BenchmarkLog back = BenchmarkLog::parse(again, "row_atlas.log");
    EXPECT_EQ(back.runCount("geometric_bitstar:atlas"), 3u) << out.str();
    EXPECT_EQ(back.runCount("geometric_rrt:atlas"), 1u) << out.str();
    const auto &p = back.planners().front();
    ASSERT_EQ(p.name, "geometric_bitstar:atlas");
    const std::vector<std::string> expected = {"overrun BOOLEAN", "planner status STRING", "solved BOOLEAN",
                                               "time REAL"};
    EXPECT_EQ(p.properties, expected);
    ASSERT_EQ(p.runs.size(), 3u);
    EXPECT_EQ(p.runs[0], (std::vector<std::string>{"", "Exact solution", "1", "0.25"}));
    EXPECT_EQ(p.runs[2], (std::vector<std::string>{"1", "Overrun", "0", "140.5"}));
}
