// The continuation planner on textbook manifolds (sphere, torus, 3-sphere) and on the paper's queries.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include <Eigen/QR>
#include <gtest/gtest.h>
#include <ompl/base/ConstrainedSpaceInformation.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/constraint/AtlasStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include "TestUtil.h"
#include "cablenav/manifold/StagedMotionValidator.h"
#include "cablenav/planning/DiagonalBlockNullBasis.h"
#include "cablenav/planning/ContinuationPlanner.h"
#include "cablenav/problem/Planning.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace cablenav;
using planning::ContinuationPlanner;

namespace
{
    /// unit sphere S^(n-1) in R^n
    class SphereConstraint : public ob::Constraint
    {
    public:
        explicit SphereConstraint(unsigned int n) : ob::Constraint(n, 1)
        {
        }
        void function(const Eigen::Ref<const Eigen::VectorXd> &x, Eigen::Ref<Eigen::VectorXd> out) const override
        {
            out[0] = x.norm() - 1;
        }
        void jacobian(const Eigen::Ref<const Eigen::VectorXd> &x, Eigen::Ref<Eigen::MatrixXd> out) const override
        {
            out = x.transpose().normalized();
        }
    };

    /// torus in R^3: (sqrt(x² + y²) - R)² + z² = r²
    class TorusConstraint : public ob::Constraint
    {
    public:
        TorusConstraint(double R, double r) : ob::Constraint(3, 1), R_(R), r_(r)
        {
        }
        void function(const Eigen::Ref<const Eigen::VectorXd> &x, Eigen::Ref<Eigen::VectorXd> out) const override
        {
            const double q = std::hypot(x[0], x[1]);
            out[0] = std::hypot(q - R_, x[2]) - r_;
        }
        void jacobian(const Eigen::Ref<const Eigen::VectorXd> &x, Eigen::Ref<Eigen::MatrixXd> out) const override
        {
            const double q = std::hypot(x[0], x[1]);
            const double d = std::hypot(q - R_, x[2]);
            out(0, 0) = (q - R_) / d * x[0] / q;
            out(0, 1) = (q - R_) / d * x[1] / q;
            out(0, 2) = x[2] / d;
        }
        Eigen::Vector3d point(double u, double v) const
        {
            return {(R_ + r_ * std::cos(v)) * std::cos(u), (R_ + r_ * std::cos(v)) * std::sin(u), r_ * std::sin(v)};
        }

    private:
        double R_, r_;
    };

    struct Textbook
    {
        std::shared_ptr<ob::AtlasStateSpace> space;
        og::SimpleSetupPtr ss;
        std::shared_ptr<ContinuationPlanner> planner;
    };

    /// a new query on the same atlas: start and goal (ambient), the previous solution and the planner's query dropped
    void newQuery(Textbook &t, const Eigen::VectorXd &start, const Eigen::VectorXd &goal)
    {
        ob::ScopedState<> s(t.space), g(t.space);
        s->as<ob::ConstrainedStateSpace::StateType>()->copy(start);
        g->as<ob::ConstrainedStateSpace::StateType>()->copy(goal);
        t.ss->getProblemDefinition()->clearSolutionPaths();
        t.ss->setStartAndGoalStates(s, g);
        t.planner->clearQuery();
    }

    /// OMPL motion validator from a predicate on the two ambient end points
    class PredicateMotionValidator : public ob::MotionValidator
    {
    public:
        using Predicate = std::function<bool(const Eigen::VectorXd &, const Eigen::VectorXd &)>;
        PredicateMotionValidator(const ob::SpaceInformationPtr &si, Predicate p) : ob::MotionValidator(si), p_(std::move(p))
        {
        }
        bool checkMotion(const ob::State *a, const ob::State *b) const override
        {
            return p_(vec(a), vec(b));
        }
        bool checkMotion(const ob::State *a, const ob::State *b, std::pair<ob::State *, double> &last) const override
        {
            const bool ok = checkMotion(a, b);
            if (!ok)
            {
                si_->copyState(last.first, a);
                last.second = 0;
            }
            return ok;
        }
        static Eigen::VectorXd vec(const ob::State *s)
        {
            return *s->as<ob::ConstrainedStateSpace::StateType>();
        }

    private:
        Predicate p_;
    };

    /// the textbook set-up; lo/hi: ambient bounds, enforced by the validity checker when boundsChecked
    Textbook makeTextbook(const ob::ConstraintPtr &c, const Eigen::VectorXd &start, const Eigen::VectorXd &goal,
                          double radius, const Eigen::VectorXd &lo = Eigen::VectorXd(),
                          const Eigen::VectorXd &hi = Eigen::VectorXd(),
                          const PredicateMotionValidator::Predicate &motion = nullptr)
    {
        const unsigned int n = c->getAmbientDimension();
        auto rv = std::make_shared<ob::RealVectorStateSpace>(n);
        rv->setBounds(-5, 5);
        const bool boundsChecked = lo.size() == n;
        if (boundsChecked)
        {
            ob::RealVectorBounds b(n);
            for (unsigned int j = 0; j < n; ++j)
            {
                b.setLow(j, lo[j]);
                b.setHigh(j, hi[j]);
            }
            rv->setBounds(b);
        }
        Textbook t;
        t.space = std::make_shared<ob::AtlasStateSpace>(rv, c);
        auto si = std::make_shared<ob::ConstrainedSpaceInformation>(t.space);
        t.ss = std::make_shared<og::SimpleSetup>(si);
        ob::SpaceInformation *sip = si.get();
        t.ss->setStateValidityChecker([boundsChecked, sip](const ob::State *s) {
            return !boundsChecked || sip->satisfiesBounds(s);
        });
        // every motion of the textbook manifolds is valid unless a predicate says otherwise (not OMPL's default
        // validator: its discrete geodesic walks OMPL's own atlas, which the planner fills only when handed out)
        si->setMotionValidator(std::make_shared<PredicateMotionValidator>(
            si, motion ? motion : [](const Eigen::VectorXd &, const Eigen::VectorXd &) { return true; }));
        ob::ScopedState<> s(t.space), g(t.space);
        s->as<ob::ConstrainedStateSpace::StateType>()->copy(start);
        g->as<ob::ConstrainedStateSpace::StateType>()->copy(goal);
        t.ss->setStartAndGoalStates(s, g);
        t.planner = std::make_shared<ContinuationPlanner>(si);
        t.planner->setRadius(radius);
        t.ss->setPlanner(t.planner);
        t.ss->setup();
        return t;
    }

    /// every chart closed, and random points of the manifold lie in some chart's ball
    void expectClosedCovering(const ContinuationPlanner &p, const std::function<Eigen::VectorXd(std::mt19937 &)> &sample,
                              double epsilon)
    {
        for (std::size_t i = 0; i < p.chartCount(); ++i)
        {
            const auto info = p.chartInfo(i);
            EXPECT_FALSE(info.open) << "chart " << i << " still open";
        }
        std::mt19937 rng(5);
        int uncovered = 0;
        for (int t = 0; t < 500; ++t)
        {
            const Eigen::VectorXd x = sample(rng);
            bool covered = false;
            for (std::size_t i = 0; i < p.chartCount() && !covered; ++i)
            {
                const auto info = p.chartInfo(i);
                covered = !info.frontier && (x - info.centre).norm() <= info.radius * (1 + epsilon);
            }
            uncovered += !covered;
        }
        EXPECT_EQ(uncovered, 0);
    }

    Eigen::VectorXd randomUnit(std::mt19937 &rng, int n)
    {
        std::normal_distribution<double> g;
        Eigen::VectorXd v(n);
        for (int i = 0; i < n; ++i)
            v[i] = g(rng);
        return v.normalized();
    }
}  // namespace

TEST(ContinuationTextbook, SphereAtlasClosesAndCovers)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    // the goal is off the manifold: it is never reached, so A* covers the whole sphere and proves it
    const Eigen::Vector3d start(1, 0, 0), goal(0, 0, 3);
    auto t = makeTextbook(std::make_shared<SphereConstraint>(3), start, goal, 0.2);
    const auto status = t.ss->solve(ob::timedPlannerTerminationCondition(120.0));
    EXPECT_EQ(status, ob::PlannerStatus::ABORT);
    EXPECT_TRUE(t.planner->provedInfeasible());
    EXPECT_NE(t.planner->lastMessage().find("no path with every tension margin"), std::string::npos);
    EXPECT_NE(t.planner->lastMessage().find("chart resolution r = 0.2"), std::string::npos);
    EXPECT_GT(t.planner->chartCount(), 100u);
    expectClosedCovering(*t.planner, [](std::mt19937 &rng) { return randomUnit(rng, 3); }, 0.01);
    // the charts enter OMPL's atlas when it is handed out (not during the search)
    const unsigned int before = t.space->getChartCount();
    ob::PlannerData data(t.ss->getSpaceInformation());
    t.planner->getPlannerData(data);
    unsigned int interior = 0;
    for (std::size_t i = 0; i < t.planner->chartCount(); ++i)
        interior += !t.planner->chartInfo(i).frontier;
    EXPECT_GE(t.space->getChartCount(), before + interior);
    EXPECT_EQ(data.numVertices(), t.planner->chartCount());
}

