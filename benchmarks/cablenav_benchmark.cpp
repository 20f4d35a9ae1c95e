// cablenav_benchmark CONFIG.cfg [CONFIG.cfg ...] [--output DIR] [--precheck on|off]
// Runs the planners of each configuration's [planner] section on its problem with ompl::tools::Benchmark (one
// benchmark, and one OMPL log, per space) and prints one line per run. Bad input: one line on stderr, exit 2.
#include <cstring>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <ompl/util/Console.h>

#include "cablenav/Errors.h"
#include "cablenav/problem/Benchmark.h"

int main(int argc, char **argv)
{
    std::vector<std::string> configs;
    std::string output;
    std::optional<bool> precheck;
    for (int i = 1; i < argc; ++i)
    {
        const std::string a = argv[i];
        if (a == "--output" && i + 1 < argc)
            output = argv[++i];
        else if (a == "--precheck" && i + 1 < argc && (std::string(argv[i + 1]) == "on" || std::string(argv[i + 1]) == "off"))
            precheck = std::string(argv[++i]) == "on";
        else if (a == "-h" || a == "--help")
        {
            std::cout << "usage: cablenav_benchmark CONFIG.cfg [CONFIG.cfg ...] [--output DIR] [--precheck on|off]\n"
                         "  CONFIG: a problem file (or a file with benchmark.problem = PATH) with a [benchmark]\n"
                         "  section (time_limit s, mem_limit MB, run_count, output) and a [planner] section listing\n"
                         "  planners (atlas-astar =, rrtconnect:atlas =, ...) and their parameters\n"
                         "  (rrtconnect:atlas.range = 0.5). Writes one OMPL log per space.\n"
                         "  --precheck on: the det J sign certificate before each run's search (default: the\n"
                         "  configuration's [space] precheck, else off: the search itself is timed).\n";
            return 0;
        }
        else if (!a.empty() && a[0] == '-')
        {
            std::cerr << "cablenav_benchmark: error: unknown option " << a << " (expected --output DIR, --precheck on|off)\n";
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
            if (precheck)
                req.precheck = precheck;
            jobs.emplace_back(std::move(pb), std::move(req));
        }
        for (const auto &[pb, req] : jobs)
            for (const auto &log : cablenav::problem::runBenchmark(pb, req, [](const std::string &line) {
                     std::cout << line << std::endl;
                 }))
                std::cout << "wrote " << log << std::endl;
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
