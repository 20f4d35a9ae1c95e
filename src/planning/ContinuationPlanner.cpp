#include "cablenav/planning/ContinuationPlanner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>

#include <Eigen/LU>
#include <Eigen/QR>
#include "cablenav/manifold/LinearAlgebra.h"
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/constraint/AtlasChart.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Exception.h>

namespace ob = ompl::base;

namespace cablenav::planning
{
    struct ContinuationPlanner::Chart
    {
        Eigen::VectorXd x;                 ///< centre, periodic coordinates wrapped
        Eigen::MatrixXd phi;               ///< n × k orthonormal tangent basis (interior charts)
        double r = 0;                      ///< radius
        std::unique_ptr<Polytope> P;       ///< null for frontier charts
        bool frontier = false;
        std::vector<int> neighbours;       ///< charts whose balls intersect this one's
        std::vector<std::pair<int, double>> edges;  ///< graph neighbours (motion valid) and cost
    };

    ContinuationPlanner::ContinuationPlanner(const ob::SpaceInformationPtr &si) : ob::Planner(si, "ContinuationPlanner")
    {
        atlas_ = dynamic_cast<ob::AtlasStateSpace *>(si->getStateSpace().get());
        if (atlas_ == nullptr)
            throw ompl::Exception("ContinuationPlanner (atlas-astar / atlas-gbf): the state space is " +
                                  si->getStateSpace()->getName() +
                                  ", but the continuation planner needs an ompl::base::AtlasStateSpace");
        k_ = atlas_->getManifoldDimension();
        n_ = atlas_->getAmbientDimension();
        specs_.approximateSolutions = false;
        specs_.directed = false;
        specs_.multithreaded = false;
        specs_.canReportIntermediateSolutions = false;

        declareParam<std::string>("strategy", this, &ContinuationPlanner::setStrategyName,
                                  &ContinuationPlanner::getStrategyName, "astar,gbf");
        declareParam<double>("radius", this, &ContinuationPlanner::setRadius, &ContinuationPlanner::getRadius,
                             "0.001:0.001:10.");
        declareParam<double>("epsilon", this, &ContinuationPlanner::setEpsilon, &ContinuationPlanner::getEpsilon,
                             "0.0001:0.001:1.");
        declareParam<double>("alpha", this, &ContinuationPlanner::setAlpha, &ContinuationPlanner::getAlpha,
                             "0.01:0.01:1.57");
        declareParam<double>("beta", this, &ContinuationPlanner::setBeta, &ContinuationPlanner::getBeta,
                             "1.:0.01:3.");
        declareParam<unsigned int>("max_charts", this, &ContinuationPlanner::setMaxCharts,
                                   &ContinuationPlanner::getMaxCharts, "1:1:10000000");
        declareParam<bool>("smoothing", this, &ContinuationPlanner::setSmoothing, &ContinuationPlanner::getSmoothing,
                           "0,1");

        nn_.setDistanceFunction([this](const int &a, const int &b) {
            return difference(charts_[a]->x, charts_[b]->x).norm();
        });
    }

    ContinuationPlanner::~ContinuationPlanner()
    {
        freeDataStates();
    }