TEST(ContinuationTextbook, TorusAtlasClosesAndCovers)
{
    auto torus = std::make_shared<TorusConstraint>(2.0, 0.7);
    auto t = makeTextbook(torus, torus->point(0, 0), Eigen::Vector3d(0, 0, 4), 0.25);
    t.ss->solve(ob::timedPlannerTerminationCondition(120.0));
    EXPECT_TRUE(t.planner->provedInfeasible());
    std::uniform_real_distribution<double> u(-M_PI, M_PI);
    expectClosedCovering(*t.planner, [&](std::mt19937 &rng) { return Eigen::VectorXd(torus->point(u(rng), u(rng))); },
                         0.01);
}

TEST(ContinuationTextbook, ThreeSphereAtlasClosesAndCovers)
{
    Eigen::VectorXd start = Eigen::VectorXd::Zero(4), goal = Eigen::VectorXd::Zero(4);
    start[0] = 1;
    goal[3] = 3;
    auto t = makeTextbook(std::make_shared<SphereConstraint>(4), start, goal, 0.35);
    t.ss->solve(ob::timedPlannerTerminationCondition(300.0));
    EXPECT_TRUE(t.planner->provedInfeasible()) << t.planner->lastMessage();
    expectClosedCovering(*t.planner, [](std::mt19937 &rng) { return randomUnit(rng, 4); }, 0.01);
}

namespace
{
    /// the graph z = a exp(-(x² + y²) / w²) in R^3: a bump of curvature about 2a / w² at the top, flat far from it
    class BumpConstraint : public ob::Constraint
    {
    public:
        BumpConstraint(double a, double w) : ob::Constraint(3, 1), a_(a), w_(w)
        {
        }
        double height(double x, double y) const
        {
            return a_ * std::exp(-(x * x + y * y) / (w_ * w_));
        }
        void function(const Eigen::Ref<const Eigen::VectorXd> &x, Eigen::Ref<Eigen::VectorXd> out) const override
        {
            out[0] = x[2] - height(x[0], x[1]);
        }
        void jacobian(const Eigen::Ref<const Eigen::VectorXd> &x, Eigen::Ref<Eigen::MatrixXd> out) const override
        {
            const double e = height(x[0], x[1]);
            out(0, 0) = 2 * x[0] / (w_ * w_) * e;
            out(0, 1) = 2 * x[1] / (w_ * w_) * e;
            out(0, 2) = 1;
        }

    private:
        double a_, w_;
    };
}  // namespace

TEST(ContinuationTextbook, ChartRadiiFollowTheCurvatureBothWaysAndCellsKeepTheCurrentRadii)
{
    // A* covers the square [-2, 2]² of the bump's graph (the goal is off the manifold, so the atlas is proved to
    // cover the start's component). Charts shrink on the bump; their children grow back to the full radius as soon
    // as a step is flat again, so every chart away from the bump has the radius parameter.
    // Both orders of A*'s expansion (a chart's vertices one at a time or all at once) make such atlases; the
    // children of shrunk charts made by flat steps are counted over both.
    auto bump = std::make_shared<BumpConstraint>(0.3, 0.3);
    const double r = 0.2;
    const Eigen::Vector3d lo(-2, -2, -1), hi(2, 2, 1);
    std::size_t flatChildrenOfShrunk = 0;
    for (const bool partial : {true, false})
    {
        SCOPED_TRACE(partial ? "partial expansion" : "full expansion");
        auto t = makeTextbook(bump, Eigen::Vector3d(0, 0, bump->height(0, 0)), Eigen::Vector3d(0, 0, 3), r, lo, hi);
        t.planner->setPartialExpansion(partial);
        t.ss->solve(ob::timedPlannerTerminationCondition(120.0));
        ASSERT_TRUE(t.planner->provedInfeasible()) << t.planner->lastMessage();
        std::uniform_real_distribution<double> u(-1.9, 1.9);
        expectClosedCovering(
            *t.planner,
            [&](std::mt19937 &rng) {
                const double x = u(rng), y = u(rng);
                return Eigen::VectorXd(Eigen::Vector3d(x, y, bump->height(x, y)));
            },
            0.01);
        const std::size_t n = t.planner->chartCount();
        double smallest = r;
        std::size_t far = 0, farFull = 0;
        for (std::size_t i = 0; i < n; ++i)
        {
            const auto ci = t.planner->chartInfo(i);
            smallest = std::min(smallest, ci.radius);
            if (!ci.frontier && ci.centre.head<2>().norm() > 1.2)
            {
                ++far;
                farFull += ci.radius == r;
            }
        }
        EXPECT_LT(smallest, 0.7 * r);  // the bump's curvature shrank charts
        EXPECT_GT(far, 50u);
        EXPECT_EQ(farFull, far) << "charts away from the bump that did not grow back to the radius " << r;

        // A child of a shrunk chart (step from its parent 0.4 r to 0.78 r) made by a flat step (its centre within ε / 10
        // of the parent's tangent plane, the tangent plane turned by less than α / 3) starts with the full radius at
        // once, not a little above its parent's.
        Eigen::MatrixXd Jp(1, 3), Jc(1, 3);
        std::size_t fullAtOnce = 0, flat = 0;
        for (std::size_t i = 0; i < n; ++i)
        {
            const auto ci = t.planner->chartInfo(i);
            if (ci.parent < 0 || ci.frontier)
                continue;
            const auto cp = t.planner->chartInfo(static_cast<std::size_t>(ci.parent));
            bump->jacobian(cp.centre, Jp);
            bump->jacobian(ci.centre, Jc);
            const Eigen::Vector3d np = Jp.row(0).transpose().normalized(), nc = Jc.row(0).transpose().normalized();
            const double deviation = std::abs(np.dot(ci.centre - cp.centre));
            const double angle = std::acos(std::min(1.0, std::abs(np.dot(nc))));
            // the step's length: the tangential distance from the parent's centre (the parent's radius at the time)
            const Eigen::Vector3d d = ci.centre - cp.centre;
            const double step = std::sqrt(d.squaredNorm() - std::pow(np.dot(d), 2));
            if (step < 0.78 * r && step > 0.4 * r && deviation < 0.02 / 10 && angle < 0.4 / 3)
            {
                ++flat;
                fullAtOnce += ci.initialRadius == r;
            }
        }
        flatChildrenOfShrunk += flat;
        EXPECT_EQ(fullAtOnce, flat);

        // Every chart's cell is the power-diagram cell of the radii it has now: for each pair of overlapping balls, the
        // vertices x_i + Φ_i v of chart i's polytope satisfy v·s ≤ (|s|² + r_i² − r_k²) / 2 with s = Φ_iᵀ(x_k − x_i).
        // Here v·s = (x − x_i)·d and |s|² = |d|² − (ν·d)² with ν the unit normal at x_i (any basis Φ_i).
        std::size_t pairs = 0, violations = 0;
        Eigen::MatrixXd J(1, 3);
        for (std::size_t i = 0; i < n; ++i)
        {
            const auto ci = t.planner->chartInfo(i);
            if (ci.frontier)
                continue;
            bump->jacobian(ci.centre, J);
            const Eigen::Vector3d nu = J.row(0).transpose().normalized();
            const auto poly = t.planner->chartPolygon(i);
            for (std::size_t k = 0; k < n; ++k)
            {
                const auto ck = t.planner->chartInfo(k);
                const Eigen::Vector3d d = ck.centre - ci.centre;
                if (k == i || d.norm() >= ci.radius + ck.radius)
                    continue;
                // (charts whose difference leaves a tangent space by more than α are not separated by a plane)
                Eigen::MatrixXd Jk(1, 3);
                bump->jacobian(ck.centre, Jk);
                const double ca2 = std::pow(std::cos(t.planner->getAlpha()), 2);
                const double s2 = d.squaredNorm() - std::pow(nu.dot(d), 2);
                if (s2 < ca2 * d.squaredNorm() ||
                    d.squaredNorm() - std::pow(Jk.row(0).normalized().dot(d), 2) < ca2 * d.squaredNorm())
                    continue;
                ++pairs;
                const double b = 0.5 * (s2 + ci.radius * ci.radius - ck.radius * ck.radius);
                for (const Eigen::VectorXd &x : poly)
                    violations += (x - ci.centre).dot(d) > b + 1e-9;
            }
        }
        EXPECT_GT(pairs, 500u);
        EXPECT_EQ(violations, 0u) << "polytope vertices beyond the plane of the current radii";
    }
    EXPECT_GT(flatChildrenOfShrunk, 3u);
}

TEST(ContinuationTextbook, AStarPathOnTheSphereIsNearTheGreatCircle)
{
    const double r = 0.15;
    const Eigen::Vector3d start(1, 0, 0), goal = Eigen::Vector3d(-0.3, 0.9, 0.2).normalized();
    auto t = makeTextbook(std::make_shared<SphereConstraint>(3), start, goal, r);
    t.planner->setSmoothing(false);
    // cost: great-circle distance, so the heuristic is admissible
    t.planner->setCostFunction([](const Eigen::VectorXd &a, const Eigen::VectorXd &b) {
        return std::atan2(a.head<3>().cross(b.head<3>()).norm(), a.dot(b));
    });
    ASSERT_EQ(t.ss->solve(ob::timedPlannerTerminationCondition(60.0)), ob::PlannerStatus::EXACT_SOLUTION);
    const auto &path = t.ss->getSolutionPath();
    double len = 0;
    for (std::size_t k = 1; k < path.getStateCount(); ++k)
    {
        const Eigen::Vector3d a = *path.getState(k - 1)->as<ob::ConstrainedStateSpace::StateType>();
        const Eigen::Vector3d b = *path.getState(k)->as<ob::ConstrainedStateSpace::StateType>();
        len += std::atan2(a.cross(b).norm(), a.dot(b));
    }
    const double gc = std::atan2(start.cross(goal).norm(), start.dot(goal));
    EXPECT_GE(len, gc - 1e-9);
    EXPECT_LE(len, gc + 3 * r);
}

