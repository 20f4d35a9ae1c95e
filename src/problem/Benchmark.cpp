#include "cablenav/problem/Benchmark.h"

#include <atomic>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/constraint/AtlasStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>

#include "cablenav/Errors.h"
#include "cablenav/planning/LazyConfirmationPlanner.h"
#include "cablenav/problem/BenchmarkLog.h"
#include "cablenav/problem/Planning.h"
#include "cablenav/problem/PlanningContext.h"
#include "cablenav/problem/PrecheckedPlanner.h"
#include "cablenav/problem/RunWatchdog.h"

#ifndef CABLENAV_VERSION
#define CABLENAV_VERSION "0.0.0"
#endif

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace cablenav::problem
{
    const char *version()
    {
        return CABLENAV_VERSION;
    }

    namespace
    {
        double number(const Problem &c, const std::string &key, double def, bool positive)
        {
            auto it = c.sections.find(key);
            if (it == c.sections.end())
                return def;
            const std::string &file = c.configFile.empty() ? c.file : c.configFile;
            const auto v = parseNumbers(it->second, file, key, {1})[0];
            if (positive && !(v > 0))
                throw ProblemFileError(file, key, "expected a positive number, got \"" + it->second + "\"");
            return v;
        }
    }  // namespace

    BenchmarkRequest benchmarkRequest(const Problem &c)
    {
        BenchmarkRequest r;
        const std::string &file = c.configFile.empty() ? c.file : c.configFile;
        r.timeLimit = number(c, "benchmark.time_limit", r.timeLimit, true);
        if (r.timeLimit > 1e6)  // OMPL turns it into a clock duration: keep it representable
            throw ProblemFileError(file, "benchmark.time_limit", "expected at most 1e6 s, got \"" +
                                                                     c.sections.at("benchmark.time_limit") + "\"");
        r.memLimit = number(c, "benchmark.mem_limit", r.memLimit, true);
        if (r.memLimit > 1e9)
            throw ProblemFileError(file, "benchmark.mem_limit", "expected at most 1e9 MB, got \"" +
                                                                    c.sections.at("benchmark.mem_limit") + "\"");
        const double runs = number(c, "benchmark.run_count", r.runCount, true);
        if (runs != std::floor(runs) || runs > 1e6)
            throw ProblemFileError(file, "benchmark.run_count", "expected a positive integer (at most 1e6)");
        r.runCount = static_cast<unsigned int>(runs);
        r.overrunLimit = number(c, "benchmark.overrun_limit", r.overrunLimit, false);
        if (!(r.overrunLimit >= 0) || r.overrunLimit > 1e6)
            throw ProblemFileError(file, "benchmark.overrun_limit",
                                   "expected seconds in [0, 1e6] (0: no watchdog), got \"" +
                                       c.sections.at("benchmark.overrun_limit") + "\"");
        auto out = c.sections.find("benchmark.output");
        if (out != c.sections.end())
        {
            r.output = out->second;
            // relative to the configuration file (the problem file when it is the configuration)
            const std::string &base = c.configFile.empty() ? c.file : c.configFile;
            if (!r.output.empty() && r.output.front() != '/')
            {
                const auto slash = base.find_last_of('/');
                if (slash != std::string::npos)
                    r.output = base.substr(0, slash + 1) + r.output;
            }
        }
        for (const auto &[k, v] : c.sectionList)
        {
            if (k.rfind("planner.", 0) != 0)
                continue;
            const std::string rest = k.substr(8);
            // "planner.rrtconnect:atlas = " lists a planner; "planner.rrtconnect:atlas.range = 0.5" sets a parameter
            std::string name;
            SpaceKind kind;
            try
            {
                PlanningContext::parseSpec(rest, name, kind);
            }
            catch (const InputError &e)
            {
                if (rest.find('.') != std::string::npos)
                    continue;  // a parameter of a listed planner
                throw ProblemFileError(file, k, e.what());
            }
            if (rest.find('.') != std::string::npos)
                continue;
            if (!v.empty())
                throw ProblemFileError(file, k, "a planner is listed with an empty value (\"" + rest +
                                                      " =\"); parameters are \"" + rest + ".NAME = VALUE\"");
            r.planners.push_back(rest);
        }
        if (r.planners.empty())
            throw ProblemFileError(c.configFile.empty() ? c.file : c.configFile, "planner", "no planners listed (expected a [planner] section with e.g. "
                                                      "\"atlas-astar =\" and \"rrtconnect:atlas =\")");
        return r;
    }

    BenchmarkInterrupted::BenchmarkInterrupted(std::vector<std::string> logs, std::size_t runs)
      : logs_(std::move(logs)), runs_(runs)
    {
        what_ = "interrupted: " + std::to_string(runs_) + " finished runs saved";
        for (std::size_t k = 0; k < logs_.size(); ++k)
            what_ += (k == 0 ? " in " : ", ") + logs_[k];
        what_ += "; run again with --resume to finish";
    }

    namespace
    {
        std::atomic<bool> interruptRequested{false};

        extern "C" void onInterrupt(int)
        {
            interruptRequested = true;  // SA_RESETHAND: a second Ctrl-C ends the process at once
        }

        /// SIGINT sets interruptRequested while a benchmark runs; the previous handler comes back afterwards
        class InterruptGuard
        {
        public:
            InterruptGuard()
            {
                interruptRequested = false;
                struct sigaction sa = {};
                sa.sa_handler = onInterrupt;
                sigemptyset(&sa.sa_mask);
                sa.sa_flags = SA_RESETHAND;
                installed_ = sigaction(SIGINT, &sa, &old_) == 0;
            }
            ~InterruptGuard()
            {
                if (installed_)
                    sigaction(SIGINT, &old_, nullptr);
            }
            InterruptGuard(const InterruptGuard &) = delete;
            InterruptGuard &operator=(const InterruptGuard &) = delete;

        private:
            struct sigaction old_ = {};
            bool installed_ = false;
        };

        /// thrown from the pre-run event to leave ompl::tools::Benchmark::benchmark (which catches runtime_error)
        struct StopBenchmark
        {
        };
    }  // namespace

    void checkBenchmark(const Problem &config, const BenchmarkRequest &request)
    {
        const std::string &file = config.configFile.empty() ? config.file : config.configFile;
        std::vector<std::pair<SpaceKind, std::unique_ptr<PlanningContext>>> contexts;
        for (const auto &spec : request.planners)
        {
            try
            {
                std::string name;
                SpaceKind kind;
                PlanningContext::parseSpec(spec, name, kind);
                auto it =
                    std::find_if(contexts.begin(), contexts.end(), [&](const auto &c) { return c.first == kind; });
                if (it == contexts.end())
                    contexts.emplace_back(kind, std::make_unique<PlanningContext>(config, spec));
                else
                    it->second->makePlanner(spec);
            }
            catch (const ProblemFileError &)
            {
                throw;
            }
            catch (const InputError &e)
            {
                // a planner or parameter error names the configuration and the planner's key
                const std::string what = e.what();
                if (what.rfind(config.file + ": ", 0) == 0)
                    throw;  // about the problem file (start, goal, ...): it names that file
                throw ProblemFileError(file, "planner." + spec, what);
            }
        }
    }

    std::vector<std::string> runBenchmark(const Problem &config, const BenchmarkRequest &request,
                                          const std::function<void(const std::string &)> &progress, bool resume)
    {
        // group the planners by space, in order of first appearance
        std::vector<std::pair<SpaceKind, std::vector<std::string>>> groups;
        for (const auto &spec : request.planners)
        {
            std::string name;
            SpaceKind kind;
            PlanningContext::parseSpec(spec, name, kind);
            auto it = std::find_if(groups.begin(), groups.end(), [&](const auto &g) { return g.first == kind; });
            if (it == groups.end())
                groups.push_back({kind, {spec}});
            else
                it->second.push_back(spec);
        }
        // every planner and parameter is checked before the first run
        checkBenchmark(config, request);
        const std::string outDir = request.output.empty() ? "." : request.output;
        std::filesystem::create_directories(outDir);
        const std::string versionLine = std::string("OMPL version 1.5.2+cablenav.") + CABLENAV_VERSION;

        // what the logs already hold (--resume), and so what is left to run
        std::vector<BenchmarkLog> done(groups.size());
        std::size_t totalRuns = 0, alreadyDone = 0;
        for (std::size_t g = 0; g < groups.size(); ++g)
        {
            const std::string file = outDir + "/" + config.name + "_" + toString(groups[g].first) + ".log";
            if (resume && std::filesystem::exists(file))
                done[g] = BenchmarkLog::read(file);
            for (const auto &spec : groups[g].second)
            {
                const std::size_t d = std::min<std::size_t>(request.runCount, done[g].runCount("geometric_" + spec));
                alreadyDone += d;
                totalRuns += request.runCount - d;
            }
        }
        if (resume && progress)
            progress(config.name + ": " + std::to_string(alreadyDone) + " runs already in the logs, " +
                     std::to_string(totalRuns) + " to run");

        InterruptGuard guard;
        std::vector<std::string> logs;
        std::size_t runIndex = 0;

        // the watchdog: a run still in its planner overrunLimit s past its time limit is written to the log as an
        // abandoned run and the process ends (the planner's thread cannot be stopped); the last log saved (or the
        // one the run started from) is what it adds that run to
        std::mutex saveMutex;
        BenchmarkLog lastSaved;
        std::string currentFile, currentSpec, currentRow;
        RunWatchdog watchdog([&](double elapsed) {
            std::lock_guard<std::mutex> lock(saveMutex);
            BenchmarkLog merged = lastSaved;
            // "geometric_SPEC": ompl::tools::Benchmark's planner name
            merged.addRun("geometric_" + currentSpec, {{"time REAL", std::to_string(elapsed)},
                                                       {"solved BOOLEAN", "0"},
                                                       {"verified BOOLEAN", "0"},
                                                       {"planner status STRING", "Overrun"},
                                                       {"overrun BOOLEAN", "1"}});
            merged.setVersionLine(versionLine);
            merged.setRunsPerPlanner(request.runCount);
            merged.save(currentFile);
            std::fprintf(stderr,
                         "cablenav bench: %s on %s is still running %.1f s after its start (time limit %g s, "
                         "overrun limit %g s): the run is abandoned and recorded as a failed run (planner status "
                         "\"Overrun\") in %s; the process ends with exit status %d, run again with --resume to go "
                         "on\n",
                         currentSpec.c_str(), currentRow.c_str(), elapsed, request.timeLimit, request.overrunLimit,
                         currentFile.c_str(), runOverrunExitStatus);
            std::fflush(stderr);
            std::fflush(stdout);
            std::_Exit(runOverrunExitStatus);
        });
        for (std::size_t g = 0; g < groups.size(); ++g)
        {
            const SpaceKind kind = groups[g].first;
            const auto &specs = groups[g].second;
            const std::string space = toString(kind);
            const std::string file = outDir + "/" + config.name + "_" + space + ".log";
            BenchmarkLog &log = done[g];
            // planners by the number of runs they still need (one ompl::tools::Benchmark each)
            std::vector<std::pair<unsigned int, std::vector<std::string>>> batches;
            for (const auto &spec : specs)
            {
                const auto d = std::min<std::size_t>(request.runCount, log.runCount("geometric_" + spec));
                const auto left = static_cast<unsigned int>(request.runCount - d);
                if (left == 0)
                    continue;
                auto it = std::find_if(batches.begin(), batches.end(), [&](const auto &b) { return b.first == left; });
                if (it == batches.end())
                    batches.push_back({left, {spec}});
                else
                    it->second.push_back(spec);
            }
            logs.push_back(file);
            if (batches.empty())
                continue;

            PlanningContext ctx(config, specs.front());
            const bool precheck = request.precheck ? *request.precheck
                                                   : (config.sections.count("space.precheck") ? ctx.precheck() : false);
            for (const auto &[left, batch] : batches)
            {
                ompl::tools::Benchmark bench(*ctx.setup(), config.name + " [" + space + "]");
                for (const auto &spec : batch)
                {
                    ob::PlannerPtr planner = spec == specs.front() ? ctx.setup()->getPlanner() : ctx.makePlanner(spec);
                    if (precheck)
                        planner = std::make_shared<PrecheckedPlanner>(planner, config.model, ctx.problem().start,
                                                                      ctx.problem().goal);
                    bench.addPlanner(planner);
                }
                bench.addExperimentParameter("problem", "STRING", config.name);
                bench.addExperimentParameter("precheck", "BOOLEAN", precheck ? "1" : "0");
                bench.addExperimentParameter("space", "STRING", space);
                bench.addExperimentParameter("cablenav_version", "STRING", version());

                // the log on disk: the runs it held before, and every run of this benchmark finished so far
                auto currentLog = [&, file]() {
                    std::ostringstream text;
                    bench.saveResultsToStream(text);
                    std::istringstream in(text.str());
                    BenchmarkLog now = BenchmarkLog::parse(in, file);
                    now.setVersionLine(versionLine);
                    BenchmarkLog merged = log;
                    merged.merge(now);
                    merged.setVersionLine(versionLine);
                    merged.setRunsPerPlanner(request.runCount);
                    return merged;
                };
                auto saveLog = [&, file]() {
                    std::lock_guard<std::mutex> lock(saveMutex);
                    lastSaved = currentLog();
                    lastSaved.save(file);
                    return lastSaved;
                };

                bench.setPreRunEvent([&](const ob::PlannerPtr &planner) {
                    if (runIndex > 0)
                        saveLog();  // the run that just finished is on disk before the next one starts
                    else
                    {
                        std::lock_guard<std::mutex> lock(saveMutex);
                        lastSaved = currentLog();  // the header, for a first run the watchdog would record
                    }
                    if (interruptRequested)
                        throw StopBenchmark();
                    // every run starts from an empty atlas (its anchors, start and goal, stay)
                    if (kind == SpaceKind::Atlas || kind == SpaceKind::TangentBundle)
                    {
                        ctx.setup()->getStateSpace()->as<ob::AtlasStateSpace>()->clear();
                        // the query's states cache the charts they were found in: those charts are gone
                        const auto pdef = ctx.setup()->getProblemDefinition();
                        for (unsigned int k = 0; k < pdef->getStartStateCount(); ++k)
                            pdef->getStartState(k)->as<ob::AtlasStateSpace::StateType>()->setChart(nullptr);
                        if (auto goals = std::dynamic_pointer_cast<ob::GoalStates>(pdef->getGoal()))
                            for (std::size_t k = 0; k < goals->getStateCount(); ++k)
                                goals->getState(k)->as<ob::AtlasStateSpace::StateType>()->setChart(nullptr);
                    }
                    planner->clear();
                    // set up again here, before OMPL starts the run's progress-property thread: BIT*'s clear()
                    // drops its sample set and its solve() would rebuild it while that thread reads its size
                    // (a null dereference in BITstar::ImplicitGraph::numSamples under `make stress-sanitize`)
                    planner->setup();
                    {
                        std::lock_guard<std::mutex> lock(saveMutex);
                        currentFile = file;
                        currentSpec = planner->getName();
                        currentRow = config.name;
                    }
                    watchdog.arm(request.overrunLimit > 0 ? request.timeLimit + request.overrunLimit : 0.0);
                });
                bench.setPostRunEvent([&](const ob::PlannerPtr &planner, ompl::tools::Benchmark::RunProperties &run) {
                    if (!watchdog.disarm())
                        for (;;)  // the watchdog is recording this run and ending the process
                            std::this_thread::sleep_for(std::chrono::seconds(1));
                    ++runIndex;
                    const auto pdef = planner->getProblemDefinition();
                    const bool exact = pdef->hasExactSolution();
                    std::string status = "Timeout";
                    if (auto it = run.find("status ENUM"); it != run.end())
                        status = ob::PlannerStatus(static_cast<ob::PlannerStatus::StatusType>(std::stoi(it->second))).asString();
                    const ob::Planner *searched = planner.get();
                    bool certified = false;
                    if (const auto *pc = dynamic_cast<const PrecheckedPlanner *>(searched))
                    {
                        certified = pc->provedInfeasible();
                        searched = pc->inner().get();
                    }
                    const auto *cp = dynamic_cast<const planning::ContinuationPlanner *>(searched);
                    if (certified || (cp != nullptr && cp->provedInfeasible()))
                        status = "Infeasible";
                    run["det J certificate BOOLEAN"] = certified ? "1" : "0";
                    run["overrun BOOLEAN"] = "0";
                    std::size_t charts = cp != nullptr ? cp->chartCount() : ctx.charts();
                    // lazy confirmation: whole checks of the motions of candidate paths, and how many failed
                    std::size_t confirmations = 0, refuted = 0;
                    if (cp != nullptr)
                    {
                        confirmations = cp->edgeConfirmations();
                        refuted = cp->edgesRefuted();
                    }
                    else if (const auto *lp = dynamic_cast<const planning::LazyConfirmationPlanner *>(searched))
                    {
                        confirmations = lp->motionConfirmations();
                        refuted = lp->motionsRefuted();
                    }
                    run["motion confirmations INTEGER"] = std::to_string(confirmations);
                    run["motions refuted INTEGER"] = std::to_string(refuted);
                    bool verified = false;
                    std::ostringstream line;
                    if (exact)
                    {
                        const auto *path = pdef->getSolutionPath()->as<og::PathGeometric>();
                        std::vector<Eigen::VectorXd> ys;
                        for (std::size_t k = 0; k < path->getStateCount(); ++k)
                            ys.push_back(ctx.motionCoordinates(path->getState(k)));
                        const auto poses = densify(ctx.motion(), ys);
                        const auto v = verifyPath(ctx.taskSpace(), poses, true);
                        verified = v.feasible;
                        run["min margin REAL"] = std::to_string(v.check.minMargin);
                        run["violations INTEGER"] = std::to_string(v.check.violations);
                        run["pose path length REAL"] = std::to_string(v.length);
                    }
                    run["verified BOOLEAN"] = verified ? "1" : "0";
                    run["charts INTEGER"] = std::to_string(charts);
                    run["planner status STRING"] = status;
                    if (progress)
                    {
                        line << "[" << runIndex << "/" << totalRuns << "] " << config.name << " " << planner->getName()
                             << ": " << status << (certified ? " (det J sign certificate)" : "")
                             << (exact ? (verified ? ", verified" : ", REJECTED by the verifier") : "")
                             << ", " << run["time REAL"] << " s, " << charts << " charts";
                        if (confirmations > 0)
                            line << ", " << confirmations << " path motions whole-checked (" << refuted << " refuted)";
                        progress(line.str());
                    }
                });

                ompl::tools::Benchmark::Request req(request.timeLimit, request.memLimit, left, 0.05,
                                                    /*displayProgress=*/false, /*saveConsoleOutput=*/false,
                                                    /*simplify=*/false);
                // OMPL's constrained-space sanity check (run when the benchmark records the setup) compares the
                // analytic Jacobian with its own finite differences at a 1e-8 tolerance its approximation cannot
                // meet, and logs an error; cablenav's Jacobians are checked against finite differences in its tests
                const auto level = ompl::msg::getLogLevel();
                auto *handler = ompl::msg::getOutputHandler();  // benchmark() replaces it while it runs
                ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
                bool stopped = false;
                try
                {
                    bench.benchmark(req);
                }
                catch (const StopBenchmark &)
                {
                    stopped = true;
                }
                watchdog.disarm();
                ompl::msg::useOutputHandler(handler);
                ompl::msg::setLogLevel(level);
                log = saveLog();
                if (stopped || interruptRequested)
                    throw BenchmarkInterrupted(logs, alreadyDone + runIndex);
            }
        }
        return logs;
    }
}  // namespace cablenav::problem