    void ContinuationPlanner::setStrategy(Strategy s)
    {
        strategy_ = s;
    }
    void ContinuationPlanner::setStrategyName(const std::string &name)
    {
        if (name == "astar")
            strategy_ = Strategy::AStar;
        else if (name == "gbf")
            strategy_ = Strategy::GreedyBestFirst;
        else
            throw ompl::Exception("ContinuationPlanner: strategy: expected astar or gbf, got \"" + name + "\"");
    }
    std::string ContinuationPlanner::getStrategyName() const
    {
        return strategy_ == Strategy::AStar ? "astar" : "gbf";
    }
    void ContinuationPlanner::setRadius(double r)
    {
        if (!(r > 0))
            throw ompl::Exception("ContinuationPlanner: radius must be positive");
        if (!charts_.empty() && r != radius_)
            clear();  // the atlas was built at another resolution
        radius_ = r;
    }
    void ContinuationPlanner::setEpsilon(double e)
    {
        if (!(e > 0))
            throw ompl::Exception("ContinuationPlanner: epsilon must be positive");
        epsilon_ = e;
    }
    void ContinuationPlanner::setAlpha(double a)
    {
        if (!(a > 0 && a < M_PI / 2))
            throw ompl::Exception("ContinuationPlanner: alpha must be in (0, pi/2)");
        alpha_ = a;
    }
    void ContinuationPlanner::setBeta(double b)
    {
        if (!(b >= 1))
            throw ompl::Exception("ContinuationPlanner: beta must be >= 1");
        beta_ = b;
    }
    void ContinuationPlanner::setMaxCharts(unsigned int n)
    {
        if (n == 0)
            throw ompl::Exception("ContinuationPlanner: max_charts must be positive");
        maxCharts_ = n;
    }

    void ContinuationPlanner::setup()
    {
        ob::Planner::setup();
    }

    void ContinuationPlanner::clearQuery()
    {
        // not ob::Planner::clearQuery(): it calls clear(), which would drop the atlas
        pis_.clear();
        pis_.update();
        message_.clear();
        infeasible_ = false;
    }

    void ContinuationPlanner::clear()
    {
        ob::Planner::clear();
        freeDataStates();
        charts_.clear();
        nn_.clear();
        maxRadius_ = 0;
        message_.clear();
        if (atlas_ != nullptr)
            atlas_->clear();  // drops the charts made here (the space's anchors are rebuilt)
    }

    Eigen::VectorXd ContinuationPlanner::difference(const Eigen::VectorXd &a, const Eigen::VectorXd &b) const
    {
        Eigen::VectorXd d = b - a;
        for (int j : periodic_)
        {
            d[j] = std::fmod(d[j] + M_PI, 2 * M_PI);
            if (d[j] < 0)
                d[j] += 2 * M_PI;
            d[j] -= M_PI;
        }
        return d;
    }

    void ContinuationPlanner::wrap(Eigen::VectorXd &x) const
    {
        for (int j : periodic_)
        {
            double w = std::fmod(x[j] + M_PI, 2 * M_PI);
            if (w < 0)
                w += 2 * M_PI;
            x[j] = w - M_PI;
        }
    }

    double ContinuationPlanner::cost(const Eigen::VectorXd &a, const Eigen::VectorXd &b) const
    {
        return cost_ ? cost_(a, b) : difference(a, b).norm();
    }

    bool ContinuationPlanner::stateValid(const Eigen::VectorXd &x) const
    {
        ob::State *s = si_->allocState();
        atlas_->copyFromReals(s, std::vector<double>(x.data(), x.data() + x.size()));
        const bool ok = si_->isValid(s);
        si_->freeState(s);
        return ok;
    }

    bool ContinuationPlanner::motionValid(const Eigen::VectorXd &a, const Eigen::VectorXd &b) const
    {
        ob::State *sa = si_->allocState();
        ob::State *sb = si_->allocState();
        // b is expressed next to a, so that the motion is the short one
        const Eigen::VectorXd bn = a + difference(a, b);
        atlas_->copyFromReals(sa, std::vector<double>(a.data(), a.data() + a.size()));
        atlas_->copyFromReals(sb, std::vector<double>(bn.data(), bn.data() + bn.size()));
        const bool ok = si_->checkMotion(sa, sb);
        si_->freeState(sa);
        si_->freeState(sb);
        return ok;
    }

    bool ContinuationPlanner::tangentBasis(const Eigen::VectorXd &x, Eigen::MatrixXd &basis) const
    {
        const auto &c = atlas_->getConstraint();
        Eigen::MatrixXd J(n_ - k_, n_);
        c->jacobian(x, J);
        if (!J.allFinite())
            return false;
        Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(J.transpose());
        if (qr.rank() < static_cast<Eigen::Index>(n_ - k_))
            return false;
        const Eigen::MatrixXd Q = qr.householderQ();
        basis = Q.rightCols(k_);
        return true;
    }