namespace
{
    /// the plane z = 0 in R^3
    class PlaneConstraint : public ob::Constraint
    {
    public:
        PlaneConstraint() : ob::Constraint(3, 1)
        {
        }
        void function(const Eigen::Ref<const Eigen::VectorXd> &x, Eigen::Ref<Eigen::VectorXd> out) const override
        {
            out[0] = x[2];
        }
        void jacobian(const Eigen::Ref<const Eigen::VectorXd> &, Eigen::Ref<Eigen::MatrixXd> out) const override
        {
            out << 0, 0, 1;
        }
    };

    struct PlaneRun
    {
        std::size_t charts = 0;
        double cost = 0;    ///< of the graph path (no smoothing)
        double excess = 0;  ///< largest |x - start| + |x - goal| over the charts made, minus the path's cost
        std::size_t edgeChecks = 0;
    };

    /// A* around a disc (|x, y| < 0.5, invalid states and motions) on the plane, from (-1.5, 0.05) to (1.5, 0)
    PlaneRun planeAroundADisc(bool partial, double r)
    {
        const Eigen::Vector3d start(-1.5, 0.05, 0), goal(1.5, 0, 0);
        const double disc = 0.5;
        auto clear = [disc](const Eigen::VectorXd &a, const Eigen::VectorXd &b) {
            // the segment's distance from the disc's centre
            const Eigen::Vector2d p = a.head<2>(), d = b.head<2>() - a.head<2>();
            const double t = d.squaredNorm() > 0 ? std::clamp(-p.dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
            return (p + t * d).norm() >= disc;
        };
        auto t = makeTextbook(std::make_shared<PlaneConstraint>(), start, goal, r, Eigen::Vector3d(-2, -2, -1),
                              Eigen::Vector3d(2, 2, 1), clear);
        ob::SpaceInformation *si = t.ss->getSpaceInformation().get();
        si->setStateValidityChecker([si, disc](const ob::State *s) {
            const Eigen::VectorXd x = *s->as<ob::ConstrainedStateSpace::StateType>();
            return si->satisfiesBounds(s) && x.head<2>().norm() >= disc;
        });
        t.planner->setSmoothing(false);
        t.planner->setPartialExpansion(partial);
        t.planner->setGoalSteps(false);  // children at polytope vertices only (goal steps: ContinuationGoalSteps)
        PlaneRun out;
        EXPECT_EQ(t.ss->solve(ob::timedPlannerTerminationCondition(60.0)), ob::PlannerStatus::EXACT_SOLUTION);
        const auto &path = t.ss->getSolutionPath();
        for (std::size_t k = 1; k < path.getStateCount(); ++k)
            out.cost += (PredicateMotionValidator::vec(path.getState(k)) -
                         PredicateMotionValidator::vec(path.getState(k - 1))).norm();
        out.charts = t.planner->chartCount();
        out.edgeChecks = t.planner->edgeChecks();
        out.excess = -std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < out.charts; ++i)
        {
            const Eigen::VectorXd x = t.planner->chartInfo(i).centre;
            out.excess = std::max(out.excess, (x - start).norm() + (x - goal).norm() - out.cost);
        }
        return out;
    }
}  // namespace

TEST(ContinuationAStar, PartialExpansionMakesOnlyChartsWhoseKeysStayBelowThePathCost)
{
    // A* with a consistent heuristic closes charts in the order of g + h. Expanded all at once, a popped chart makes
    // children in every direction, also ones whose g + h exceeds the cost of the path found; expanded one vertex at a
    // time (best child key first, the chart back in the queue with its next vertex's key), only children whose key
    // reaches the top of the queue are made: every chart centre x then has |x - s| + |x - g| <= g + h of its key,
    // which stays near the path's cost (the search ends when a child covers the goal, and a key is the cost of the
    // straight step to the vertex's point, not of the path that later reaches it), and the path is as short.
    const double r = 0.1;
    const PlaneRun full = planeAroundADisc(false, r), partial = planeAroundADisc(true, r);
    RecordProperty("charts_full", static_cast<int>(full.charts));
    RecordProperty("charts_partial", static_cast<int>(partial.charts));
    // the bound partial expansion keeps, which full expansion breaks (0.020 here; 0.148 while the queue processed a
    // chart's older entries again: the atlases differ, and how far beyond the ellipse is chaotic)
    EXPECT_GT(full.excess, 0.1 * r) << "full expansion makes charts beyond the path's ellipse";
    EXPECT_LE(partial.excess, 0.1 * r) << "a chart whose key exceeds the path's cost was made";
    // A* checks an edge when its end is popped with it as its best way (settle), not at every relaxation that
    // improves g: expanded all at once, a chart is popped about once, and the charts made but never popped need no
    // edge (252 checks for 340 charts here; checked at each improvement of g, 473 on the same atlas)
    EXPECT_LT(full.edgeChecks, full.charts) << "edges checked before their end was popped";
    EXPECT_LT(partial.charts, full.charts * 2 / 3);
    EXPECT_LE(partial.cost, full.cost * 1.02);
    std::cout << "full: " << full.charts << " charts, cost " << full.cost << ", excess " << full.excess << ", "
              << full.edgeChecks << " edge checks; partial: " << partial.charts << " charts, cost " << partial.cost
              << ", excess " << partial.excess << ", " << partial.edgeChecks << " edge checks\n";
}

namespace
{
    /// the hyperplane x_k = 0 in R^(k+1): a flat k-dimensional manifold
    class HyperplaneConstraint : public ob::Constraint
    {
    public:
        explicit HyperplaneConstraint(unsigned int k) : ob::Constraint(k + 1, 1), k_(k)
        {
        }
        void function(const Eigen::Ref<const Eigen::VectorXd> &x, Eigen::Ref<Eigen::VectorXd> out) const override
        {
            out[0] = x[k_];
        }
        void jacobian(const Eigen::Ref<const Eigen::VectorXd> &, Eigen::Ref<Eigen::MatrixXd> out) const override
        {
            out.setZero();
            out(0, k_) = 1;
        }

    private:
        unsigned int k_;
    };

    struct FlatRun
    {
        ob::PlannerStatus::StatusType status = ob::PlannerStatus::UNKNOWN;
        std::size_t charts = 0;
        std::size_t startChildren = 0;  ///< charts made from the start chart
        double cost = 0;      ///< of the graph path (no smoothing)
        double distance = 0;  ///< |goal - start|
    };

    /// A* or GBF across the flat k-manifold, start and goal 2 apart along a direction that is neither an axis nor a
    /// diagonal of the chart boxes, r = 0.1, at most maxCharts charts
    FlatRun acrossTheFlat(unsigned int k, ContinuationPlanner::Strategy strategy, bool goalSteps, unsigned int maxCharts)
    {
        Eigen::VectorXd dir = Eigen::VectorXd::Zero(k + 1);
        for (unsigned int j = 0; j < k; ++j)
            dir[j] = 1.0 + 0.7 * j;
        dir.normalize();
        const Eigen::VectorXd start = -dir, goal = dir;
        auto t = makeTextbook(std::make_shared<HyperplaneConstraint>(k), start, goal, 0.1);
        t.planner->setStrategy(strategy);
        t.planner->setGoalSteps(goalSteps);
        t.planner->setMaxCharts(maxCharts);
        t.planner->setSmoothing(false);
        FlatRun out;
        out.distance = (goal - start).norm();
        out.status = t.ss->solve(ob::timedPlannerTerminationCondition(120.0));
        out.charts = t.planner->chartCount();
        for (std::size_t i = 0; i < out.charts; ++i)
            out.startChildren += t.planner->chartInfo(i).parent == 0;
        if (out.status == ob::PlannerStatus::EXACT_SOLUTION)
        {
            const auto &path = t.ss->getSolutionPath();
            for (std::size_t i = 1; i < path.getStateCount(); ++i)
                out.cost += (PredicateMotionValidator::vec(path.getState(i)) -
                             PredicateMotionValidator::vec(path.getState(i - 1))).norm();
        }
        return out;
    }
}  // namespace

