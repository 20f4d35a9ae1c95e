#include "cablenav/problem/PlanningContext.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include <ompl/base/ConstrainedSpaceInformation.h>
#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/constraint/AtlasStateSpace.h>
#include <ompl/base/spaces/constraint/ProjectedStateSpace.h>
#include <ompl/base/spaces/constraint/TangentBundleStateSpace.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/est/ProjEST.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/pdst/PDST.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/prm/SPARS.h>
#include <ompl/geometric/planners/prm/SPARStwo.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTXstatic.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/SORRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/sst/SST.h>
#include <ompl/geometric/planners/stride/STRIDE.h>

#include "cablenav/Errors.h"
#include "cablenav/model/Pose.h"
#include "cablenav/planning/ContinuationPlanner.h"
#include "cablenav/problem/CollisionMotion.h"
#include "cablenav/problem/PathVerifier.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace cablenav::problem
{
    namespace
    {
        using Allocator = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr &)>;

        template <class P>
        Allocator alloc()
        {
            return [](const ob::SpaceInformationPtr &si) { return std::make_shared<P>(si); };
        }

        const std::map<std::string, Allocator> &plannerAllocators()
        {
            static const std::map<std::string, Allocator> m = {
                {"rrt", alloc<og::RRT>()},
                {"rrtconnect", alloc<og::RRTConnect>()},
                {"rrtstar", alloc<og::RRTstar>()},
                {"informedrrtstar", alloc<og::InformedRRTstar>()},
                {"sorrtstar", alloc<og::SORRTstar>()},
                {"rrtsharp", alloc<og::RRTsharp>()},
                {"rrtxstatic", alloc<og::RRTXstatic>()},
                {"lazyrrt", alloc<og::LazyRRT>()},
                {"trrt", alloc<og::TRRT>()},
                {"bitrrt", alloc<og::BiTRRT>()},
                {"kpiece1", alloc<og::KPIECE1>()},
                {"bkpiece1", alloc<og::BKPIECE1>()},
                {"lbkpiece1", alloc<og::LBKPIECE1>()},
                {"est", alloc<og::EST>()},
                {"biest", alloc<og::BiEST>()},
                {"projest", alloc<og::ProjEST>()},
                {"sbl", alloc<og::SBL>()},
                {"stride", alloc<og::STRIDE>()},
                {"pdst", alloc<og::PDST>()},
                {"prm", alloc<og::PRM>()},
                {"prmstar", alloc<og::PRMstar>()},
                {"lazyprm", alloc<og::LazyPRM>()},
                {"lazyprmstar", alloc<og::LazyPRMstar>()},
                {"spars", alloc<og::SPARS>()},
                {"spars2", alloc<og::SPARStwo>()},
                {"fmt", alloc<og::FMT>()},
                {"bfmt", alloc<og::BFMT>()},
                {"bitstar", alloc<og::BITstar>()},
                {"abitstar", alloc<og::ABITstar>()},
                {"aitstar", alloc<og::AITstar>()},
                {"sst", alloc<og::SST>()},
            };
            return m;
        }

        const std::map<std::string, SpaceKind> &spaceKinds()
        {
            static const std::map<std::string, SpaceKind> m = {{"atlas", SpaceKind::Atlas},
                                                               {"projected", SpaceKind::Projected},
                                                               {"tangent-bundle", SpaceKind::TangentBundle},
                                                               {"pointwise", SpaceKind::Pointwise},
                                                               {"pointwise-naive", SpaceKind::PointwiseNaive}};
            return m;
        }

        template <class Map>
        std::string joinKeys(const Map &m)
        {
            std::string s;
            for (const auto &kv : m)
                s += (s.empty() ? "" : ", ") + kv.first;
            return s;
        }

        double toNumber(const std::string &key, const std::string &value)
        {
            char *end = nullptr;
            const double v = std::strtod(value.c_str(), &end);
            if (value.empty() || *end != '\0' || !std::isfinite(v))
                throw InputError(key + ": expected a number, got \"" + value + "\"");
            return v;
        }

        bool toBool(const std::string &key, const std::string &value)
        {
            if (value == "1" || value == "true" || value == "yes")
                return true;
            if (value == "0" || value == "false" || value == "no")
                return false;
            throw InputError(key + ": expected true or false, got \"" + value + "\"");
        }

        /// validity: the state is on M⁺ with all margins positive (constrained spaces), or its pose is
        /// feasible (pointwise spaces)
        class NavigationValidityChecker : public ob::StateValidityChecker
        {
        public:
            NavigationValidityChecker(const ob::SpaceInformationPtr &si, const PlanningContext &ctx, bool requireOnManifold)
              : ob::StateValidityChecker(si), ctx_(ctx), requireOnManifold_(requireOnManifold)
            {
                ctx.constraint() ? ctx.constraint()->ambientBounds(ctx.positionBound(), lo_, hi_)
                                 : ctx.motion().bounds(ctx.positionBound(), lo_, hi_);
            }

            bool isValid(const ob::State *s) const override
            {
                if (ctx_.constraint())
                {
                    const auto &x = *s->as<ob::ConstrainedStateSpace::StateType>();
                    if (requireOnManifold_)
                        return ctx_.constraint()->isValidState(x, ctx_.positionBound());
                    // lazy tangent-bundle states are off M until projected: check bounds, branch and pose
                    if (!x.allFinite() || (x.array() < lo_.array()).any() || (x.array() > hi_.array()).any() ||
                        !ctx_.constraint()->inPositiveBranch(x))
                        return false;
                }
                else
                {
                    const Eigen::VectorXd y = ctx_.motionCoordinates(s);
                    if (!y.allFinite() || (y.array() < lo_.array()).any() || (y.array() > hi_.array()).any())
                        return false;
                }
                const Pose q = ctx_.pose(s);
                model::computeFeasibility(*ctx_.problem().model, q, data_);
                // margins above the clearances (on the constrained spaces the barrier bounds say the same), and
                // no contact between platform, cables and obstacles (FCL) when the problem has geometry
                return data_.feasible && (data_.margins - ctx_.checker()->requiredMargins()).minCoeff() > 0 &&
                       collisionFree(ctx_.problem(), q);
            }

        private:
            const PlanningContext &ctx_;
            bool requireOnManifold_;
            Eigen::VectorXd lo_, hi_;
            mutable model::HexapodData data_;
        };

        /// the motion as the robot executes it: the straight segment in motion coordinates, certified with
        /// the closed-form margins (PoseMotionChecker)
        class PoseSpaceMotionValidator : public ob::MotionValidator
        {
        public:
            PoseSpaceMotionValidator(const ob::SpaceInformationPtr &si, const PlanningContext &ctx)
              : ob::MotionValidator(si), ctx_(ctx)
            {
            }

            bool checkMotion(const ob::State *s1, const ob::State *s2) const override
            {
                if (!si_->isValid(s2))
                {
                    ++invalid_;
                    return false;
                }
                const Eigen::VectorXd y1 = ctx_.motionCoordinates(s1), y2 = ctx_.motionCoordinates(s2);
                const bool ok = ctx_.checker()->checkMotion(y1, y2).valid &&
                                checkCollisionMotion(ctx_.problem(), ctx_.motion(), y1, y2).valid;
                ok ? ++valid_ : ++invalid_;
                return ok;
            }

            bool checkMotion(const ob::State *s1, const ob::State *s2, std::pair<ob::State *, double> &lastValid) const override
            {
                auto r = ctx_.checker()->checkMotion(ctx_.motionCoordinates(s1), ctx_.motionCoordinates(s2));
                // the first contact of the motion counts as its first violation (conservative advancement)
                const auto c = checkCollisionMotion(ctx_.problem(), ctx_.motion(), ctx_.motionCoordinates(s1),
                                                    ctx_.motionCoordinates(s2));
                if (!c.valid && (r.valid || c.at < r.firstViolationAt))
                {
                    r.valid = false;
                    r.firstViolationAt = c.at;
                }
                if (r.valid && si_->isValid(s2))
                {
                    ++valid_;
                    return true;
                }
                ++invalid_;
                if (lastValid.first != nullptr)
                {
                    // back off from the first violation and keep the state only if it and its motion are valid
                    double t = r.valid ? 0.9 : std::max(0.0, r.firstViolationAt - 0.05);
                    si_->getStateSpace()->interpolate(s1, s2, t, lastValid.first);
                    if (t <= 0 || !si_->isValid(lastValid.first) ||
                        !ctx_.checker()->checkMotion(ctx_.motionCoordinates(s1), ctx_.motionCoordinates(lastValid.first)).valid ||
                        !checkCollisionMotion(ctx_.problem(), ctx_.motion(), ctx_.motionCoordinates(s1),
                                              ctx_.motionCoordinates(lastValid.first)).valid)
                    {
                        si_->copyState(lastValid.first, s1);
                        t = 0;
                    }
                    lastValid.second = t;
                }
                else
                    lastValid.second = r.valid ? 0.9 : std::max(0.0, r.firstViolationAt - 0.05);
                return false;
            }

        private:
            const PlanningContext &ctx_;
        };
        /// KPIECE, SBL, ProjEST, PDST, ... project onto the motion coordinates (at most the first three). OMPL
        /// 1.5.2's default projection of a small RealVectorStateSpace aborts inside libompl (an Eigen resize
        /// assertion), and on the constrained spaces a random projection of the barrier variables says little.
        class MotionCoordinateProjection : public ob::ProjectionEvaluator
        {
        public:
            MotionCoordinateProjection(const ob::StateSpace *space, const PlanningContext &ctx)
              : ob::ProjectionEvaluator(space), ctx_(ctx), dim_(std::min(3u, ctx.motion().dimension()))
            {
                Eigen::VectorXd lo, hi;
                ctx.motion().bounds(ctx.positionBound(), lo, hi);
                cellSizes_.resize(dim_);
                for (unsigned int j = 0; j < dim_; ++j)
                    cellSizes_[j] = (hi[j] - lo[j]) / 20.0;
            }
            unsigned int getDimension() const override
            {
                return dim_;
            }
            void defaultCellSizes() override
            {
            }
            void project(const ob::State *state, Eigen::Ref<Eigen::VectorXd> projection) const override
            {
                projection = ctx_.motionCoordinates(state).head(dim_);
            }

        private:
            const PlanningContext &ctx_;
            unsigned int dim_;
        };
    }  // namespace

    std::string toString(SpaceKind k)
    {
        for (const auto &kv : spaceKinds())
            if (kv.second == k)
                return kv.first;
        return "?";
    }

    const std::vector<std::string> &plannerNames()
    {
        static const std::vector<std::string> names = [] {
            std::vector<std::string> n{"atlas-astar", "atlas-gbf"};
            for (const auto &kv : plannerAllocators())
                n.push_back(kv.first);
            return n;
        }();
        return names;
    }

    const std::vector<std::string> &spaceNames()
    {
        static const std::vector<std::string> names = [] {
            std::vector<std::string> n;
            for (const auto &kv : spaceKinds())
                n.push_back(kv.first);
            return n;
        }();
        return names;
    }

    double defaultPositionScale(const Problem &problem)
    {
        return manifold::magic::defaultPositionScaleFraction * problem.model->characteristicLength();
    }

    manifold::MotionMap makeMotionMap(const Problem &problem, double positionScale)
    {
        switch (problem.motion)
        {
            case MotionType::Free:
                return manifold::MotionMap::free(positionScale);
            case MotionType::Slice:
                return manifold::MotionMap::slice(problem.start, problem.fixed, positionScale);
            case MotionType::Sphere:
                return manifold::MotionMap::sphere(problem.sphere.center, problem.sphere.radius,
                                                   problem.sphere.torsionFree);
        }
        throw InputError("unknown motion");
    }

    manifold::Clearance makeClearance(const Problem &problem)
    {
        manifold::Clearance c = manifold::Clearance::defaults(*problem.model);
        if (problem.clearanceTension >= 0)
            c.tension = problem.clearanceTension;
        if (problem.clearanceLength >= 0)
            c.length = problem.clearanceLength;
        return c;
    }

    PlanningContext::PlanningContext(const Problem &problem, const std::string &spec, const ParamMap &params)
      : problem_(problem), spec_(spec)
    {
        parseSpec(spec, plannerName_, spaceKind_);

        ParamMap all = gatherParams(problem, plannerName_, spec, params);
        double positionScale = defaultPositionScale(problem);
        if (all.count("position_scale"))
            positionScale = toNumber("position_scale", all["position_scale"]);
        if (!(positionScale > 0))
            throw InputError("position_scale: expected a positive number");
        positionBound_ = magic::positionBoundFactor * problem.model->limits().lengthHi.maxCoeff();
        if (all.count("position_bound"))
            positionBound_ = toNumber("position_bound", all["position_bound"]);
        motion_ = makeMotionMap(problem, positionScale);
        checker_ = std::make_shared<manifold::PoseMotionChecker>(problem.model, motion_);
        if (all.count("motion_resolution"))
            checker_->setResolution(toNumber("motion_resolution", all["motion_resolution"]));

        // motions stay in C_kappa like the states: margins >= clearance (a hair below: lifted states sit on it
        // within the projection tolerance)
        {
            const manifold::Clearance cl = makeClearance(problem);
            Margins req;
            req.head<12>().setConstant(cl.length * (1 - 1e-6));
            req.tail<12>().setConstant(cl.tension * (1 - 1e-6));
            checker_->setRequiredMargins(req);
        }

        prepareQuery(problem.start, problem.goal);

        if (constrained())
        {
            Eigen::VectorXd lo, hi;
            constraint_->ambientBounds(positionBound_, lo, hi);
            auto rv = std::make_shared<ob::RealVectorStateSpace>(constraint_->getAmbientDimension());
            ob::RealVectorBounds b(constraint_->getAmbientDimension());
            for (unsigned int j = 0; j < constraint_->getAmbientDimension(); ++j)
            {
                b.setLow(j, lo[j]);
                b.setHigh(j, hi[j]);
            }
            rv->setBounds(b);
            ob::SpaceInformationPtr si;
            switch (spaceKind_)
            {
                case SpaceKind::Atlas:
                    space_ = std::make_shared<ob::AtlasStateSpace>(rv, constraint_);
                    si = std::make_shared<ob::ConstrainedSpaceInformation>(space_);
                    break;
                case SpaceKind::Projected:
                    space_ = std::make_shared<ob::ProjectedStateSpace>(rv, constraint_);
                    si = std::make_shared<ob::ConstrainedSpaceInformation>(space_);
                    break;
                default:
                    space_ = std::make_shared<ob::TangentBundleStateSpace>(rv, constraint_);
                    si = std::make_shared<ob::TangentBundleSpaceInformation>(space_);
                    break;
            }
            setup_ = std::make_shared<og::SimpleSetup>(si);
        }
        else
        {
            Eigen::VectorXd ylo, yhi;
            motion_.bounds(positionBound_, ylo, yhi);
            auto rv = std::make_shared<ob::RealVectorStateSpace>(motion_.dimension());
            ob::RealVectorBounds b(motion_.dimension());
            for (unsigned int j = 0; j < motion_.dimension(); ++j)
            {
                b.setLow(j, ylo[j]);
                b.setHigh(j, yhi[j]);
            }
            rv->setBounds(b);
            space_ = rv;
            setup_ = std::make_shared<og::SimpleSetup>(space_);
        }
        auto si = setup_->getSpaceInformation();
        applyParams(all);

        si->setStateValidityChecker(
            std::make_shared<NavigationValidityChecker>(si, *this, spaceKind_ != SpaceKind::TangentBundle));
        if (spaceKind_ == SpaceKind::PointwiseNaive)
        {
            // the discretisation baseline as the paper criticises it: states checked every 1 % of the extent
            si->setStateValidityCheckingResolution(0.01);
            si->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(si));
        }
        else
            si->setMotionValidator(std::make_shared<PoseSpaceMotionValidator>(si, *this));

        installQuery();
        setup_->setPlanner(allocatePlanner(si, plannerName_));
        configurePlanner(setup_->getPlanner(), spec, all);
        // the space's setup registers its default projections: ours replaces them before the planner's setup
        si->setup();
        space_->registerDefaultProjection(std::make_shared<MotionCoordinateProjection>(space_.get(), *this));
        setup_->setup();
    }

    void PlanningContext::parseSpec(const std::string &spec, std::string &plannerName, SpaceKind &spaceKind)
    {
        const auto colon = spec.find(':');
        if (spec == "atlas-astar" || spec == "atlas-gbf")
        {
            plannerName = spec;
            spaceKind = SpaceKind::Atlas;
        }
        else
        {
            plannerName = spec.substr(0, colon);
            const std::string space = colon == std::string::npos ? "atlas" : spec.substr(colon + 1);
            if (plannerName == "atlas-astar" || plannerName == "atlas-gbf")
            {
                if (space != "atlas")
                    throw InputError("planner \"" + spec + "\": the continuation planner runs on the atlas space only");
            }
            else if (plannerAllocators().count(plannerName) == 0)
                throw InputError("unknown planner \"" + plannerName + "\" in \"" + spec +
                                 "\": expected atlas-astar, atlas-gbf or one of " + joinKeys(plannerAllocators()) +
                                 " followed by :space");
            const auto it = spaceKinds().find(space);
            if (it == spaceKinds().end())
                throw InputError("unknown space \"" + space + "\" in \"" + spec + "\": expected one of " +
                                 joinKeys(spaceKinds()));
            spaceKind = it->second;
        }

    }

    ParamMap PlanningContext::gatherParams(const Problem &problem, const std::string &plannerName,
                                           const std::string &spec, const ParamMap &params)
    {
        // [space] section, then [planner] keys for this planner, then explicit ones
        ParamMap all;
        for (const auto &kv : problem.sections)
        {
            if (kv.first.rfind("space.", 0) == 0)
                all[kv.first.substr(6)] = kv.second;
            for (const std::string &prefix : {plannerName + ".", spec + "."})
                if (kv.first.rfind("planner." + prefix, 0) == 0)
                    all[kv.first.substr(8 + prefix.size())] = kv.second;
        }
        for (const auto &kv : params)
            all[kv.first] = kv.second;

        return all;
    }

    void PlanningContext::configurePlanner(const ob::PlannerPtr &planner, const std::string &spec, const ParamMap &all) const
    {
        planner->setName(spec);
        // the parameters that are not the space's belong to the planner
        for (const auto &kv : all)
        {
            static const std::vector<std::string> spaceKeys{"rho", "epsilon", "alpha", "exploration", "delta", "lambda",
                                                            "max_charts_per_extension", "separated", "backoff",
                                                            "position_scale", "position_bound", "motion_resolution"};
            if (std::find(spaceKeys.begin(), spaceKeys.end(), kv.first) != spaceKeys.end())
                continue;
            if (!planner->params().hasParam(kv.first))
            {
                std::vector<std::string> names;
                planner->params().getParamNames(names);
                std::string list;
                for (const auto &n : names)
                    list += (list.empty() ? "" : ", ") + n;
                throw InputError("unknown parameter \"" + kv.first + "\" for " + spec +
                                 ": expected a space parameter (rho, epsilon, alpha, exploration, delta, lambda, "
                                 "max_charts_per_extension, separated, backoff, position_scale, position_bound, "
                                 "motion_resolution) or a planner parameter (" + list + ")");
            }
            bool ok = false;
            try
            {
                ok = planner->params().setParam(kv.first, kv.second);
            }
            catch (const std::exception &e)
            {
                throw InputError("parameter \"" + kv.first + "\" of " + spec + ": cannot set it to \"" + kv.second +
                                 "\" (" + e.what() + ")");
            }
            if (!ok)
                throw InputError("parameter \"" + kv.first + "\" of " + spec + ": cannot set it to \"" + kv.second + "\"");
        }
    }

    ob::PlannerPtr PlanningContext::makePlanner(const std::string &spec, const ParamMap &params) const
    {
        std::string name;
        SpaceKind kind;
        parseSpec(spec, name, kind);
        if (kind != spaceKind_)
            throw InputError("planner \"" + spec + "\" runs on the " + toString(kind) + " space, this context is " +
                             toString(spaceKind_));
        auto planner = allocatePlanner(setup_->getSpaceInformation(), name);
        configurePlanner(planner, spec, gatherParams(problem_, name, spec, params));
        return planner;
    }

    void PlanningContext::prepareQuery(const Pose &start, const Pose &goal)
    {
        // --- the query
        const double taskTol = 1e-6;
        if (motion_.residual(start) > taskTol)
            throw InputError(problem_.file + ": start: the start pose is not on the " + toString(problem_.motion) +
                             " task (residual " + std::to_string(motion_.residual(start)) + ")");
        if (motion_.residual(goal) > taskTol)
            throw InputError(problem_.file + ": goal: the goal pose is not on the " + toString(problem_.motion) +
                             " task" +
                             (problem_.motion == MotionType::Slice ? " (its fixed coordinates differ from the start's)"
                                                                  : "") +
                             " (residual " + std::to_string(motion_.residual(goal)) + ")");
        {
            const Pose d = manifold::PoseMotionChecker::poseDifference(start, goal);
            if (checker_->poseStepLength(d) < 1e-9)
                throw InputError(problem_.file + ": start and goal are the same pose: nothing to plan");
        }

        const Eigen::VectorXd ys = motion_.coordinates(start);
        Eigen::VectorXd yg = motion_.coordinates(goal);
        Eigen::VectorXd ylo, yhi;
        motion_.bounds(positionBound_, ylo, yhi);
        // goal copies: every 2π shift of the periodic coordinates that stays within the bounds
        std::vector<Eigen::VectorXd> goalYs{yg};
        for (int j : motion_.periodicCoordinates())
        {
            std::vector<Eigen::VectorXd> more;
            for (const auto &g : goalYs)
                for (int k : {-1, 1})
                {
                    Eigen::VectorXd c = g;
                    c[j] += 2 * M_PI * k;
                    if (c[j] >= ylo[j] && c[j] <= yhi[j])
                        more.push_back(c);
                }
            goalYs.insert(goalYs.end(), more.begin(), more.end());
        }

        {
            // every space plans in C_kappa: start and goal must be in it
            const auto c = manifold::makeNavigationConstraint(problem_.manifold, problem_.model, motion_, makeClearance(problem_));
            for (const auto &[what, q] : {std::pair<std::string, Pose>{"start", start}, {"goal", goal}})
            {
                const std::string why = c->liftFailure(q);
                if (!why.empty())
                    throw InputError(problem_.file + ": " + what + ": " + why);
                if (problem_.collision)
                {
                    const auto pc = problem_.collision->checkPose(q);
                    if (pc.collides)
                        throw InputError(problem_.file + ": " + what + ": expected a collision-free pose, but " +
                                         pc.bodyA + " and " + pc.bodyB + " are in contact");
                }
            }
            if (constrained() && !constraint_)
                constraint_ = c;
        }
        if (constrained())
        {
            start_ = Eigen::VectorXd(constraint_->getAmbientDimension());
            constraint_->lift(ys, start_);
            goals_.clear();
            for (const auto &g : goalYs)
            {
                Eigen::VectorXd x(constraint_->getAmbientDimension());
                constraint_->lift(g, x);
                goals_.push_back(x);
            }
        }
        else
        {
            start_ = ys;
            goals_ = goalYs;
        }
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
        ob::ScopedState<> start = toState(start_);
        auto goal = std::make_shared<ob::GoalStates>(si);
        for (const auto &g : goals_)
            goal->addState(toState(g));
        setup_->setStartState(start);
        setup_->setGoal(goal);
        if (spaceKind_ == SpaceKind::Atlas || spaceKind_ == SpaceKind::TangentBundle)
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
        for (const Pose *q : {&start, &goal})
            if (!q->allFinite() || (*q)[4] < 0 || (*q)[4] > M_PI)
                throw InputError("query: expected finite poses x y z phi theta sigma with theta in [0, pi]");
        prepareQuery(start, goal);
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

    void PlanningContext::applyParams(const ParamMap &all)
    {
        auto num = [&](const char *k, const std::function<void(double)> &set) {
            auto it = all.find(k);
            if (it == all.end())
                return;
            try
            {
                set(toNumber(k, it->second));
            }
            catch (const ompl::Exception &e)
            {
                throw InputError(std::string(k) + ": " + e.what());
            }
        };
        if (!constrained())
        {
            for (const char *k : {"rho", "epsilon", "alpha", "exploration", "lambda", "max_charts_per_extension",
                                  "separated", "backoff", "delta"})
                if (all.count(k))
                    throw InputError(std::string(k) + ": an atlas/constrained-space parameter, but the space is " +
                                     toString(spaceKind_));
            return;
        }
        auto css = space_->as<ob::ConstrainedStateSpace>();
        num("delta", [&](double v) { css->setDelta(v); });
        num("lambda", [&](double v) { css->setLambda(v); });
        const bool atlasLike = spaceKind_ == SpaceKind::Atlas || spaceKind_ == SpaceKind::TangentBundle;
        for (const char *k : {"rho", "epsilon", "alpha", "exploration", "max_charts_per_extension", "separated", "backoff"})
            if (all.count(k) && !atlasLike)
                throw InputError(std::string(k) + ": an atlas parameter, but the space is " + toString(spaceKind_));
        if (!atlasLike)
            return;
        auto atlas = space_->as<ob::AtlasStateSpace>();
        num("rho", [&](double v) { atlas->setRho(v); });
        num("epsilon", [&](double v) { atlas->setEpsilon(v); });
        num("alpha", [&](double v) { atlas->setAlpha(v); });
        num("exploration", [&](double v) { atlas->setExploration(v); });
        num("backoff", [&](double v) { atlas->setBackoff(v); });
        num("max_charts_per_extension", [&](double v) { atlas->setMaxChartsPerExtension(static_cast<unsigned int>(v)); });
        if (all.count("separated"))
            atlas->setSeparated(toBool("separated", all.at("separated")));
    }

    ob::PlannerPtr PlanningContext::allocatePlanner(const ob::SpaceInformationPtr &si, const std::string &plannerName) const
    {
        if (plannerName == "atlas-astar" || plannerName == "atlas-gbf")
        {
            auto p = std::make_shared<planning::ContinuationPlanner>(si);
            p->setStrategy(plannerName == "atlas-astar" ? planning::ContinuationPlanner::Strategy::AStar
                                                         : planning::ContinuationPlanner::Strategy::GreedyBestFirst);
            p->setPeriodicCoordinates(motion_.periodicCoordinates());
            const unsigned int m = motion_.dimension();
            const double scale = defaultPositionScale(problem_);
            p->setCostFunction([this, m, scale](const Eigen::VectorXd &a, const Eigen::VectorXd &b) {
                return stepCost(problem_.cost, problem_.sphere.center, problem_.sphere.radius,
                                motion_.pose(a.head(m)), motion_.pose(b.head(m)), scale);
            });
            return p;
        }
        return plannerAllocators().at(plannerName)(si);
    }

    Eigen::VectorXd PlanningContext::motionCoordinates(const ob::State *s) const
    {
        const unsigned int m = motion_.dimension();
        if (constraint_)
            return s->as<ob::ConstrainedStateSpace::StateType>()->head(m);
        Eigen::VectorXd y(m);
        const auto *rv = s->as<ob::RealVectorStateSpace::StateType>();
        for (unsigned int j = 0; j < m; ++j)
            y[j] = rv->values[j];
        return y;
    }

    Pose PlanningContext::pose(const ob::State *s) const
    {
        return motion_.pose(motionCoordinates(s));
    }

    std::size_t PlanningContext::charts() const
    {
        if (spaceKind_ == SpaceKind::Atlas || spaceKind_ == SpaceKind::TangentBundle)
            return space_->as<ob::AtlasStateSpace>()->getChartCount();
        return 0;
    }
}  // namespace cablenav::problem
