#pragma once

#include <exception>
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
        /// s a run may go on past timeLimit before the watchdog abandons it (benchmark.overrun_limit; 0: never).
        /// Some of OMPL's planners do not return when their time is up (BIT*'s informed sampler once ran 13 minutes
        /// past a 20 s limit): such a run is recorded as a failed run with planner status "Overrun", the log is
        /// saved and the process ends with exit status runOverrunExitStatus; --resume goes on with the next run.
        double overrunLimit = 120.0;
    };

    /// \brief The exit status of a process whose benchmark run overran (BenchmarkRequest::overrunLimit).
    constexpr int runOverrunExitStatus = 3;

    /// \brief Read the [benchmark] and [planner] sections of a configuration loaded with loadBenchmarkConfig.
    BenchmarkRequest benchmarkRequest(const Problem &config);

    /// \brief Run the benchmark: one ompl::tools::Benchmark per space, every planner of that space in it, and one
    /// OMPL log per space, "<output>/<problem>_<space>.log". Every run gets the properties
    ///   verified BOOLEAN, min margin REAL, violations INTEGER, pose path length REAL, charts INTEGER,
    ///   planner status STRING ("Infeasible" for a proof, by exhaustion or by the det J certificate),
    ///   det J certificate BOOLEAN (the run was answered by the certificate, without search),
    ///   overrun BOOLEAN (1 only for a run the watchdog abandoned: see BenchmarkRequest::overrunLimit)
    /// (the verifier's view of the raw path, the problem's cost metric); the log's version line names OMPL 1.5.2 and
    /// cablenav; the experiment parameter "precheck" says whether the certificate was tried. \p progress gets one
    /// line per run. Returns the log files written.
    ///
    /// Nothing finished is lost: the log of a space is rewritten (atomically) after every run, so that a crash or
    /// a kill leaves every finished run on disk. With \p resume, the runs a log already holds (per planner) are not
    /// run again: only the missing ones are, and their runs are merged into that log. SIGINT (Ctrl-C) while it runs
    /// lets the current run finish, saves the logs and throws BenchmarkInterrupted (a second Ctrl-C ends the
    /// process at once, the logs holding every run finished before). Every planner and parameter is checked (as
    /// checkBenchmark) before the first run. A run still inside the planner overrunLimit s after its time limit is
    /// written to the log as a failed run (time = the seconds it had run, solved 0, planner status "Overrun",
    /// overrun 1) and the process ends at once with exit status runOverrunExitStatus (the planner's thread cannot
    /// be stopped), with a message on stderr; run again with \p resume to go on.
    std::vector<std::string> runBenchmark(const Problem &config, const BenchmarkRequest &request,
                                          const std::function<void(const std::string &)> &progress = {},
                                          bool resume = false);

    /// \brief Build every planner of the request on its space (no planning): throws InputError for a bad planner
    /// name or parameter, so that a benchmark fails before its first run rather than after hours.
    void checkBenchmark(const Problem &config, const BenchmarkRequest &request);

    /// \brief runBenchmark was interrupted (SIGINT): the logs hold every finished run.
    class BenchmarkInterrupted : public std::exception
    {
    public:
        BenchmarkInterrupted(std::vector<std::string> logs, std::size_t runs);
        const char *what() const noexcept override
        {
            return what_.c_str();
        }
        /// \brief The log files written (complete, or with the runs finished before the interruption).
        const std::vector<std::string> &logs() const
        {
            return logs_;
        }
        /// \brief Finished runs in the logs of this configuration.
        std::size_t runs() const
        {
            return runs_;
        }

    private:
        std::vector<std::string> logs_;
        std::size_t runs_;
        std::string what_;
    };

    /// \brief cablenav's version (CMake project version).
    const char *version();
}  // namespace cablenav::problem
