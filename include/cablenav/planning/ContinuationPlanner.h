#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>
#include <ompl/base/Planner.h>
#include <ompl/base/spaces/constraint/AtlasStateSpace.h>

#include "cablenav/manifold/StagedMotionValidator.h"
#include "cablenav/planning/ChartGrid.h"
#include "cablenav/planning/DiagonalBlockNullBasis.h"
#include "cablenav/planning/Polytope.h"

namespace cablenav::planning
{
    namespace magic
    {
        /// largest chart radius r (ambient units): the start chart's; a child's follows the curvature (childRadius)
        constexpr double radius = 0.1;
        /// largest distance between the manifold and a chart's tangent plane at a new chart centre
        constexpr double epsilon = 0.02;
        /// largest angle (rad) between the tangent spaces of a chart and its child
        constexpr double alpha = 0.4;
        /// a chart's box is [-boxFactor r, boxFactor r]^k, enclosing its ball
        constexpr double boxFactor = 1.1;
        /// radius reduction when a child fails the ε / α test; also the largest reduction from a chart to its child
        constexpr double shrinkFactor = 0.8;
        /// a child's radius is the one at which its parent's step would have reached this fraction of ε and α
        /// (the step's deviation grows with the square of the distance, its tangent angle linearly), between
        /// shrinkFactor times the parent's radius and the radius parameter
        constexpr double radiusSafety = 0.9;
        /// a chart is not shrunk below this fraction of the radius: the direction is given up
        constexpr double minRadiusFraction = 0.02;
        /// GBF: key multiplier of a chart popped again without a better child (paper §4.3)
        constexpr double beta = 1.1;
        /// largest number of charts of one solve (a TIMEOUT, never INFEASIBLE, when reached)
        constexpr unsigned int maxCharts = 200000;
    }  // namespace magic

    /// \brief The paper's planner (§4): Henderson's multiple-hypersphere continuation grows an atlas of the
    /// constraint manifold systematically from the start chart, guided by A* or Greedy Best-First, until the
    /// goal lies in a chart — or the start's component is covered with every chart closed, which proves that no
    /// path exists at resolution r (reported by provedInfeasible(); solve() returns ABORT, OMPL 1.5.2 having no INFEASIBLE status). Runs on an ompl::base::AtlasStateSpace.
    /// The planner keeps, per chart, its centre, tangent basis, radius and a polytope with explicit vertices
    /// (Polytope); the charts are entered into OMPL's atlas (AtlasStateSpace::newChart, with OMPL's own
    /// halfspaces) when the atlas is handed out — getPlannerData() or registerCharts() — not during the search.
    ///
    /// Graph edges join neighbouring charts (overlapping balls) whose centre motion si->checkMotion() accepts
    /// (cablenav installs the pose-space motion validator there). Edges are validated lazily, when the search
    /// first relaxes them, and the result is cached. With a manifold::StagedMotionValidator (cablenav's), the
    /// search relaxes edges that pass its screen, and the whole check runs on the motions of the path found (with
    /// smoothing: on the shortcuts kept and on the edges no shortcut replaces); an edge that fails it leaves the graph and the search starts again (a lazy roadmap search): a returned path
    /// is made of motions that passed the whole check (smoothing's screens and whole checks between two chart
    /// centres are remembered with the atlas, so a later query on it does not pay them again), and an edge the whole check could not decide
    /// (Verdict::Undecided) blocks a proof of "no path". Children whose centre is invalid (si->isValid: off M⁺, out
    /// of bounds, infeasible) become frontier charts: they bound their neighbours' polytopes and are never
    /// expanded. Every chart with a valid centre is expanded before "no path" is claimed, whether or not the
    /// motion from its parent was valid (a failed straight motion proves nothing about the region).
    ///
    /// Chart radii follow the curvature both ways: a chart whose child fails the ε / α test shrinks (× shrinkFactor)
    /// and builds its polytope again with the planes of its smaller radius (shrinkChart; a neighbour whose cell the
    /// old radius cut is built again before "no path" is claimed, consolidate), and a child starts with
    /// the radius at which its parent's step would have reached radiusSafety of ε and α (childRadius) — the full
    /// radius r at once where the step was flat, at least shrinkFactor times the step where it curved.
    ///
    /// Periodic ambient coordinates (setPeriodicCoordinates) are compared modulo 2π everywhere a difference of
    /// states is taken; chart centres are stored with those coordinates wrapped to [-π, π).
    class ContinuationPlanner : public ompl::base::Planner
    {
    public:
        enum class Strategy
        {
            AStar,
            GreedyBestFirst
        };

