#pragma once
// The Polytope of cablenav as it was before its storage was pooled (commit 94a5fdd), kept verbatim under another
// name as the reference of the differential test (test_polytope_differential) and of benchmarks/bench_polytope.
// Not part of the library; do not use it elsewhere.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace cablenav::reference
{
    /// \brief Convex polytope P = { s in R^k : n_i·s <= d_i } of one chart of Henderson's
    /// multiple-hypersphere continuation, kept as an explicit vertex graph.
    ///
    /// P starts as the box [-h, h]^k and is clipped by halfspaces. Every live vertex stores its
    /// coordinates, the sorted set of constraints tight at it and its adjacent vertices (the other
    /// ends of its edges). A clip costs in proportion to the vertices it touches: a greedy walk on
    /// the vertex graph that increases a·s - b finds an outside vertex (or proves there is none),
    /// a graph search collects the connected set of outside vertices, new vertices are made on the
    /// edges leaving that set, and the edges of the new face are found with a hash map keyed on
    /// shared constraints. Nothing scans all vertices.
    ///
    /// Box faces (created by the constructor), for coordinate i = 0..k-1:
    ///  - id -(2i+1): s_i <= h   (upper face of coordinate i), e.g. -1: s_0 <= h
    ///  - id -(2i+2): -s_i <= h  (lower face of coordinate i), e.g. -2: -s_0 <= h
    /// They are halfspaces 0..2k-1 in the halfspace list (halfspace 2i is id -(2i+1)).
    ///
    /// Tolerance rule. Every halfspace is normalised on entry (a/|a|, b/|a|), so a·s - b is a
    /// signed distance. Let eps = tolerance() = relativeTolerance · h (fixed at construction).
    /// For a clip, a vertex with a·s - b > eps is outside (it is cut); every other vertex is inside,
    /// and one with |a·s - b| <= eps is "on the plane": it is kept unchanged (not moved, no
    /// duplicate made next to it) and the new constraint is added to its tight set. New vertices
    /// are made only on edges from a strictly inside vertex (a·s - b < -eps) to an outside one, so
    /// they lie farther than eps from the surviving old endpoint. Consequently a vertex may have more
    /// than k tight constraints (degenerate vertex, e.g. a plane through existing vertices, a plane
    /// containing a face, the same plane twice). A new vertex's tight set is the constraints shared
    /// by the ends of its edge plus the new one, so with exact degeneracies (planes through vertices
    /// up to rounding) tight sets are exactly the constraints tight at the point, and two vertices
    /// are adjacent exactly when the constraints tight at both have rank k - 1 (normals, rank
    /// threshold 1e-9); this holds for degenerate vertices and for repeated planes. A clip whose
    /// outside set is empty changes no vertex and returns false (its halfspace is still recorded, and
    /// vertices on its plane get its id). A clip that leaves no vertex makes the polytope empty; a
    /// clip may also leave a lower-dimensional polytope (e.g. keep only a face), handled by the same
    /// rules.
    ///
    /// Near-degenerate input (a plane passing within a few eps of a vertex but not through it) can
    /// make edges shorter than about eps; a later plane within eps of both ends then puts k shared
    /// tight constraints on such an edge. The edge is kept (adjacency is maintained explicitly and
    /// stays symmetric and connected), so the rank rule above then holds as "rank >= k - 1". Every
    /// vertex satisfies every halfspace within eps, and a vertex kept on a plane can lie up to about
    /// eps / sin(angle) from the exact crossing of an edge nearly parallel to that plane.
    ///
    /// Ids. Vertex ids are slot indices: an id is stable until the vertex is cut; after that the slot
    /// may be reused by a vertex created by a later clip (check isVertex() before using a stored id
    /// across clips if it may have been cut). Halfspace ids are the caller's (e.g. neighbour chart
    /// index >= 0); they need not be unique (internally each halfspace has its own index), but a
    /// tight set then may list the same id twice.
    class ReferencePolytope
    {
    public:
        /// \brief The box [-halfWidth, halfWidth]^k (2^k vertices); box faces get ids -1..-2k (see
        /// the class documentation). Throws std::invalid_argument if k == 0, k > 20 or
        /// halfWidth <= 0. The tolerance is relativeTolerance · halfWidth.
        ReferencePolytope(unsigned int k, double halfWidth, double relativeTolerance = 1e-9);

        /// \brief Dimension k of the ambient space (the tangent space of the chart).
        unsigned int dimension() const;

        /// \brief Absolute tolerance eps (a distance) used by clip() to classify vertices.
        double tolerance() const;

        /// \brief Clips by the halfspace { s : a·s <= b } (a of size k). id identifies the halfspace
        /// (e.g. the neighbour chart's index). Returns true if the polytope changed, i.e. some
        /// vertex was cut (outside by more than tolerance()). a == 0 is allowed: it keeps
        /// everything if b >= -eps and empties the polytope otherwise. Invalidates references
        /// returned by neighbours() and tightSet(). Throws std::invalid_argument on a size mismatch
        /// or non-finite input.
        bool clip(const Eigen::Ref<const Eigen::VectorXd> &a, double b, int id);

        /// \brief Number of live vertices.
        std::size_t numVertices() const;

        /// \brief true if no vertex is left (everything was cut).
        bool empty() const;

        /// \brief Ids of the live vertices (arbitrary order). Ids are stable until the vertex is cut.
        std::vector<std::size_t> vertexIds() const;

        /// \brief true if id is the id of a live vertex.
        bool isVertex(std::size_t id) const;

        /// \brief Coordinates of a live vertex.
        const Eigen::VectorXd &vertex(std::size_t id) const;

        /// \brief Ids of the halfspaces tight at a live vertex, sorted ascending (at least k of them;
        /// more at a degenerate vertex).
        const std::vector<int> &tightSet(std::size_t id) const;

        /// \brief Indices (into the halfspace list, sorted ascending) of the halfspaces tight at a
        /// live vertex; unlike tightSet() these are unique even if ids repeat.
        const std::vector<int> &tightHalfspaces(std::size_t id) const;

        /// \brief Adjacent vertices of a live vertex (the other ends of its edges).
        const std::vector<std::size_t> &neighbours(std::size_t id) const;

        /// \brief true if n_i·s - d_i <= tol for every recorded halfspace, box faces included
        /// (normalised halfspaces, so tol is a distance).
        bool contains(const Eigen::Ref<const Eigen::VectorXd> &s, double tol = 1e-9) const;

        /// \brief Number of recorded halfspaces: the 2k box faces and one per clip() call.
        std::size_t numHalfspaces() const;

        /// \brief Unit normal n_i of halfspace i (zero for a clip() by a == 0).
        const Eigen::VectorXd &halfspaceNormal(std::size_t i) const;

        /// \brief Offset d_i of halfspace i (n_i·s <= d_i).
        double halfspaceOffset(std::size_t i) const;

        /// \brief Caller's id of halfspace i (box faces -1..-2k).
        int halfspaceId(std::size_t i) const;

        /// \brief Henderson bookkeeping: finds a live vertex with norm > r + tolerance() that is not
        /// marked used; returns true and its id (the one with the largest norm), false if none.
        /// Amortised O(log n): a lazily updated max-heap on the vertex norms (mutable, so this const
        /// method is not safe to call concurrently on one polytope).
        bool findOpenVertex(double r, std::size_t &id) const;

        /// \brief Marks a live vertex used (it points at a frontier that was already expanded).
        /// The mark stays while the vertex lives; vertices created by later clips are not used,
        /// even if made on an edge of a used vertex.
        void markUsed(std::size_t id);

        /// \brief true if the live vertex was marked used.
        bool isUsed(std::size_t id) const;

        /// \brief Number of vertex visits (evaluations of a·s - b, at most one per vertex, plus
        /// vertices created) done by the last clip(): a work count, not a time.
        std::size_t lastClipWork() const;

        /// \brief Full consistency check for tests and debugging (scans everything, O(n·m·k)):
        /// every vertex satisfies all halfspaces and those in its tight set (within 100·eps), its
        /// tight set has rank k, adjacency is symmetric and every edge's shared tight constraints
        /// have rank k - 1 (strict) or at least k - 1 (strict == false, which near-degenerate input
        /// needs, see the class documentation). On failure returns false and, if why is given, a
        /// description.
        bool checkInvariants(std::string *why = nullptr, bool strict = true) const;

    private:
        struct Vertex
        {
            Eigen::VectorXd x;
            std::vector<int> tight;     ///< halfspace indices, sorted
            std::vector<int> tightIds;  ///< the caller's ids of tight, sorted
            std::vector<std::size_t> nbrs;
            double norm = 0.0;
            double f = 0.0;              ///< a·x - b of the current clip (valid if stamp == stamp_)
            std::uint64_t stamp = 0;     ///< clip in which f was evaluated
            std::uint64_t mark = 0;      ///< clip in which the vertex was queued / collected
            std::size_t alivePos = 0;    ///< position in alive_
            std::uint32_t generation = 0;
            bool alive = false;
            bool used = false;
        };

        struct HeapEntry
        {
            double norm;
            std::size_t id;
            std::uint32_t generation;
            bool operator<(const HeapEntry &o) const { return norm < o.norm; }
        };

        double evaluate(std::size_t v);
        std::size_t allocateVertex();
        void freeVertex(std::size_t v);
        void clearVertices();
        void pushHeap(std::size_t v);
        void connect(std::size_t x, std::size_t y);
        void addTight(std::size_t v, int h);
        int rank(const std::vector<int> &halfspaces) const;
        void linkNewFace(const std::vector<std::size_t> &faceVertices, int h);
        std::size_t startVertex();
        const Vertex &live(std::size_t id) const;

        unsigned int k_;
        double tol_;
        std::vector<Eigen::VectorXd> normals_;
        std::vector<double> offsets_;
        std::vector<int> ids_;

        std::vector<Vertex> vertices_;
        std::vector<std::size_t> alive_;
        std::vector<std::size_t> free_;
        std::size_t hint_ = 0;
        std::uint64_t stamp_ = 0;
        std::size_t work_ = 0;
        Eigen::VectorXd a_;  ///< normal of the clip in progress
        double b_ = 0.0;     ///< offset of the clip in progress

        mutable std::vector<HeapEntry> heap_;

        // clip() workspaces, reused so that a clip allocates nothing once they have grown
        std::vector<std::size_t> outside_, onPlane_, face_, heavy_, on_;
        std::vector<std::pair<std::size_t, std::size_t>> crossing_;
        std::vector<int> keyBuf_, key_, test_, common_;   ///< linkNewFace: the (k-2)-keys, flat
        std::vector<std::size_t> keyOwner_, keyOrder_, group_, comb_;
    };
}  // namespace cablenav::reference
