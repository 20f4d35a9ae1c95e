#pragma once

#include <cstddef>
#include <vector>

#include "cablenav/manifold/StagedMotionValidator.h"
#include "cablenav/planning/PlannerWrapper.h"

namespace cablenav::planning
{
    namespace magic
    {
        /// an Undecided motion of a path is confirmed as its halves, down to pieces of 2⁻ᵈ of it (the whole check's
        /// limits are per motion: a long motion can exhaust them where its pieces do not)
        constexpr int confirmationSplitDepth = 4;
    }  // namespace magic

    /// \brief Lazy confirmation for an OMPL planner that knows only checkMotion: while the planner it wraps
    /// searches, the space's manifold::StagedMotionValidator answers checkMotion by its screen; a path the planner
    /// returns is whole-checked motion by motion (the straight pose segments between consecutive states, as the
    /// validator checks them) before it is returned; a motion the whole check leaves Undecided is checked again as
    /// its two halves (recursively, magic::confirmationSplitDepth), and the returned path then has the halfway
    /// states in it: the same straight motion, each piece whole-checked. A refuted motion is remembered (the screen rejects it from then
    /// on), the planner's solutions and its tree or roadmap are cleared, and it searches again until the termination
    /// condition: a path in the problem definition after solve() is made of motions that passed the whole check,
    /// and a termination before one is confirmed leaves none (TIMEOUT). Without a staged validator it runs the
    /// planner as it is. For the runs: the same name, parameters, progress properties and planner data as the
    /// wrapped planner (PlannerWrapper).
    class LazyConfirmationPlanner : public PlannerWrapper
    {
    public:
        explicit LazyConfirmationPlanner(const ompl::base::PlannerPtr &inner);

        ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
        /// \brief Clears the planner it wraps and forgets the refuted motions.
        void clear() override;
        /// \brief Whole checks run on the motions of returned paths in the last solve(), and how many failed.
        std::size_t motionConfirmations() const
        {
            return confirmations_;
        }
        std::size_t motionsRefuted() const
        {
            return refuted_;
        }
        /// \brief Searches of the last solve() (1 + the searches started again after a refuted motion).
        std::size_t searches() const
        {
            return searches_;
        }

    private:
        /// the validator of the space, if it is staged
        manifold::StagedMotionValidator *staged() const;
        /// whole-check the solutions in the problem definition, best first; keep the first whose motions all pass
        /// (as the only one), refute the first failing motion of each other; the kept one's status, or UNKNOWN
        ompl::base::PlannerStatus::StatusType confirmSolutions(manifold::StagedMotionValidator &validator);
        /// the whole check on each motion of a path, stopping at (and refuting) the first that fails; the confirmed
        /// path (with the states that split Undecided motions), or null
        ompl::base::PathPtr confirmPath(manifold::StagedMotionValidator &validator, const ompl::base::Path &path);
        /// a → b whole-checked, split while Undecided; appends the states after a to \p out
        bool confirmMotion(const manifold::StagedMotionValidator &validator, const ompl::base::State *a,
                           const ompl::base::State *b, int depth, std::vector<ompl::base::State *> &out);

        std::size_t confirmations_ = 0, refuted_ = 0, searches_ = 0;
    };
}  // namespace cablenav::planning
