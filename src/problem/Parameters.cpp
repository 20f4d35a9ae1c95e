#include "cablenav/problem/Parameters.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/constraint/AtlasStateSpace.h>
#include <ompl/base/spaces/constraint/ConstrainedStateSpace.h>
#include <ompl/util/Console.h>

#include "cablenav/Errors.h"
#include "cablenav/manifold/NavigationConstraint.h"
#include "cablenav/manifold/PoseMotionChecker.h"
#include "cablenav/planning/ContinuationPlanner.h"

namespace ob = ompl::base;

namespace cablenav::problem
{
    namespace
    {
        using T = ParameterInfo::Type;

        std::string num(double v)
        {
            std::ostringstream s;
            s << v;
            return s.str();
        }

        /// where a space parameter applies
        enum class Scope
        {
            AnySpace,
            Constrained,
            Atlas,
            OmplPlanners  ///< OMPL's planners on the spaces with the pose-space motion validator
        };

        struct Declared
        {
            ParameterInfo info;
            Scope scope = Scope::AnySpace;
        };

        const std::vector<Declared> &table()
        {
            namespace pm = planning::magic;
            static const std::vector<Declared> t = {
                {{"problem", "clearance.tension", T::Number, "0.2 % of the smallest tension range", "[0, inf)",
                  "N: planned states and motions keep every tension margin at or above it (overrides the file's)"}},
                {{"problem", "clearance.length", T::Number, "0.2 % of the smallest length range", "[0, inf)",
                  "length unit: likewise for the length margins"}},
                {{"space", "position_scale", T::Number, "half the largest anchor distance", "(0, inf)",
                  "length unit per ambient unit of position"}},
                {{"space", "position_bound", T::Number, "the largest cable length limit", "(0, inf)",
                  "position coordinates stay within ± this (length unit)"}},
                {{"space", "motion_resolution", T::Number, num(manifold::magic::motionResolution), "[1e-06, inf)",
                  "largest step of the pose-space motion check (ambient units; >= 1e-6 keeps a check bounded)"}},
                {{"space", "precheck", T::Boolean, "true", "true, false",
                  "det J sign certificate before the search: Infeasible at once when start and goal have proven "
                  "opposite signs of det J (cablenav bench: off unless asked)"}},
                {{"space", "motion_bounded_steps", T::Boolean, "true", "true, false",
                  "walk every accepted motion with steps a derivative enclosure proves (false: samples alone)"}},
                {{"space", "lazy_confirmation", T::Boolean, "true", "true, false",
                  "OMPL planners: search with the sampled motion check, run the bounded-step stage on the returned "
                  "path's motions only (a refuted motion: search again)"},
                 Scope::OmplPlanners},
                {{"space", "projection_tolerance", T::Number, num(manifold::magic::projectionTolerance), "(0, 0.001]",
                  "Newton tolerance of a projection onto the manifold (norm of the scaled equations' residual): the "
                  "continuation planner's charts and OMPL's projections"},
                 Scope::Constrained},
                {{"space", "delta", T::Number, num(ompl::magic::CONSTRAINED_STATE_SPACE_DELTA), "[1e-06, inf)",
                  "OMPL: step of the discrete geodesic on the manifold (>= 1e-6 keeps a geodesic bounded)"},
                 Scope::Constrained},
                {{"space", "lambda", T::Number, num(ompl::magic::CONSTRAINED_STATE_SPACE_LAMBDA), "(1, inf)",
                  "OMPL: largest ratio of geodesic length to ambient distance"},
                 Scope::Constrained},
                {{"space", "rho", T::Number,
                  num(ompl::magic::CONSTRAINED_STATE_SPACE_DELTA * ompl::magic::ATLAS_STATE_SPACE_RHO_MULTIPLIER),
                  "(0, inf)", "OMPL atlas: chart radius of OMPL's own charts"},
                 Scope::Atlas},
                {{"space", "epsilon", T::Number, num(ompl::magic::ATLAS_STATE_SPACE_EPSILON), "(0, inf)",
                  "OMPL atlas: largest distance of OMPL's charts from the manifold"},
                 Scope::Atlas},
                {{"space", "alpha", T::Number, num(ompl::magic::ATLAS_STATE_SPACE_ALPHA), "(0, pi/2)",
                  "OMPL atlas: largest angle between OMPL's chart and the manifold (rad)"},
                 Scope::Atlas},
                {{"space", "exploration", T::Number, num(ompl::magic::ATLAS_STATE_SPACE_EXPLORATION), "[0, 1)",
                  "OMPL atlas: share of samples that explore beyond the charts"},
                 Scope::Atlas},
                {{"space", "max_charts_per_extension", T::Integer,
                  num(ompl::magic::ATLAS_STATE_SPACE_MAX_CHARTS_PER_EXTENSION), "[1, inf)",
                  "OMPL atlas: charts created by one traversal at most"},
                 Scope::Atlas},
                {{"space", "separated", T::Boolean, "true", "true, false",
                  "OMPL atlas: separate charts by halfspaces"},
                 Scope::Atlas},
                {{"space", "backoff", T::Number, num(ompl::magic::ATLAS_STATE_SPACE_BACKOFF), "(0, 1]",
                  "OMPL atlas: step back from a failed traversal (fraction)"},
                 Scope::Atlas},
                {{"continuation", "strategy", T::Text, "astar (atlas-astar), gbf (atlas-gbf)", "astar, gbf",
                  "search strategy (set by the planner name)"}},
                {{"continuation", "radius", T::Number, num(pm::radius), "[0.001, 10]",
                  "largest chart radius r (ambient units): the start chart's; a child's follows the curvature below it"}},
                {{"continuation", "epsilon", T::Number, num(pm::epsilon), "[0.0001, 1]",
                  "largest manifold–tangent-plane distance at a new chart centre"}},
                {{"continuation", "alpha", T::Number, num(pm::alpha), "[0.01, 1.57]",
                  "largest angle between the tangent spaces of a chart and its child (rad)"}},
                {{"continuation", "beta", T::Number, num(pm::beta), "[1, 3]",
                  "GBF: key multiplier of a chart popped again without a better child"}},
                {{"continuation", "max_charts", T::Integer, num(pm::maxCharts), "[1, 10000000]",
                  "chart limit (reaching it is a TIMEOUT, never \"Infeasible\")"}},
                {{"continuation", "smoothing", T::Boolean, "true", "true, false",
                  "shortcut the path while every motion stays valid"}},
                {{"continuation", "lazy_confirmation", T::Boolean, "true", "true, false",
                  "screen edges by the sampled motion check, run the bounded-step stage on the path's edges only"}},
                {{"continuation", "partial_expansion", T::Boolean, "true", "true, false",
                  "A*: a chart's vertices are expanded one at a time, best child key first (false: all at once)"}},
                {{"continuation", "lazy_polytopes", T::Boolean, "true", "true, false",
                  "build a chart's polytope when the search first looks at it (false: when the chart is made)"}},
                {{"continuation", "goal_steps", T::Boolean, "true", "true, false",
                  "a chart's first child may be made towards the goal, where its ball's boundary there is still uncovered"}},
            };
            return t;
        }

