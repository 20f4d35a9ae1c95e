#pragma once

#include <memory>

#include "cablenav/collision/CollisionChecker.h"
#include "cablenav/manifold/PoseMotionChecker.h"
#include "cablenav/manifold/StagedMotionValidator.h"
#include "cablenav/manifold/StateCoordinates.h"

namespace cablenav::manifold
{
    /// \brief OMPL motion validator for every space: the motion as the robot executes it — the straight segment
    /// in motion coordinates — checked by the PoseMotionChecker, and the end state by the validity checker. Its
    /// screen (StagedMotionValidator) is the end state, the checker's sampled stage and the collision check; the
    /// bounded-step stage comes on top in checkMotion().
    class PoseSpaceMotionValidator : public StagedMotionValidator
    {
    public:
        PoseSpaceMotionValidator(const ompl::base::SpaceInformationPtr &si,
                                 std::shared_ptr<const PoseMotionChecker> checker, bool constrained);

        bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2) const override;
        bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2,
                         std::pair<ompl::base::State *, double> &lastValid) const override;
        bool screenMotion(const ompl::base::State *s1, const ompl::base::State *s2) const override;
        bool screenMotionBetweenValid(const ompl::base::State *s1, const ompl::base::State *s2) const override;
        Verdict checkVerdict(const ompl::base::State *s1, const ompl::base::State *s2) const override;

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
        std::shared_ptr<const PoseMotionChecker> checker_;
        StateCoordinates coordinates_;
    };
}  // namespace cablenav::manifold
