#pragma once

#include <string>

#include <ompl/base/Planner.h>

namespace cablenav::problem
{
    /// \brief Check a planner parameter before ParamSet::setParam (OMPL's own conversions accept "1e308" as 1 for
    /// an unsigned, anything as false for a bool, and negative ranges): a bool must be 0/1/true/false (returned as
    /// "0"/"1"); an enumeration one of its values; a number a complete finite number, not below the low end of
    /// the parameter's range suggestion (nor above its high end when that is 1: fractions). Returns the value to
    /// set. Throws InputError("parameter \"KEY\" of SPEC: expected ..., got \"VALUE\"").
    std::string checkPlannerParameter(const ompl::base::Planner &planner, const std::string &spec,
                                      const std::string &key, const std::string &value);

    /// \brief After setParam: the planner must read back the number it was given (an integer parameter given 2.5,
    /// or an unsigned given -5, does not). Throws InputError as above.
    void checkPlannerParameterReadBack(const ompl::base::Planner &planner, const std::string &spec,
                                       const std::string &key, const std::string &value);
}  // namespace cablenav::problem