        bool applies(const Declared &d, const PlannerSpec &spec)
        {
            if (d.info.owner == "continuation")
                return spec.continuation();
            switch (d.scope)
            {
                case Scope::AnySpace:
                    return true;
                case Scope::Constrained:
                    return isConstrained(spec.space);
                case Scope::Atlas:
                    return hasAtlas(spec.space);
                case Scope::OmplPlanners:
                    return spec.lazyConfirmable();
            }
            return true;
        }

        std::vector<ParameterInfo> omplPlannerParameters(const PlannerSpec &spec)
        {
            // the planner's own declarations, read from an instance on a small space
            auto space = std::make_shared<ob::RealVectorStateSpace>(2);
            space->setBounds(0, 1);
            auto si = std::make_shared<ob::SpaceInformation>(space);
            const auto level = ompl::msg::getLogLevel();
            ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
            const ob::PlannerPtr planner = allocateOmplPlanner(spec.planner, si);
            ompl::msg::setLogLevel(level);
            std::vector<ParameterInfo> out;
            for (const auto &[name, param] : planner->params().getParams())
                out.push_back({spec.planner, name, T::Text, param->getValue(), param->getRangeSuggestion(),
                               "OMPL " + spec.planner + " parameter"});
            return out;
        }

        /// "[a, b]", "(a, b)", "[a, inf)"; numbers, "inf"
        bool inRange(double v, const std::string &range)
        {
            if (range.size() < 5 || (range.front() != '[' && range.front() != '('))
                return true;
            const auto comma = range.find(',');
            if (comma == std::string::npos)
                return true;
            auto bound = [](std::string s) {
                s.erase(0, s.find_first_not_of(' '));
                s.erase(s.find_last_not_of(' ') + 1);
                if (s == "pi/2")
                    return M_PI / 2;
                return s == "inf" ? INFINITY : (s == "-inf" ? -INFINITY : std::strtod(s.c_str(), nullptr));
            };
            const double lo = bound(range.substr(1, comma - 1));
            const double hi = bound(range.substr(comma + 1, range.size() - comma - 2));
            const bool loOk = range.front() == '[' ? v >= lo : v > lo;
            const bool hiOk = range.back() == ']' ? v <= hi : v < hi;
            return loOk && hiOk;
        }