    int ContinuationPlanner::addChart(const Eigen::VectorXd &x, int parent, bool frontier)
    {
        auto ch = std::make_unique<Chart>();
        ch->x = x;
        ch->r = parent < 0 ? radius_ : std::min(radius_, charts_[parent]->r / magic::shrinkFactor);
        ch->frontier = frontier;
        if (!frontier)
        {
            ob::State *s = si_->allocState();
            atlas_->copyFromReals(s, std::vector<double>(x.data(), x.data() + x.size()));
            ob::AtlasChart *oc = atlas_->newChart(s->as<ob::AtlasStateSpace::StateType>());
            si_->freeState(s);
            if (oc == nullptr)
                ch->frontier = true;
            else
            {
                // the tangent basis of OMPL's chart: phi(e_j) - origin
                ch->phi.resize(n_, k_);
                Eigen::VectorXd u = Eigen::VectorXd::Zero(k_), out(n_);
                for (unsigned int j = 0; j < k_; ++j)
                {
                    u.setZero();
                    u[j] = 1;
                    oc->phi(u, out);
                    ch->phi.col(j) = out - *oc->getOrigin();
                }
                ch->P = std::make_unique<Polytope>(k_, magic::boxFactor * ch->r);
            }
        }
        const int j = static_cast<int>(charts_.size());
        charts_.push_back(std::move(ch));
        maxRadius_ = std::max(maxRadius_, charts_[j]->r);
        clipWithNeighbours(j);
        nn_.add(j);
        if (parent >= 0 && !charts_[j]->frontier)
        {
            // the motion from the parent was validated before creating the chart
            auto &pe = charts_[parent]->edges;
            if (std::none_of(pe.begin(), pe.end(), [j](const auto &e) { return e.first == j; }))
            {
                const double c = cost(charts_[parent]->x, charts_[j]->x);
                pe.emplace_back(j, c);
                charts_[j]->edges.emplace_back(parent, c);
            }
        }
        return j;
    }

    void ContinuationPlanner::clipWithNeighbours(int j)
    {
        if (nn_.size() == 0)
            return;
        Chart &cj = *charts_[j];
        std::vector<int> near;
        nn_.nearestR(j, cj.r + maxRadius_, near);
        for (int k : near)
        {
            if (k == j)
                continue;
            Chart &ck = *charts_[k];
            const Eigen::VectorXd d = difference(cj.x, ck.x);
            if (d.norm() >= cj.r + ck.r)
                continue;
            cj.neighbours.push_back(k);
            ck.neighbours.push_back(j);
            if (cj.P)
            {
                const Eigen::VectorXd s = cj.phi.transpose() * d;
                if (s.norm() > 1e-12)
                    cj.P->clip(s, 0.5 * (s.squaredNorm() + cj.r * cj.r - ck.r * ck.r), k);
            }
            if (ck.P)
            {
                const Eigen::VectorXd s = ck.phi.transpose() * (-d);
                if (s.norm() > 1e-12)
                    ck.P->clip(s, 0.5 * (s.squaredNorm() + ck.r * ck.r - cj.r * cj.r), j);
            }
            if (!cj.frontier && !ck.frontier && motionValid(cj.x, ck.x))
            {
                const double c = cost(cj.x, ck.x);
                cj.edges.emplace_back(k, c);
                ck.edges.emplace_back(j, c);
            }
        }
    }

    bool ContinuationPlanner::isOpen(int i) const
    {
        const Chart &c = *charts_[i];
        std::size_t v;
        return c.P && c.P->findOpenVertex(c.r, v);
    }