TEST(ContinuationGoalSteps, OnAFlatManifoldTheChartsLineUpTowardsTheGoal)
{
    // A chart's first child of a search is made at the point of its ball towards the goal when that point is still in
    // its cell. On a flat manifold every such step lies on the segment to the goal: the charts of A* and GBF line up
    // along it, d / r of them and a few more, whatever the dimension (A* also makes the start chart's other children:
    // the queue holds nothing else while the start chart is expanded). Without goal steps a child is made at a
    // polytope vertex, which in k dimensions starts as a corner of the box, and A* fills the ellipsoid of its keys:
    // in 6-D it makes several times more charts (or runs out of the limit given to it).
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const double r = 0.1;
    for (const unsigned int k : {2u, 3u, 6u})
        for (const auto strategy : {ContinuationPlanner::Strategy::AStar, ContinuationPlanner::Strategy::GreedyBestFirst})
        {
            const bool astar = strategy == ContinuationPlanner::Strategy::AStar;
            const FlatRun with = acrossTheFlat(k, strategy, true, 2000);
            ASSERT_EQ(with.status, ob::PlannerStatus::EXACT_SOLUTION) << "k = " << k;
            EXPECT_LE(static_cast<double>(with.charts - with.startChildren), 1.2 * with.distance / r + 4)
                << "k = " << k << ", A* " << astar;
            if (!astar)
            {
                EXPECT_EQ(with.startChildren, 1u) << "k = " << k;
            }
            EXPECT_LE(with.cost, with.distance * (1 + 1e-6)) << "k = " << k << ", A* " << astar;
            const unsigned int limit = static_cast<unsigned int>(4 * with.charts);
            const FlatRun without = acrossTheFlat(k, strategy, false, limit);
            std::cout << "k = " << k << (astar ? ", A*" : ", GBF") << ": " << with.charts << " charts with goal steps ("
                      << with.startChildren << " from the start), "
                      << without.charts << (without.status == ob::PlannerStatus::EXACT_SOLUTION ? "" : " (stopped)")
                      << " without\n";
            if (k == 6 && astar)
            {
                EXPECT_GT(without.charts, 3 * with.charts);
            }
        }
}

TEST(ContinuationGoalSteps, AnExhaustiveAtlasIsAsLargeAndCoversAsWithoutThem)
{
    // A goal step is a point of the ball's boundary inside the chart's cell, as an open vertex is: the atlas of a
    // search that never reaches its goal (off the manifold) still closes and covers the sphere, with about the
    // charts of the atlas made from vertices alone (a step outside the cell would make charts where others cover)
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const Eigen::Vector3d start(1, 0, 0), goal(0, 0.6, 3);
    std::size_t charts[2];
    for (const bool steps : {false, true})
    {
        auto t = makeTextbook(std::make_shared<SphereConstraint>(3), start, goal, 0.2);
        t.planner->setGoalSteps(steps);
        t.ss->solve(ob::timedPlannerTerminationCondition(120.0));
        EXPECT_TRUE(t.planner->provedInfeasible()) << t.planner->lastMessage();
        expectClosedCovering(*t.planner, [](std::mt19937 &rng) { return randomUnit(rng, 3); }, 0.01);
        charts[steps] = t.planner->chartCount();
    }
    std::cout << charts[0] << " charts without goal steps, " << charts[1] << " with\n";
    EXPECT_LE(static_cast<double>(charts[1]), 1.1 * static_cast<double>(charts[0]));
}

namespace
{
    /// two parallel planes z = 0 and z = gap: F = z (z − gap), smooth on both sheets (∂F/∂z = ±gap)
    class TwoSheetsConstraint : public ob::Constraint
    {
    public:
        explicit TwoSheetsConstraint(double gap) : ob::Constraint(3, 1), gap_(gap)
        {
        }
        void function(const Eigen::Ref<const Eigen::VectorXd> &x, Eigen::Ref<Eigen::VectorXd> out) const override
        {
            out[0] = x[2] * (x[2] - gap_);
        }
        void jacobian(const Eigen::Ref<const Eigen::VectorXd> &x, Eigen::Ref<Eigen::MatrixXd> out) const override
        {
            out << 0, 0, 2 * x[2] - gap_;
        }

    private:
        double gap_;
    };
}  // namespace

TEST(ContinuationTextbook, ChartsOfTwoSheetsCloserThanTheirBallsDoNotCutEachOthersCells)
{
    // Two sheets of M 0.15 apart, charts of radius 0.2: a chart of one sheet overlaps the balls of the other's. The
    // plane between two such balls, in either tangent space, would give a chart's territory to a chart of the other
    // sheet, whose ψ never reaches it: holes in the covering. The first query covers the lower sheet (its goal is off
    // M: a proof); the second covers the upper one on the same atlas. Each proof must rest on a covering of its sheet:
    // every point of it is found in some chart (findChart: in its ball and reached by its ψ).
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const double gap = 0.15, half = 0.7;
    const Eigen::Vector3d lower(0.01, 0.02, 0), upper(-0.03, 0.01, gap), off(0, 0, 2);
    auto t = makeTextbook(std::make_shared<TwoSheetsConstraint>(gap), lower, off, 0.2,
                          Eigen::Vector3d(-half, -half, -1), Eigen::Vector3d(half, half, 1));
    ASSERT_EQ(t.ss->solve(ob::timedPlannerTerminationCondition(120.0)), ob::PlannerStatus::ABORT);
    ASSERT_TRUE(t.planner->provedInfeasible()) << t.planner->lastMessage();
    newQuery(t, upper, off);
    ASSERT_EQ(t.ss->solve(ob::timedPlannerTerminationCondition(120.0)), ob::PlannerStatus::ABORT);
    ASSERT_TRUE(t.planner->provedInfeasible()) << t.planner->lastMessage();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.95 * half, 0.95 * half);
    for (const double z : {0.0, gap})
    {
        int uncovered = 0;
        for (int i = 0; i < 400; ++i)
            uncovered += t.planner->findChart(Eigen::Vector3d(u(rng), u(rng), z)) < 0;
        EXPECT_EQ(uncovered, 0) << "sheet z = " << z << ": points in no chart";
    }
    // the planner's own audit of its closed charts' balls says the same
    const auto audit = t.planner->auditCovering();
    EXPECT_GT(audit.points, 1000u);
    EXPECT_EQ(audit.uncovered, 0u) << "of " << audit.points << " points on " << audit.charts << " closed charts";
}

TEST(ContinuationTextbook, APointOfTheChartFartherThanEpsilonFromItsTangentPlaneIsInTheChart)
{
    // On the unit sphere with r = 0.25, the manifold leaves the start chart's tangent plane by 1 - cos 0.24 ≈ 0.029
    // > ε = 0.02 inside the chart's ball. Such a point is still the chart's (ψ of its tangent coordinates): a query
    // there must find the chart, or a goal there would be missed and "no path" claimed over a covered region. A
    // point off the manifold at the same tangent coordinates, farther than ε from the tangent plane, is in no chart.
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const Eigen::Vector3d start(1, 0, 0), goal(0, 1, 0);
    auto t = makeTextbook(std::make_shared<SphereConstraint>(3), start, goal, 0.25);
    t.planner->setMaxCharts(1);  // the start chart alone
    t.ss->solve(ob::timedPlannerTerminationCondition(10.0));
    ASSERT_EQ(t.planner->chartCount(), 1u);
    ASSERT_EQ(t.planner->chartInfo(0).radius, 0.25);
    for (const double a : {0.1, 0.2, 0.24})
    {
        const Eigen::Vector3d onSphere(std::cos(a), 0, std::sin(a)), offSphere(1.08 * std::cos(a), 0, 1.08 * std::sin(a));
        EXPECT_EQ(t.planner->findChart(onSphere), 0) << "angle " << a;
        EXPECT_EQ(t.planner->findChart(offSphere), -1) << "angle " << a;
    }
    // beyond the ball: not the chart's
    EXPECT_EQ(t.planner->findChart(Eigen::Vector3d(std::cos(0.3), 0, std::sin(0.3))), -1);
}

TEST(ContinuationTextbook, RefusesOtherSpaces)
{
    auto rv = std::make_shared<ob::RealVectorStateSpace>(2);
    rv->setBounds(-1, 1);
    auto si = std::make_shared<ob::SpaceInformation>(rv);
    EXPECT_THROW(ContinuationPlanner p(si), ompl::Exception);
}

// ----- the paper's queries ----------------------------------------------------------------------------------

namespace
{
    problem::PlanResult planPaper(const std::string &name, const std::string &spec, double limit = 120.0)
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        problem::seedRandom(7);
        // the searches themselves: the det J certificate (test_precheck.cpp) would answer robot1_nopath first
        problem::PlanningContext ctx(test::loadPaperProblem(name), spec, {{"precheck", "false"}});
        return problem::solve(ctx, test::searchLimitFactor * limit);
    }
}  // namespace

class PaperQueries : public ::testing::TestWithParam<std::tuple<std::string, std::string>>
{
};

TEST_P(PaperQueries, SolvedAndVerified)
{
    const auto &[name, spec] = GetParam();
    const auto r = planPaper(name, spec);
    EXPECT_TRUE(r.solved) << r.status << ": " << r.message;
    EXPECT_TRUE(r.verified) << r.verification.describeViolation();
    EXPECT_GT(r.verification.check.minMargin, 0);
    EXPECT_EQ(r.verification.check.violations, 0u);
}