        /// \brief Cost of a step between two ambient points (default: Euclidean distance with wrapping).
        using CostFunction = std::function<double(const Eigen::VectorXd &, const Eigen::VectorXd &)>;

        explicit ContinuationPlanner(const ompl::base::SpaceInformationPtr &si);
        ~ContinuationPlanner() override;

        ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
        /// \brief Forget the query, keep the atlas and its graph.
        void clearQuery() override;
        /// \brief Drop the atlas (the charts this planner made) too.
        void clear() override;
        void setup() override;
        void getPlannerData(ompl::base::PlannerData &data) const override;

        void setStrategy(Strategy s);
        Strategy getStrategy() const
        {
            return strategy_;
        }
        void setStrategyName(const std::string &name);   ///< "astar" | "gbf"
        std::string getStrategyName() const;
        void setRadius(double r);
        double getRadius() const
        {
            return radius_;
        }
        void setEpsilon(double e);
        double getEpsilon() const
        {
            return epsilon_;
        }
        void setAlpha(double a);
        double getAlpha() const
        {
            return alpha_;
        }
        void setBeta(double b);
        double getBeta() const
        {
            return beta_;
        }
        void setMaxCharts(unsigned int n);
        unsigned int getMaxCharts() const
        {
            return maxCharts_;
        }
        void setSmoothing(bool s)
        {
            smoothing_ = s;
        }
        bool getSmoothing() const
        {
            return smoothing_;
        }
        /// \brief Screen edges during the search and run the whole motion check only on the path's edges (default
        /// true; used only with a manifold::StagedMotionValidator). false: the whole check on every relaxed edge.
        void setLazyConfirmation(bool lazy)
        {
            lazyConfirmation_ = lazy;
        }
        bool getLazyConfirmation() const
        {
            return lazyConfirmation_;
        }
        /// \brief A*: expand a popped chart's open vertices one at a time, the one whose child would have the smallest
        /// g + h first, and put the chart back in the queue with the key of its best remaining vertex once another
        /// chart's key is smaller (Partial Expansion A*; default true). false: a popped chart makes all its children
        /// at once, farthest vertex first. Every chart is still expanded before "no path" is claimed.
        void setPartialExpansion(bool on)
        {
            partialExpansion_ = on;
        }
        bool getPartialExpansion() const
        {
            return partialExpansion_;
        }
        /// \brief A chart's first child of a search may be made towards the goal: the point of its ball in the
        /// direction of the goal's tangent projection, if that point is still in its cell (a point of the uncovered
        /// boundary, like a vertex: the coverage and the proof of "no path" are the same). A*: when its key is the
        /// chart's best; GBF: first.
        void setGoalSteps(bool on)
        {
            goalSteps_ = on;
        }
        bool getGoalSteps() const
        {
            return goalSteps_;
        }
        /// \brief Build a chart's polytope when the search first looks at it (default true), not when the chart is
        /// made: charts made but never popped pay nothing for it. It is clipped by the planes of the radii its
        /// neighbours had when they were linked, in the same order, so it is the polytope an eager build gives, to
        /// the last bit. The planes of neighbours made after it was built wait likewise until it is looked at again.
        /// false: every interior chart's polytope is built and clipped as its neighbours appear.
        void setLazyPolytopes(bool on)
        {
            lazyPolytopes_ = on;
        }
        bool getLazyPolytopes() const
        {
            return lazyPolytopes_;
        }
        void setPeriodicCoordinates(std::vector<int> coords);
        /// \brief Declare the constraint's Jacobian to be [A | D] with D diagonal in its last n − k columns (the
        /// reduced navigation constraint: one barrier variable per margin). ψ's Newton step then eliminates the
        /// barrier block: a k × k system instead of the n × n LU. Where a Jacobian lacks that form (a tiny diagonal
        /// entry, or a singular k × k system), the step takes the LU. For 2-D motions the tangent basis takes the
        /// Householder QR of Jᵀ on its band (DiagonalBlockNullBasis).
        void setDiagonalAuxiliaryBlock(bool on)
        {
            diagonalAux_ = on;
        }
        bool diagonalAuxiliaryBlock() const
        {
            return diagonalAux_;
        }
        void setCostFunction(CostFunction c)
        {
            cost_ = std::move(c);
        }

