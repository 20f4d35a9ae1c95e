#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/SimpleSetup.h>

#include "cablenav/manifold/NavigationConstraint.h"
#include "cablenav/manifold/PoseMotionChecker.h"
#include "cablenav/planning/ContinuationPlanner.h"
#include "cablenav/problem/ProblemFile.h"

namespace cablenav::problem
{
    /// \brief Parameters by name, as strings (problem-file sections, CLI, Python keyword arguments).
    using ParamMap = std::map<std::string, std::string>;

    namespace magic
    {
        /// output paths: consecutive poses at most this far apart (ambient units: rad, or position / scale)
        constexpr double outputStep = 0.01;
        /// default bound of position coordinates, as a multiple of the largest cable length limit
        constexpr double positionBoundFactor = 1.0;
    }  // namespace magic

    /// \brief Kinds of state space a planner runs on ("planner:space").
    enum class SpaceKind
    {
        Atlas,           ///< ompl::base::AtlasStateSpace on the navigation constraint
        Projected,       ///< ompl::base::ProjectedStateSpace
        TangentBundle,   ///< ompl::base::TangentBundleStateSpace
        Pointwise,       ///< motion coordinates, closed-form validity, pose-space motion validator
        PointwiseNaive   ///< motion coordinates, closed-form validity, OMPL's discrete motion checks (1 %)
    };

    std::string toString(SpaceKind k);

    /// \brief The planner names accepted before ":space" (OMPL geometric planners, lower case), and the
    /// continuation planner names (atlas-astar, atlas-gbf) that need no space.
    const std::vector<std::string> &plannerNames();
    const std::vector<std::string> &spaceNames();

    /// \brief Everything needed to plan one problem with one (planner, space): the constraint, the OMPL space
    /// and setup with start, goal copies (2π-shifted), validity checker and pose-space motion validator.
    /// Construction validates the query (feasible, distinct start and goal, on the motion constraint) and
    /// throws InputError with a message naming what is wrong.
    class PlanningContext
    {
    public:
        /// \param spec  "planner:space" (e.g. "rrtconnect:atlas") or "atlas-astar" / "atlas-gbf"
        /// \param params  space parameters (rho, epsilon, alpha, exploration, delta, lambda,
        ///   max_charts_per_extension, separated, position_scale, position_bound, motion_resolution) and planner
        ///   parameters (by OMPL name, e.g. range); unknown names are an error. Problem sections [space] and
        ///   [planner] are applied first, then params.
        PlanningContext(const Problem &problem, const std::string &spec, const ParamMap &params = {});

        const Problem &problem() const
        {
            return problem_;
        }
        const std::string &spec() const
        {
            return spec_;
        }
        const std::string &plannerName() const
        {
            return plannerName_;
        }
        SpaceKind spaceKind() const
        {
            return spaceKind_;
        }
        bool constrained() const
        {
            return spaceKind_ != SpaceKind::Pointwise && spaceKind_ != SpaceKind::PointwiseNaive;
        }
        /// \brief The navigation constraint (null on the pointwise spaces).
        const std::shared_ptr<manifold::NavigationConstraint> &constraint() const
        {
            return constraint_;
        }
        const manifold::MotionMap &motion() const
        {
            return motion_;
        }
        const std::shared_ptr<manifold::PoseMotionChecker> &checker() const
        {
            return checker_;
        }
        const ompl::geometric::SimpleSetupPtr &setup() const
        {
            return setup_;
        }
        ompl::base::SpaceInformationPtr spaceInformation() const
        {
            return setup_->getSpaceInformation();
        }
        double positionBound() const
        {
            return positionBound_;
        }

        /// \brief Motion coordinates y of a state of this context's space.
        Eigen::VectorXd motionCoordinates(const ompl::base::State *s) const;
        /// \brief Pose of a state (angles not wrapped).
        Pose pose(const ompl::base::State *s) const;
        /// \brief Lifted start / goal (the goal copy with k = 0) as ambient vectors.
        const Eigen::VectorXd &startVector() const
        {
            return start_;
        }
        const std::vector<Eigen::VectorXd> &goalVectors() const
        {
            return goals_;
        }
        /// \brief Number of charts of the atlas (0 for other spaces).
        std::size_t charts() const;

        /// \brief A new query on the same problem: validates and lifts start and goal (as at construction) and
        /// clears the planner's query only, so that an atlas built by earlier queries is reused.
        void setQuery(const Pose &start, const Pose &goal);

        /// \brief Another planner on this context's space (for benchmarks): \p spec must name the same space;
        /// its [planner] parameters and \p params are applied; its name is set to \p spec.
        ompl::base::PlannerPtr makePlanner(const std::string &spec, const ParamMap &params = {}) const;

        /// \brief Split "planner:space" (or atlas-astar / atlas-gbf); throws InputError on unknown names.
        static void parseSpec(const std::string &spec, std::string &plannerName, SpaceKind &spaceKind);

        /// \brief The continuation planner of this context (atlas-astar / atlas-gbf), or null.
        const planning::ContinuationPlanner *continuation() const;

    private:
        void applyParams(const ParamMap &params);
        void prepareQuery(const Pose &start, const Pose &goal);
        void installQuery();
        ompl::base::PlannerPtr allocatePlanner(const ompl::base::SpaceInformationPtr &si, const std::string &plannerName) const;
        static ParamMap gatherParams(const Problem &problem, const std::string &plannerName, const std::string &spec,
                                     const ParamMap &params);
        void configurePlanner(const ompl::base::PlannerPtr &planner, const std::string &spec, const ParamMap &all) const;

        Problem problem_;
        std::string spec_, plannerName_;
        SpaceKind spaceKind_ = SpaceKind::Atlas;
        manifold::MotionMap motion_;
        std::shared_ptr<manifold::NavigationConstraint> constraint_;
        std::shared_ptr<manifold::PoseMotionChecker> checker_;
        ompl::base::StateSpacePtr space_;
        ompl::geometric::SimpleSetupPtr setup_;
        double positionBound_ = 0;
        Eigen::VectorXd start_;
        std::vector<Eigen::VectorXd> goals_;
    };

    /// \brief Position scale default for a problem (length unit per ambient unit).
    double defaultPositionScale(const Problem &problem);
    /// \brief The motion map of a problem (slice at the start, sphere task, or free).
    manifold::MotionMap makeMotionMap(const Problem &problem, double positionScale);
    /// \brief The clearance of a problem (file keys or defaults).
    manifold::Clearance makeClearance(const Problem &problem);
    /// \brief Default bound of the position coordinates of a problem (length unit): positionBoundFactor times the
    /// largest cable length limit.
    double defaultPositionBound(const Problem &problem);
}  // namespace cablenav::problem