    bool ContinuationPlanner::expandOne(int i, int &child)
    {
        child = -1;
        Chart &c = *charts_[i];
        if (!c.P)
            return false;
        std::size_t v;
        if (!c.P->findOpenVertex(c.r, v))
            return false;
        const Eigen::VectorXd vert = c.P->vertex(v);
        const Eigen::VectorXd s = c.r * vert / vert.norm();

        // psi: Newton projection of x_i + Φ s onto M keeping Φᵀ(x - x_i) = s
        const auto &con = atlas_->getConstraint();
        const unsigned int co = n_ - k_;
        Eigen::VectorXd x = c.x + c.phi * s, F(co), rhs(n_);
        Eigen::MatrixXd A(n_, n_), J(co, n_);
        bool converged = false;
        for (unsigned int it = 0; it < con->getMaxIterations() && x.allFinite(); ++it)
        {
            con->function(x, F);
            if (F.norm() <= con->getTolerance())
            {
                converged = true;
                break;
            }
            con->jacobian(x, J);
            A.topRows(co) = J;
            A.bottomRows(k_) = c.phi.transpose();
            rhs.head(co) = F;
            rhs.tail(k_) = c.phi.transpose() * (x - c.x) - s;
            x -= A.partialPivLu().solve(rhs);
        }
        bool ok = converged && x.allFinite() && (x - (c.x + c.phi * s)).norm() <= epsilon_;
        Eigen::MatrixXd basis;
        if (ok && tangentBasis(x, basis))
        {
            const Eigen::VectorXd sv = manifold::singularValues(c.phi.transpose() * basis);
            ok = sv.minCoeff() >= std::cos(alpha_);
        }
        else
            ok = false;
        if (!ok)
        {
            // the manifold curves away from the tangent plane here: shrink the chart (its box)
            if (c.r * magic::shrinkFactor >= magic::minRadiusFraction * radius_)
            {
                c.r *= magic::shrinkFactor;
                const double h = magic::boxFactor * c.r;
                Eigen::VectorXd e = Eigen::VectorXd::Zero(k_);
                for (unsigned int j = 0; j < k_; ++j)
                {
                    e.setZero();
                    e[j] = 1;
                    c.P->clip(e, h, -1);
                    e[j] = -1;
                    c.P->clip(e, h, -1);
                }
            }
            else
                c.P->markUsed(v);
            return true;
        }
        wrap(x);
        const bool valid = stateValid(x) && motionValid(c.x, x);
        child = addChart(x, i, !valid);
        // charts_ may have reallocated: re-fetch
        Chart &cc = *charts_[i];
        if (cc.P->isVertex(v) && !cc.P->isUsed(v) && cc.P->vertex(v).norm() > cc.r)
            cc.P->markUsed(v);
        return true;
    }