        /// \brief What a proof of "no path" depends on besides the chart resolution: set by the planning context,
        /// printed in the Infeasible message. A NaN / empty field is printed as "not stated".
        struct ProofTerms
        {
            double tensionClearance = std::numeric_limits<double>::quiet_NaN();  ///< N, every tension margin >= it
            double lengthClearance = std::numeric_limits<double>::quiet_NaN();   ///< length unit, every length margin >= it
            std::string lengthUnit;        ///< e.g. "mm"
            std::string bounds;            ///< the ambient bounds, e.g. "|p| <= 1100 mm, theta in [0, pi]"
            double motionResolution = std::numeric_limits<double>::quiet_NaN();  ///< step of the motion check
        };
        void setProofTerms(ProofTerms t)
        {
            proofTerms_ = std::move(t);
        }
        const ProofTerms &getProofTerms() const
        {
            return proofTerms_;
        }

        /// \brief Enters every chart made so far into OMPL's atlas (AtlasStateSpace::newChart, without OMPL's
        /// halfspaces: the separation is this planner's polytopes), so that OMPL's samplers see the atlas. Called by
        /// getPlannerData(); the search itself does not pay for it. Idempotent.
        void registerCharts() const;

        /// \brief Motion checks of graph edges done on the current atlas (lazy: only edges the search relaxed);
        /// like the two counts below, it starts again at zero when clear() drops the atlas.
        std::size_t edgeChecks() const
        {
            return edgeChecks_;
        }
        /// \brief Whole motion checks run on screened edges of paths (StagedMotionValidator), and how many failed.
        std::size_t edgeConfirmations() const
        {
            return edgeConfirmations_;
        }
        std::size_t edgesRefuted() const
        {
            return edgesRefuted_;
        }

        /// \brief Why the last solve ended ("goal reached", "no path at resolution r = ..., N charts", ...).
        const std::string &lastMessage() const
        {
            return message_;
        }

        /// \brief true when the last solve covered the start's component with every chart closed and no goal:
        /// no path exists at resolution r. OMPL 1.5.2 has no PlannerStatus::INFEASIBLE (it came with OMPL 1.6), so
        /// solve() then returns ABORT; cablenav reports the status as "Infeasible", OMPL 1.6's name.
        bool provedInfeasible() const
        {
            return infeasible_;
        }