INSTANTIATE_TEST_SUITE_P(
    Robot1AndRobot2, PaperQueries,
    ::testing::Values(std::make_tuple("robot1_qs_qg", "atlas-astar"), std::make_tuple("robot1_qs_qg", "atlas-gbf"),
                      std::make_tuple("robot1_qs1_qg", "atlas-astar"), std::make_tuple("robot1_qs1_qg", "atlas-gbf"),
                      std::make_tuple("robot1_qs2_qg", "atlas-astar"), std::make_tuple("robot1_qs2_qg", "atlas-gbf"),
                      std::make_tuple("robot2_q1_q2", "atlas-astar"), std::make_tuple("robot2_q1_q2", "atlas-gbf"),
                      std::make_tuple("robot2_q2_q3", "atlas-astar"), std::make_tuple("robot2_q2_q3", "atlas-gbf"),
                      std::make_tuple("robot2_q2_q3_sigma_free", "atlas-gbf"),
                      std::make_tuple("robot2_q2_q3_free", "atlas-gbf")),
    [](const auto &info) {
        std::string s = std::get<0>(info.param) + "_" + std::get<1>(info.param);
        for (char &c : s)
            if (!std::isalnum(static_cast<unsigned char>(c)))
                c = '_';
        return s;
    });

TEST(PaperNoPath, AStarProvesNoPathWhileTheDiscretizationBaselineIsVerified)
{
    const auto r = planPaper("robot1_nopath", "atlas-astar");
    EXPECT_FALSE(r.solved);
    EXPECT_EQ(r.status, "Infeasible") << r.message;
    EXPECT_NE(r.message.find("no path with every tension margin"), std::string::npos) << r.message;
    // the discretisation baseline, as the paper criticises it: whatever it returns goes through the verifier
    const auto p = planPaper("robot1_nopath", "rrtconnect:pointwise-naive", 5.0);
    RecordProperty("pointwise_naive_status", p.status);
    RecordProperty("pointwise_naive_verified", p.verified ? "true" : "false");
    EXPECT_FALSE(p.verified);
    if (p.solved)
    {
        EXPECT_GT(p.verification.check.violations, 0u);
    }
    const auto q = planPaper("robot1_nopath", "rrtconnect:pointwise", 5.0);
    RecordProperty("pointwise_status", q.status);
    EXPECT_FALSE(q.verified);
}

TEST(PaperNoPath, TheProofRestsOnACoveringOfTheBallsOfItsClosedCharts)
{
    // "no path" by exhaustion claims that the start's component is covered: every point of M⁺ on the ball of a closed
    // chart lies in another chart (its ball and its ψ), or in the ball of a frontier chart at the border. Henderson's
    // construction leaves slivers where tangent spaces meet (27 of 244,211 points here); the holes of planes between
    // two sheets and of a shrunk neighbour's old plane (255 of 164,662 points at 258c1a1) must not come back
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    problem::seedRandom(7);
    problem::PlanningContext ctx(test::loadPaperProblem("robot1_nopath"), "atlas-astar", {{"precheck", "false"}});
    const auto r = problem::solve(ctx, test::searchLimitFactor * 120.0);
    ASSERT_EQ(r.status, "Infeasible") << r.message;
    const auto audit = ctx.continuation()->auditCovering(64);
    RecordProperty("points", std::to_string(audit.points));
    RecordProperty("uncovered", std::to_string(audit.uncovered));
    EXPECT_GT(audit.points, 100000u);
    EXPECT_LE(audit.uncovered * 10000, 3 * audit.points) << audit.uncovered << " of " << audit.points << " points on "
                                                     << audit.chartsWithUncovered << " charts in no other chart";
}

TEST(PaperMultiQuery, SecondQueryInsideTheAtlasNeedsNoNewCharts)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    auto pb = test::loadPaperProblem("robot1_qs_qg");
    problem::PlanningContext ctx(pb, "atlas-astar");
    auto r1 = problem::solve(ctx, 120);
    ASSERT_TRUE(r1.verified);
    const std::size_t charts = ctx.continuation()->chartCount();
    // back from the goal to the start: every chart of that corridor exists already
    ctx.setQuery(pb.goal, pb.start);
    auto r2 = problem::solve(ctx, 120);
    EXPECT_TRUE(r2.verified);
    EXPECT_EQ(ctx.continuation()->chartCount(), charts) << r2.message;
    EXPECT_NE(r2.message.find("(0 new)"), std::string::npos) << r2.message;
}

// ----- what "Infeasible" proves (guarantees.md, "Infeasible by exhaustion") ------------------------------------

namespace
{
    /// the torus (R = 2, r = 0.5) cut by |y| <= 1 falls apart into two pieces, around x = +2 and x = -2
    struct CutTorus
    {
        std::shared_ptr<TorusConstraint> torus = std::make_shared<TorusConstraint>(2.0, 0.5);
        Eigen::VectorXd lo = Eigen::Vector3d(-5, -1, -5), hi = Eigen::Vector3d(5, 1, 5);
    };

    ContinuationPlanner::ProofTerms torusTerms(const std::string &bounds)
    {
        ContinuationPlanner::ProofTerms t;
        t.tensionClearance = 0;
        t.lengthClearance = 0;
        t.lengthUnit = "m";
        t.bounds = bounds;
        t.motionResolution = 0.01;
        return t;
    }
}  // namespace

TEST(ContinuationInfeasible, LimitedByTheBoundsAndSolvedWithoutThem)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    CutTorus c;
    const Eigen::VectorXd start = c.torus->point(0, 0), goal = c.torus->point(M_PI, 0);
    {
        auto t = makeTextbook(c.torus, start, goal, 0.25, c.lo, c.hi);
        t.planner->setProofTerms(torusTerms("|y| <= 1"));
        EXPECT_EQ(t.ss->solve(ob::timedPlannerTerminationCondition(120.0)), ob::PlannerStatus::ABORT);
        EXPECT_TRUE(t.planner->provedInfeasible()) << t.planner->lastMessage();
        const std::string &m = t.planner->lastMessage();
        EXPECT_NE(m.find("within bounds |y| <= 1"), std::string::npos) << m;
        EXPECT_NE(m.find("tension margin >= 0 N and length margin >= 0 m"), std::string::npos) << m;
        EXPECT_NE(m.find("motion resolution 0.01"), std::string::npos) << m;
        // only the start's piece was covered: no chart near x = -2
        for (std::size_t i = 0; i < t.planner->chartCount(); ++i)
            EXPECT_GT(t.planner->chartInfo(i).centre[0], 0.0);
    }
    {
        const Eigen::VectorXd wide = Eigen::Vector3d(5, 5, 5);
        auto t = makeTextbook(c.torus, start, goal, 0.25, -wide, wide);
        EXPECT_EQ(t.ss->solve(ob::timedPlannerTerminationCondition(120.0)), ob::PlannerStatus::EXACT_SOLUTION)
            << t.planner->lastMessage();
    }
}

TEST(ContinuationInfeasible, SecondQueryOnAReusedAtlas)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    CutTorus c;
    const Eigen::VectorXd start = c.torus->point(0, 0);
    auto t = makeTextbook(c.torus, start, c.torus->point(0.3, 1.0), 0.25, c.lo, c.hi);
    ASSERT_EQ(t.ss->solve(ob::timedPlannerTerminationCondition(120.0)), ob::PlannerStatus::EXACT_SOLUTION);
    const std::size_t charts = t.planner->chartCount();
    // the other piece: the atlas of the first query is kept, grown to the whole piece, and the answer is a proof
    ob::ScopedState<> s(t.space), g(t.space);
    s->as<ob::ConstrainedStateSpace::StateType>()->copy(start);
    g->as<ob::ConstrainedStateSpace::StateType>()->copy(c.torus->point(M_PI, 0));
    t.ss->getProblemDefinition()->clearSolutionPaths();
    t.ss->setStartAndGoalStates(s, g);
    t.planner->clearQuery();
    EXPECT_EQ(t.ss->solve(ob::timedPlannerTerminationCondition(120.0)), ob::PlannerStatus::ABORT);
    EXPECT_TRUE(t.planner->provedInfeasible()) << t.planner->lastMessage();
    EXPECT_GT(t.planner->chartCount(), charts);
    // and a third query back into the piece is answered on the same atlas
    g->as<ob::ConstrainedStateSpace::StateType>()->copy(c.torus->point(-0.3, 2.0));
    t.ss->setStartAndGoalStates(s, g);
    t.planner->clearQuery();
    EXPECT_EQ(t.ss->solve(ob::timedPlannerTerminationCondition(120.0)), ob::PlannerStatus::EXACT_SOLUTION)
        << t.planner->lastMessage();
}

TEST(ContinuationInfeasible, ChildWhoseMotionFromItsParentFailsIsExpandedAndConnected)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    // a membrane at x = 0 that straight motions can only cross at a shallow angle: many children made across it
    // have an invalid motion from their parent, and are reached through neighbours beside them instead
    auto motion = [](const Eigen::VectorXd &a, const Eigen::VectorXd &b) {
        if (a[0] * b[0] >= 0)
            return true;
        return std::abs(b[0] - a[0]) <= 0.5 * (b - a).norm();
    };
    const Eigen::VectorXd none;
    const Eigen::Vector3d start(1, 0, 0), goal(-1, 0, 0);
    auto t = makeTextbook(std::make_shared<SphereConstraint>(3), start, goal, 0.2, none, none, motion);
    ASSERT_EQ(t.ss->solve(ob::timedPlannerTerminationCondition(120.0)), ob::PlannerStatus::EXACT_SOLUTION)
        << t.planner->lastMessage();
    // every centre is valid: no chart is a frontier, whatever its parent's motion did
    for (std::size_t i = 0; i < t.planner->chartCount(); ++i)
        EXPECT_FALSE(t.planner->chartInfo(i).frontier) << "chart " << i;
    const auto &path = t.ss->getSolutionPath();
    for (std::size_t k = 1; k < path.getStateCount(); ++k)
        EXPECT_TRUE(motion(PredicateMotionValidator::vec(path.getState(k - 1)),
                           PredicateMotionValidator::vec(path.getState(k))))
            << "segment " << k;
}

