#include "cablenav/problem/Benchmark.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/constraint/AtlasStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>

#include "cablenav/Errors.h"
#include "cablenav/problem/Planning.h"
#include "cablenav/problem/PlanningContext.h"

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

        /// the OMPL log's version line: Debian's OMPL writes an empty version
        void fixVersionLine(const std::string &file)
        {
            std::ifstream in(file);
            std::stringstream text;
            text << in.rdbuf();
            in.close();
            std::string s = text.str();
            const auto nl = s.find('\n');
            if (nl == std::string::npos || s.rfind("OMPL version", 0) != 0)
                return;
            s = std::string("OMPL version 1.5.2+cablenav.") + CABLENAV_VERSION + s.substr(nl);
            std::ofstream out(file);
            out << s;
        }
    }  // namespace

    BenchmarkRequest benchmarkRequest(const Problem &c)
    {
        BenchmarkRequest r;
        r.timeLimit = number(c, "benchmark.time_limit", r.timeLimit, true);
        r.memLimit = number(c, "benchmark.mem_limit", r.memLimit, true);
        const double runs = number(c, "benchmark.run_count", r.runCount, true);
        if (runs != std::floor(runs))
            throw ProblemFileError(c.configFile.empty() ? c.file : c.configFile, "benchmark.run_count",
                                   "expected a positive integer");
        r.runCount = static_cast<unsigned int>(runs);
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
            catch (const InputError &)
            {
                if (rest.find('.') != std::string::npos)
                    continue;  // a parameter of a listed planner
                throw;
            }
            if (rest.find('.') != std::string::npos)
                continue;
            if (!v.empty())
                throw ProblemFileError(c.configFile.empty() ? c.file : c.configFile, k, "a planner is listed with an empty value (\"" + rest +
                                                      " =\"); parameters are \"" + rest + ".NAME = VALUE\"");
            r.planners.push_back(rest);
        }
        if (r.planners.empty())
            throw ProblemFileError(c.configFile.empty() ? c.file : c.configFile, "planner", "no planners listed (expected a [planner] section with e.g. "
                                                      "\"atlas-astar =\" and \"rrtconnect:atlas =\")");
        return r;
    }

    std::vector<std::string> runBenchmark(const Problem &config, const BenchmarkRequest &request,
                                          const std::function<void(const std::string &)> &progress)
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
        const std::string outDir = request.output.empty() ? "." : request.output;
        std::filesystem::create_directories(outDir);

        std::vector<std::string> logs;
        std::size_t runIndex = 0;
        const std::size_t totalRuns = request.planners.size() * request.runCount;
        for (const auto &[kind, specs] : groups)
        {
            PlanningContext ctx(config, specs.front());
            const std::string space = toString(kind);
            ompl::tools::Benchmark bench(*ctx.setup(), config.name + " [" + space + "]");
            for (const auto &spec : specs)
                bench.addPlanner(spec == specs.front() ? ctx.setup()->getPlanner() : ctx.makePlanner(spec));
            bench.addExperimentParameter("problem", "STRING", config.name);
            bench.addExperimentParameter("space", "STRING", space);
            bench.addExperimentParameter("cablenav_version", "STRING", version());

            bench.setPreRunEvent([&](const ob::PlannerPtr &planner) {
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
            });
            bench.setPostRunEvent([&](const ob::PlannerPtr &planner, ompl::tools::Benchmark::RunProperties &run) {
                ++runIndex;
                const auto pdef = planner->getProblemDefinition();
                const bool exact = pdef->hasExactSolution();
                std::string status = "Timeout";
                if (auto it = run.find("status ENUM"); it != run.end())
                    status = ob::PlannerStatus(static_cast<ob::PlannerStatus::StatusType>(std::stoi(it->second))).asString();
                const auto *cp = dynamic_cast<const planning::ContinuationPlanner *>(planner.get());
                if (cp != nullptr && cp->provedInfeasible())
                    status = "Infeasible";
                std::size_t charts = cp != nullptr ? cp->chartCount() : ctx.charts();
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
                         << ": " << status << (exact ? (verified ? ", verified" : ", REJECTED by the verifier") : "")
                         << ", " << run["time REAL"] << " s, " << charts << " charts";
                    progress(line.str());
                }
            });

            ompl::tools::Benchmark::Request req(request.timeLimit, request.memLimit, request.runCount, 0.05,
                                                /*displayProgress=*/false, /*saveConsoleOutput=*/false,
                                                /*simplify=*/false);
            // OMPL's constrained-space sanity check (run when the benchmark records the setup) compares the analytic
            // Jacobian with its own finite differences at a 1e-8 tolerance its approximation cannot meet, and
            // logs an error; cablenav's Jacobians are checked against finite differences in its tests
            const auto level = ompl::msg::getLogLevel();
            ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
            bench.benchmark(req);
            ompl::msg::setLogLevel(level);
            std::string file = outDir + "/" + config.name + "_" + space + ".log";
            bench.saveResultsToFile(file.c_str());
            fixVersionLine(file);
            logs.push_back(file);
        }
        return logs;
    }
}  // namespace cablenav::problem
