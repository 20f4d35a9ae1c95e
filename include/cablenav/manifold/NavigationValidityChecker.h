#pragma once

#include <memory>

#include <Eigen/Core>
#include <ompl/base/StateValidityChecker.h>

#include "cablenav/collision/CollisionChecker.h"
#include "cablenav/manifold/NavigationConstraint.h"
#include "cablenav/manifold/PoseMotionChecker.h"
#include "cablenav/manifold/StateCoordinates.h"
#include "cablenav/model/Feasibility.h"

namespace cablenav::manifold
{
    /// \brief OMPL validity of a state: within the ambient bounds, on M⁺ (constrained spaces; lazily projected
    /// tangent-bundle states only in bounds and in the positive branch), and its pose wrench-feasible with every
    /// margin above the checker's required margins (the clearance).
    class NavigationValidityChecker : public ompl::base::StateValidityChecker
    {
    public:
        /// \param constraint  the navigation constraint, or null on the pose (pointwise) spaces
        /// \param requireOnManifold  false on the tangent bundle, whose states are off M until projected
        NavigationValidityChecker(const ompl::base::SpaceInformationPtr &si,
                                  std::shared_ptr<const NavigationConstraint> constraint,
                                  std::shared_ptr<const PoseMotionChecker> checker, double positionBound,
                                  bool requireOnManifold);

        bool isValid(const ompl::base::State *s) const override;

        /// \brief Geometry (obstacles, cables, platform body): a valid state is then also collision-free (FCL).
        void setCollisionChecker(std::shared_ptr<const collision::CollisionChecker> collision)
        {
            collision_ = std::move(collision);
        }

    private:
        std::shared_ptr<const collision::CollisionChecker> collision_;
        std::shared_ptr<const NavigationConstraint> constraint_;
        std::shared_ptr<const PoseMotionChecker> checker_;
        StateCoordinates coordinates_;
        double positionBound_;
        bool requireOnManifold_;
        Eigen::VectorXd lo_, hi_;
        mutable model::HexapodData data_;
    };
}  // namespace cablenav::manifold
