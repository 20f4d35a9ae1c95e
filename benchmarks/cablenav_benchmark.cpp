// cablenav_benchmark CONFIG.cfg [CONFIG.cfg ...] [--output DIR] [--time-limit S] [--run-count N] [--resume]
//                    [--precheck on|off] [--overrun-limit S]
// Runs the planners of each configuration's [planner] section on its problem with ompl::tools::Benchmark (one
// benchmark, and one OMPL log, per space) and prints one line per run. Bad input: one line on stderr, exit 2.
// Each log is rewritten after every run; --resume runs only what the logs lack; Ctrl-C saves and exits 130; a run
// that overruns its time limit by --overrun-limit s is recorded as "Overrun" and the process exits 3.
#include <cstdlib>
#include <optional>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include <ompl/util/Console.h>

#include "cablenav/Errors.h"
#include "cablenav/problem/Benchmark.h"

int main(int argc, char **argv)
{
    std::vector<std::string> configs;
    std::string output;
    bool resume = false;
    std::optional<bool> precheck;
    double timeLimit = 0, runCount = 0, overrunLimit = -1;
    for (int i = 1; i < argc; ++i)
    {
        const std::string a = argv[i];
        if (a == "--output" && i + 1 < argc)
            output = argv[++i];
        else if (a == "--resume")
            resume = true;
        else if (a == "--precheck" && i + 1 < argc && (std::string(argv[i + 1]) == "on" || std::string(argv[i + 1]) == "off"))
            precheck = std::string(argv[++i]) == "on";
        else if ((a == "--time-limit" || a == "--run-count" || a == "--overrun-limit") && i + 1 < argc)
        {
            const std::string v = argv[++i];
            char *end = nullptr;
            const double x = std::strtod(v.c_str(), &end);
            const bool count = a == "--run-count", overrun = a == "--overrun-limit";
            const bool inRange = overrun ? x >= 0 : x > 0;  // an overrun limit of 0 turns the watchdog off
            if (v.empty() || *end != '\0' || !inRange || x > 1e6 || (count && x != static_cast<long>(x)))
            {
                std::cerr << "cablenav_benchmark: error: " << a << ": expected "
                          << (overrun ? std::string("seconds in [0, 1e6] (0: no watchdog)")
                                      : std::string("a positive ") + (count ? "integer" : "number of seconds") +
                                            " (at most 1e6)")
                          << ", got \"" << v << "\"\n";
                return 2;
            }
            (count ? runCount : overrun ? overrunLimit : timeLimit) = x;
        }
        else if (a == "-h" || a == "--help")
        {
            std::cout << "usage: cablenav_benchmark CONFIG.cfg [CONFIG.cfg ...] [--output DIR] [--time-limit S]\n"
                         "                          [--run-count N] [--resume] [--precheck on|off]\n"
                         "                          [--overrun-limit S]\n"
                         "  CONFIG: a problem file (or a file with benchmark.problem = PATH) with a [benchmark]\n"
                         "  section (time_limit s, mem_limit MB, run_count, output) and a [planner] section listing\n"
                         "  planners (atlas-astar =, rrtconnect:atlas =, ...) and their parameters\n"
                         "  (rrtconnect:atlas.range = 0.5). Writes one OMPL log per space, rewritten after every\n"
                         "  run. --resume: keep the runs the logs hold, run only the missing ones. Ctrl-C: the\n"
                         "  current run finishes, the logs are saved, exit 130.\n"
                         "  --precheck on: the det J sign certificate before each run's search (default: the\n"
                         "  configuration's [space] precheck, else off: the search itself is timed).\n"
                         "  --overrun-limit S: a run still in its planner S s past its time limit (default: the\n"
                         "  configuration's overrun_limit, else 120; 0: never) is recorded as a failed run\n"
                         "  (planner status Overrun), the log is saved and the process exits 3; --resume goes on.\n";
            return 0;
        }
        else if (!a.empty() && a[0] == '-')
        {
            std::cerr << "cablenav_benchmark: error: unknown option " << a << " (expected --output DIR, --time-limit S, --run-count N, --resume, --precheck on|off or --overrun-limit S)\n";
            return 2;
        }
        else
            configs.push_back(a);
    }
    if (configs.empty())
    {
        std::cerr << "cablenav_benchmark: error: expected at least one CONFIG.cfg (see --help)\n";
        return 2;
    }
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    try
    {
        std::vector<std::pair<cablenav::problem::Problem, cablenav::problem::BenchmarkRequest>> jobs;
        for (const auto &c : configs)
        {
            auto pb = cablenav::problem::loadBenchmarkConfig(c);
            auto req = cablenav::problem::benchmarkRequest(pb);
            if (!output.empty())
                req.output = output;
            if (timeLimit > 0)
                req.timeLimit = timeLimit;
            if (runCount > 0)
                req.runCount = static_cast<unsigned int>(runCount);
            if (precheck)
                req.precheck = precheck;
            if (overrunLimit >= 0)
                req.overrunLimit = overrunLimit;
            jobs.emplace_back(std::move(pb), std::move(req));
        }
        for (const auto &[pb, req] : jobs)
            for (const auto &log : cablenav::problem::runBenchmark(
                     pb, req, [](const std::string &line) { std::cout << line << std::endl; }, resume))
                std::cout << "wrote " << log << std::endl;
    }
    catch (const cablenav::problem::BenchmarkInterrupted &e)
    {
        std::cerr << "cablenav_benchmark: " << e.what() << "\n";
        return 130;
    }
    catch (const cablenav::InputError &e)
    {
        std::cerr << "cablenav_benchmark: error: " << e.what() << "\n";
        return 2;
    }
    catch (const std::exception &e)
    {
        std::cerr << "cablenav_benchmark: error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