        /// \brief Atlas inspection (for output and tests).
        struct ChartInfo
        {
            Eigen::VectorXd centre;  ///< ambient, periodic coordinates wrapped
            double radius = 0;
            bool frontier = false;   ///< never expanded (invalid centre)
            bool open = false;       ///< some polytope vertex outside the ball and not used up
            std::vector<int> edges;  ///< graph neighbours whose motion was checked and is valid (edges are lazy)
            int parent = -1;         ///< the chart it was expanded from (-1: a start, goal or query chart)
            double initialRadius = 0;  ///< r_i when the chart was made (it only shrinks afterwards)
        };
        /// \brief What auditCovering found: points sampled on the balls of closed charts, and those no other chart holds.
        struct CoverageAudit
        {
            std::size_t charts = 0;     ///< closed interior charts sampled
            std::size_t points = 0;     ///< valid points of M⁺ sampled on their balls
            std::size_t uncovered = 0;  ///< of those, in no other chart (findChart's test: its ball and its ψ)
            std::size_t chartsWithUncovered = 0;
        };
        /// \brief Checks the covering that "no path" rests on. On each closed interior chart, samplesPerChart points
        /// ψ(0.999 r u) of its ball's boundary are sampled: evenly spaced u in 2-D, seeded random unit u otherwise.
        /// Points that are not valid states (beyond the border of M⁺, the frontier's) are skipped. A point is
        /// covered if another chart holds it: it lies in that chart's ball in its tangent coordinates, and that
        /// chart's ψ reaches it. A diagnostic: O(charts · samplesPerChart) projections and nearest-neighbour queries.
        CoverageAudit auditCovering(unsigned int samplesPerChart = 64) const;
        /// \brief Charts whose polytope has been built (with setLazyPolytopes(true), those the search or a query of
        /// the atlas has looked at; chartInfo and chartPolygon build the one they read).
        std::size_t builtPolytopes() const;
        std::size_t chartCount() const
        {
            return charts_.size();
        }
        ChartInfo chartInfo(std::size_t i) const;
        /// \brief Vertices of chart i's polytope mapped to the ambient space (x_i + Φ_i v), for pictures.
        std::vector<Eigen::VectorXd> chartPolygon(std::size_t i) const;
        /// \brief Index of a chart whose ball (in tangent coordinates) holds x and from whose centre the motion
        /// to x is valid; -1 if none.
        int findChart(const Eigen::VectorXd &x) const;
        /// \brief Ambient difference b − a with periodic coordinates wrapped.
        Eigen::VectorXd difference(const Eigen::VectorXd &a, const Eigen::VectorXd &b) const;

    private:
        struct Chart;
        struct Search;

