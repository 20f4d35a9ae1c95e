#pragma once

#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

namespace cablenav::problem
{
    /// \brief An OMPL benchmark log (the text ompl::tools::Benchmark::saveResultsToStream writes and
    /// ompl_benchmark_statistics reads), parsed into its header and one block per planner, so that the runs of
    /// several logs of one experiment can be merged (an interrupted benchmark resumed) and written again.
    class BenchmarkLog
    {
    public:
        /// \brief One planner's block: name ("geometric_SPEC"), common properties, run properties and rows.
        struct Planner
        {
            std::string name;
            std::vector<std::string> common;          ///< "key = value" lines
            std::vector<std::string> properties;      ///< "name TYPE" lines
            std::vector<std::vector<std::string>> runs;  ///< one value per property, per run
            std::vector<std::string> progressProperties;  ///< "name TYPE" lines (may be empty)
            std::vector<std::string> progressRuns;   ///< one line of "v,v,...;" samples per run
        };

        /// \brief Parse a log; throws InputError("FILE: not an OMPL benchmark log (...)") on other text.
        static BenchmarkLog parse(std::istream &in, const std::string &file);
        /// \brief Read a log file (see parse).
        static BenchmarkLog read(const std::string &file);

        /// \brief Add the runs of \p other's planners (matched by name; new planners appended). Run properties are
        /// matched by name: a property a run lacks is written empty (NULL in the database).
        void merge(const BenchmarkLog &other);

        /// \brief Add one run of planner \p name ("geometric_SPEC"; a new planner block if absent) with the given
        /// ("name TYPE", value) run properties; the planner's other properties are empty in that run (as merge).
        void addRun(const std::string &name, const std::vector<std::pair<std::string, std::string>> &values);

        /// \brief Runs recorded for planner \p name (0 if absent).
        std::size_t runCount(const std::string &name) const;

        /// \brief Replace the first line ("OMPL version ...").
        void setVersionLine(const std::string &line);

        /// \brief Set the "N runs per planner" line of the header.
        void setRunsPerPlanner(unsigned int runs);

        /// \brief Write the log (the format parse reads, which ompl_benchmark_statistics reads); planners without
        /// runs are left out.
        void write(std::ostream &out) const;

        /// \brief Write to \p file atomically (a temporary file renamed over it): a kill leaves the old or the new
        /// log, never half of one.
        void save(const std::string &file) const;

        const std::vector<Planner> &planners() const
        {
            return planners_;
        }

    private:
        std::vector<std::string> header_;   ///< every line before "N planners"
        std::vector<Planner> planners_;
    };
}  // namespace cablenav::problem
