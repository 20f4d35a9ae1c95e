#include "cablenav/planning/ContinuationPlanner.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <queue>
#include <random>
#include <sstream>

#include "cablenav/manifold/LinearAlgebra.h"
#include "cablenav/manifold/StagedMotionValidator.h"
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/constraint/AtlasChart.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Exception.h>

namespace ob = ompl::base;

namespace cablenav::planning
{
    namespace
    {
        constexpr double inf = std::numeric_limits<double>::infinity();

        /// angle wrapped to [-π, π)
        double wrapAngle(double a)
        {
            double w = std::fmod(a + M_PI, 2 * M_PI);
            if (w < 0)
                w += 2 * M_PI;
            return w - M_PI;
        }

        std::string valueOrNotStated(double v, const std::string &unit)
        {
            if (!std::isfinite(v))
                return "(not stated)";
            std::ostringstream s;
            s << v;
            if (!unit.empty())
                s << " " << unit;
            return s.str();
        }
    }  // namespace

    /// what is known of the motion between two neighbouring charts; > 0: a graph edge of the search
    enum EdgeState : signed char
    {
        undecidedEdge = -2,  ///< passed the screen, the whole check could not decide: not an edge, no evidence
        invalidEdge = -1,    ///< shown invalid (or a frontier end)
        uncheckedEdge = 0,
        screenedEdge = 1,    ///< passed the validator's screen (StagedMotionValidator); confirmed when on a path
        validEdge = 2        ///< passed the whole motion check
    };

    /// one neighbour of a chart (overlapping balls): a graph edge once its motion is checked and valid
    struct Neighbour
    {
        double cost;       ///< step cost of the edge, NaN until needed
        int id;
        signed char state; ///< EdgeState
        bool plane;        ///< the cells are separated by the plane between the balls (sameSheet); else only an edge
    };

    struct ContinuationPlanner::Chart
    {
        Eigen::VectorXd x;                 ///< centre, periodic coordinates wrapped
        Eigen::MatrixXd phi;               ///< n × k orthonormal tangent basis (interior charts)
        double r = 0;                      ///< radius
        double initialRadius = 0;          ///< radius when made
        int parent = -1;                   ///< the chart it was expanded from (-1: start, goal, query)
        std::unique_ptr<Polytope> P;       ///< null for frontier charts, and for interior ones until first needed
        bool pending = false;              ///< interior chart whose polytope is not built yet (buildPolytope)
        std::uint32_t clipped = 0;         ///< leading entries of nbrs whose planes P has (buildPolytope: the rest)
        std::uint32_t firstNbrs = 0;       ///< the neighbours it had when made (the first build clips them nearest first)
        bool stale = false;                ///< a neighbour shrank and its plane was a facet (shrinkChart, consolidate)
        bool frontier = false;             ///< invalid centre (or no tangent basis): never expanded
        bool numericFailure = false;       ///< valid centre but no tangent basis: a proof cannot rely on it
        unsigned int givenUp = 0;          ///< polytope vertices abandoned at the minimum radius
        std::vector<Neighbour> nbrs;       ///< charts whose balls intersected this one's when it was made
        /// partial expansion: cost(x, p) + h(p) of the child point p of each open vertex, by vertex slot, with the
        /// vertex's generation (valid for one search and one radius: p moves with r); freed when the chart closes
        std::vector<std::pair<std::uint32_t, double>> vertexKeys;
        double vertexKeysRadius = -1;
        std::uint64_t vertexKeysSearch = 0;
        std::uint64_t goalStepSearch = 0;  ///< the search that last looked at this chart's goal step (goalStep)
        double goalStepRadius = -1;        ///< the radius it had no goal step at then (-1: the step was taken)
        mutable bool registered = false;   ///< entered into OMPL's atlas (registerCharts)
    };

    /// the state of one solve() (the atlas outlives it)
    struct ContinuationPlanner::Search
    {
        Eigen::VectorXd xs;                ///< start, ambient
        std::vector<Eigen::VectorXd> goals;
        std::size_t chartsBefore = 0;
        std::size_t checksBefore = 0, confirmationsBefore = 0, refutedBefore = 0;
        int startChart = -1, goalChart = -1, goalIndex = -1;
        std::size_t expansions = 0, completions = 0;
        bool stopped = false;
        std::vector<double> g, key, h;
        std::vector<char> reached;
        std::vector<int> returns;
        /// A*: the chart whose relaxation gave g its value through an edge not checked yet (-1: none); the edge is
        /// checked when the chart is popped (settle)
        std::vector<int> via;
        /// A*: g along checked, valid edges (inf until reached); g is below it while an unchecked way is pending
        std::vector<double> gValid;
        std::uint64_t id = 0;              ///< distinguishes the searches of one planner (the goals may differ)
        std::priority_queue<std::pair<double, int>, std::vector<std::pair<double, int>>, std::greater<>> open;

        /// forget the search (not the goals, the start chart or the counters): it starts again from the start chart
        void restart()
        {
            std::fill(g.begin(), g.end(), inf);
            std::fill(key.begin(), key.end(), inf);
            std::fill(reached.begin(), reached.end(), 0);
            std::fill(returns.begin(), returns.end(), 0);
            std::fill(via.begin(), via.end(), -1);
            std::fill(gValid.begin(), gValid.end(), inf);
            open = {};
            goalChart = goalIndex = -1;
            g[startChart] = 0;
            gValid[startChart] = 0;
            reached[startChart] = 1;
        }

        void grow(std::size_t n)
        {
            if (g.size() >= n)
                return;
            g.resize(n, inf);
            key.resize(n, inf);
            h.resize(n, std::numeric_limits<double>::quiet_NaN());
            reached.resize(n, 0);
            returns.resize(n, 0);
            via.resize(n, -1);
            gValid.resize(n, inf);
        }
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
        declareParam<bool>("lazy_confirmation", this, &ContinuationPlanner::setLazyConfirmation,
                           &ContinuationPlanner::getLazyConfirmation, "0,1");
        declareParam<bool>("partial_expansion", this, &ContinuationPlanner::setPartialExpansion,
                           &ContinuationPlanner::getPartialExpansion, "0,1");
        declareParam<bool>("goal_steps", this, &ContinuationPlanner::setGoalSteps, &ContinuationPlanner::getGoalSteps,
                           "0,1");
        declareParam<bool>("lazy_polytopes", this, &ContinuationPlanner::setLazyPolytopes,
                           &ContinuationPlanner::getLazyPolytopes, "0,1");

        const unsigned int co = n_ - k_;
        dw_.resize(n_);
        bw_.resize(n_);
        distWork_.resize(n_);
        d_.resize(n_);
        s_.resize(k_);
        x_.resize(n_);
        F_.resize(co);
        rhs_.resize(n_);
        plane_.resize(k_);
        g_.resize(k_);
        A_.resize(n_, n_);
        J_.resize(co, n_);
        Jc_.resize(co, n_);
        Q_.resize(n_, n_);
        qr_ = Eigen::HouseholderQR<Eigen::MatrixXd>(n_, co);
        lu_ = Eigen::PartialPivLU<RowMatrix>(n_);
    }