        /// \p basis: the tangent basis at x if already computed (else computed here)
        int addChart(const Eigen::VectorXd &x, double r, bool frontier, int parent = -1,
                     const Eigen::MatrixXd *basis = nullptr);
        double childRadius(double step, double deviation, double angle) const;
        /// shrinks chart i's radius (a failed ε / α test): its polytope is built again; neighbours whose cells the
        /// old radius cut are marked stale
        void shrinkChart(int i);
        /// c's polytope from its box: the planes towards nbrs[0, sorted) nearest first, used marks kept
        void rebuildPolytope(Chart &c, std::size_t sorted) const;
        /// the stale charts built again; true if the search has reached charts open again (queued)
        bool consolidate(Search &s);
        void clipTowards(Chart &c, const Eigen::VectorXd &d, double rOther, int id) const;
        /// the offset b of the plane s·x <= b between a ball of radius r and one of radius rOther at s (tangent space)
        template <class Vector>
        static double planeOffset(const Vector &s, double r, double rOther)
        {
            return 0.5 * (s.squaredNorm() + r * r - rOther * rOther);
        }
        /// the cells of two overlapping charts are separated by the plane between their balls (d: b − a, ambient)
        bool sameSheet(const Chart &a, const Chart &b, const Eigen::VectorXd &d) const;
        /// the chart's polytope if it is still pending (addChart leaves it so with setLazyPolytopes(true))
        void buildPolytope(Chart &c) const;
        void clipWithNeighbours(int j);
        /// \p vertex: the open vertex of chart i to expand (default: the farthest one)
        bool expandOne(int i, int &child, const std::size_t *vertex = nullptr);
        /// A*: the open vertex of chart c whose child would have the smallest g + h, and that key
        bool bestVertex(Search &s, int c, std::size_t &v, double &key);
        /// ψ_c(s) by Newton from d_ (x_c + Φ s); the point in x_ (const: its workspaces are mutable, so that a
        /// query's membership test can run it too)
        bool psi(const Chart &c, const Eigen::VectorXd &s) const;
        bool isOpen(int i) const;
        bool edgeValid(int c, std::size_t slot);
        void setEdgeState(int c, std::size_t slot, signed char state);
        bool confirmEdge(int a, int b);
        void loadMotion(const Eigen::VectorXd &a, const Eigen::VectorXd &b) const;
        bool motionValid(const Eigen::VectorXd &a, const Eigen::VectorXd &b) const;
        bool screenValid(const Eigen::VectorXd &a, const Eigen::VectorXd &b) const;
        manifold::StagedMotionValidator::Verdict verdict(const Eigen::VectorXd &a, const Eigen::VectorXd &b) const;
        bool stateValid(const Eigen::VectorXd &x) const;
        bool tangentBasis(const Eigen::VectorXd &x, Eigen::MatrixXd &basis) const;
        double cost(const Eigen::VectorXd &a, const Eigen::VectorXd &b) const;
        double distance(const Eigen::VectorXd &a, const Eigen::VectorXd &b) const;
        /// the charts whose centres are within distance r of x (withReach: r + their radius when made), nearest first
        /// (ties by index), into out
        void nearCharts(const Eigen::VectorXd &x, double r, std::vector<int> &out, bool withReach = false) const;
        void differenceInto(const Eigen::VectorXd &a, const Eigen::VectorXd &b, Eigen::VectorXd &d) const;
        void wrap(Eigen::VectorXd &x) const;
        /// x lies in chart c: within its ball in tangent coordinates, and the chart's point there (ψ) is x
        bool inChart(int c, const Eigen::VectorXd &x) const;
        /// ψ_c at the tangent coordinates of the difference d = x − x_c reaches x (uses ψ's workspaces d_, x_)
        bool chartPointIs(const Chart &c, const Eigen::VectorXd &d, const Eigen::VectorXd &x) const;
        int connectQueryState(const Eigen::VectorXd &x);
        std::vector<int> shortestPath(int from, int to) const;
        bool smooth(const std::vector<Eigen::VectorXd> &path, const std::vector<int> &ids,
                    std::vector<Eigen::VectorXd> &out);
        /// smoothing's motion checks between path[a] and path[b]: between two chart centres (ids >= 0) the answer
        /// is remembered with the atlas (the centres never move), so later queries on it do not pay again
        bool shortcutValid(const std::vector<Eigen::VectorXd> &path, const std::vector<int> &ids, std::size_t a,
                           std::size_t b, bool whole);
        bool pathPoints(Search &s, std::vector<Eigen::VectorXd> &out);
        void freeDataStates() const;

        // solve(), in steps
        ompl::base::PlannerStatus::StatusType readQuery(Search &s);
        int goalIn(Search &s, int c) const;
        double heuristic(Search &s, int c) const;
        double edgeCost(int c, std::size_t slot);
        void push(Search &s, int c, double key);
        void relax(Search &s, int c);
        bool settle(Search &s, int c);
        bool limitHit(Search &s, const ompl::base::PlannerTerminationCondition &ptc);
        void connectCoveredGoal(Search &s);
        /// a new interior child of c holds a goal: c's edges are relaxed, and if the child is reached it becomes the
        /// search's goal chart (true)
        bool childReachesGoal(Search &s, int c, int child);
        void runSearch(Search &s, const ompl::base::PlannerTerminationCondition &ptc);
        void searchForGoal(Search &s, const ompl::base::PlannerTerminationCondition &ptc);
        bool completeSearch(Search &s, const ompl::base::PlannerTerminationCondition &ptc);
        bool checkAllClosed(const Search &s, std::string &why) const;
        ompl::base::PlannerStatus reportNoPath(Search &s);
        ompl::base::PlannerStatus extractPath(Search &s, const std::vector<Eigen::VectorXd> &points);
        std::string resolutionText() const;

