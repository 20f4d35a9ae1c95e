/// \file
/// cablenav._core.run_benchmark: the C++ benchmark runner (problem/Benchmark.h) for `cablenav bench`.

#include "bindings.h"

#include "cablenav/problem/Benchmark.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace cablenav::python
{
    void bind_benchmark(nb::module_ &m)
    {
        m.def(
            "run_benchmark",
            [](const std::string &config, const std::string &output, double timeLimit, int runCount,
               const std::function<void(const std::string &)> &progress, std::optional<bool> precheck) {
                const problem::Problem pb = problem::loadBenchmarkConfig(config);
                problem::BenchmarkRequest req = problem::benchmarkRequest(pb);
                if (!output.empty())
                    req.output = output;
                if (timeLimit > 0)
                    req.timeLimit = timeLimit;
                if (runCount > 0)
                    req.runCount = static_cast<unsigned int>(runCount);
                if (precheck)
                    req.precheck = precheck;
                // planning runs in OMPL's benchmark threads: release the GIL, take it back for each progress line
                nb::gil_scoped_release release;
                return problem::runBenchmark(pb, req, [&](const std::string &line) {
                    nb::gil_scoped_acquire acquire;
                    if (progress)
                        progress(line);
                });
            },
            "config"_a, "output"_a = "", "time_limit"_a = 0.0, "run_count"_a = 0, "progress"_a = nb::none(),
            "precheck"_a = nb::none(),
            "Run the benchmark of a configuration file ([benchmark], [planner] sections); one OMPL log per space.\n"
            "output / time_limit / run_count override the file's values when given; precheck (None: the file's\n"
            "[space] precheck, else off) tries the det J sign certificate before each run. Returns the log files.");
        m.def("version", &problem::version, "cablenav's version (C++ library).");
    }
}  // namespace cablenav::python
