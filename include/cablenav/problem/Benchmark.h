#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cablenav/problem/ProblemFile.h"

namespace cablenav::problem
{
    /// \brief What a benchmark configuration asks for (OMPL.app's [benchmark] section and a [planner] section).
    struct BenchmarkRequest
    {
        double timeLimit = 10.0;         ///< s per run (benchmark.time_limit)
        double memLimit = 4096.0;        ///< MB per run (benchmark.mem_limit)
        unsigned int runCount = 10;      ///< runs per planner (benchmark.run_count)
        std::string output;              ///< folder of the logs (benchmark.output, relative to the configuration)
        std::vector<std::string> planners;  ///< "planner:space" specs in the order of the [planner] section
        /// det J sign certificate before each run's search (PrecheckedPlanner): this value when set (e.g. by
        /// `cablenav bench --precheck`), else the configuration's [space] precheck, else off — a benchmark times
        /// the search itself unless asked otherwise
        std::optional<bool> precheck;
    };

    /// \brief Read the [benchmark] and [planner] sections of a configuration loaded with loadBenchmarkConfig.
    BenchmarkRequest benchmarkRequest(const Problem &config);

    /// \brief Run the benchmark: one ompl::tools::Benchmark per space, every planner of that space in it, and one
    /// OMPL log per space, "<output>/<problem>_<space>.log". Every run gets the properties
    ///   verified BOOLEAN, min margin REAL, violations INTEGER, pose path length REAL, charts INTEGER,
    ///   planner status STRING ("Infeasible" for a proof, by exhaustion or by the det J certificate),
    ///   det J certificate BOOLEAN (the run was answered by the certificate, without search)
    /// (the verifier's view of the raw path, the problem's cost metric); the log's version line names OMPL 1.5.2 and
    /// cablenav; the experiment parameter "precheck" says whether the certificate was tried. \p progress gets one line per run. Returns the log files written.
    std::vector<std::string> runBenchmark(const Problem &config, const BenchmarkRequest &request,
                                          const std::function<void(const std::string &)> &progress = {});

    /// \brief cablenav's version (CMake project version).
    const char *version();
}  // namespace cablenav::problem