    int ContinuationPlanner::findChart(const Eigen::VectorXd &xin) const
    {
        if (charts_.empty())
            return -1;
        Eigen::VectorXd x = xin;
        wrap(x);
        // query with a temporary element: the distance function reads charts_, so compare directly
        int best = -1;
        double bestD = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < charts_.size(); ++i)
        {
            const Chart &c = *charts_[i];
            if (c.frontier)
                continue;
            const Eigen::VectorXd d = difference(c.x, x);
            if (d.norm() > 2 * c.r + epsilon_)
                continue;
            const Eigen::VectorXd s = c.phi.transpose() * d;
            if (s.norm() <= c.r && (d - c.phi * s).norm() <= epsilon_ && d.norm() < bestD &&
                motionValid(c.x, x))
            {
                best = static_cast<int>(i);
                bestD = d.norm();
            }
        }
        return best;
    }

    std::vector<int> ContinuationPlanner::shortestPath(int from, int to) const
    {
        std::vector<double> g(charts_.size(), std::numeric_limits<double>::infinity());
        std::vector<int> parent(charts_.size(), -1);
        using Item = std::pair<double, int>;
        std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
        g[from] = 0;
        q.emplace(0, from);
        while (!q.empty())
        {
            auto [d, c] = q.top();
            q.pop();
            if (d > g[c])
                continue;
            if (c == to)
                break;
            for (const auto &[nb, w] : charts_[c]->edges)
                if (g[c] + w < g[nb])
                {
                    g[nb] = g[c] + w;
                    parent[nb] = c;
                    q.emplace(g[nb], nb);
                }
        }
        std::vector<int> path;
        if (!std::isfinite(g[to]))
            return path;
        for (int c = to; c >= 0; c = parent[c])
            path.push_back(c);
        std::reverse(path.begin(), path.end());
        return path;
    }

    std::vector<Eigen::VectorXd> ContinuationPlanner::smooth(const std::vector<Eigen::VectorXd> &path) const
    {
        if (path.size() < 3)
            return path;
        std::vector<Eigen::VectorXd> out{path.front()};
        std::size_t i = 0;
        while (i + 1 < path.size())
        {
            // galloping search for the farthest point reachable by one valid motion
            std::size_t good = i + 1, step = 2;
            while (i + step < path.size() && motionValid(path[i], path[i + step]))
            {
                good = i + step;
                step *= 2;
            }
            // refine between good and the failed jump
            std::size_t lo = good, hi = std::min(path.size() - 1, i + step);
            while (hi > lo + 1)
            {
                const std::size_t mid = (lo + hi) / 2;
                if (motionValid(path[i], path[mid]))
                    lo = mid;
                else
                    hi = mid;
            }
            out.push_back(path[lo]);
            i = lo;
        }
        return out;
    }

    int ContinuationPlanner::connectQueryState(const Eigen::VectorXd &x, const ob::PlannerTerminationCondition &)
    {
        const int c = findChart(x);
        if (c >= 0)
            return c;
        Eigen::VectorXd w = x;
        wrap(w);
        if (!stateValid(w))
            return -1;
        const int j = addChart(w, -1, false);
        return charts_[j]->frontier ? -1 : j;
    }

    ob::PlannerStatus ContinuationPlanner::solve(const ob::PlannerTerminationCondition &ptc)
    {
        checkValidity();
        message_.clear();
        infeasible_ = false;
        const ob::State *startState = pis_.nextStart();
        if (startState == nullptr)
        {
            message_ = "no valid start state";
            return ob::PlannerStatus::INVALID_START;
        }
        std::vector<double> reals;
        atlas_->copyToReals(reals, startState);
        const Eigen::VectorXd xs = Eigen::Map<const Eigen::VectorXd>(reals.data(), reals.size());

        // goals: the states of the goal (GoalState / GoalStates), wrapped and deduplicated
        std::vector<Eigen::VectorXd> goals;
        const ob::Goal *goal = pdef_->getGoal().get();
        auto addGoal = [&](const ob::State *g) {
            atlas_->copyToReals(reals, g);
            Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(reals.data(), reals.size());
            wrap(v);
            for (const auto &o : goals)
                if ((o - v).norm() < 1e-9)
                    return;
            goals.push_back(v);
        };
        if (const auto *gs = dynamic_cast<const ob::GoalStates *>(goal))
            for (std::size_t k = 0; k < gs->getStateCount(); ++k)
                addGoal(gs->getState(k));
        else if (const auto *g1 = dynamic_cast<const ob::GoalState *>(goal))
            addGoal(g1->getState());
        else
        {
            message_ = "the continuation planner needs a goal given as state(s)";
            return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
        }

        const std::size_t chartsBefore = charts_.size();
        const int startChart = connectQueryState(xs, ptc);
        if (startChart < 0)
        {
            message_ = "the start state is not valid on the manifold";
            return ob::PlannerStatus::INVALID_START;
        }

        // goal membership of a chart
        auto goalIn = [&](int c) -> int {
            const Chart &ch = *charts_[c];
            if (ch.frontier)
                return -1;
            for (std::size_t gi = 0; gi < goals.size(); ++gi)
            {
                const Eigen::VectorXd d = difference(ch.x, goals[gi]);
                if (d.norm() > 2 * ch.r + epsilon_)
                    continue;
                const Eigen::VectorXd s = ch.phi.transpose() * d;
                if (s.norm() <= ch.r && (d - ch.phi * s).norm() <= epsilon_ && motionValid(ch.x, goals[gi]))
                    return static_cast<int>(gi);
            }
            return -1;
        };
        auto h = [&](int c) {
            double best = std::numeric_limits<double>::infinity();
            for (const auto &g : goals)
                best = std::min(best, cost(charts_[c]->x, g));
            return best;
        };

        std::vector<double> g;        // cost from the start chart (per query)
        std::vector<char> reached;    // in the search tree
        auto grow = [&] {
            g.resize(charts_.size(), std::numeric_limits<double>::infinity());
            reached.resize(charts_.size(), 0);
        };
        grow();
        g[startChart] = 0;
        reached[startChart] = 1;

        int goalChart = -1, goalIndex = -1;
        std::size_t expansions = 0;
        bool stopped = false;
        using Item = std::pair<double, int>;
        std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
        std::vector<double> key;
        std::vector<int> returns;
        auto push = [&](int c, double k) {
            grow();
            key.resize(charts_.size(), std::numeric_limits<double>::infinity());
            key[c] = k;
            open.emplace(k, c);
        };
        push(startChart, h(startChart));  // A*: g + h with g = 0
        returns.assign(charts_.size(), 0);

        auto limitHit = [&] {
            if (ptc())
            {
                stopped = true;
                message_ = "time limit reached after " + std::to_string(charts_.size()) + " charts";
                return true;
            }
            if (charts_.size() >= maxCharts_)
            {
                stopped = true;
                message_ = "chart limit (max_charts = " + std::to_string(maxCharts_) + ") reached";
                return true;
            }
            return false;
        };
        // relax the graph edges of chart c (A*: g + w; GBF: reach and push by h)
        auto relax = [&](int c) {
            for (const auto &[nb, w] : charts_[c]->edges)
            {
                grow();
                if (strategy_ == Strategy::AStar)
                {
                    if (g[c] + w < g[nb])
                    {
                        g[nb] = g[c] + w;
                        reached[nb] = 1;
                        push(nb, g[nb] + h(nb));
                    }
                }
                else if (!reached[nb])
                {
                    reached[nb] = 1;
                    g[nb] = g[c] + w;
                    push(nb, h(nb));
                }
            }
        };

        goalIndex = goalIn(startChart);
        if (goalIndex >= 0)
            goalChart = startChart;
        // multi-query: a goal already in a chart connected to the start's is answered by graph search alone
        for (std::size_t gi = 0; goalChart < 0 && gi < goals.size() && chartsBefore > 0; ++gi)
        {
            const int c = findChart(goals[gi]);
            if (c >= 0 && !shortestPath(startChart, c).empty())
            {
                goalChart = c;
                goalIndex = static_cast<int>(gi);
            }
        }
        while (goalChart < 0 && !open.empty() && !limitHit())
        {
            auto [k, c] = open.top();
            open.pop();
            if (k > key[c])
                continue;  // stale
            key[c] = std::numeric_limits<double>::infinity();
            if ((goalIndex = goalIn(c)) >= 0)
            {
                goalChart = c;
                break;
            }
            ++expansions;
            const double hc = h(c);
            bool better = false;
            int child;
            while (!limitHit() && expandOne(c, child))
            {
                if (child < 0 || charts_[child]->frontier)
                    continue;
                grow();
                returns.resize(charts_.size(), 0);
                if ((goalIndex = goalIn(child)) >= 0)
                {
                    relax(c);
                    goalChart = child;
                    break;
                }
                if (strategy_ == Strategy::GreedyBestFirst && h(child) < hc)
                {
                    better = true;
                    break;
                }
            }
            if (goalChart >= 0 || stopped)
                break;
            relax(c);
            if (strategy_ == Strategy::GreedyBestFirst && isOpen(c))
            {
                returns.resize(charts_.size(), 0);
                if (!better)
                    ++returns[c];
                push(c, hc * std::pow(beta_, returns[c]));
            }
        }

        if (goalChart < 0)
        {
            std::ostringstream s;
            if (stopped)
                s << message_ << " (" << charts_.size() << " charts, " << charts_.size() - chartsBefore
                  << " new): TIMEOUT";
            else
                s << "no path at resolution r = " << radius_ << ": the start's component is covered by "
                  << std::count(reached.begin(), reached.end(), 1) << " charts, all closed (" << charts_.size()
                  << " charts in the atlas)";
            message_ = s.str();
            OMPL_INFORM("%s: %s", getName().c_str(), message_.c_str());
            infeasible_ = !stopped;
            // OMPL 1.5.2 has no PlannerStatus::INFEASIBLE (OMPL 1.6 added it): ABORT + provedInfeasible()
            return stopped ? ob::PlannerStatus::TIMEOUT : ob::PlannerStatus::ABORT;
        }

        // the path: chart centres on the graph's shortest path, start and goal at the ends
        const std::vector<int> chain = shortestPath(startChart, goalChart);
        std::vector<Eigen::VectorXd> pts{xs};
        for (int c : chain)
            pts.push_back(charts_[c]->x);
        pts.push_back(goals[goalIndex]);
        // drop the duplicates (start chart at the start itself, goal at a centre)
        std::vector<Eigen::VectorXd> uniq;
        for (const auto &p : pts)
            if (uniq.empty() || difference(uniq.back(), p).norm() > 1e-12)
                uniq.push_back(p);
        if (smoothing_)
            uniq = smooth(uniq);
        // unwrap next to the start, so that consecutive states are close in the ambient space
        auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
        Eigen::VectorXd prev = xs;
        for (std::size_t i = 0; i < uniq.size(); ++i)
        {
            const Eigen::VectorXd p = i == 0 ? xs : Eigen::VectorXd(prev + difference(prev, uniq[i]));
            ob::State *st = si_->allocState();
            atlas_->copyFromReals(st, std::vector<double>(p.data(), p.data() + p.size()));
            path->append(st);
            si_->freeState(st);
            prev = p;
        }
        std::ostringstream s;
        s << "goal reached: " << charts_.size() << " charts (" << charts_.size() - chartsBefore << " new), "
          << expansions << " expansions, " << chain.size() << " charts on the path";
        message_ = s.str();
        OMPL_INFORM("%s: %s", getName().c_str(), message_.c_str());
        pdef_->addSolutionPath(path, false, 0.0, getName());
        return ob::PlannerStatus::EXACT_SOLUTION;
    }

    ContinuationPlanner::ChartInfo ContinuationPlanner::chartInfo(std::size_t i) const
    {
        ChartInfo info;
        const Chart &c = *charts_[i];
        info.centre = c.x;
        info.radius = c.r;
        info.frontier = c.frontier;
        info.open = isOpen(static_cast<int>(i));
        for (const auto &e : c.edges)
            info.edges.push_back(e.first);
        return info;
    }

    std::vector<Eigen::VectorXd> ContinuationPlanner::chartPolygon(std::size_t i) const
    {
        std::vector<Eigen::VectorXd> out;
        const Chart &c = *charts_[i];
        if (!c.P)
            return out;
        for (std::size_t v : c.P->vertexIds())
            out.push_back(c.x + c.phi * c.P->vertex(v));
        return out;
    }

    void ContinuationPlanner::getPlannerData(ob::PlannerData &data) const
    {
        ob::Planner::getPlannerData(data);
        // PlannerData keeps pointers: the states live here until the next call or clear()
        freeDataStates();
        for (const auto &c : charts_)
        {
            ob::State *s = si_->allocState();
            atlas_->copyFromReals(s, std::vector<double>(c->x.data(), c->x.data() + c->x.size()));
            dataStates_.push_back(s);
            data.addVertex(ob::PlannerDataVertex(s));
        }
        for (std::size_t i = 0; i < charts_.size(); ++i)
            for (const auto &e : charts_[i]->edges)
                if (static_cast<int>(i) < e.first)
                    data.addEdge(ob::PlannerDataVertex(dataStates_[i]), ob::PlannerDataVertex(dataStates_[e.first]));
    }

    void ContinuationPlanner::freeDataStates() const
    {
        for (auto *s : dataStates_)
            si_->freeState(s);
        dataStates_.clear();
    }
}  // namespace cablenav::planning