        std::string whereItApplies(const Declared &d)
        {
            if (d.info.owner == "continuation")
                return "the continuation planner (atlas-astar, atlas-gbf)";
            switch (d.scope)
            {
                case Scope::Constrained:
                    return "the constrained spaces (atlas, projected, tangent-bundle)";
                case Scope::Atlas:
                    return "the atlas spaces (atlas, tangent-bundle)";
                case Scope::OmplPlanners:
                    return "OMPL's planners on the atlas, projected, tangent-bundle and pointwise spaces (the "
                           "continuation planner has continuation.lazy_confirmation)";
                default:
                    return "every space";
            }
        }

        std::string joinQualified(const std::vector<ParameterInfo> &table)
        {
            std::string s;
            for (const auto &p : table)
                s += (s.empty() ? "" : ", ") + p.qualifiedName();
            return s;
        }
    }  // namespace

    std::string toString(ParameterInfo::Type t)
    {
        switch (t)
        {
            case T::Number:
                return "number";
            case T::Integer:
                return "integer";
            case T::Boolean:
                return "bool";
            case T::Text:
                return "text";
        }
        return "?";
    }

    bool parseBoolean(const std::string &key, const std::string &value)
    {
        if (value == "1" || value == "true" || value == "yes")
            return true;
        if (value == "0" || value == "false" || value == "no")
            return false;
        throw InputError(key + ": expected true or false, got \"" + value + "\"");
    }

    double parseNumber(const std::string &key, const std::string &value)
    {
        errno = 0;
        char *end = nullptr;
        const double v = std::strtod(value.c_str(), &end);
        if (value.empty() || end != value.c_str() + value.size() || errno == ERANGE || !std::isfinite(v))
            throw InputError(key + ": expected a number, got \"" + value + "\"");
        return v;
    }

    const std::vector<ParameterInfo> &declaredParameters()
    {
        static const std::vector<ParameterInfo> infos = [] {
            std::vector<ParameterInfo> v;
            for (const auto &d : table())
                v.push_back(d.info);
            return v;
        }();
        return infos;
    }

    std::vector<ParameterInfo> parametersFor(const std::string &specText)
    {
        const PlannerSpec spec = PlannerSpec::parse(specText);
        std::vector<ParameterInfo> out;
        for (const auto &d : table())
            if (applies(d, spec))
                out.push_back(d.info);
        if (!spec.continuation())
            for (auto &p : omplPlannerParameters(spec))
                out.push_back(std::move(p));
        return out;
    }

    const ParameterInfo &resolveParameter(const std::vector<ParameterInfo> &table, const std::string &name,
                                          const std::string &spec)
    {
        const auto dot = name.find('.');
        if (dot != std::string::npos)
        {
            std::string owner = name.substr(0, dot);
            const std::string rest = name.substr(dot + 1);
            bool ownerKnown = false;
            for (const auto &p : table)
                if (p.owner == owner)
                {
                    ownerKnown = true;
                    if (p.name == rest)
                        return p;
                }
            for (const auto &d : ::cablenav::problem::table())
                if (ownerKnown && d.info.owner == owner && d.info.name == rest)
                    throw InputError("parameter \"" + name + "\" does not apply to " + spec + ": it is a parameter of " +
                                     whereItApplies(d));
            if (ownerKnown)
            {
                std::string list;
                for (const auto &p : table)
                    if (p.owner == owner)
                        list += (list.empty() ? "" : ", ") + p.name;
                throw InputError("unknown parameter \"" + name + "\" for " + spec + ": " + owner + " has " + list);
            }
        }
        std::vector<const ParameterInfo *> candidates;
        for (const auto &p : table)
            if (p.name == name)
                candidates.push_back(&p);
        if (candidates.size() == 1)
            return *candidates.front();
        if (candidates.empty())
        {
            // declared, but for other spaces or planners: say where it applies
            const std::string bare = dot == std::string::npos ? name : name.substr(dot + 1);
            for (const auto &d : ::cablenav::problem::table())
                if (d.info.name == bare && (dot == std::string::npos || d.info.owner == name.substr(0, dot)))
                    throw InputError("parameter \"" + name + "\" does not apply to " + spec + ": " +
                                     d.info.qualifiedName() + " is a parameter of " + whereItApplies(d));
            throw InputError("unknown parameter \"" + name + "\" for " + spec + ": expected one of " +
                             joinQualified(table) + " (a bare name when only one owner has it)");
        }
        std::string list;
        for (const auto *p : candidates)
            list += (list.empty() ? "" : " or ") + p->qualifiedName() + " (" + p->doc + ")";
        throw InputError("parameter \"" + name + "\" is ambiguous for " + spec + ": write " + list);
    }

