/// \file
/// cablenav._core.run_benchmark: the C++ benchmark runner (problem/Benchmark.h) for `cablenav bench`;
/// read_benchmark_config: its configuration reader alone (every planner built, nothing run).

#include "bindings.h"

#include "cablenav/Errors.h"
#include "cablenav/problem/Benchmark.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace cablenav::python
{
    namespace
    {
        problem::BenchmarkRequest request(const problem::Problem &pb, const std::string &output, double timeLimit,
                                          int runCount, std::optional<double> overrunLimit)
        {
            problem::BenchmarkRequest req = problem::benchmarkRequest(pb);
            if (!output.empty())
                req.output = output;
            if (timeLimit > 1e6)
                throw InputError("--time-limit: expected at most 1e6 s");
            if (timeLimit > 0)
                req.timeLimit = timeLimit;
            if (runCount > 1000000)
                throw InputError("--run-count: expected at most 1e6");
            if (runCount > 0)
                req.runCount = static_cast<unsigned int>(runCount);
            if (overrunLimit)
            {
                if (!(*overrunLimit >= 0) || *overrunLimit > 1e6)
                    throw InputError("--overrun-limit: expected seconds in [0, 1e6] (0: no watchdog)");
                req.overrunLimit = *overrunLimit;
            }
            return req;
        }
    }  // namespace

    void bind_benchmark(nb::module_ &m)
    {
        // an interrupted benchmark (SIGINT) is Python's KeyboardInterrupt, its message naming the saved logs
        nb::register_exception_translator([](const std::exception_ptr &p, void *) {
            try
            {
                std::rethrow_exception(p);
            }
            catch (const problem::BenchmarkInterrupted &e)
            {
                PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
            }
        });
        m.def(
            "run_benchmark",
            [](const std::string &config, const std::string &output, double timeLimit, int runCount,
               const std::function<void(const std::string &)> &progress, bool resume, std::optional<bool> precheck,
               std::optional<double> overrunLimit) {
                const problem::Problem pb = problem::loadBenchmarkConfig(config);
                problem::BenchmarkRequest req = request(pb, output, timeLimit, runCount, overrunLimit);
                if (precheck)
                    req.precheck = precheck;
                // planning runs in OMPL's benchmark threads: release the GIL, take it back for each progress line
                nb::gil_scoped_release release;
                return problem::runBenchmark(
                    pb, req,
                    [&](const std::string &line) {
                        nb::gil_scoped_acquire acquire;
                        if (progress)
                            progress(line);
                    },
                    resume);
            },
            "config"_a, "output"_a = "", "time_limit"_a = 0.0, "run_count"_a = 0, "progress"_a = nb::none(),
            "resume"_a = false, "precheck"_a = nb::none(), "overrun_limit"_a = nb::none(),
            "Run the benchmark of a configuration file ([benchmark], [planner] sections); one OMPL log per space,\n"
            "rewritten after every run. output / time_limit / run_count override the file's values when given.\n"
            "resume: run only the runs the existing logs lack. SIGINT: the logs are saved, KeyboardInterrupt is\n"
            "raised. precheck (None: the file's [space] precheck, else off) tries the det J sign certificate before\n"
            "each run. overrun_limit (None: the file's benchmark.overrun_limit, default 120 s; 0: none): a run still\n"
            "in its planner that long past its time limit is recorded as an \"Overrun\" failure and the process\n"
            "ends with exit status 3 (resume goes on). Returns the log files.");
        m.def(
            "read_benchmark_config",
            [](const std::string &config) {
                const problem::Problem pb = problem::loadBenchmarkConfig(config);
                const problem::BenchmarkRequest req = problem::benchmarkRequest(pb);
                problem::checkBenchmark(pb, req);
                nb::dict d;
                d["problem"] = pb.name;
                d["time_limit"] = req.timeLimit;
                d["mem_limit"] = req.memLimit;
                d["run_count"] = req.runCount;
                d["overrun_limit"] = req.overrunLimit;
                d["output"] = req.output;
                d["planners"] = req.planners;
                return d;
            },
            "config"_a,
            "Read a benchmark configuration and build every planner it lists (nothing runs): a dict of problem,\n"
            "time_limit, mem_limit, run_count, output, planners; bad input raises InputError.");
        m.def("version", &problem::version, "cablenav's version (C++ library).");
    }
}  // namespace cablenav::python
