#pragma once

#include <memory>

#include "cablenav/collision/CollisionChecker.h"
#include "cablenav/manifold/NavigationConstraint.h"
#include "cablenav/manifold/PoseMotionChecker.h"
#include "cablenav/manifold/StagedMotionValidator.h"
#include "cablenav/manifold/StateCoordinates.h"

namespace cablenav::manifold
{
    /// \brief OMPL motion validator for every space: the motion as the robot executes it — the straight segment
    /// in motion coordinates — checked by the PoseMotionChecker, and the end state by the validity checker. Its
    /// screen (StagedMotionValidator) is the end state, the checker's sampled stage and the collision check; the
    /// bounded-step stage comes on top in checkMotion() (unless screening() is on: then the screen alone).
    class PoseSpaceMotionValidator : public StagedMotionValidator
    {
    public:
        PoseSpaceMotionValidator(const ompl::base::SpaceInformationPtr &si,
                                 std::shared_ptr<const PoseMotionChecker> checker, bool constrained);

        using StagedMotionValidator::checkMotion;
        /// \brief The whole check, or while screening() the screen (a refuted() motion fails at once, lastValid
        /// at s1), with the last valid state backed off from the first violation.
        bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2,
                         std::pair<ompl::base::State *, double> &lastValid) const override;
        bool screenMotion(const ompl::base::State *s1, const ompl::base::State *s2) const override;
        bool screenMotionBetweenValid(const ompl::base::State *s1, const ompl::base::State *s2) const override;
        Verdict checkVerdict(const ompl::base::State *s1, const ompl::base::State *s2) const override;
        /// \brief Halfway along the straight segment in motion coordinates (the short way round); on a constrained
        /// space lifted onto M⁺ in closed form (false when its pose is not wrench-feasible, or without a constraint).
        bool midpoint(const ompl::base::State *s1, const ompl::base::State *s2,
                      ompl::base::State *mid) const override;

        /// \brief The constraint of a constrained space (its states are lifted motion coordinates).
        void setConstraint(std::shared_ptr<const NavigationConstraint> constraint)
        {
            constraint_ = std::move(constraint);
        }

        /// \brief Geometry: a valid motion is then also proven collision-free by conservative advancement
        /// (CollisionChecker), its first contact counting as its first violation.
        void setCollisionChecker(std::shared_ptr<const collision::CollisionChecker> collision)
        {
            collision_ = std::move(collision);
        }

    private:
        /// wrench-feasibility check, then (if that passed) the collision check of the same motion
        SegmentCheck check(const Eigen::VectorXd &y1, const Eigen::VectorXd &y2, bool screen = false) const;

        std::shared_ptr<const collision::CollisionChecker> collision_;
        std::shared_ptr<const NavigationConstraint> constraint_;
        std::shared_ptr<const PoseMotionChecker> checker_;
        StateCoordinates coordinates_;
    };
}  // namespace cablenav::manifold