namespace
{
    /// a thin wall (zero thickness) on the plane x = 0.04 of R^3, for y > 0.7 and |z| < 0.3: it stands between the
    /// goal (0, 1, 0) of the unit sphere and the side the search comes from (the start (1, 0, 0))
    struct GoalWall
    {
        static constexpr double x = 0.04, yMin = 0.7, halfWidth = 0.3;

        static bool inPatch(const Eigen::VectorXd &p)
        {
            return p[1] > yMin && std::abs(p[2]) < halfWidth;
        }
        /// the motion validator: the straight segment a-b does not cross the wall
        static bool motionValid(const Eigen::VectorXd &a, const Eigen::VectorXd &b)
        {
            const double da = a[0] - x, db = b[0] - x;
            if (da * db > 0 || da == db)
                return true;
            const double t = da / (da - db);
            return !inPatch(a + t * (b - a));
        }
        /// an independent dense check of a segment: points every 1e-4 along it, none of two consecutive ones on
        /// opposite sides of the plane with a point of the patch between them
        static bool denseCrosses(const Eigen::VectorXd &a, const Eigen::VectorXd &b)
        {
            const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 1e-4)));
            Eigen::VectorXd prev = a;
            for (int i = 1; i <= steps; ++i)
            {
                const Eigen::VectorXd p = a + (b - a) * (static_cast<double>(i) / steps);
                if ((prev[0] - x) * (p[0] - x) <= 0 && (prev[0] != x || p[0] != x) && inPatch(0.5 * (prev + p)))
                    return true;
                prev = p;
            }
            return false;
        }
    };

    /// chart i's ball holds x (the planner's test: tangent distance <= r, distance off the tangent plane <= epsilon),
    /// with the sphere's tangent plane at the centre
    bool sphereChartCovers(const ContinuationPlanner &p, std::size_t i, const Eigen::VectorXd &x)
    {
        const auto info = p.chartInfo(i);
        if (info.frontier)
            return false;
        const Eigen::VectorXd n = info.centre.normalized(), d = x - info.centre;
        const double normal = d.dot(n);
        return (d - normal * n).norm() <= info.radius && std::abs(normal) <= p.getEpsilon();
    }

    void expectPathAvoidsTheWall(const og::PathGeometric &path, const Eigen::VectorXd &start,
                                 const Eigen::VectorXd &goal)
    {
        ASSERT_GE(path.getStateCount(), 2u);
        EXPECT_LT((PredicateMotionValidator::vec(path.getState(0)) - start).norm(), 1e-9);
        EXPECT_LT((PredicateMotionValidator::vec(path.getState(path.getStateCount() - 1)) - goal).norm(), 1e-9);
        for (std::size_t k = 1; k < path.getStateCount(); ++k)
            EXPECT_FALSE(GoalWall::denseCrosses(PredicateMotionValidator::vec(path.getState(k - 1)),
                                                PredicateMotionValidator::vec(path.getState(k))))
                << "segment " << k << " of " << path.getStateCount() - 1 << " goes through the wall";
    }
}  // namespace

TEST(ContinuationGoal, CoveringChartWhoseMotionToTheGoalIsInvalidIsNotTheConnection)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    // the first chart whose ball covers the goal lies on the start's side of the wall: the goal may only be joined
    // from a chart behind the wall, reached around its ends (continuation.md: the goal test, then "join the goal")
    const Eigen::VectorXd none;
    const Eigen::Vector3d start(1, 0, 0), goal(0, 1, 0);
    auto t = makeTextbook(std::make_shared<SphereConstraint>(3), start, goal, 0.1, none, none, GoalWall::motionValid);
    // the wall is placed for the atlas of A* that expands a chart's vertices all at once (farthest first); the goal
    // test and its connection do not depend on the order of expansion
    t.planner->setPartialExpansion(false);
    ASSERT_EQ(t.ss->solve(ob::timedPlannerTerminationCondition(120.0)), ob::PlannerStatus::EXACT_SOLUTION)
        << t.planner->lastMessage();
    {
        SCOPED_TRACE("first query");
        expectPathAvoidsTheWall(t.ss->getSolutionPath(), start, goal);
    }
    // the case is the one named: the first chart made whose ball covers the goal has an invalid motion to it, and a
    // later one has a valid motion
    int first = -1, valid = -1;
    for (std::size_t i = 0; i < t.planner->chartCount(); ++i)
        if (sphereChartCovers(*t.planner, i, goal))
        {
            const bool ok = GoalWall::motionValid(t.planner->chartInfo(i).centre, goal);
            if (first < 0)
            {
                first = static_cast<int>(i);
                EXPECT_FALSE(ok) << "chart " << i << " covers the goal with a valid motion: the wall is not tested";
            }
            if (ok && valid < 0)
                valid = static_cast<int>(i);
        }
    EXPECT_GE(first, 0);
    EXPECT_GT(valid, first);

    // on the reused atlas (multi-query: a covered goal is answered from the charts already made): a point behind the
    // wall whose nearest covering chart is before it, and which a chart behind it covers too
    Eigen::VectorXd behind;
    for (double z = -0.25; z <= 0.25 && behind.size() == 0; z += 0.01)
        for (double x = GoalWall::x - 0.001; x >= -0.08 && behind.size() == 0; x -= 0.004)
        {
            const Eigen::Vector3d p(x, std::sqrt(1 - x * x - z * z), z);
            int nearest = -1;
            bool someValid = false;
            for (std::size_t i = 0; i < t.planner->chartCount(); ++i)
                if (sphereChartCovers(*t.planner, i, p))
                {
                    const Eigen::VectorXd &c = t.planner->chartInfo(i).centre;
                    someValid = someValid || GoalWall::motionValid(c, p);
                    if (nearest < 0 || (c - p).norm() < (t.planner->chartInfo(nearest).centre - p).norm())
                        nearest = static_cast<int>(i);
                }
            if (nearest >= 0 && someValid && !GoalWall::motionValid(t.planner->chartInfo(nearest).centre, p))
                behind = p;
        }
    ASSERT_EQ(behind.size(), 3) << "no point behind the wall whose nearest covering chart is before it";
    for (const auto &[a, b] : {std::pair<Eigen::VectorXd, Eigen::VectorXd>{start, behind}, {behind, start}})
    {
        SCOPED_TRACE(a[0] == 1 ? "second query, to the point behind the wall" : "third query, back from it");
        newQuery(t, a, b);
        ASSERT_EQ(t.ss->solve(ob::timedPlannerTerminationCondition(120.0)), ob::PlannerStatus::EXACT_SOLUTION)
            << t.planner->lastMessage();
        expectPathAvoidsTheWall(t.ss->getSolutionPath(), a, b);
    }
}

TEST(PaperClearance, InfeasibleOnlyBecauseOfTheClearance)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    problem::seedRandom(7);
    auto pb = test::loadPaperProblem("robot1_qs_qg");
    pb.clearanceTension = 0.005;  // N
    {
        problem::PlanningContext ctx(pb, "atlas-astar");
        const auto r = problem::solve(ctx, 120);
        EXPECT_EQ(r.status, "Infeasible") << r.message;
        // the statement names the clearance, the bounds and the motion resolution it depends on
        EXPECT_NE(r.message.find("every tension margin >= 0.005 N and length margin >= "), std::string::npos)
            << r.message;
        EXPECT_NE(r.message.find("within bounds phi in ["), std::string::npos) << r.message;
        EXPECT_NE(r.message.find("and motion resolution "), std::string::npos) << r.message;
    }
    pb.clearanceTension = 0.001;
    {
        problem::PlanningContext ctx(pb, "atlas-astar");
        const auto r = problem::solve(ctx, 120);
        EXPECT_TRUE(r.verified) << r.status << ": " << r.message;
    }
}

namespace
{
    /// the context's own staged validator, recording the motions it whole-checks; with \p optimistic its screen
    /// passes every motion to a valid state (the weakest screen the contract allows: screen false ⇒ whole check
    /// false), else it is the context's screen
    class RecordingValidator : public manifold::StagedMotionValidator
    {
    public:
        RecordingValidator(const ompl::base::SpaceInformationPtr &si, ompl::base::MotionValidatorPtr real,
                           bool optimistic)
          : manifold::StagedMotionValidator(si), real_(std::move(real)),
            staged_(dynamic_cast<const manifold::StagedMotionValidator *>(real_.get())), optimistic_(optimistic)
        {
        }
        bool checkMotion(const ompl::base::State *a, const ompl::base::State *b) const override
        {
            record(a, b);
            return counted(real_->checkMotion(a, b));
        }
        bool checkMotion(const ompl::base::State *a, const ompl::base::State *b,
                         std::pair<ompl::base::State *, double> &last) const override
        {
            record(a, b);
            return counted(real_->checkMotion(a, b, last));
        }
        bool screenMotion(const ompl::base::State *a, const ompl::base::State *b) const override
        {
            return optimistic_ ? si_->isValid(b) : staged_->screenMotion(a, b);
        }
        Verdict checkVerdict(const ompl::base::State *a, const ompl::base::State *b) const override
        {
            record(a, b);
            const Verdict v = staged_->checkVerdict(a, b);
            counted(v == Verdict::Valid);
            return v;
        }
        /// the whole-checked motions (start and end states), and how many of them failed
        mutable std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> motions;
        mutable std::size_t failed = 0;

