#pragma once

#include <map>
#include <string>
#include <vector>

#include "cablenav/problem/PlannerRegistry.h"
#include "cablenav/problem/ProblemFile.h"

namespace cablenav::problem
{
    /// \brief Parameter values by name, as strings (problem-file sections, --param, Python keyword arguments).
    using ParamMap = std::map<std::string, std::string>;

    /// \brief One declared parameter: the single place its owner, name, type, default, range and meaning are
    /// written. The problem-file reader, --param, Python keyword arguments, error messages, `cablenav params`
    /// and the README's table are all read from these declarations.
    struct ParameterInfo
    {
        enum class Type
        {
            Number,
            Integer,
            Boolean,
            Text
        };

        /// "problem", "space", "continuation", or the OMPL planner's name ("rrtconnect", ...)
        std::string owner;
        std::string name;
        Type type = Type::Number;
        /// default as text; a computed default is described in words ("half the largest anchor distance")
        std::string defaultValue;
        /// accepted values: for numbers an interval such as "(0, inf)" or "[0, 1]", for text a list "a, b"
        std::string range;
        std::string doc;

        /// \brief owner.name, the name that always addresses this parameter.
        std::string qualifiedName() const
        {
            return owner + "." + name;
        }
    };

    std::string toString(ParameterInfo::Type t);

    /// \brief cablenav's own parameters (owners problem, space, continuation), in documentation order.
    const std::vector<ParameterInfo> &declaredParameters();

    /// \brief Every parameter that applies to \p spec ("planner:space", or atlas-astar / atlas-gbf): the
    /// problem's, the space's (those of OMPL's atlas only on atlas spaces, ...), and the planner's (the
    /// continuation planner's declarations, or the OMPL planner's own ParamSet with its current defaults and
    /// range suggestions). Throws InputError on an unknown spec.
    std::vector<ParameterInfo> parametersFor(const std::string &spec);

    /// \brief The parameter a user's name stands for: `owner.name` always; a bare name when exactly one
    /// parameter of \p table has it. Throws InputError naming the candidates (or listing every parameter).
    const ParameterInfo &resolveParameter(const std::vector<ParameterInfo> &table, const std::string &name,
                                          const std::string &spec);

    /// \brief The parameter values of one planning run, by qualified name, each resolved against
    /// parametersFor(spec) and checked against its type and range. Sources, later ones winning: the problem's
    /// [space] section (`NAME = VALUE`, owner space unless qualified), its [planner] section
    /// (`PLANNER.NAME = VALUE` or `PLANNER:SPACE.NAME = VALUE` for this planner), then \p given.
    class ParameterValues
    {
    public:
        ParameterValues() = default;
        ParameterValues(const Problem &problem, const std::string &spec, const ParamMap &given = {});

        bool has(const std::string &qualified) const
        {
            return values_.count(qualified) != 0;
        }
        /// \brief The value of a number parameter, or \p fallback when it was not given.
        double number(const std::string &qualified, double fallback) const;
        /// \brief The value of a boolean parameter, or \p fallback.
        bool boolean(const std::string &qualified, bool fallback) const;
        /// \brief The value as given, or \p fallback.
        std::string text(const std::string &qualified, const std::string &fallback = "") const;
        /// \brief The given values of one owner, by bare name.
        ParamMap ownedBy(const std::string &owner) const;
        /// \brief Every given value, by qualified name.
        const ParamMap &all() const
        {
            return values_;
        }

    private:
        void set(const std::vector<ParameterInfo> &table, const std::string &name, const std::string &value,
                 const std::string &spec, const std::string &source);

        ParamMap values_;
    };

    /// \brief Parse a boolean as the parameters accept it (true/false, 1/0, yes/no); throws InputError.
    bool parseBoolean(const std::string &key, const std::string &value);
    /// \brief Parse a finite number; throws InputError naming \p key.
    double parseNumber(const std::string &key, const std::string &value);
}  // namespace cablenav::problem
