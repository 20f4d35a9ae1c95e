#include "cablenav/problem/PlanningContext.h"
#include "cablenav/problem/ParameterCheck.h"
#include "cablenav/problem/RememberingCost.h"

#include <memory>
#include <sstream>
#include <ompl/base/ConstrainedSpaceInformation.h>
#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/constraint/AtlasStateSpace.h>
#include <ompl/base/spaces/constraint/ProjectedStateSpace.h>
#include <ompl/base/spaces/constraint/TangentBundleStateSpace.h>

#include "cablenav/Errors.h"
#include "cablenav/manifold/ConstrainedSpaces.h"
#include "cablenav/manifold/MotionCoordinateProjection.h"
#include "cablenav/manifold/NavigationConstraint.h"
#include "cablenav/manifold/NavigationValidityChecker.h"
#include "cablenav/manifold/PoseSpaceMotionValidator.h"
#include "cablenav/model/Pose.h"
#include "cablenav/planning/LazyConfirmationPlanner.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace cablenav::problem
{
    namespace
    {
        ob::RealVectorBounds toBounds(const Eigen::VectorXd &lo, const Eigen::VectorXd &hi)
        {
            ob::RealVectorBounds b(static_cast<unsigned int>(lo.size()));
            for (Eigen::Index j = 0; j < lo.size(); ++j)
            {
                b.setLow(static_cast<unsigned int>(j), lo[j]);
                b.setHigh(static_cast<unsigned int>(j), hi[j]);
            }
            return b;
        }
    }  // namespace

    PlanningContext::PlanningContext(const Problem &problem, const std::string &spec, const ParamMap &params)
      : problem_(problem)
      , spec_(PlannerSpec::parse(spec))
      , values_(problem, spec, params)
      , task_(problem, values_)
      , constraint_(constrained() ? task_.makeConstraint() : nullptr)
      , coordinates_(task_.motion().dimension(), constrained())
      , query_(liftQuery(problem_, task_, constraint_, problem.start, problem.goal))
    {
        buildSpace();
        auto si = setup_->getSpaceInformation();
        applySpaceParameters();

        auto validity = std::make_shared<manifold::NavigationValidityChecker>(
            si, constraint_, task_.checker(), task_.positionBound(), spec_.space != SpaceKind::TangentBundle);
        validity->setCollisionChecker(problem_.collision);  // obstacles, cables, platform body (if any)
        si->setStateValidityChecker(validity);
        if (spec_.space == SpaceKind::PointwiseNaive)
        {
            // the discretisation baseline as the paper criticises it: states checked every 1 % of the extent
            si->setStateValidityCheckingResolution(0.01);
            si->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(si));
        }
        else
        {
            auto motions = std::make_shared<manifold::PoseSpaceMotionValidator>(si, task_.checker(), constrained());
            motions->setCollisionChecker(problem_.collision);
            motions->setConstraint(constraint_);  // null on the pose space
            si->setMotionValidator(motions);
        }

        installQuery();
        setup_->setPlanner(allocatePlanner(spec_, values_));
        configurePlanner(setup_->getPlanner(), spec_, values_);
        // the space's setup registers its default projections: ours replaces them before the planner's setup
        si->setup();
        space_->registerDefaultProjection(std::make_shared<manifold::MotionCoordinateProjection>(
            space_.get(), task_.motion(), task_.positionBound(), constrained()));
        setup_->setup();
    }

    void PlanningContext::buildSpace()
    {
        if (!constrained())
        {
            Eigen::VectorXd lo, hi;
            task_.motion().bounds(task_.positionBound(), lo, hi);
            auto rv = std::make_shared<ob::RealVectorStateSpace>(task_.motion().dimension());
            rv->setBounds(toBounds(lo, hi));
            space_ = rv;
            setup_ = std::make_shared<og::SimpleSetup>(space_);
            return;
        }
        Eigen::VectorXd lo, hi;
        constraint_->ambientBounds(task_.positionBound(), lo, hi);
        auto rv = std::make_shared<ob::RealVectorStateSpace>(constraint_->getAmbientDimension());
        rv->setBounds(toBounds(lo, hi));
        ob::SpaceInformationPtr si;
        switch (spec_.space)
        {
            case SpaceKind::Atlas:
                space_ = std::make_shared<manifold::SanityCheckedSpace<ob::AtlasStateSpace>>(rv, constraint_);
                si = std::make_shared<ob::ConstrainedSpaceInformation>(space_);
                break;
            case SpaceKind::Projected:
                space_ = std::make_shared<manifold::SanityCheckedSpace<ob::ProjectedStateSpace>>(rv, constraint_);
                si = std::make_shared<ob::ConstrainedSpaceInformation>(space_);
                break;
            default:
                space_ = std::make_shared<manifold::SanityCheckedSpace<ob::TangentBundleStateSpace>>(rv, constraint_);
                si = std::make_shared<ob::TangentBundleSpaceInformation>(space_);
                break;
        }
        setup_ = std::make_shared<og::SimpleSetup>(si);
    }

    void PlanningContext::applySpaceParameters()
    {
        // the table only admits these parameters on the spaces that have them (parametersFor)
        const ParamMap p = values_.ownedBy("space");
        auto number = [&](const char *k, const std::function<void(double)> &set) {
            const auto it = p.find(k);
            if (it == p.end())
                return;
            try
            {
                set(parseNumber(std::string("space.") + k, it->second));
            }
            catch (const ompl::Exception &e)
            {
                throw InputError(std::string("space.") + k + ": " + e.what());
            }
        };
        if (!constrained())
            return;
        auto css = space_->as<ob::ConstrainedStateSpace>();
        number("projection_tolerance", [&](double v) { constraint_->setTolerance(v); });
        number("delta", [&](double v) { css->setDelta(v); });
        number("lambda", [&](double v) { css->setLambda(v); });
        if (!hasAtlas(spec_.space))
            return;
        auto atlas = space_->as<ob::AtlasStateSpace>();
        number("rho", [&](double v) { atlas->setRho(v); });
        number("epsilon", [&](double v) { atlas->setEpsilon(v); });
        number("alpha", [&](double v) { atlas->setAlpha(v); });
        number("exploration", [&](double v) { atlas->setExploration(v); });
        number("backoff", [&](double v) { atlas->setBackoff(v); });
        number("max_charts_per_extension",
               [&](double v) { atlas->setMaxChartsPerExtension(static_cast<unsigned int>(v)); });
        if (p.count("separated"))
            atlas->setSeparated(parseBoolean("space.separated", p.at("separated")));
    }

    void PlanningContext::parseSpec(const std::string &spec, std::string &plannerName, SpaceKind &spaceKind)
    {
        const PlannerSpec p = PlannerSpec::parse(spec);
        plannerName = p.planner;
        spaceKind = p.space;
    }

    void PlanningContext::configurePlanner(const ob::PlannerPtr &planner, const PlannerSpec &spec,
                                           const ParameterValues &values) const
    {
        planner->setName(spec.text);
        for (const auto &[name, value] : values.ownedBy(spec.parameterOwner()))
        {
            bool ok = false;
            const std::string checked = checkPlannerParameter(*planner, spec.text, name, value);
            try
            {
                ok = planner->params().setParam(name, checked);
            }
            catch (const std::exception &e)
            {
                throw InputError("parameter \"" + name + "\" of " + spec.text + ": cannot set it to \"" + value +
                                 "\" (" + e.what() + ")");
            }
            if (!ok)
                throw InputError("parameter \"" + name + "\" of " + spec.text + ": cannot set it to \"" + value + "\"");
            checkPlannerParameterReadBack(*planner, spec.text, name, checked);
        }
    }

    ob::PlannerPtr PlanningContext::makePlanner(const std::string &specText, const ParamMap &params) const
    {
        const PlannerSpec spec = PlannerSpec::parse(specText);
        if (spec.space != spec_.space)
            throw InputError("planner \"" + specText + "\" runs on the " + toString(spec.space) +
                             " space, this context is " + toString(spec_.space));
        const ParameterValues values(problem_, specText, params);
        auto planner = allocatePlanner(spec, values);
        configurePlanner(planner, spec, values);
        return planner;
    }

    void PlanningContext::installQuery()
    {
        auto si = setup_->getSpaceInformation();
        auto toState = [&](const Eigen::VectorXd &v) {
            ob::ScopedState<> s(space_);
            for (unsigned int j = 0; j < v.size(); ++j)
                s[j] = v[j];
            return s;
        };
        ob::ScopedState<> start = toState(query_.start);
        auto goal = std::make_shared<ob::GoalStates>(si);
        for (const auto &g : query_.goals)
            goal->addState(toState(g));
        setup_->setStartState(start);
        setup_->setGoal(goal);
        if (hasAtlas(spec_.space))
        {
            // anchor charts at start and goal copies (after setting them, before setup())
            auto atlas = space_->as<ob::AtlasStateSpace>();
            atlas->anchorChart(setup_->getProblemDefinition()->getStartState(0));
            for (std::size_t k = 0; k < goal->getStateCount(); ++k)
                atlas->anchorChart(goal->getState(k));
        }
    }

    void PlanningContext::setQuery(const Pose &start, const Pose &goal)
    {
        query_ = liftQuery(problem_, task_, constraint_, start, goal);
        problem_.start = start;
        problem_.goal = goal;
        setup_->getProblemDefinition()->clearStartStates();
        setup_->getProblemDefinition()->clearSolutionPaths();
        installQuery();
        setup_->getPlanner()->clearQuery();
        setup_->setup();
    }

    const planning::ContinuationPlanner *PlanningContext::continuation() const
    {
        return dynamic_cast<const planning::ContinuationPlanner *>(setup_->getPlanner().get());
    }

    bool PlanningContext::lazyConfirmation(const PlannerSpec &spec, const ParameterValues &values)
    {
        return spec.lazyConfirmable() && values.boolean("space.lazy_confirmation", true);
    }

    ob::PlannerPtr PlanningContext::allocatePlanner(const PlannerSpec &spec, const ParameterValues &values) const
    {
        const auto si = setup_->getSpaceInformation();
        if (!spec.continuation())
        {
            auto planner = allocateOmplPlanner(spec.planner, si);
            if (lazyConfirmation(spec, values))
                return std::make_shared<planning::LazyConfirmationPlanner>(planner);
            return planner;
        }
        auto p = std::make_shared<planning::ContinuationPlanner>(si);
        p->setStrategy(spec.planner == "atlas-astar" ? planning::ContinuationPlanner::Strategy::AStar
                                                     : planning::ContinuationPlanner::Strategy::GreedyBestFirst);
        p->setPeriodicCoordinates(task_.motion().periodicCoordinates());
        // the reduced formulation's Jacobian is [∂F/∂y | diag(K m)]: ψ and the tangent basis eliminate the barriers
        p->setDiagonalAuxiliaryBlock(dynamic_cast<const manifold::ReducedNavigationConstraint *>(constraint_.get()) !=
                                     nullptr);
        // g and h in the problem's metric: the task space's cost, on the poses of the motion coordinates
        const manifold::MotionMap motion = task_.motion();
        const model::PoseCost cost = task_.cost();
        // the poses and rotations of the points it asks about often kept (the same values to the last bit)
        auto remembering = std::make_shared<RememberingCost>(motion, cost);
        p->setCostFunction(
            [remembering](const Eigen::VectorXd &a, const Eigen::VectorXd &b) { return (*remembering)(a, b); });
        // what an Infeasible answer depends on (guarantees.md): clearances, bounds, motion resolution
        planning::ContinuationPlanner::ProofTerms t;
        t.tensionClearance = task_.clearance().tension;
        t.lengthClearance = task_.clearance().length;
        t.lengthUnit = problem_.units;
        Eigen::VectorXd lo, hi;
        motion.bounds(task_.positionBound(), lo, hi);
        std::ostringstream b;
        for (Eigen::Index j = 0; j < lo.size(); ++j)
            b << (j ? ", " : "") << motion.names()[j] << " in [" << lo[j] << ", " << hi[j] << "]";
        b << " (position bound " << task_.positionBound() << " " << problem_.units << ")";
        t.bounds = b.str();
        t.motionResolution = task_.checker()->resolution();
        p->setProofTerms(t);
        return p;
    }

    Eigen::VectorXd PlanningContext::motionCoordinates(const ob::State *s) const
    {
        return coordinates_(s);
    }

    Pose PlanningContext::pose(const ob::State *s) const
    {
        return task_.motion().pose(motionCoordinates(s));
    }

    std::size_t PlanningContext::charts() const
    {
        if (hasAtlas(spec_.space))
            return space_->as<ob::AtlasStateSpace>()->getChartCount();
        return 0;
    }
}  // namespace cablenav::problem
