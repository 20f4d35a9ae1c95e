#pragma once

#include <ompl/base/MotionValidator.h>

namespace cablenav::manifold
{
    /// \brief A motion validator whose check has a cheap first stage (a screen) and an expensive rest, and that
    /// tells a motion shown invalid from one it could not decide. The continuation planner screens graph edges
    /// while it searches and runs the whole check only on the edges of a path it is about to return (as a lazy
    /// roadmap planner does), so the path guarantee is the whole check's.
    class StagedMotionValidator : public ompl::base::MotionValidator
    {
    public:
        using ompl::base::MotionValidator::MotionValidator;

        enum class Verdict
        {
            Invalid,    ///< a sample of the motion (or its end state) violates a constraint
            Undecided,  ///< the check reached its limits without a violating sample: not valid, not shown invalid
            Valid       ///< the whole check passed: what checkMotion(s1, s2) returns true for
        };

        /// \brief The first stage alone: false only if checkMotion(s1, s2) is false too (same samples).
        virtual bool screenMotion(const ompl::base::State *s1, const ompl::base::State *s2) const = 0;

        /// \brief screenMotion for two states the caller knows to be valid (si->isValid true for both, as the
        /// continuation planner knows of its chart centres): the end state is not checked again.
        virtual bool screenMotionBetweenValid(const ompl::base::State *s1, const ompl::base::State *s2) const
        {
            return screenMotion(s1, s2);
        }

        /// \brief The whole check, with its verdict; checkMotion(s1, s2) == (checkVerdict(s1, s2) == Valid).
        virtual Verdict checkVerdict(const ompl::base::State *s1, const ompl::base::State *s2) const = 0;
    };
}  // namespace cablenav::manifold
