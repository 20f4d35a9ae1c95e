#pragma once

#include <memory>

#include "cablenav/manifold/MotionMap.h"
#include "cablenav/manifold/NavigationConstraint.h"
#include "cablenav/manifold/PoseMotionChecker.h"
#include "cablenav/model/PoseCost.h"
#include "cablenav/problem/Parameters.h"
#include "cablenav/problem/ProblemFile.h"

namespace cablenav::problem
{
    namespace magic
    {
        /// default bound of position coordinates, as a multiple of the largest cable length limit
        constexpr double positionBoundFactor = 1.0;
    }  // namespace magic

    /// \brief What a problem and its parameters fix before any OMPL space exists, in one place: the motion map
    /// (slice at the start, sphere task, free) with its position scale, the pose-space motion checker with its
    /// resolution and required margins (the clearance), the path cost, the position bound. Planning contexts,
    /// the verifier, the costs and Python all use the same instance, so none can disagree on a scale, a
    /// resolution or a metric.
    class TaskSpace
    {
    public:
        /// \param values  resolved parameters (space.position_scale, space.position_bound,
        ///   space.motion_resolution, problem.clearance.*); the defaults otherwise
        TaskSpace(const Problem &problem, const ParameterValues &values);
        /// \brief With the parameters of the problem file's [space] section that apply to every space.
        explicit TaskSpace(const Problem &problem);

        const std::shared_ptr<const model::HexapodModel> &model() const
        {
            return model_;
        }
        const manifold::MotionMap &motion() const
        {
            return motion_;
        }
        /// \brief The planners' motion checker: samples must keep every margin at the clearance.
        const std::shared_ptr<manifold::PoseMotionChecker> &checker() const
        {
            return checker_;
        }
        /// \brief The verifier's checker: the same motion map and resolution, threshold 0 (wrench feasibility).
        manifold::PoseMotionChecker verificationChecker() const;
        const model::PoseCost &cost() const
        {
            return cost_;
        }
        const manifold::Clearance &clearance() const
        {
            return clearance_;
        }
        double positionBound() const
        {
            return positionBound_;
        }
        /// \brief The problem's collision checker (obstacles, cables, platform body), or null without geometry.
        const std::shared_ptr<const collision::CollisionChecker> &collision() const
        {
            return collision_;
        }
        /// \brief The navigation constraint of the problem's formulation on this motion map and clearance.
        std::shared_ptr<manifold::NavigationConstraint> makeConstraint() const;

    private:
        std::shared_ptr<const model::HexapodModel> model_;
        std::string formulation_;
        manifold::MotionMap motion_;
        manifold::Clearance clearance_;
        std::shared_ptr<manifold::PoseMotionChecker> checker_;
        model::PoseCost cost_;
        double positionBound_ = 0;
        std::shared_ptr<const collision::CollisionChecker> collision_;
    };

    /// \brief Position scale default for a problem (length unit per ambient unit).
    double defaultPositionScale(const Problem &problem);
    /// \brief Position bound default (the largest cable length limit).
    double defaultPositionBound(const Problem &problem);
    /// \brief The motion map of a problem (slice at the start, sphere task, or free).
    manifold::MotionMap makeMotionMap(const Problem &problem, double positionScale);
    /// \brief The clearance of a problem (file keys or defaults).
    manifold::Clearance makeClearance(const Problem &problem);
}  // namespace cablenav::problem