    private:
        bool counted(bool valid) const
        {
            failed += valid ? 0 : 1;
            return valid;
        }
        void record(const ompl::base::State *a, const ompl::base::State *b) const
        {
            motions.emplace_back(*a->as<ob::ConstrainedStateSpace::StateType>(),
                                 *b->as<ob::ConstrainedStateSpace::StateType>());
        }
        ompl::base::MotionValidatorPtr real_;
        const manifold::StagedMotionValidator *staged_;
        bool optimistic_;
    };

    struct LazyRun
    {
        problem::PlanResult result;
        std::size_t confirmations = 0, refuted = 0, invalidSegments = 0, segments = 0, failedWholeChecks = 0;
    };

    LazyRun planWithOptimisticScreen(const std::string &name, const std::string &spec, bool smoothing)
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        problem::seedRandom(7);
        problem::PlanningContext ctx(test::loadPaperProblem(name), spec,
                                     {{"precheck", "false"}, {"max_charts", "20000"},
                                      {"smoothing", smoothing ? "true" : "false"}});
        const auto si = ctx.spaceInformation();
        const auto real = si->getMotionValidator();
        EXPECT_NE(dynamic_cast<const manifold::StagedMotionValidator *>(real.get()), nullptr);
        const auto recording = std::make_shared<RecordingValidator>(si, real, true);
        si->setMotionValidator(recording);
        LazyRun run;
        run.result = problem::solve(ctx, 300.0);
        run.failedWholeChecks = recording->failed;
        run.confirmations = ctx.continuation()->edgeConfirmations();
        run.refuted = ctx.continuation()->edgesRefuted();
        // every motion of the returned path, checked again by the context's own validator
        if (run.result.solved)
        {
            const auto &geo = *ctx.setup()->getProblemDefinition()->getSolutionPath()->as<ompl::geometric::PathGeometric>();
            for (std::size_t i = 0; i + 1 < geo.getStateCount(); ++i, ++run.segments)
                if (!real->checkMotion(geo.getState(i), geo.getState(i + 1)))
                    ++run.invalidSegments;
        }
        return run;
    }
}  // namespace

TEST(ContinuationLazyConfirmation, PathsAreMadeOfWholeCheckedMotionsWhateverTheScreenLetsThrough)
{
    // with a screen that passes everything, the search relaxes every neighbour pair; only the whole check on the
    // path's motions (and the re-search without the refuted edges) keeps the path valid. With smoothing, the whole
    // check runs on the shortcuts and on the edges no shortcut replaces; without it, on every edge of the path.
    for (const bool smoothing : {true, false})
        for (const std::string spec : {"atlas-astar", "atlas-gbf"})
        {
            const LazyRun run = planWithOptimisticScreen("robot1_qs_qg", spec, smoothing);
            const std::string what = spec + (smoothing ? " (smoothing)" : " (no smoothing)");
            EXPECT_TRUE(run.result.solved) << what << ": " << run.result.status << ": " << run.result.message;
            EXPECT_TRUE(run.result.verified) << what;
            EXPECT_GT(run.segments, 0u);
            EXPECT_EQ(run.invalidSegments, 0u) << what << ": motions of the returned path fail the whole check";
            // the screen let motions through that the whole check rejects (else the test is void): without
            // smoothing, edges of candidate paths, refuted and searched around; with it, shortcuts, or edges
            EXPECT_GT(run.failedWholeChecks, 0u) << what << ": the whole check rejected nothing; the test is void";
            if (!smoothing)
            {
                EXPECT_GT(run.refuted, 0u) << what << ": the screen let no invalid edge through; the test is void";
            }
            EXPECT_LE(run.refuted, run.confirmations);
            EXPECT_LE(run.refuted, run.failedWholeChecks);
        }
}

TEST(ContinuationLazyConfirmation, TheCountsOfWholeChecksStartAgainWithEachAtlas)
{
    // a benchmark clears the planner between runs and logs these counts per run: the second run of the same
    // query on a fresh atlas must report what the first did, not the sum of both
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    problem::seedRandom(5);
    // (without smoothing every edge of the path gets the whole check; a shortcut could replace them all)
    problem::PlanningContext ctx(test::loadPaperProblem("robot1_qs2_qg"), "atlas-gbf",
                                 {{"precheck", "false"}, {"smoothing", "false"}});
    std::size_t checks[2], confirmations[2];
    for (int run = 0; run < 2; ++run)
    {
        ctx.setup()->getPlanner()->clear();
        ASSERT_TRUE(problem::solve(ctx, 60).verified);
        checks[run] = ctx.continuation()->edgeChecks();
        confirmations[run] = ctx.continuation()->edgeConfirmations();
    }
    EXPECT_GT(confirmations[0], 0u) << "no whole check ran: the test is void";
    EXPECT_EQ(checks[1], checks[0]);
    EXPECT_EQ(confirmations[1], confirmations[0]);
}

TEST(PaperMultiQuery, ARepeatedQueryDoesNotCheckTheMotionsBetweenChartCentresAgain)
{
    // smoothing's checks between two chart centres are kept with the atlas (the centres never move): the same
    // query asked again gives the same path and runs the whole check only on motions from or to its start and goal
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    problem::seedRandom(3);
    const auto pb = test::loadPaperProblem("robot1_qs_qg");
    problem::PlanningContext ctx(pb, "atlas-astar", {{"precheck", "false"}});
    const auto si = ctx.spaceInformation();
    auto counting = std::make_shared<RecordingValidator>(si, si->getMotionValidator(), false);
    si->setMotionValidator(counting);
    ASSERT_TRUE(problem::solve(ctx, 120).verified);

    // the same point (angles modulo 2 pi: a motion's end is expressed next to its start)
    auto same = [](const Eigen::VectorXd &x, const Eigen::VectorXd &y) {
        for (Eigen::Index j = 0; j < x.size(); ++j)
            if (std::abs(std::remainder(x[j] - y[j], 2 * M_PI)) > 1e-9)
                return false;
        return true;
    };
    std::vector<std::size_t> betweenCentres, whole;
    std::vector<std::vector<Eigen::VectorXd>> paths;
    for (int q = 0; q < 2; ++q)
    {
        ctx.setQuery(pb.goal, pb.start);
        counting->motions.clear();
        const auto r = problem::solve(ctx, 120);
        ASSERT_TRUE(r.verified) << r.status << ": " << r.message;
        const auto &geo = *ctx.setup()->getProblemDefinition()->getSolutionPath()->as<og::PathGeometric>();
        std::vector<Eigen::VectorXd> states;
        for (std::size_t i = 0; i < geo.getStateCount(); ++i)
            states.push_back(*geo.getState(i)->as<ob::ConstrainedStateSpace::StateType>());
        const Eigen::VectorXd &xs = states.front(), &xg = states.back();  // the query's start and goal
        std::size_t n = 0;
        for (const auto &[a, b] : counting->motions)
            if (!same(a, xs) && !same(a, xg) && !same(b, xs) && !same(b, xg))
                ++n;
        betweenCentres.push_back(n);
        whole.push_back(counting->motions.size());
        paths.push_back(states);
    }
    ASSERT_EQ(paths[0].size(), paths[1].size());
    for (std::size_t i = 0; i < paths[0].size(); ++i)
        EXPECT_LT((paths[0][i] - paths[1][i]).norm(), 1e-12) << "state " << i;
    RecordProperty("whole_checks_reverse", std::to_string(whole[0]));
    RecordProperty("whole_checks_repeat", std::to_string(whole[1]));
    EXPECT_GT(betweenCentres[0], 0u) << "the reverse query checked no motion between chart centres: the test is void";
    EXPECT_EQ(betweenCentres[1], 0u) << "the repeated query checked motions between chart centres again ("
                                     << betweenCentres[0] << " the first time; whole checks " << whole[0] << ", "
                                     << whole[1] << ")";
}

