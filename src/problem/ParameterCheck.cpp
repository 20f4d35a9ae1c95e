#include "cablenav/problem/ParameterCheck.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include "cablenav/Errors.h"

namespace cablenav::problem
{
    namespace
    {
        bool fullNumber(const std::string &s, double &v)
        {
            if (s.empty())
                return false;
            char *end = nullptr;
            errno = 0;
            v = std::strtod(s.c_str(), &end);
            return end != s.c_str() && end == s.c_str() + s.size() && std::isfinite(v) && errno != ERANGE;
        }

        std::string fmt(double v)
        {
            std::ostringstream s;
            s.precision(17);
            s << v;
            return s.str();
        }

        [[noreturn]] void bad(const std::string &spec, const std::string &key, const std::string &expected,
                              const std::string &value)
        {
            throw InputError("parameter \"" + key + "\" of " + spec + ": expected " + expected + ", got \"" + value +
                             "\"");
        }

        /// "lo:step:hi" -> (lo, hi); false if the suggestion is not a numeric range
        bool numericRange(const std::string &s, double &lo, double &hi)
        {
            const auto a = s.find(':');
            const auto b = s.rfind(':');
            if (a == std::string::npos || a == b)
                return false;
            return fullNumber(s.substr(0, a), lo) && fullNumber(s.substr(b + 1), hi);
        }
    }  // namespace

    std::string checkPlannerParameter(const ompl::base::Planner &planner, const std::string &spec,
                                      const std::string &key, const std::string &value)
    {
        const auto &all = planner.params().getParams();
        const auto it = all.find(key);
        if (it == all.end())
            return value;  // the caller reports unknown names
        const std::string suggestion = it->second->getRangeSuggestion();
        std::string current = it->second->getValue();
        if (suggestion == "0,1" || current == "true" || current == "false")
        {
            if (value == "1" || value == "true")
                return "1";
            if (value == "0" || value == "false")
                return "0";
            bad(spec, key, "0 or 1 (or true / false)", value);
        }
        double lo = 0, hi = 0, cur = 0;
        const bool ranged = numericRange(suggestion, lo, hi);
        if (ranged || fullNumber(current, cur))
        {
            double v = 0;
            if (!fullNumber(value, v))
                bad(spec, key, "a finite number", value);
            if (ranged && v < lo)
                bad(spec, key, "a number >= " + fmt(lo), value);
            if (ranged && hi == 1 && v > hi)
                bad(spec, key, "a number in [" + fmt(lo) + ", 1]", value);
            return value;
        }
        if (suggestion.find(',') != std::string::npos)
        {
            std::stringstream ss(suggestion);
            std::string option;
            while (std::getline(ss, option, ','))
                if (option == value)
                    return value;
            bad(spec, key, "one of " + suggestion, value);
        }
        return value;
    }

    void checkPlannerParameterReadBack(const ompl::base::Planner &planner, const std::string &spec,
                                       const std::string &key, const std::string &value)
    {
        std::string got;
        double v = 0, g = 0;
        if (!planner.params().getParam(key, got) || !fullNumber(value, v) || !fullNumber(got, g))
            return;
        // OMPL prints doubles with a few digits only: a relative 1e-5 still catches truncated or wrapped integers
        if (std::abs(g - v) > 1e-5 * std::max(1.0, std::abs(v)))
            bad(spec, key,
                "a value the planner can hold (it read back " + got + "; integer parameters take whole numbers "
                "within their type's range)",
                value);
    }
}  // namespace cablenav::problem