    ParameterValues::ParameterValues(const Problem &problem, const std::string &specText, const ParamMap &given)
    {
        const std::string file = problem.configFile.empty() ? problem.file : problem.configFile;
        if (specText.empty())
        {
            // no planner (verification): the problem's parameters and those of every space; the file's other
            // [space] keys belong to particular spaces and are checked when a planner is chosen
            std::vector<ParameterInfo> params;
            for (const auto &d : table())
                if (d.info.owner == "problem" || (d.info.owner == "space" && d.scope == Scope::AnySpace))
                    params.push_back(d.info);
            for (const auto &[key, value] : problem.sections)
                if (key.rfind("space.", 0) == 0)
                    for (const auto &p : params)
                        if (p.owner == "space" && p.name == key.substr(6))
                            set(params, p.qualifiedName(), value, "verification", file + ": " + key);
            for (const auto &[name, value] : given)
                set(params, name, value, "verification", "parameter " + name);
            return;
        }
        const PlannerSpec spec = PlannerSpec::parse(specText);
        const std::vector<ParameterInfo> params = parametersFor(specText);
        for (const auto &[key, value] : problem.sections)
        {
            if (key.rfind("space.", 0) == 0)
            {
                const std::string name = key.substr(6);
                // [space] holds the space's parameters; a qualified name may address another owner
                const bool qualified = name.find('.') != std::string::npos;
                set(params, qualified ? name : "space." + name, value, specText, file + ": " + key);
            }
            else if (key.rfind("planner.", 0) == 0)
            {
                const std::string rest = key.substr(8);
                for (const std::string &prefix : {spec.text + ".", spec.planner + "."})
                    if (rest.rfind(prefix, 0) == 0 && rest.size() > prefix.size())
                    {
                        const std::string name = rest.substr(prefix.size());
                        const bool qualified = name.find('.') != std::string::npos;
                        set(params, qualified ? name : spec.parameterOwner() + "." + name, value, specText,
                            file + ": " + key);
                        break;
                    }
            }
        }
        for (const auto &[name, value] : given)
            set(params, name, value, specText, "parameter " + name);
    }

    void ParameterValues::set(const std::vector<ParameterInfo> &table, const std::string &name,
                              const std::string &value, const std::string &spec, const std::string &source)
    {
        const ParameterInfo *info = nullptr;
        try
        {
            info = &resolveParameter(table, name, spec);
        }
        catch (const InputError &e)
        {
            throw InputError(source.rfind("parameter ", 0) == 0 ? e.what() : source + ": " + e.what());
        }
        const std::string what = source.rfind("parameter ", 0) == 0 ? "parameter \"" + name + "\" of " + spec : source;
        switch (info->type)
        {
            case T::Number:
            case T::Integer:
            {
                double v = 0;
                try
                {
                    v = parseNumber(what, value);
                }
                catch (const InputError &)
                {
                    throw InputError(what + ": expected a number in " + info->range + ", got \"" + value + "\"");
                }
                if (info->type == T::Integer && v != std::floor(v))
                    throw InputError(what + ": expected an integer in " + info->range + ", got \"" + value + "\"");
                if (!inRange(v, info->range))
                    throw InputError(what + ": expected a number in " + info->range + ", got \"" + value + "\"");
                break;
            }
            case T::Boolean:
                parseBoolean(what, value);
                break;
            case T::Text:
                if (info->owner == "problem" || info->owner == "space" || info->owner == "continuation")
                {
                    // a list of choices "a, b"
                    bool ok = false;
                    std::istringstream s(info->range);
                    std::string opt;
                    while (std::getline(s, opt, ','))
                        ok = ok || opt.substr(opt.find_first_not_of(' ')) == value;
                    if (!ok)
                        throw InputError(what + ": expected one of " + info->range + ", got \"" + value + "\"");
                }
                break;
        }
        values_[info->qualifiedName()] = value;
    }

    double ParameterValues::number(const std::string &qualified, double fallback) const
    {
        const auto it = values_.find(qualified);
        return it == values_.end() ? fallback : parseNumber(qualified, it->second);
    }

    bool ParameterValues::boolean(const std::string &qualified, bool fallback) const
    {
        const auto it = values_.find(qualified);
        return it == values_.end() ? fallback : parseBoolean(qualified, it->second);
    }

    std::string ParameterValues::text(const std::string &qualified, const std::string &fallback) const
    {
        const auto it = values_.find(qualified);
        return it == values_.end() ? fallback : it->second;
    }

    ParamMap ParameterValues::ownedBy(const std::string &owner) const
    {
        ParamMap m;
        for (const auto &[q, v] : values_)
            if (q.rfind(owner + ".", 0) == 0)
                m[q.substr(owner.size() + 1)] = v;
        return m;
    }
}  // namespace cablenav::problem