        ompl::base::AtlasStateSpace *atlas_ = nullptr;
        Strategy strategy_ = Strategy::AStar;
        double radius_ = magic::radius;
        double epsilon_ = magic::epsilon;
        double alpha_ = magic::alpha;
        double beta_ = magic::beta;
        unsigned int maxCharts_ = magic::maxCharts;
        bool smoothing_ = true;
        std::vector<int> periodic_;
        CostFunction cost_;
        std::string message_;
        bool infeasible_ = false;
        ProofTerms proofTerms_;
        std::size_t edgeChecks_ = 0, edgeConfirmations_ = 0, edgesRefuted_ = 0;
        std::uint64_t searches_ = 0;  ///< solve() calls so far (Search::id)
        /// answers of smoothing's screens and whole checks between chart centres, by the unordered pair of charts
        /// (a segment's verdict does not depend on the direction it is checked in)
        std::unordered_map<std::uint64_t, bool> shortcutScreens_, shortcutChecks_;
        bool lazyConfirmation_ = true;
        bool partialExpansion_ = true;
        bool lazyPolytopes_ = true;
        bool goalSteps_ = true;
        std::uint64_t goalStepSearch_ = 0;  ///< the id of the search running (expandOne marks the goal step tried)
        mutable Eigen::VectorXd goalPoint_;
        static constexpr std::size_t goalStepVertex = std::numeric_limits<std::size_t>::max();
        /// the chart's goal step for search s, if it has one (tangent point in goalPoint_, ambient in vp_)
        bool goalStep(Search &s, int c) const;
        /// the smallest cost from x to a goal of s (the heuristic's value at x)
        double goalCost(const Search &s, const Eigen::VectorXd &x) const;
        const manifold::StagedMotionValidator *staged_ = nullptr;

        std::vector<std::unique_ptr<Chart>> charts_;
        ChartGrid grid_;  ///< the chart centres, for fixed-radius queries (nearCharts)
        unsigned int k_ = 0, n_ = 0;
        double maxRadius_ = 0;
        mutable std::vector<ompl::base::State *> dataStates_;

        // workspaces (no heap allocation in the inner loops)
        mutable ompl::base::State *stateA_ = nullptr, *stateB_ = nullptr;
        mutable Eigen::VectorXd dw_, bw_, distWork_, vp_;  ///< difference workspaces
        std::vector<int> near_;
        // (not ColPivHouseholderQR<MatrixXd> / PartialPivLU<MatrixXd>: libompl.so exports its own Eigen 3.3
        // instances of those, whose layout differs from Eigen 3.4's; these types are not among its symbols)
        using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
        mutable Eigen::MatrixXd planeNormals_;  ///< rebuildPolytope: the planes' normals, offsets, sort keys and order
        mutable std::vector<double> planeOffsets_, planeKeys_;
        mutable std::vector<std::uint32_t> planeOrder_;
        mutable std::vector<std::vector<int>> usedSets_;  ///< rebuildPolytope: tight sets of the used vertices
        std::vector<int> stale_;  ///< charts marked stale since the last consolidate
        mutable Eigen::VectorXd s_;  ///< a plane's normal (clipTowards, also from buildPolytope in const queries)
        Eigen::VectorXd plane_;
        Eigen::MatrixXd basis_;
        // ψ's workspaces
        mutable Eigen::VectorXd d_, x_, F_, rhs_, g_;
        mutable Eigen::MatrixXd J_;
        mutable RowMatrix A_;
        mutable Eigen::MatrixXd Jc_, Q_;
        mutable Eigen::HouseholderQR<Eigen::MatrixXd> qr_;
        mutable DiagonalBlockNullBasis banded_;  ///< the tangent basis of a Jacobian [A | D] (setDiagonalAuxiliaryBlock)
        mutable Eigen::PartialPivLU<RowMatrix> lu_;
        // J = [A | D] with D diagonal (setDiagonalAuxiliaryBlock): the block elimination's workspaces
        bool diagonalAux_ = false;
        using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 8, 8>;
        mutable Eigen::VectorXd dinv_, dy_;
        mutable Eigen::MatrixXd W_;
        mutable Small S_;
        mutable Eigen::FullPivLU<Small> slu_;
        /// D⁻¹ of a Jacobian of the form [A | D] into dinv_ (false: not of that form, or D nearly singular)
        bool diagonalInverse(const Eigen::MatrixXd &J) const;
    };
}  // namespace cablenav::planning
