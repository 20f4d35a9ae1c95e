#include "cablenav/problem/BenchmarkLog.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "cablenav/Errors.h"

namespace cablenav::problem
{
    namespace
    {
        /// the leading count of "N something"
        bool leadingCount(const std::string &line, const std::string &suffix, std::size_t &n)
        {
            if (line.size() <= suffix.size() || line.compare(line.size() - suffix.size(), suffix.size(), suffix) != 0)
                return false;
            const std::string num = line.substr(0, line.size() - suffix.size());
            if (num.empty() || num.find_first_not_of("0123456789") != std::string::npos || num.size() > 9)
                return false;
            n = std::stoul(num);
            return true;
        }

        std::vector<std::string> splitValues(const std::string &line)
        {
            // "v1; v2; ...; vn; " (OMPL ends every value with "; ")
            std::vector<std::string> out;
            std::size_t pos = 0;
            while (true)
            {
                const auto k = line.find("; ", pos);
                if (k == std::string::npos)
                    break;
                out.push_back(line.substr(pos, k - pos));
                pos = k + 2;
            }
            return out;
        }
    }  // namespace

    BenchmarkLog BenchmarkLog::parse(std::istream &in, const std::string &file)
    {
        auto fail = [&](const std::string &what) -> BenchmarkLog {
            throw InputError(file + ": not an OMPL benchmark log (" + what + ")");
        };
        BenchmarkLog log;
        std::string line;
        std::size_t nPlanners = 0;
        bool seenPlanners = false;
        bool first = true;
        while (std::getline(in, line))
        {
            if (first && line.rfind("OMPL version", 0) != 0)
                return fail("expected the first line \"OMPL version ...\"");
            first = false;
            // the setup and CPU sections (<<<| ... |>>>) are free text
            if (line == "<<<|")
            {
                log.header_.push_back(line);
                while (std::getline(in, line) && line != "|>>>")
                    log.header_.push_back(line);
                log.header_.push_back("|>>>");
                continue;
            }
            if (leadingCount(line, " planners", nPlanners))
            {
                seenPlanners = true;
                break;
            }
            log.header_.push_back(line);
        }
        if (!seenPlanners)
            return fail("no \"N planners\" line");
        auto next = [&](const std::string &what) {
            if (!std::getline(in, line))
                fail("ends before " + what);
            return line;
        };
        for (std::size_t i = 0; i < nPlanners; ++i)
        {
            Planner p;
            p.name = next("a planner name");
            std::size_t n = 0;
            if (!leadingCount(next("the common properties"), " common properties", n))
                fail("expected \"N common properties\" for " + p.name);
            for (std::size_t k = 0; k < n; ++k)
                p.common.push_back(next("a common property"));
            if (!leadingCount(next("the run properties"), " properties for each run", n))
                fail("expected \"N properties for each run\" for " + p.name);
            for (std::size_t k = 0; k < n; ++k)
                p.properties.push_back(next("a run property"));
            std::size_t runs = 0;
            if (!leadingCount(next("the run count"), " runs", runs))
                fail("expected \"N runs\" for " + p.name);
            for (std::size_t k = 0; k < runs; ++k)
            {
                auto v = splitValues(next("a run"));
                if (v.size() != p.properties.size())
                    fail("a run of " + p.name + " has " + std::to_string(v.size()) + " values, expected " +
                         std::to_string(p.properties.size()));
                p.runs.push_back(std::move(v));
            }
            next("the end of a planner (\".\")");
            if (line != ".")
            {
                // "N progress properties for each run": the statistics script reads only the count
                const auto sp = line.find(' ');
                if (sp == std::string::npos || !leadingCount(line.substr(0, sp) + " x", " x", n))
                    fail("expected \".\" or \"N progress properties for each run\" for " + p.name);
                for (std::size_t k = 0; k < n; ++k)
                    p.progressProperties.push_back(next("a progress property"));
                if (!leadingCount(next("the progress run count"), " runs", runs))
                    fail("expected \"N runs\" of progress for " + p.name);
                for (std::size_t k = 0; k < runs; ++k)
                    p.progressRuns.push_back(next("a progress run"));
                if (next("the end of a planner (\".\")") != ".")
                    fail("expected \".\" after " + p.name);
            }
            log.planners_.push_back(std::move(p));
        }
        return log;
    }

    BenchmarkLog BenchmarkLog::read(const std::string &file)
    {
        std::ifstream in(file);
        if (!in)
            throw InputError(file + ": cannot open the benchmark log");
        return parse(in, file);
    }