TEST(ContinuationBlockElimination, PsiThatEliminatesTheBarriersMakesTheChartsOfTheFullLU)
{
    // the reduced formulation's Jacobian is [∂F/∂y | diag(K m)]: ψ's Newton step eliminates the barrier block (a
    // k × k system). It must make the same charts as the n × n LU, up to rounding. The search turns rounding into
    // discrete choices sooner or later (keys that tie, vertices on a plane: chart 66 of the 3-D row, measured), so
    // the charts are compared until the first that differs, which must come late, after equal charts
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    for (const std::string name : {"robot1_qs_qg", "robot2_q2_q3_sigma_free"})
    {
        std::vector<std::vector<Eigen::VectorXd>> centres;
        for (const bool eliminate : {true, false})
        {
            problem::seedRandom(5);
            problem::PlanningContext ctx(test::loadPaperProblem(name), "atlas-astar",
                                         {{"precheck", "false"}, {"max_charts", "80"}});
            auto p = std::dynamic_pointer_cast<ContinuationPlanner>(ctx.setup()->getPlanner());
            ASSERT_NE(p, nullptr);
            EXPECT_TRUE(p->diagonalAuxiliaryBlock()) << name << ": the reduced formulation's context declares it";
            p->setDiagonalAuxiliaryBlock(eliminate);
            problem::solve(ctx, 60);
            std::vector<Eigen::VectorXd> xs;
            for (std::size_t i = 0; i < p->chartCount(); ++i)
                xs.push_back(p->chartInfo(i).centre);
            centres.push_back(xs);
        }
        ASSERT_GE(std::min(centres[0].size(), centres[1].size()), 80u) << name;
        std::size_t same = 0;
        double worst = 0;
        for (; same < 80; ++same)
        {
            const double d = (centres[0][same] - centres[1][same]).norm();
            if (d > 1e-9)
                break;
            worst = std::max(worst, d);
        }
        RecordProperty(name + "_equal_charts", std::to_string(same));
        RecordProperty(name + "_largest_difference", std::to_string(worst));
        EXPECT_GE(same, 50u) << name << ": chart " << same << " differs";
    }
    // the full formulation's Jacobian has no such block
    auto full = test::loadPaperProblem("robot1_qs_qg");
    full.manifold = "full";
    problem::PlanningContext ctx(full, "atlas-astar", {{"precheck", "false"}});
    EXPECT_FALSE(ctx.continuation()->diagonalAuxiliaryBlock());
}

TEST(ContinuationLazyPolytopes, TheSameAtlasWithPolytopesBuiltOnlyForTheChartsTheSearchLooksAt)
{
    // a pending chart is clipped, when first looked at, by the planes it would have been clipped by as its
    // neighbours appeared (their radii then), and a built chart gets the planes of the neighbours made since when it
    // is looked at again: the same atlas to the last bit, eager (every plane when the neighbour appears) or lazy, in
    // 2-D, 3-D and 6-D, with a proof of no path and with GBF, which makes many charts it never pops
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    struct Case
    {
        const char *problem, *planner, *maxCharts, *goalSteps;
    };
    // (GBF without goal steps makes its old 6-D atlas, of which it pops a few: with them it pops most of its charts)
    for (const Case &cs : {Case{"robot1_qs_qg", "atlas-astar", "100000", "true"},
                           Case{"robot1_nopath", "atlas-astar", "100000", "true"},
                           Case{"robot2_q2_q3_sigma_free", "atlas-astar", "100000", "true"},
                           Case{"robot2_q2_q3_free", "atlas-gbf", "100000", "false"},
                           Case{"robot2_q2_q3_free", "atlas-gbf", "100000", "true"},
                           Case{"robot2_q2_q3_free", "atlas-astar", "60", "true"}})
    {
        const std::string name = std::string(cs.problem) + " " + cs.planner + " goal steps " + cs.goalSteps;
        std::vector<std::vector<Eigen::VectorXd>> centres(2), polygons(2);
        std::vector<std::size_t> built(2), interior(2);
        std::vector<std::string> status(2);
        for (const bool lazy : {false, true})
        {
            problem::seedRandom(5);
            problem::PlanningContext ctx(test::loadPaperProblem(cs.problem), cs.planner,
                                         {{"precheck", "false"}, {"max_charts", cs.maxCharts},
                                          {"goal_steps", cs.goalSteps}});
            auto p = std::dynamic_pointer_cast<ContinuationPlanner>(ctx.setup()->getPlanner());
            ASSERT_NE(p, nullptr);
            EXPECT_TRUE(p->getLazyPolytopes()) << "the default";
            p->setLazyPolytopes(lazy);
            status[lazy] = problem::solve(ctx, 120 * test::searchLimitFactor).status;
            built[lazy] = p->builtPolytopes();
            for (std::size_t i = 0; i < p->chartCount(); ++i)
            {
                const auto info = p->chartInfo(i);
                centres[lazy].push_back(info.centre);
                interior[lazy] += info.frontier ? 0 : 1;
                for (const Eigen::VectorXd &v : p->chartPolygon(i))
                    polygons[lazy].push_back(v);
            }
            EXPECT_EQ(p->builtPolytopes(), interior[lazy]) << name << ": reading the atlas builds the rest";
        }
        EXPECT_EQ(status[0], status[1]) << name;
        ASSERT_EQ(centres[0].size(), centres[1].size()) << name;
        for (std::size_t i = 0; i < centres[0].size(); ++i)
            ASSERT_TRUE(centres[0][i] == centres[1][i]) << name << ": chart " << i;
        ASSERT_EQ(polygons[0].size(), polygons[1].size()) << name;
        for (std::size_t v = 0; v < polygons[0].size(); ++v)
            ASSERT_TRUE(polygons[0][v] == polygons[1][v]) << name << ": polytope vertex " << v;
        EXPECT_EQ(built[0], interior[0]) << name << ": eager, every interior chart has its polytope";
        EXPECT_LE(built[1], built[0]) << name;
        RecordProperty(name + " built lazily", std::to_string(built[1]) + " of " + std::to_string(built[0]));
        if (std::string(cs.planner) == "atlas-gbf" && std::string(cs.goalSteps) == "false")
        {
            EXPECT_LT(2 * built[1], built[0]) << name << ": GBF pops fewer than half of the charts it makes";
        }
    }
}

TEST(ContinuationBlockElimination, TheBandedQrGivesTheTangentBasisOfTheDenseQr)
{
    // J = [A | D] (m × (m + k), D diagonal): DiagonalBlockNullBasis is the Householder QR of Jᵀ on its band. Its basis
    // must be the dense HouseholderQR's (last k columns of Q) up to rounding, orthonormal and in null(J), for the
    // motion dimensions of the navigation constraint (2, 3, 6) and for entries of D of mixed sizes and signs; a
    // rank-deficient J is refused like the dense path refuses it.
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    planning::DiagonalBlockNullBasis banded;
    for (const int k : {2, 3, 6})
        for (int trial = 0; trial < 20; ++trial)
        {
            const int m = 24, n = m + k;
            Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, n);
            for (int r = 0; r < m; ++r)
            {
                for (int c = 0; c < k; ++c)
                    J(r, c) = u(rng) * std::pow(10.0, 2 * u(rng));
                J(r, k + r) = (u(rng) < 0 ? -1 : 1) * std::pow(10.0, 3 * u(rng));
            }
            Eigen::MatrixXd B, D(n, k);
            ASSERT_TRUE(banded.compute(J, B)) << "k " << k << " trial " << trial;
            Eigen::HouseholderQR<Eigen::MatrixXd> qr(J.transpose());
            D.setZero();
            D.bottomRows(k).setIdentity();
            D.applyOnTheLeft(qr.householderQ());
            EXPECT_LT((B - D).cwiseAbs().maxCoeff(), 1e-12) << "k " << k << " trial " << trial;
            EXPECT_LT((B.transpose() * B - Eigen::MatrixXd::Identity(k, k)).cwiseAbs().maxCoeff(), 1e-13);
            EXPECT_LT((J * B).cwiseAbs().maxCoeff(), 1e-10 * J.cwiseAbs().maxCoeff());
        }
    // a zero row: J has rank m - 1
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(24, 26), B;
    for (int r = 0; r < 24; ++r)
        J(r, 2 + r) = 1 + r;
    J.row(7).setZero();
    EXPECT_FALSE(banded.compute(J, B));
}

TEST(ContinuationEdges, TheScreenBetweenValidCentresAnswersAsTheScreen)
{
    // graph edges join valid chart centres, so the planner screens them without checking the end state again
    // (StagedMotionValidator::screenMotionBetweenValid): for valid states it must answer as screenMotion does
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    problem::seedRandom(2);
    problem::PlanningContext ctx(test::loadPaperProblem("robot1_qs_qg"), "atlas-astar",
                                 {{"precheck", "false"}, {"max_charts", "300"}});
    problem::solve(ctx, 60);
    const auto *p = ctx.continuation();
    const auto si = ctx.spaceInformation();
    const auto *staged = dynamic_cast<const manifold::StagedMotionValidator *>(si->getMotionValidator().get());
    ASSERT_NE(staged, nullptr);
    std::vector<ob::State *> valid;
    for (std::size_t i = 0; i < p->chartCount() && valid.size() < 60; i += 5)
    {
        ob::State *s = si->allocState();
        s->as<ob::ConstrainedStateSpace::StateType>()->copy(p->chartInfo(i).centre);
        if (si->isValid(s))
            valid.push_back(s);
        else
            si->freeState(s);
    }
    ASSERT_GE(valid.size(), 40u);
    std::size_t pass = 0, fail = 0;
    for (std::size_t a = 0; a < valid.size(); ++a)
        for (std::size_t b = a + 1; b < valid.size(); b += 3)
        {
            const bool screen = staged->screenMotion(valid[a], valid[b]);
            EXPECT_EQ(staged->screenMotionBetweenValid(valid[a], valid[b]), screen) << a << " -> " << b;
            (screen ? pass : fail) += 1;
        }
    EXPECT_GT(pass, 0u);
    EXPECT_GT(fail, 0u) << "every pair passed the screen: the test is void";
    for (auto *s : valid)
        si->freeState(s);
}
