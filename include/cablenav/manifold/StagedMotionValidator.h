#pragma once

#include <atomic>
#include <utility>
#include <vector>

#include <ompl/base/MotionValidator.h>

namespace cablenav::manifold
{
    /// \brief A motion validator whose check has a cheap first stage (a screen) and an expensive rest, and that
    /// tells a motion shown invalid from one it could not decide. The continuation planner screens graph edges
    /// while it searches and runs the whole check only on the edges of a path it is about to return (as a lazy
    /// roadmap planner does), so the path guarantee is the whole check's. OMPL's planners know only checkMotion:
    /// while screening() is on, checkMotion answers by the screen, and planning::LazyConfirmationPlanner runs the
    /// whole check on the motions of the path the planner returns.
    class StagedMotionValidator : public ompl::base::MotionValidator
    {
    public:
        using ompl::base::MotionValidator::MotionValidator;
        using ompl::base::MotionValidator::checkMotion;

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

        /// \brief The whole check, with its verdict, whatever screening() says; with screening() off,
        /// checkMotion(s1, s2) == (checkVerdict(s1, s2) == Valid).
        virtual Verdict checkVerdict(const ompl::base::State *s1, const ompl::base::State *s2) const = 0;

        /// \brief The state halfway along the motion s1 -> s2 as checkVerdict walks it, into \p mid (allocated by the
        /// caller); false when there is none. An Undecided motion can be confirmed as its two halves: the same
        /// motion, each half checked with the whole check's limits. Default: none.
        virtual bool midpoint(const ompl::base::State * /*s1*/, const ompl::base::State * /*s2*/,
                              ompl::base::State * /*mid*/) const
        {
            return false;
        }

        /// \brief The whole check (checkVerdict == Valid); while screening() is on, the screen, false for a motion
        /// refuted() in either direction. Counted as OMPL counts checked motions.
        bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2) const override;

        /// \brief Switch checkMotion (both overloads, in the subclasses that honour it) to the screen. For a planner
        /// whose returned paths are whole-checked afterwards. Atomic: a planner's helper threads may read it while
        /// the planning thread switches it, but it is meant to be switched only between two solves.
        void setScreening(bool on)
        {
            screening_.store(on, std::memory_order_release);
        }
        bool screening() const
        {
            return screening_.load(std::memory_order_acquire);
        }

        /// \brief Remember a motion the whole check refuted: checkMotion rejects it, in either direction, while
        /// screening. The list is not locked: call refute() and clearRefuted() only while no planner checks motions.
        void refute(const ompl::base::State *s1, const ompl::base::State *s2);
        /// \brief s1 -> s2 or s2 -> s1 is a refuted motion (same state values).
        bool refuted(const ompl::base::State *s1, const ompl::base::State *s2) const;
        void clearRefuted()
        {
            refuted_.clear();
        }
        std::size_t refutedCount() const
        {
            return refuted_.size();
        }

    private:
        std::vector<double> values(const ompl::base::State *s) const;

        std::atomic<bool> screening_{false};
        std::vector<std::pair<std::vector<double>, std::vector<double>>> refuted_;
    };

    /// \brief Screening on for the lifetime of this object (and off afterwards, also on an exception).
    class ScreeningScope
    {
    public:
        explicit ScreeningScope(StagedMotionValidator &validator) : validator_(validator)
        {
            validator_.setScreening(true);
        }
        ~ScreeningScope()
        {
            validator_.setScreening(false);
        }
        ScreeningScope(const ScreeningScope &) = delete;
        ScreeningScope &operator=(const ScreeningScope &) = delete;

    private:
        StagedMotionValidator &validator_;
    };
}  // namespace cablenav::manifold
