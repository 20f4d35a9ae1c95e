#pragma once

#include <memory>
#include <string>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/SimpleSetup.h>

#include "cablenav/manifold/NavigationConstraint.h"
#include "cablenav/manifold/PoseMotionChecker.h"
#include "cablenav/manifold/StateCoordinates.h"
#include "cablenav/planning/ContinuationPlanner.h"
#include "cablenav/problem/Parameters.h"
#include "cablenav/problem/PlannerRegistry.h"
#include "cablenav/problem/ProblemFile.h"
#include "cablenav/problem/Query.h"
#include "cablenav/problem/TaskSpace.h"

namespace cablenav::problem
{
    namespace magic
    {
        /// output paths: consecutive poses at most this far apart (ambient units: rad, or position / scale)
        constexpr double outputStep = 0.01;
    }  // namespace magic

    /// \brief Assembles everything needed to plan one problem with one (planner, space): the task space
    /// (motion map, checker, cost, bounds), the constraint, the OMPL space and setup with the query (start,
    /// 2π-shifted goal copies), the validity checker, motion validator and projection, and the planner with its
    /// parameters. Construction validates the query (Query) and throws InputError naming what is wrong.
    class PlanningContext
    {
    public:
        /// \param spec  "planner:space" (e.g. "rrtconnect:atlas") or "atlas-astar" / "atlas-gbf"
        /// \param params  parameters by name (owner.name or a bare name; `cablenav params SPEC` lists them);
        ///   the problem's [space] and [planner] sections are applied first
        PlanningContext(const Problem &problem, const std::string &spec, const ParamMap &params = {});

        const Problem &problem() const
        {
            return problem_;
        }
        const std::string &spec() const
        {
            return spec_.text;
        }
        const std::string &plannerName() const
        {
            return spec_.planner;
        }
        SpaceKind spaceKind() const
        {
            return spec_.space;
        }
        bool constrained() const
        {
            return isConstrained(spec_.space);
        }
        const ParameterValues &parameters() const
        {
            return values_;
        }
        const TaskSpace &taskSpace() const
        {
            return task_;
        }
        /// \brief The navigation constraint (null on the pointwise spaces).
        const std::shared_ptr<manifold::NavigationConstraint> &constraint() const
        {
            return constraint_;
        }
        const manifold::MotionMap &motion() const
        {
            return task_.motion();
        }
        const std::shared_ptr<manifold::PoseMotionChecker> &checker() const
        {
            return task_.checker();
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
            return task_.positionBound();
        }
        /// \brief Parameter space.precheck (default true): solve() first tries the det J sign certificate
        /// (model/DetJCertificate.h) and answers Infeasible without searching when it applies.
        bool precheck() const
        {
            return values_.boolean("space.precheck", true);
        }
        /// \brief Parameter space.lazy_confirmation (default true; OMPL's planners except on pointwise-naive): the
        /// planner searches with the motion validator's screen and its returned paths are whole-checked
        /// (planning::LazyConfirmationPlanner).
        bool lazyConfirmation() const
        {
            return lazyConfirmation(spec_, values_);
        }

        /// \brief Motion coordinates y of a state of this context's space.
        Eigen::VectorXd motionCoordinates(const ompl::base::State *s) const;
        /// \brief Pose of a state (angles not wrapped).
        Pose pose(const ompl::base::State *s) const;
        /// \brief Lifted start / goal (the goal copy with k = 0) as ambient vectors.
        const Eigen::VectorXd &startVector() const
        {
            return query_.start;
        }
        const std::vector<Eigen::VectorXd> &goalVectors() const
        {
            return query_.goals;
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
        void buildSpace();
        void applySpaceParameters();
        void installQuery();
        ompl::base::PlannerPtr allocatePlanner(const PlannerSpec &spec, const ParameterValues &values) const;
        static bool lazyConfirmation(const PlannerSpec &spec, const ParameterValues &values);
        void configurePlanner(const ompl::base::PlannerPtr &planner, const PlannerSpec &spec,
                              const ParameterValues &values) const;

        Problem problem_;
        PlannerSpec spec_;
        ParameterValues values_;
        TaskSpace task_;
        std::shared_ptr<manifold::NavigationConstraint> constraint_;
        manifold::StateCoordinates coordinates_;
        ompl::base::StateSpacePtr space_;
        ompl::geometric::SimpleSetupPtr setup_;
        LiftedQuery query_;
    };
}  // namespace cablenav::problem