    void BenchmarkLog::addRun(const std::string &name,
                              const std::vector<std::pair<std::string, std::string>> &values)
    {
        BenchmarkLog one;
        Planner p;
        p.name = name;
        p.runs.emplace_back();
        for (const auto &[property, value] : values)
        {
            p.properties.push_back(property);
            p.runs.back().push_back(value);
        }
        one.planners_.push_back(std::move(p));
        merge(one);
    }

    void BenchmarkLog::merge(const BenchmarkLog &other)
    {
        if (header_.empty())
            header_ = other.header_;
        for (const Planner &o : other.planners_)
        {
            auto it = std::find_if(planners_.begin(), planners_.end(), [&](const Planner &p) { return p.name == o.name; });
            if (it == planners_.end())
            {
                planners_.push_back(o);
                continue;
            }
            Planner &p = *it;
            if (p.common.empty())
                p.common = o.common;
            const std::size_t oldRuns = p.runs.size();
            // run properties: the union, sorted as OMPL sorts them; rows remapped by name
            std::vector<std::string> names = p.properties;
            for (const auto &n : o.properties)
                if (std::find(names.begin(), names.end(), n) == names.end())
                    names.push_back(n);
            std::sort(names.begin(), names.end());
            auto remap = [&](const std::vector<std::string> &from, const std::vector<std::string> &row) {
                std::vector<std::string> r(names.size());
                for (std::size_t k = 0; k < from.size(); ++k)
                    r[std::find(names.begin(), names.end(), from[k]) - names.begin()] = row[k];
                return r;
            };
            std::vector<std::vector<std::string>> rows;
            for (const auto &r : p.runs)
                rows.push_back(remap(p.properties, r));
            for (const auto &r : o.runs)
                rows.push_back(remap(o.properties, r));
            p.properties = names;
            p.runs = std::move(rows);
            // progress: one line per run (empty for runs without progress data)
            if (p.progressProperties.empty())
                p.progressProperties = o.progressProperties;
            const bool sameProgress = p.progressProperties == o.progressProperties;
            p.progressRuns.resize(oldRuns);
            for (std::size_t k = 0; k < o.runs.size(); ++k)
                p.progressRuns.push_back(sameProgress && k < o.progressRuns.size() ? o.progressRuns[k] : "");
            if (p.progressProperties.empty())
                p.progressRuns.clear();
        }
    }

    std::size_t BenchmarkLog::runCount(const std::string &name) const
    {
        for (const auto &p : planners_)
            if (p.name == name)
                return p.runs.size();
        return 0;
    }

    void BenchmarkLog::setVersionLine(const std::string &line)
    {
        if (!header_.empty())
            header_.front() = line;
    }

    void BenchmarkLog::setRunsPerPlanner(unsigned int runs)
    {
        for (auto &h : header_)
        {
            std::size_t n = 0;
            if (leadingCount(h, " runs per planner", n))
                h = std::to_string(runs) + " runs per planner";
        }
    }

    void BenchmarkLog::write(std::ostream &out) const
    {
        for (const auto &h : header_)
            out << h << '\n';
        // a planner without runs (not started when a partial log was taken) is left out
        out << std::count_if(planners_.begin(), planners_.end(), [](const Planner &p) { return !p.runs.empty(); })
            << " planners\n";
        for (const auto &p : planners_)
        {
            if (p.runs.empty())
                continue;
            out << p.name << '\n' << p.common.size() << " common properties\n";
            for (const auto &c : p.common)
                out << c << '\n';
            out << p.properties.size() << " properties for each run\n";
            for (const auto &c : p.properties)
                out << c << '\n';
            out << p.runs.size() << " runs\n";
            for (const auto &r : p.runs)
            {
                for (const auto &v : r)
                    out << v << "; ";
                out << '\n';
            }
            if (!p.progressProperties.empty())
            {
                out << p.progressProperties.size() << " progress properties for each run\n";
                for (const auto &c : p.progressProperties)
                    out << c << '\n';
                out << p.progressRuns.size() << " runs\n";
                for (const auto &r : p.progressRuns)
                    out << r << '\n';
            }
            out << ".\n";
        }
    }

    void BenchmarkLog::save(const std::string &file) const
    {
        const std::string tmp = file + ".tmp";
        {
            std::ofstream out(tmp);
            if (!out)
                throw InputError(file + ": cannot write the benchmark log");
            write(out);
            out.flush();
            if (!out)
                throw InputError(file + ": cannot write the benchmark log");
        }
        if (std::rename(tmp.c_str(), file.c_str()) != 0)
            throw InputError(file + ": cannot write the benchmark log (rename failed)");
    }
}  // namespace cablenav::problem