    ContinuationPlanner::~ContinuationPlanner()
    {
        freeDataStates();
        if (stateA_ != nullptr)
            si_->freeState(stateA_);
        if (stateB_ != nullptr)
            si_->freeState(stateB_);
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

    void ContinuationPlanner::setPeriodicCoordinates(std::vector<int> coords)
    {
        for (int j : coords)
            if (j < 0 || j >= static_cast<int>(n_))
                throw ompl::Exception("ContinuationPlanner: periodic coordinate " + std::to_string(j) +
                                      " is not an ambient coordinate");
        periodic_ = std::move(coords);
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
        grid_.clear();
        shortcutScreens_.clear();
        shortcutChecks_.clear();
        maxRadius_ = 0;
        edgeChecks_ = edgeConfirmations_ = edgesRefuted_ = 0;  // counted per atlas: a benchmark run's own
        message_.clear();
        infeasible_ = false;
        if (atlas_ != nullptr)
            atlas_->clear();  // drops the charts entered there (the space's anchors are rebuilt)
    }

    Eigen::VectorXd ContinuationPlanner::difference(const Eigen::VectorXd &a, const Eigen::VectorXd &b) const
    {
        Eigen::VectorXd d(a.size());
        differenceInto(a, b, d);
        return d;
    }

    void ContinuationPlanner::differenceInto(const Eigen::VectorXd &a, const Eigen::VectorXd &b,
                                             Eigen::VectorXd &d) const
    {
        d = b - a;
        for (int j : periodic_)
            d[j] = wrapAngle(d[j]);
    }

    double ContinuationPlanner::distance(const Eigen::VectorXd &a, const Eigen::VectorXd &b) const
    {
        // the nearest-neighbour structure's metric (called most often of all): a vectorised squared norm, then the
        // periodic coordinates replaced by their wrapped difference (nearest multiple of 2π, no fmod)
        distWork_ = b - a;
        for (int j : periodic_)
            distWork_[j] -= 2 * M_PI * std::nearbyint(distWork_[j] / (2 * M_PI));
        return distWork_.norm();
    }

    void ContinuationPlanner::nearCharts(const Eigen::VectorXd &x, double r, std::vector<int> &out,
                                         bool withReach) const
    {
        grid_.nearestR(x, r, [&](int id) { return distance(x, charts_[id]->x); }, out, withReach);
    }

    void ContinuationPlanner::wrap(Eigen::VectorXd &x) const
    {
        for (int j : periodic_)
            x[j] = wrapAngle(x[j]);
    }

    double ContinuationPlanner::cost(const Eigen::VectorXd &a, const Eigen::VectorXd &b) const
    {
        return cost_ ? cost_(a, b) : distance(a, b);
    }

    bool ContinuationPlanner::stateValid(const Eigen::VectorXd &x) const
    {
        if (stateA_ == nullptr)
            stateA_ = si_->allocState();
        stateA_->as<ob::ConstrainedStateSpace::StateType>()->copy(x);
        return si_->isValid(stateA_);
    }

    bool ContinuationPlanner::motionValid(const Eigen::VectorXd &a, const Eigen::VectorXd &b) const
    {
        loadMotion(a, b);
        return si_->checkMotion(stateA_, stateB_);
    }

    void ContinuationPlanner::loadMotion(const Eigen::VectorXd &a, const Eigen::VectorXd &b) const
    {
        if (stateA_ == nullptr)
            stateA_ = si_->allocState();
        if (stateB_ == nullptr)
            stateB_ = si_->allocState();
        // b is expressed next to a, so that the motion is the short one
        differenceInto(a, b, bw_);
        bw_ += a;
        stateA_->as<ob::ConstrainedStateSpace::StateType>()->copy(a);
        stateB_->as<ob::ConstrainedStateSpace::StateType>()->copy(bw_);
    }

    bool ContinuationPlanner::screenValid(const Eigen::VectorXd &a, const Eigen::VectorXd &b) const
    {
        loadMotion(a, b);
        return staged_->screenMotion(stateA_, stateB_);
    }

    manifold::StagedMotionValidator::Verdict ContinuationPlanner::verdict(const Eigen::VectorXd &a,
                                                                          const Eigen::VectorXd &b) const
    {
        loadMotion(a, b);
        return staged_->checkVerdict(stateA_, stateB_);
    }

    bool ContinuationPlanner::diagonalInverse(const Eigen::MatrixXd &J) const
    {
        // J = [A | D], D = diag(d) in the last co columns, each d_r well above rounding relative to its row
        if (!diagonalAux_ || n_ - J.rows() != k_)
            return false;
        const Eigen::Index co = J.rows(), m = n_ - co;
        // D is diagonal by the constraint's declaration (setDiagonalAuxiliaryBlock): a row's largest entry is its
        // largest in A or d_r
        dinv_.resize(co);
        for (Eigen::Index r = 0; r < co; ++r)
        {
            const double d = J(r, m + r);
            double rowMax = std::abs(d);
            bool finite = std::isfinite(d);
            for (Eigen::Index j = 0; j < m; ++j)
            {
                rowMax = std::max(rowMax, std::abs(J(r, j)));
                finite = finite && std::isfinite(J(r, j));  // (std::max drops a NaN)
            }
            if (!finite || !(std::abs(d) > 1e-12 * rowMax))
                return false;
            dinv_[r] = 1.0 / d;
        }
        return true;
    }

    bool ContinuationPlanner::tangentBasis(const Eigen::VectorXd &x, Eigen::MatrixXd &basis) const
    {
        const auto &c = atlas_->getConstraint();
        c->jacobian(x, Jc_);
        if (!Jc_.allFinite())
            return false;
        // [A | D] with D diagonal, 2-D motions: the same Householder QR of Jᵀ on its band. Its rounding differs from
        // the dense QR's; the 2-D atlases keep their chart counts, the 3-D and 6-D GBF atlases grew (docs/decisions.md)
        if (diagonalAux_ && k_ == 2 && Jc_.rows() + k_ == n_)
            return banded_.compute(Jc_, basis);
        qr_.compute(Jc_.transpose());
        // full rank n - k: no tiny diagonal entry of R (relative to the largest)
        const auto diag = qr_.matrixQR().diagonal().cwiseAbs();
        if (!(diag.minCoeff() > DiagonalBlockNullBasis::rankTolerance * diag.maxCoeff()))
            return false;
        // the last k columns of Q (an orthonormal basis of the null space of J): Q applied to [0; I_k], without
        // forming the n × n Q
        basis.setZero(n_, k_);
        basis.bottomRows(k_).setIdentity();
        basis.applyOnTheLeft(qr_.householderQ());
        return true;
    }

    double ContinuationPlanner::childRadius(double step, double deviation, double angle) const
    {
        // the parent's step of length `step` left the tangent plane by `deviation` and turned the tangent space by
        // `angle`; the child's radius is the step length at which these would reach radiusSafety of ε (deviation
        // ~ step²) and α (angle ~ step): it grows back where the manifold is flat and shrinks before a failed test
        // where it curves. It is kept within [shrinkFactor · step, radius] (and above the smallest radius), so
        // that neighbouring radii stay comparable.
        double r = radius_;
        if (angle > 0)
            r = std::min(r, step * magic::radiusSafety * alpha_ / angle);
        if (deviation > 0)
            r = std::min(r, step * std::sqrt(magic::radiusSafety * epsilon_ / deviation));
        r = std::max(r, magic::shrinkFactor * step);
        return std::max(magic::minRadiusFraction * radius_, std::min(radius_, r));
    }

    int ContinuationPlanner::addChart(const Eigen::VectorXd &x, double r, bool frontier, int parent,
                                      const Eigen::MatrixXd *basis)
    {
        auto ch = std::make_unique<Chart>();
        ch->x = x;
        ch->r = ch->initialRadius = r;
        ch->parent = parent;
        ch->frontier = frontier;
        if (!frontier)
        {
            if (basis != nullptr || tangentBasis(x, ch->phi))
            {
                if (basis != nullptr)
                    ch->phi = *basis;
                ch->pending = true;  // the polytope is built when the chart is first looked at (buildPolytope)
            }
            else
            {
                // a valid centre without a tangent space: kept as a frontier, and no proof may rest on it
                ch->frontier = true;
                ch->numericFailure = true;
            }
        }
        const int j = static_cast<int>(charts_.size());
        charts_.push_back(std::move(ch));
        maxRadius_ = std::max(maxRadius_, charts_[j]->r);
        clipWithNeighbours(j);
        charts_[j]->firstNbrs = static_cast<std::uint32_t>(charts_[j]->nbrs.size());
        if (grid_.size() == 0)
            // cells as wide as the widest query (a little more, so that it looks at 3 cells per grid coordinate)
            grid_.setup(k_, periodic_, (2 * radius_ + epsilon_) * (1 + 1e-9));
        grid_.add(j, charts_[j]->x, charts_[j]->r);  // the reach: the radius only shrinks afterwards
        if (!lazyPolytopes_)
            buildPolytope(*charts_[j]);
        return j;
    }

    void ContinuationPlanner::buildPolytope(Chart &c) const
    {
        // A pending chart gets the box clipped by the planes towards the neighbours it had when it was made, nearest
        // plane first (a plane nearer the centre cuts more, so the later ones find less to cut), then by those of
        // the neighbours made after it in the order they came. The eager path (lazy polytopes off) builds at the
        // chart's creation and clips the later ones as they come: the same clips in the same order, so the same
        // polytope to the last bit and the same atlas. A chart the search never looks at (made but never popped)
        // never pays for it. The neighbours made after a build wait in nbrs until the chart is looked at again.
        if (c.pending)
        {
            rebuildPolytope(c, c.firstNbrs);
            c.pending = false;
        }
        if (!c.P)
            return;
        for (; c.clipped < c.nbrs.size(); ++c.clipped)
        {
            const Neighbour &e = c.nbrs[c.clipped];
            if (!e.plane)
                continue;
            differenceInto(c.x, charts_[e.id]->x, d_);
            clipTowards(c, d_, charts_[e.id]->r, e.id);
        }
    }

    void ContinuationPlanner::rebuildPolytope(Chart &c, std::size_t sorted) const
    {
        // the box of the current radius clipped by the planes towards nbrs[0, sorted) nearest first (buildPolytope
        // clips the rest in order). The vertices marked used (their direction was expanded, or given up) keep their
        // mark: a vertex is named by the ids of the planes tight at it, so a vertex of the new polytope with the same
        // set (outside the ball) is the same corner, moved at most by the planes that moved
        auto tightIds = [&c](std::size_t v) {
            std::vector<int> t = c.P->tightSet(v);
            t.erase(std::unique(t.begin(), t.end()), t.end());
            return t;
        };
        usedSets_.clear();
        if (c.P)
            for (const std::size_t v : c.P->vertexIds())
                if (c.P->isUsed(v))
                    usedSets_.push_back(tightIds(v));
        if (c.P)
            c.P->reset(magic::boxFactor * c.r);  // the same polytope as a new one, in the old one's storage
        else
        {
            c.P = std::make_unique<Polytope>(k_, magic::boxFactor * c.r);
            // Partial Expansion A* picks its vertices by their keys (bestVertex) and asks the heap of open vertices
            // nothing but whether one exists: it is not kept (expandOne turns it on if another strategy asks)
            c.P->setOpenVertexHeap(!(strategy_ == Strategy::AStar && partialExpansion_));
        }
        c.stale = false;
        planeNormals_.resize(k_, static_cast<Eigen::Index>(sorted));
        planeOffsets_.resize(sorted);
        planeKeys_.resize(sorted);
        planeOrder_.resize(sorted);
        for (std::size_t j = 0; j < sorted; ++j)
        {
            const Neighbour &e = c.nbrs[j];
            differenceInto(c.x, charts_[e.id]->x, d_);
            auto sj = planeNormals_.col(static_cast<Eigen::Index>(j));
            sj.noalias() = c.phi.transpose() * d_;
            const double len = sj.norm();
            // the clip's offset, and the plane's distance from the centre as the key (none: no plane, as clipTowards
            // skips a zero normal)
            planeOffsets_[j] = planeOffset(sj, c.r, charts_[e.id]->r);
            planeKeys_[j] = len > 1e-12 && e.plane ? planeOffsets_[j] / len : inf;
            planeOrder_[j] = static_cast<std::uint32_t>(j);
        }
        std::stable_sort(planeOrder_.begin(), planeOrder_.end(),
                         [&](std::uint32_t a, std::uint32_t b) { return planeKeys_[a] < planeKeys_[b]; });
        for (const std::uint32_t j : planeOrder_)
            if (planeKeys_[j] < inf)
                c.P->clip(planeNormals_.col(j), planeOffsets_[j], c.nbrs[j].id);
        c.clipped = static_cast<std::uint32_t>(sorted);
        if (!usedSets_.empty())
        {
            std::sort(usedSets_.begin(), usedSets_.end());
            for (const std::size_t v : c.P->vertexIds())
            {
                if (c.P->vertex(v).norm() <= c.r)
                    continue;
                if (std::binary_search(usedSets_.begin(), usedSets_.end(), tightIds(v)))
                    c.P->markUsed(v);
            }
        }
        // what was kept per vertex or per cell is void: the vertex keys, and a goal step found outside the old cell
        c.vertexKeysRadius = -1;
        if (c.goalStepRadius >= 0)
            c.goalStepSearch = 0;
    }

    void ContinuationPlanner::clipWithNeighbours(int j)
    {
        if (grid_.size() == 0)
            return;
        Chart &cj = *charts_[j];
        // the charts whose balls may overlap cj's (the grid's reach of each is its radius when it was made)
        nearCharts(cj.x, cj.r, near_, true);
        for (int k : near_)
        {
            if (k == j)
                continue;
            Chart &ck = *charts_[k];
            differenceInto(cj.x, ck.x, d_);
            if (d_.norm() >= cj.r + ck.r)
                continue;
            // the edge is checked when the search first relaxes it; a frontier end is never an edge
            const signed char state = (cj.frontier || ck.frontier) ? -1 : 0;
            const double nan = std::numeric_limits<double>::quiet_NaN();
            const bool plane = sameSheet(cj, ck, d_);
            cj.nbrs.push_back({nan, k, state, plane});
            ck.nbrs.push_back({nan, j, state, plane});
            // cj is still pending (addChart builds it after this). With lazy polytopes a built ck gets the plane when
            // it is next looked at (buildPolytope), else now
            if (!lazyPolytopes_ && ck.P && plane)
            {
                // the difference taken from ck, as buildPolytope takes it (a wrapped angle difference is not exactly
                // antisymmetric)
                differenceInto(ck.x, cj.x, d_);
                clipTowards(ck, d_, cj.r, j);
                ck.clipped = static_cast<std::uint32_t>(ck.nbrs.size());
            }
        }
    }

    bool ContinuationPlanner::sameSheet(const Chart &a, const Chart &b, const Eigen::VectorXd &d) const
    {
        // Overlapping balls (|d| < r_a + r_b, d the ambient difference of the centres) separate their cells by the
        // plane between them in each tangent space, which assumes that each centre lies near the other's tangent
        // plane. Where M folds back (two sheets of M close in the ambient space, e.g. the two sides of a thin
        // singularity band), |Φᵀd| is much shorter than |d|, and the plane gives part of a chart's ball to a
        // neighbour whose ball, in its own tangent space and through its ψ, does not hold it: a hole in the covering,
        // under a proof of "no path". So the plane separates the two only if d leaves the tangent space of each
        // (interior) chart by at most α, the largest angle a chart's tangent space may turn towards its child's (a
        // child's centre leaves its parent's tangent plane by atan(ε / r) at most); otherwise the two stay
        // neighbours for the graph (their motion is checked like any other) and each sheet is covered by its own.
        const double len2 = d.squaredNorm(), c2 = std::cos(alpha_) * std::cos(alpha_);
        for (const Chart *c : {&a, &b})
            if (c->phi.size() > 0 && (c->phi.transpose() * d).squaredNorm() < c2 * len2)
                return false;
        return true;
    }

    void ContinuationPlanner::clipTowards(Chart &c, const Eigen::VectorXd &d, double rOther, int id) const
    {
        // the plane between c's ball and the other chart's, in c's tangent space: s·x <= (|s|² + r_c² − r_o²) / 2 with
        // s = Φ_cᵀ d, d the ambient difference from c's centre to the other's
        s_.noalias() = c.phi.transpose() * d;
        if (s_.norm() > 1e-12)
            c.P->clip(s_, planeOffset(s_, c.r, rOther), id);
    }

    void ContinuationPlanner::shrinkChart(int i)
    {
        // Chart i's radius r shrinks to r'. The plane between i and a neighbour k, s·x <= (|s|² + r_i² − r_k²) / 2 in
        // either tangent space, moves towards i's centre: i's own polytope is built again with it (from the smaller
        // box), so its cell is the power-diagram cell of the current radii. In k's polytope the plane towards i moves
        // away from k (by (r² − r'²) / 2|s|): the region between the two positions is in neither cell until it goes
        // back to k. A polytope is only ever clipped, so k is marked stale if that plane was one of its facets (some
        // vertex tight at it; otherwise moving it changes nothing), and built again before a proof rests on it
        // (consolidate). Until then k's cell is smaller than it should be, which a found path does not depend on.
        Chart &c = *charts_[i];
        for (const Neighbour &e : c.nbrs)
        {
            Chart &o = *charts_[e.id];
            for (Neighbour &back : o.nbrs)
            {
                if (back.id != i)
                    continue;
                if ((o.P || o.pending) && back.plane)
                {
                    // o's polytope as the eager path has it now (built when o was made, every plane since applied
                    // with the radius of its time, a stale one too: i's is still the old one), so that both paths
                    // decide and go on alike; every plane o waits for afterwards takes i's new radius
                    buildPolytope(o);
                    if (!o.stale && (o.P->empty() || o.P->isTight(i)))
                    {
                        o.stale = true;
                        stale_.push_back(e.id);
                    }
                }
            }
        }
        c.r *= magic::shrinkFactor;
        rebuildPolytope(c, c.nbrs.size());
    }

    bool ContinuationPlanner::consolidate(Search &s)
    {
        // before "no path" rests on the atlas: every stale chart is built again with the planes of the current radii;
        // one that the search reached and that is open again goes back into the queue (A*: its g stands and g + h is a
        // lower bound of its vertices' keys; GBF: as it would return). Returns true if some chart is open again.
        bool again = false;
        s.grow(charts_.size());
        std::vector<int> stale;
        stale.swap(stale_);
        for (const int o : stale)
        {
            Chart &c = *charts_[o];
            if (!c.stale || !c.P)
                continue;
            rebuildPolytope(c, c.nbrs.size());
            if (!isOpen(o))
                continue;
            again = true;  // an unreached one: the next walk of completeSearch expands it
            if (s.reached[o])
                push(s, o, strategy_ == Strategy::AStar ? s.g[o] + heuristic(s, o)
                                                       : heuristic(s, o) * std::pow(beta_, s.returns[o]));
        }
        return again;
    }

    void ContinuationPlanner::setEdgeState(int c, std::size_t slot, signed char state)
    {
        Neighbour &e = charts_[c]->nbrs[slot];
        e.state = state;
        for (Neighbour &back : charts_[e.id]->nbrs)
            if (back.id == c)
                back.state = state;
    }

    bool ContinuationPlanner::edgeValid(int c, std::size_t slot)
    {
        Neighbour &e = charts_[c]->nbrs[slot];
        if (e.state == uncheckedEdge)
        {
            ++edgeChecks_;
            // both centres are valid (a frontier end is never an edge): the screen need not check its end again
            bool ok;
            if (staged_)
            {
                loadMotion(charts_[c]->x, charts_[e.id]->x);
                ok = staged_->screenMotionBetweenValid(stateA_, stateB_);
            }
            else
                ok = motionValid(charts_[c]->x, charts_[e.id]->x);
            setEdgeState(c, slot, ok ? (staged_ ? screenedEdge : validEdge) : invalidEdge);
            if (ok)
                edgeCost(c, slot);  // graph edges always carry their cost (shortestPath)
        }
        return e.state > 0;
    }

    bool ContinuationPlanner::confirmEdge(int a, int b)
    {
        // the whole motion check of a screened graph edge; a failed one leaves the graph (invalid or undecided)
        auto &nbrs = charts_[a]->nbrs;
        for (std::size_t slot = 0; slot < nbrs.size(); ++slot)
        {
            if (nbrs[slot].id != b)
                continue;
            if (nbrs[slot].state != screenedEdge)
                return nbrs[slot].state == validEdge;
            ++edgeConfirmations_;
            const auto v = verdict(charts_[a]->x, charts_[b]->x);
            using V = manifold::StagedMotionValidator::Verdict;
            setEdgeState(a, slot, v == V::Valid ? validEdge : v == V::Undecided ? undecidedEdge : invalidEdge);
            if (v != V::Valid)
                ++edgesRefuted_;
            return v == V::Valid;
        }
        return false;
    }

    double ContinuationPlanner::edgeCost(int c, std::size_t slot)
    {
        Neighbour &e = charts_[c]->nbrs[slot];
        if (std::isnan(e.cost))
        {
            e.cost = cost(charts_[c]->x, charts_[e.id]->x);
            for (Neighbour &back : charts_[e.id]->nbrs)
                if (back.id == c)
                    back.cost = e.cost;
        }
        return e.cost;
    }

    bool ContinuationPlanner::isOpen(int i) const
    {
        Chart &c = *charts_[i];
        buildPolytope(c);
        std::size_t v;
        return c.P && c.P->findOpenVertex(c.r, v);
    }

    bool ContinuationPlanner::bestVertex(Search &s, int c, std::size_t &v, double &key)
    {
        Chart &ch = *charts_[c];
        buildPolytope(ch);
        if (!ch.P)
            return false;
        // the child of vertex u is made near p = x_c + Φ r u/|u|: its key is about g(c) + cost(x_c, p) + h(p), which
        // is never below g(c) + h(c) for a metric cost (so a chart's key only grows as its vertices are used); the
        // part after g(c) is kept per vertex while the search and the radius stay
        if (ch.vertexKeysSearch != s.id || ch.vertexKeysRadius != ch.r)
        {
            ch.vertexKeys.clear();
            ch.vertexKeysSearch = s.id;
            ch.vertexKeysRadius = ch.r;
        }
        const double gc = s.g[c];
        const bool found = ch.P->bestOpenVertex(
            ch.r,
            [&](std::size_t u) {
                if (u >= ch.vertexKeys.size())
                    ch.vertexKeys.resize(u + 1, {0, std::numeric_limits<double>::quiet_NaN()});
                auto &e = ch.vertexKeys[u];
                const std::uint32_t gen = ch.P->generation(u);
                if (e.first != gen || std::isnan(e.second))
                {
                    const auto w = ch.P->vertex(u);
                    vp_ = ch.x;
                    vp_.noalias() += (ch.r / w.norm()) * (ch.phi * w);
                    e = {gen, cost(ch.x, vp_) + goalCost(s, vp_)};
                }
                return gc + e.second;
            },
            v, key);
        if (!goalStep(s, c))
            return found;
        // the goal step's child point is in vp_: its key as a vertex's
        const double kg = gc + cost(ch.x, vp_) + goalCost(s, vp_);
        if (!found || kg <= key)
        {
            v = goalStepVertex;
            key = kg;
        }
        return true;
    }

    bool ContinuationPlanner::goalStep(Search &s, int c) const
    {
        // the point of the chart's ball towards the nearest goal (the tangent projection of the difference, scaled
        // to the radius), if that point is still in the chart's cell: once per chart and search. Tangent point in
        // goalPoint_, ambient in vp_. A chart without one is not asked again while its radius stays (the cell is
        // only ever clipped, so the point stays outside it)
        Chart &ch = *charts_[c];
        buildPolytope(ch);
        if (!goalSteps_ || !ch.P || s.goals.empty() ||
            (ch.goalStepSearch == s.id && (ch.goalStepRadius < 0 || ch.goalStepRadius == ch.r)))
            return false;
        const Eigen::VectorXd *goal = nullptr;
        double best = inf;
        for (const auto &g : s.goals)
            if (const double h = cost(ch.x, g); h < best)
            {
                best = h;
                goal = &g;
            }
        differenceInto(ch.x, *goal, dw_);
        goalPoint_.noalias() = ch.phi.transpose() * dw_;
        const double len = goalPoint_.norm();
        if (len > 1e-12 * ch.r)
        {
            goalPoint_ *= ch.r / len;
            if (ch.P->contains(goalPoint_))
            {
                vp_ = ch.x;
                vp_.noalias() += ch.phi * goalPoint_;
                return true;
            }
        }
        ch.goalStepSearch = s.id;
        ch.goalStepRadius = ch.r;
        return false;
    }

    bool ContinuationPlanner::expandOne(int i, int &child, const std::size_t *vertex)
    {
        child = -1;
        Chart &c = *charts_[i];
        buildPolytope(c);
        if (!c.P)
            return false;
        std::size_t v;
        if (vertex)
            v = *vertex;
        else if (c.P->setOpenVertexHeap(true); !c.P->findOpenVertex(c.r, v))
            return c.P->compact(), false;  // closed: the polytope gives its storage slack back
        if (v == goalStepVertex)
        {
            // the goal step (goalStep put its tangent point in goalPoint_): tried once per search whatever happens
            plane_ = goalPoint_;
            c.goalStepSearch = goalStepSearch_;
            c.goalStepRadius = -1;
        }
        else
        {
            plane_ = c.P->vertex(v);
            plane_ *= c.r / plane_.norm();
        }

        d_ = c.x;
        d_.noalias() += c.phi * plane_;  // the point on the tangent plane
        const bool converged = psi(c, plane_);
        const double deviation = (x_ - d_).norm();
        double angle = 0;
        bool ok = converged && x_.allFinite() && deviation <= epsilon_;
        if (ok && tangentBasis(x_, basis_))
        {
            const double cosAngle = manifold::singularValues(c.phi.transpose() * basis_).minCoeff();
            ok = cosAngle >= std::cos(alpha_);
            angle = std::acos(std::min(1.0, cosAngle));
        }
        else
            ok = false;
        if (!ok)
        {
            // the manifold curves away from the tangent plane here: shrink the chart (its box)
            if (c.r * magic::shrinkFactor >= magic::minRadiusFraction * radius_)
                shrinkChart(i);
            else if (v != goalStepVertex)
            {
                // a numeric limit, not evidence: a later "no path" cannot be claimed over this chart
                c.P->markUsed(v);
                ++c.givenUp;
            }
            return true;
        }
        // the α test computed the child's tangent basis at x_; it is the chart's unless wrapping moves x_ (then the
        // basis is computed again at the wrapped point, which rounds differently)
        d_ = x_;
        wrap(x_);
        const bool sameBasis = d_ == x_;
        // a valid centre is part of the manifold: an interior chart, whatever the motion from the parent does
        const Eigen::VectorXd x = x_;
        child = addChart(x, childRadius(c.r, deviation, angle), !stateValid(x), i, sameBasis ? &basis_ : nullptr);
        // charts_ may have reallocated: re-fetch
        Chart &cc = *charts_[i];
        buildPolytope(cc);  // the plane towards the child
        if (v != goalStepVertex && cc.P->isVertex(v) && !cc.P->isUsed(v) && cc.P->vertex(v).norm() > cc.r)
            cc.P->markUsed(v);
        return true;
    }

    bool ContinuationPlanner::psi(const Chart &c, const Eigen::VectorXd &s) const
    {
        // ψ_i(s): the point x of M with Φᵀ(x - x_i) = s, started at x_i + Φ s (in d_); result in x_
        const auto &con = atlas_->getConstraint();
        const double tol = con->getTolerance();
        const unsigned int maxIt = con->getMaxIterations();
        // Newton on the ambient system [F(x); Φᵀ(x - x_i) - s] = 0
        const unsigned int co = n_ - k_;
        x_ = d_;
        for (unsigned int it = 0; it < maxIt && x_.allFinite(); ++it)
        {
            con->function(x_, F_);
            if (F_.norm() <= tol)
                return true;
            con->jacobian(x_, J_);
            g_ = -s;
            g_.noalias() += c.phi.transpose() * (x_ - c.x);
            if (diagonalInverse(J_))
            {
                // [A D; Φ_yᵀ Φ_bᵀ] δ = (F, g): δ_b = D⁻¹(F − A δ_y), (Φ_yᵀ − Φ_bᵀ D⁻¹A) δ_y = g − Φ_bᵀ D⁻¹F
                const auto Py = c.phi.topRows(k_), Pb = c.phi.bottomRows(co);
                W_.noalias() = dinv_.asDiagonal() * J_.leftCols(k_);
                S_.noalias() = Py.transpose();
                S_.noalias() -= Pb.transpose() * W_;
                slu_.compute(S_);
                if (slu_.isInvertible())
                {
                    F_ = F_.cwiseProduct(dinv_);  // D⁻¹F
                    g_.noalias() -= Pb.transpose() * F_;
                    dy_ = slu_.solve(g_);
                    x_.head(k_) -= dy_;
                    F_.noalias() -= W_ * dy_;
                    x_.tail(co) -= F_;
                    continue;
                }
            }
            A_.topRows(co) = J_;
            A_.bottomRows(k_) = c.phi.transpose();
            rhs_.head(co) = F_;
            rhs_.tail(k_) = g_;
            lu_.compute(A_);
            x_ -= lu_.solve(rhs_);
        }
        return false;
    }

    bool ContinuationPlanner::inChart(int ci, const Eigen::VectorXd &x) const
    {
        const Chart &c = *charts_[ci];
        if (c.frontier)
            return false;
        differenceInto(c.x, x, dw_);
        const double dn = dw_.norm();
        if (dn > 2 * c.r + epsilon_)
            return false;
        double ss = 0, tangent = 0;
        for (unsigned int j = 0; j < k_; ++j)
        {
            const double sj = c.phi.col(j).dot(dw_);
            ss += sj * sj;
        }
        // |d - Φ s|² = |d|² - |s|² (Φ orthonormal)
        tangent = std::sqrt(std::max(0.0, dn * dn - ss));
        if (std::sqrt(ss) > c.r)
            return false;
        if (tangent <= epsilon_)
            return true;
        // farther from the tangent plane than ε (a chart on a curved piece keeps its radius when its children were
        // made where the manifold curves less): x is the chart's point ψ(s) if ψ's Newton from x_c + Φ s reaches it
        return chartPointIs(c, dw_, x);
    }

    bool ContinuationPlanner::chartPointIs(const Chart &c, const Eigen::VectorXd &d, const Eigen::VectorXd &x) const
    {
        // ψ at s = Φᵀ d (a query's test, never inside a chart's expansion, whose ψ result it would overwrite)
        const Eigen::VectorXd s = c.phi.transpose() * d;
        d_ = c.x;
        d_.noalias() += c.phi * s;
        if (!psi(c, s))
            return false;
        // x and ψ(s) both solve F = 0 to the tolerance and differ only normal to the tangent plane
        const double tol = atlas_->getConstraint()->getTolerance();
        differenceInto(x, x_, distWork_);
        return distWork_.norm() <= std::max(1e-6 * (1 + x.norm()), 100 * tol);
    }

    int ContinuationPlanner::findChart(const Eigen::VectorXd &xin) const
    {
        if (charts_.empty())
            return -1;
        Eigen::VectorXd x = xin;
        wrap(x);
        std::vector<int> near;
        nearCharts(x, 2 * maxRadius_ + epsilon_, near);  // sorted by distance
        for (int i : near)
            if (inChart(i, x) && motionValid(charts_[i]->x, x))
                return i;
        return -1;
    }

    std::vector<int> ContinuationPlanner::shortestPath(int from, int to) const
    {
        // over the edges known to be valid
        std::vector<double> g(charts_.size(), inf);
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
            for (const Neighbour &e : charts_[c]->nbrs)
                if (e.state > 0 && g[c] + e.cost < g[e.id])
                {
                    g[e.id] = g[c] + e.cost;
                    parent[e.id] = c;
                    q.emplace(g[e.id], e.id);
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

    bool ContinuationPlanner::smooth(const std::vector<Eigen::VectorXd> &path, const std::vector<int> &ids,
                                     std::vector<Eigen::VectorXd> &out)
    {
        // Greedy shortcuts: from point i, the farthest point reachable by one valid motion (galloping, then
        // bisection). With a staged validator the searches use its screen and only the shortcut chosen gets the
        // whole check (halved towards i + 1 while it fails); when no shortcut is left, the step i → i + 1 is a graph
        // edge (ids: its charts, -1 for the start and goal points, whose connections were whole-checked when made)
        // and gets the whole check now if it had only the screen. So the path's own edges are whole-checked only
        // where no shortcut replaces them. false: such an edge failed (it left the graph; the search must run again).
        out.assign(1, path.front());
        if (path.size() < 2)
            return true;
        auto usable = [&](std::size_t a, std::size_t b) { return shortcutValid(path, ids, a, b, !staged_); };
        std::size_t i = 0;
        while (i + 1 < path.size())
        {
            std::size_t lo = i + 1;
            if (smoothing_)
            {
                std::size_t good = i + 1, step = 2;
                while (i + step < path.size() && usable(i, i + step))
                {
                    good = i + step;
                    step *= 2;
                }
                lo = good;
                std::size_t hi = std::min(path.size() - 1, i + step);
                while (hi > lo + 1)
                {
                    const std::size_t mid = (lo + hi) / 2;
                    if (usable(i, mid))
                        lo = mid;
                    else
                        hi = mid;
                }
                while (staged_ && lo > i + 1 && !shortcutValid(path, ids, i, lo, true))
                    lo = i + (lo - i) / 2;
            }
            if (staged_ && lo == i + 1 && ids[i] >= 0 && ids[i + 1] >= 0 && !confirmEdge(ids[i], ids[i + 1]))
                return false;
            out.push_back(path[lo]);
            i = lo;
        }
        return true;
    }

    bool ContinuationPlanner::shortcutValid(const std::vector<Eigen::VectorXd> &path, const std::vector<int> &ids,
                                            std::size_t a, std::size_t b, bool whole)
    {
        auto check = [&] { return whole ? motionValid(path[a], path[b]) : screenValid(path[a], path[b]); };
        if (ids[a] < 0 || ids[b] < 0 || ids[a] == ids[b])
            return check();
        const auto lo = static_cast<std::uint64_t>(std::min(ids[a], ids[b]));
        const auto hi = static_cast<std::uint64_t>(std::max(ids[a], ids[b]));
        auto &memo = whole ? shortcutChecks_ : shortcutScreens_;
        const auto [it, added] = memo.try_emplace(lo << 32 | hi, false);
        if (added)
            it->second = check();
        return it->second;
    }

    int ContinuationPlanner::connectQueryState(const Eigen::VectorXd &x)
    {
        const int c = findChart(x);
        if (c >= 0)
            return c;
        Eigen::VectorXd w = x;
        wrap(w);
        if (!stateValid(w))
            return -1;
        const int j = addChart(w, radius_, false);
        return charts_[j]->frontier ? -1 : j;
    }

    // ----- solve() ---------------------------------------------------------------------------------------------

    ob::PlannerStatus::StatusType ContinuationPlanner::readQuery(Search &s)
    {
        const ob::State *startState = pis_.nextStart();
        if (startState == nullptr)
        {
            message_ = "no valid start state";
            return ob::PlannerStatus::INVALID_START;
        }
        s.xs = static_cast<const Eigen::Map<Eigen::VectorXd> &>(*startState->as<ob::ConstrainedStateSpace::StateType>());

        // goals: the states of the goal (GoalState / GoalStates), wrapped and deduplicated
        const ob::Goal *goal = pdef_->getGoal().get();
        auto addGoal = [&](const ob::State *g) {
            Eigen::VectorXd v = static_cast<const Eigen::Map<Eigen::VectorXd> &>(*g->as<ob::ConstrainedStateSpace::StateType>());
            wrap(v);
            for (const auto &o : s.goals)
                if ((o - v).norm() < 1e-9)
                    return;
            s.goals.push_back(v);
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

        s.chartsBefore = charts_.size();
        s.checksBefore = edgeChecks_;
        s.confirmationsBefore = edgeConfirmations_;
        s.refutedBefore = edgesRefuted_;
        s.startChart = connectQueryState(s.xs);
        if (s.startChart < 0)
        {
            message_ = "the start state is not valid on the manifold";
            return ob::PlannerStatus::INVALID_START;
        }
        s.grow(charts_.size());
        s.g[s.startChart] = s.gValid[s.startChart] = 0;
        s.reached[s.startChart] = 1;
        return ob::PlannerStatus::UNKNOWN;
    }

    int ContinuationPlanner::goalIn(Search &s, int c) const
    {
        for (std::size_t gi = 0; gi < s.goals.size(); ++gi)
            if (inChart(c, s.goals[gi]) && motionValid(charts_[c]->x, s.goals[gi]))
                return static_cast<int>(gi);
        return -1;
    }

    double ContinuationPlanner::heuristic(Search &s, int c) const
    {
        s.grow(charts_.size());
        if (std::isnan(s.h[c]))
            s.h[c] = goalCost(s, charts_[c]->x);
        return s.h[c];
    }

    double ContinuationPlanner::goalCost(const Search &s, const Eigen::VectorXd &x) const
    {
        double best = inf;
        for (const auto &g : s.goals)
            best = std::min(best, cost(x, g));
        return best;
    }

    void ContinuationPlanner::push(Search &s, int c, double key)
    {
        s.grow(charts_.size());
        s.key[c] = key;
        s.open.emplace(key, c);
    }

    void ContinuationPlanner::relax(Search &s, int c)
    {
        // A*: g + w; an edge not checked yet is checked only when its end is popped with it as its best way (settle:
        // lazy edge evaluation, as in Lazy Weighted A*), a known valid one reaches at once; GBF: check, reach and
        // push by h
        for (std::size_t slot = 0; slot < charts_[c]->nbrs.size(); ++slot)
        {
            const Neighbour &e = charts_[c]->nbrs[slot];
            if (e.state < 0)
                continue;
            const int nb = e.id;
            s.grow(charts_.size());
            if (strategy_ == Strategy::AStar)
            {
                const double w = edgeCost(c, slot);
                if (!(s.g[c] + w < s.g[nb]))
                    continue;
                if (e.state == uncheckedEdge)
                {
                    s.g[nb] = s.g[c] + w;  // tentative (c's own g is one of checked edges: it was settled)
                    s.via[nb] = c;
                    push(s, nb, s.g[nb] + heuristic(s, nb));
                }
                else if (edgeValid(c, slot))
                {
                    s.g[nb] = s.gValid[nb] = s.g[c] + w;
                    s.reached[nb] = 1;
                    s.via[nb] = -1;
                    push(s, nb, s.g[nb] + heuristic(s, nb));
                }
            }
            else if (!s.reached[nb] && edgeValid(c, slot))
            {
                s.reached[nb] = 1;
                s.g[nb] = s.gValid[nb] = s.g[c] + edgeCost(c, slot);
                push(s, nb, heuristic(s, nb));
            }
        }
    }

    bool ContinuationPlanner::settle(Search &s, int c)
    {
        // c was popped with g through the unchecked edge from s.via[c]. Valid: c is reached with that g. Invalid: g
        // becomes the best other way: c's own way of checked edges if it is reached, or a way from a reached
        // neighbour (its g of checked edges) whose edge is not known to be invalid; c waits in the queue with it (an
        // unchecked edge waits to be checked likewise). With none, c stays unreached (completeSearch covers it).
        // Returns true if c is reached with the g it was popped with.
        const int p = s.via[c];
        if (p < 0)
            return s.reached[c];  // false: an entry left from before its edges failed
        s.via[c] = -1;
        const auto &pn = charts_[p]->nbrs;
        for (std::size_t slot = 0; slot < pn.size(); ++slot)
            if (pn[slot].id == c)
            {
                if (edgeValid(p, slot))
                {
                    s.reached[c] = 1;
                    s.gValid[c] = s.g[c];
                    return true;
                }
                break;
            }
        double best = s.gValid[c];  // inf unless reached
        int bp = -1;
        std::size_t bslot = 0;
        const auto &cn = charts_[c]->nbrs;
        for (std::size_t slot = 0; slot < cn.size(); ++slot)
        {
            const int q = cn[slot].id;
            if (cn[slot].state < 0 || q >= static_cast<int>(s.reached.size()) || !s.reached[q])
                continue;
            if (const double v = s.gValid[q] + edgeCost(c, slot); v < best)
            {
                best = v;
                bp = q;
                bslot = slot;
            }
        }
        s.g[c] = best;
        if (!std::isfinite(best))
            return false;
        if (bp >= 0 && cn[bslot].state == uncheckedEdge)
            s.via[c] = bp;
        else
        {
            s.reached[c] = 1;
            s.gValid[c] = best;
        }
        push(s, c, best + heuristic(s, c));
        return false;
    }

    bool ContinuationPlanner::limitHit(Search &s, const ob::PlannerTerminationCondition &ptc)
    {
        if (ptc())
        {
            s.stopped = true;
            message_ = "time limit reached after " + std::to_string(charts_.size()) + " charts";
            return true;
        }
        if (charts_.size() >= maxCharts_)
        {
            s.stopped = true;
            message_ = "chart limit (max_charts = " + std::to_string(maxCharts_) + ") reached";
            return true;
        }
        return false;
    }

    void ContinuationPlanner::connectCoveredGoal(Search &s)
    {
        if ((s.goalIndex = goalIn(s, s.startChart)) >= 0)
        {
            s.goalChart = s.startChart;
            return;
        }
        // multi-query: a goal already in a chart connected to the start's (by checked edges) is answered by graph
        // search alone
        for (std::size_t gi = 0; s.chartsBefore > 0 && gi < s.goals.size(); ++gi)
        {
            const int c = findChart(s.goals[gi]);
            if (c >= 0 && !shortestPath(s.startChart, c).empty())
            {
                s.goalChart = c;
                s.goalIndex = static_cast<int>(gi);
                return;
            }
        }
    }

    bool ContinuationPlanner::childReachesGoal(Search &s, int c, int child)
    {
        // the goal chart counts once it is reached through a valid edge
        s.grow(charts_.size());
        if (goalIn(s, child) < 0)
            return false;
        relax(s, c);
        if (!s.reached[child] && s.via[child] == c)
        {
            // the goal's chart: its edge now (settle; another way leaves it waiting in the queue)
            s.key[child] = inf;
            if (!settle(s, child))
                return false;
        }
        if (!s.reached[child])
            return false;
        s.goalIndex = goalIn(s, child);
        s.goalChart = child;
        return true;
    }

    void ContinuationPlanner::runSearch(Search &s, const ob::PlannerTerminationCondition &ptc)
    {
        while (s.goalChart < 0 && !s.open.empty() && !limitHit(s, ptc))
        {
            auto [k, c] = s.open.top();
            s.open.pop();
            if (k != s.key[c])
                continue;  // an older entry: the chart was pushed again since, or popped (key inf)
            s.key[c] = inf;
            if (!settle(s, c))
                continue;
            if ((s.goalIndex = goalIn(s, c)) >= 0)
            {
                s.goalChart = c;
                return;
            }
            ++s.expansions;
            const double hc = heuristic(s, c);

            bool better = false;
            int child;
            if (strategy_ == Strategy::AStar && partialExpansion_)
            {
                // Partial Expansion A*: expand the open vertex whose child has the smallest key while no other
                // chart's key is smaller; then the chart waits in the queue with the key of its best open vertex
                std::size_t v;
                double kv;
                bool closed = false;
                while (!limitHit(s, ptc))
                {
                    if (!bestVertex(s, c, v, kv))
                    {
                        closed = true;
                        break;
                    }
                    if (!s.open.empty() && kv > s.open.top().first)
                    {
                        push(s, c, kv);
                        break;
                    }
                    expandOne(c, child, &v);
                    if (child >= 0 && !charts_[child]->frontier && childReachesGoal(s, c, child))
                        return;
                }
                if (s.stopped)
                    return;
                if (closed && charts_[c]->P)
                {
                    // the polytope gives its storage slack back, the vertex keys go
                    charts_[c]->P->compact();
                    std::vector<std::pair<std::uint32_t, double>>().swap(charts_[c]->vertexKeys);
                }
                relax(s, c);
                continue;
            }
            bool first = true;
            while (!limitHit(s, ptc))
            {
                std::size_t gv = goalStepVertex;
                const bool step = first && goalStep(s, c);
                first = false;
                if (!expandOne(c, child, step ? &gv : nullptr))
                    break;
                if (child < 0 || charts_[child]->frontier)
                    continue;
                if (childReachesGoal(s, c, child))
                    return;
                if (strategy_ == Strategy::GreedyBestFirst && heuristic(s, child) < hc)
                {
                    better = true;
                    break;
                }
            }
            if (s.stopped)
                return;
            relax(s, c);
            if (strategy_ == Strategy::GreedyBestFirst && isOpen(c))
            {
                if (!better)
                    ++s.returns[c];
                push(s, c, hc * std::pow(beta_, s.returns[c]));
            }
        }
    }

    bool ContinuationPlanner::completeSearch(Search &s, const ob::PlannerTerminationCondition &ptc)
    {
        // The queue is empty: every reached chart is closed. Charts with a valid centre that no checked edge
        // reaches (their straight motions from the reached neighbours failed) are still part of the manifold:
        // walk the overlap graph (neighbouring balls) from the reached charts, connect each such chart through
        // any reached neighbour whose motion is valid, and expand it when none is, so that its region is covered
        // too. Returns true if some chart became reached (the search goes on from there).
        ++s.completions;
        s.grow(charts_.size());
        std::vector<char> seen(charts_.size(), 0);
        std::deque<int> q;
        for (std::size_t c = 0; c < s.reached.size(); ++c)
            if (s.reached[c])
            {
                seen[c] = 1;
                q.push_back(static_cast<int>(c));
            }
        bool pushed = false;
        while (!q.empty())
        {
            if (limitHit(s, ptc))
                return false;
            const int c = q.front();
            q.pop_front();
            if (!s.reached[c])
            {
                for (std::size_t slot = 0; slot < charts_[c]->nbrs.size() && !s.reached[c]; ++slot)
                {
                    const int nb = charts_[c]->nbrs[slot].id;
                    if (s.reached[nb] && s.key[nb] == inf && edgeValid(c, slot))
                    {
                        s.reached[c] = 1;
                        s.g[c] = s.gValid[c] = s.gValid[nb] + edgeCost(c, slot);
                        push(s, c, strategy_ == Strategy::AStar ? s.g[c] + heuristic(s, c) : heuristic(s, c));
                        pushed = true;
                    }
                }
                if (!s.reached[c])
                {
                    int child;
                    while (!limitHit(s, ptc) && expandOne(c, child))
                        ;
                    if (s.stopped)
                        return false;
                    s.grow(charts_.size());
                    seen.resize(charts_.size(), 0);
                }
            }
            for (const Neighbour &e : charts_[c]->nbrs)
                if (!seen[e.id] && !charts_[e.id]->frontier)
                {
                    seen[e.id] = 1;
                    q.push_back(e.id);
                }
        }
        return pushed;
    }

    bool ContinuationPlanner::checkAllClosed(const Search &s, std::string &why) const
    {
        // the start's component of the overlap graph (not through frontier charts): every chart closed, no
        // direction given up, and every unreached chart cut off from the reached ones by checked, invalid motions
        std::vector<char> seen(charts_.size(), 0);
        std::vector<int> q{s.startChart};
        seen[s.startChart] = 1;
        std::size_t open = 0, givenUp = 0, numeric = 0, unchecked = 0, undecided = 0;
        for (std::size_t i = 0; i < q.size(); ++i)
        {
            const Chart &c = *charts_[q[i]];
            const bool reached = q[i] < static_cast<int>(s.reached.size()) && s.reached[q[i]];
            if (isOpen(q[i]))
                ++open;
            givenUp += c.givenUp;
            for (const Neighbour &e : c.nbrs)
            {
                const Chart &o = *charts_[e.id];
                if (o.numericFailure)
                    ++numeric;
                const bool otherReached = e.id < static_cast<int>(s.reached.size()) && s.reached[e.id];
                if (reached != otherReached && !c.frontier && !o.frontier && e.state == uncheckedEdge)
                    ++unchecked;
                if (reached != otherReached && e.state == undecidedEdge)
                    ++undecided;
                if (!seen[e.id] && !o.frontier)
                {
                    seen[e.id] = 1;
                    q.push_back(e.id);
                }
            }
        }
        std::ostringstream m;
        if (open > 0)
            m << open << " charts still open; ";
        if (givenUp > 0)
            m << givenUp << " polytope vertices given up at the minimum radius " << magic::minRadiusFraction * radius_
              << "; ";
        if (numeric > 0)
            m << numeric << " valid chart centres without a tangent space; ";
        if (unchecked > 0)
            m << unchecked << " unchecked edges between reached and unreached charts; ";
        if (undecided > 0)
            m << undecided / 2 << " motions between reached and unreached charts the motion check could not decide; ";
        why = m.str();
        return why.empty();
    }

    std::string ContinuationPlanner::resolutionText() const
    {
        std::ostringstream m;
        m << "chart resolution r = " << radius_ << " (radius limits " << magic::minRadiusFraction * radius_ << " to "
          << radius_ << ", epsilon = " << epsilon_ << ", alpha = " << alpha_ << ")";
        return m.str();
    }

    ob::PlannerStatus ContinuationPlanner::reportNoPath(Search &s)
    {
        std::ostringstream m;
        const std::size_t reached = std::count(s.reached.begin(), s.reached.end(), 1);
        std::string why;
        if (s.stopped)
            m << message_ << " (" << charts_.size() << " charts, " << charts_.size() - s.chartsBefore
              << " new): TIMEOUT";
        else if (!checkAllClosed(s, why))
        {
            s.stopped = true;
            m << "search exhausted without a proof: " << why << "TIMEOUT (" << charts_.size() << " charts)";
        }
        else
        {
            const ProofTerms &t = proofTerms_;
            m << "no path with every tension margin >= " << valueOrNotStated(t.tensionClearance, "N")
              << " and length margin >= " << valueOrNotStated(t.lengthClearance, t.lengthUnit) << " within bounds "
              << (t.bounds.empty() ? std::string("(not stated)") : t.bounds) << ", at " << resolutionText()
              << " and motion resolution " << valueOrNotStated(t.motionResolution, "")
              << ": the start's component is covered by " << reached << " reached charts, all closed ("
              << charts_.size() << " charts in the atlas, " << edgeChecks_ - s.checksBefore << " edge checks, "
              << edgesRefuted_ - s.refutedBefore << " edges of candidate paths refuted)";
        }
        message_ = m.str();
        OMPL_INFORM("%s: %s", getName().c_str(), message_.c_str());
        infeasible_ = !s.stopped;
        // OMPL 1.5.2 has no PlannerStatus::INFEASIBLE (OMPL 1.6 added it): ABORT + provedInfeasible()
        return s.stopped ? ob::PlannerStatus::TIMEOUT : ob::PlannerStatus::ABORT;
    }

    bool ContinuationPlanner::pathPoints(Search &s, std::vector<Eigen::VectorXd> &out)
    {
        // the chart centres on the graph's shortest path, start and goal at the ends, smoothed (if asked) and with
        // every motion whole-checked; false: an edge failed the whole check and left the graph
        const std::vector<int> chain = shortestPath(s.startChart, s.goalChart);
        if (chain.empty())
            throw ompl::Exception("ContinuationPlanner: the goal chart is not connected to the start chart");
        std::vector<Eigen::VectorXd> pts{s.xs};
        std::vector<int> ids{-1};
        for (int c : chain)
        {
            pts.push_back(charts_[c]->x);
            ids.push_back(c);
        }
        pts.push_back(s.goals[s.goalIndex]);
        ids.push_back(-1);
        // drop the duplicates (start chart at the start itself, goal at a centre); a merged point keeps its chart
        std::vector<Eigen::VectorXd> uniq;
        std::vector<int> uniqIds;
        for (std::size_t k = 0; k < pts.size(); ++k)
        {
            if (!uniq.empty() && distance(uniq.back(), pts[k]) <= 1e-12)
            {
                uniqIds.back() = std::max(uniqIds.back(), ids[k]);
                continue;
            }
            uniq.push_back(pts[k]);
            uniqIds.push_back(ids[k]);
        }
        return smooth(uniq, uniqIds, out);
    }

    ob::PlannerStatus ContinuationPlanner::extractPath(Search &s, const std::vector<Eigen::VectorXd> &uniq)
    {
        const std::size_t chainSize = shortestPath(s.startChart, s.goalChart).size();
        // unwrap next to the start, so that consecutive states are close in the ambient space
        auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
        Eigen::VectorXd prev = s.xs, p(n_);
        ob::State *st = si_->allocState();
        for (std::size_t i = 0; i < uniq.size(); ++i)
        {
            if (i == 0)
                p = s.xs;
            else
            {
                differenceInto(prev, uniq[i], p);
                p += prev;
            }
            st->as<ob::ConstrainedStateSpace::StateType>()->copy(p);
            path->append(st);
            prev = p;
        }
        si_->freeState(st);
        std::ostringstream m;
        m << "goal reached: " << charts_.size() << " charts (" << charts_.size() - s.chartsBefore << " new), "
          << s.expansions << " expansions, " << edgeChecks_ - s.checksBefore << " edge checks ("
          << edgeConfirmations_ - s.confirmationsBefore << " confirmed by the whole motion check, "
          << edgesRefuted_ - s.refutedBefore << " refuted), " << chainSize
          << " charts on the path";
        message_ = m.str();
        OMPL_INFORM("%s: %s", getName().c_str(), message_.c_str());
        pdef_->addSolutionPath(path, false, 0.0, getName());
        return ob::PlannerStatus::EXACT_SOLUTION;
    }

    void ContinuationPlanner::searchForGoal(Search &s, const ob::PlannerTerminationCondition &ptc)
    {
        push(s, s.startChart, heuristic(s, s.startChart));  // A*: g + h with g = 0
        // the search; when its queue runs dry, the charts it could not reach are connected or expanded
        do
            runSearch(s, ptc);
        while (s.goalChart < 0 && !s.stopped && (completeSearch(s, ptc) || consolidate(s)));
    }

    ob::PlannerStatus ContinuationPlanner::solve(const ob::PlannerTerminationCondition &ptc)
    {
        checkValidity();
        staged_ = lazyConfirmation_ ? dynamic_cast<const manifold::StagedMotionValidator *>(
                                          si_->getMotionValidator().get())
                                    : nullptr;
        message_.clear();
        infeasible_ = false;
        Search s;
        s.id = ++searches_;
        goalStepSearch_ = s.id;
        const ob::PlannerStatus::StatusType q = readQuery(s);
        if (q != ob::PlannerStatus::UNKNOWN)
            return q;
        connectCoveredGoal(s);
        // the search, then the whole check of the path it found (a goal answered by the graph of an earlier query
        // alike); an edge that fails leaves the graph and the search starts again without it (a lazy roadmap search)
        std::vector<Eigen::VectorXd> points;
        while (true)
        {
            if (s.goalChart < 0)
                searchForGoal(s, ptc);
            if (s.goalChart < 0)
                return reportNoPath(s);
            if (pathPoints(s, points))
                return extractPath(s, points);
            s.restart();
        }
    }

    ContinuationPlanner::CoverageAudit ContinuationPlanner::auditCovering(unsigned int samplesPerChart) const
    {
        CoverageAudit audit;
        Eigen::VectorXd u(k_), s(k_), x;
        std::vector<int> near;
        for (std::size_t o = 0; o < charts_.size(); ++o)
        {
            const Chart &c = *charts_[o];
            if (c.frontier || isOpen(static_cast<int>(o)) || !c.P)
                continue;
            ++audit.charts;
            std::mt19937 rng(static_cast<std::uint32_t>(o));
            std::normal_distribution<double> gauss;
            bool any = false;
            for (unsigned int m = 0; m < samplesPerChart; ++m)
            {
                if (k_ == 2)
                    u << std::cos(2 * M_PI * m / samplesPerChart), std::sin(2 * M_PI * m / samplesPerChart);
                else
                    for (unsigned int j = 0; j < k_; ++j)
                        u[j] = gauss(rng);
                s = (0.999 * c.r / u.norm()) * u;
                d_ = c.x;
                d_.noalias() += c.phi * s;
                if (!psi(c, s) || !x_.allFinite())
                    continue;
                x = x_;
                wrap(x);
                if (!stateValid(x))
                    continue;
                ++audit.points;
                nearCharts(x, 2 * maxRadius_ + epsilon_, near);
                bool covered = false;
                for (const int j : near)
                {
                    if (j == static_cast<int>(o))
                        continue;
                    // a frontier chart (invalid centre) holds the points of its ball: at the border of M⁺ the atlas
                    // stops there, at its resolution
                    const Chart &cj = *charts_[j];
                    if (cj.frontier ? distance(cj.x, x) < cj.r : inChart(j, x))
                    {
                        covered = true;
                        break;
                    }
                }
                if (!covered)
                {
                    ++audit.uncovered;
                    any = true;
                }
            }
            audit.chartsWithUncovered += any;
        }
        return audit;
    }

    ContinuationPlanner::ChartInfo ContinuationPlanner::chartInfo(std::size_t i) const
    {
        ChartInfo info;
        const Chart &c = *charts_[i];
        info.centre = c.x;
        info.radius = c.r;
        info.initialRadius = c.initialRadius;
        info.parent = c.parent;
        info.frontier = c.frontier;
        info.open = isOpen(static_cast<int>(i));
        for (const auto &e : c.nbrs)
            if (e.state > 0)
                info.edges.push_back(e.id);
        return info;
    }

    std::size_t ContinuationPlanner::builtPolytopes() const
    {
        return static_cast<std::size_t>(
            std::count_if(charts_.begin(), charts_.end(), [](const std::unique_ptr<Chart> &c) { return c->P != nullptr; }));
    }

    std::vector<Eigen::VectorXd> ContinuationPlanner::chartPolygon(std::size_t i) const
    {
        std::vector<Eigen::VectorXd> out;
        Chart &c = *charts_[i];
        buildPolytope(c);
        if (!c.P)
            return out;
        for (std::size_t v : c.P->vertexIds())
            out.push_back(c.x + c.phi * c.P->vertex(v));
        return out;
    }

    void ContinuationPlanner::registerCharts() const
    {
        // OMPL's charts are made without OMPL's halfspaces (setSeparated(false) while they are entered): the
        // separation is this planner's polytopes; OMPL's halfspaces against every chart within 2 rho of OMPL's
        // atlas would cost more than the whole search, and most of the process memory (docs/decisions.md)
        const bool separated = atlas_->isSeparated();
        atlas_->setSeparated(false);
        for (const auto &c : charts_)
        {
            if (c->frontier || c->registered)
                continue;
            c->registered = true;
            if (stateA_ == nullptr)
                stateA_ = si_->allocState();
            stateA_->as<ob::ConstrainedStateSpace::StateType>()->copy(c->x);
            try
            {
                atlas_->newChart(stateA_->as<ob::AtlasStateSpace::StateType>());
            }
            catch (const ompl::Exception &)
            {
                // OMPL could not make its chart there (its own projection failed): the search's chart stays
            }
        }
        atlas_->setSeparated(separated);
    }

    void ContinuationPlanner::getPlannerData(ob::PlannerData &data) const
    {
        ob::Planner::getPlannerData(data);
        registerCharts();
        // PlannerData keeps pointers: the states live here until the next call or clear()
        freeDataStates();
        for (const auto &c : charts_)
        {
            ob::State *s = si_->allocState();
            s->as<ob::ConstrainedStateSpace::StateType>()->copy(c->x);
            dataStates_.push_back(s);
            data.addVertex(ob::PlannerDataVertex(s));
        }
        for (std::size_t i = 0; i < charts_.size(); ++i)
            for (const auto &e : charts_[i]->nbrs)
                if (e.state > 0 && static_cast<int>(i) < e.id)
                    data.addEdge(ob::PlannerDataVertex(dataStates_[i]), ob::PlannerDataVertex(dataStates_[e.id]));
    }

    void ContinuationPlanner::freeDataStates() const
    {
        for (auto *s : dataStates_)
            si_->freeState(s);
        dataStates_.clear();
    }
}  // namespace cablenav::planning
