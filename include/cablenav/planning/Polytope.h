#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace cablenav::planning
{
    /// \brief Convex polytope P = { s in R^k : n_i·s <= d_i } of one chart of Henderson's
    /// multiple-hypersphere continuation, kept as an explicit vertex graph.
    ///
    /// P starts as the box [-h, h]^k and is clipped by halfspaces. Every live vertex stores its
    /// coordinates, the sorted set of constraints tight at it and its adjacent vertices (the other
    /// ends of its edges). A clip costs in proportion to the vertices it touches: a greedy walk on
    /// the vertex graph that increases a·s - b finds an outside vertex (or proves there is none),
    /// a graph search collects the connected set of outside vertices, new vertices are made on the
    /// edges leaving that set, and the edges of the new face are found by sorting keys made of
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
    /// are adjacent exactly when the constraints tight at both have rank k - 1 (normals: the number of
    /// singular values above relativeTolerance / (8 sqrt(k)), at least 1e-14 — two normals closer than that
    /// differ by less than eps / 4 over the box, so planes called parallel cannot cut each other's faces;
    /// the count never decreases when constraints are added); this holds for degenerate vertices and for
    /// repeated planes. A clip whose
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
    /// Stacks of near-parallel planes (normals agreeing to 1e-6..1e-12, offsets to about eps, e.g. many
    /// neighbour charts made at almost the same place): an edge whose ends are within eps of several
    /// planes of the stack can be crossed by the next one at a point where the constraints within eps
    /// have rank k - 1 only (they do not fix the point; the edge does). Such a vertex gets, besides the
    /// edge's constraints and the new one, the constraints of the edge's ends within eps of it; if that
    /// is still rank k - 1 the vertex is kept (it is a true crossing) and the new face's edges at it are
    /// found with rank-tested keys. checkInvariants(strict = false) accepts rank k - 1 exactly when no
    /// set of rank k passes within eps of the vertex. The graph search of a clip also goes through the
    /// vertices on the plane: an outside vertex reached only through them (the graph is a polytope's
    /// only up to eps) is cut too, so adjacency stays symmetric.
    ///
    /// Storage. Everything lives in a few flat arrays that are reused as vertices come and go (no heap
    /// allocation per vertex): per slot one 64-byte-aligned record of k + 2 doubles (coordinates, the value
    /// of the clip in progress, two stamp words) and one small struct; the tight sets and adjacency lists
    /// are blocks of k·2^c 32-bit entries (c = 0 for a simple vertex) in one pooled array (a full block
    /// moves to the next size; freed blocks are kept on per-size free lists); the halfspace normals are
    /// k doubles each in one array. The workspaces of clip() are shared by the polytopes of a thread.
    /// clip() allocates only when one of the polytope's arrays must grow (amortised: the slots, their records and
    /// the pool by a quarter, the others by doubling); compact() gives the slack back (e.g. when a chart is closed).
    ///
    /// Ids. Vertex ids are slot indices: an id is stable until the vertex is cut; after that the slot
    /// may be reused by a vertex created by a later clip (check isVertex() before using a stored id
    /// across clips if it may have been cut). Halfspace ids are the caller's (e.g. neighbour chart
    /// index >= 0); they need not be unique (internally each halfspace has its own index), but a
    /// tight set then may list the same id twice.
    class Polytope
    {
    public:
        /// \brief The box [-halfWidth, halfWidth]^k (2^k vertices); box faces get ids -1..-2k (see
        /// the class documentation). Throws std::invalid_argument if k == 0, k > 20 or
        /// halfWidth <= 0. The tolerance is relativeTolerance · halfWidth.
        Polytope(unsigned int k, double halfWidth, double relativeTolerance = 1e-9);

        /// \brief Makes this the polytope Polytope(dimension(), halfWidth, the same relative tolerance) would be, in
        /// every observable state (ids, coordinates, tight sets, adjacency, open-vertex order), keeping the arrays'
        /// storage: a chart's polytope built again allocates nothing that it held before. Throws like the
        /// constructor for a bad halfWidth (the polytope is then left as it was).
        void reset(double halfWidth);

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

        /// \brief Coordinates of a live vertex (a view into the polytope's storage, valid until the next
        /// clip() or compact()).
        Eigen::Map<const Eigen::VectorXd> vertex(std::size_t id) const;

        /// \brief Ids of the halfspaces tight at a live vertex, sorted ascending (at least k of them;
        /// more at a degenerate vertex). A copy.
        std::vector<int> tightSet(std::size_t id) const;

        /// \brief Indices (into the halfspace list, sorted ascending) of the halfspaces tight at a
        /// live vertex; unlike tightSet() these are unique even if ids repeat. A copy.
        std::vector<int> tightHalfspaces(std::size_t id) const;

        /// \brief Adjacent vertices of a live vertex (the other ends of its edges). A copy.
        std::vector<std::size_t> neighbours(std::size_t id) const;

        /// \brief true if n_i·s - d_i <= tol for every recorded halfspace, box faces included
        /// (normalised halfspaces, so tol is a distance).
        bool contains(const Eigen::Ref<const Eigen::VectorXd> &s, double tol = 1e-9) const;

        /// \brief true if some live vertex is tight at a halfspace with this caller's id (the halfspace is a facet, or
        /// touches the polytope within the tolerance); false if every vertex is strictly inside all of them, so that
        /// dropping or loosening them would leave the polytope as it is. O(live vertices · tight set).
        bool isTight(int id) const;

        /// \brief Number of recorded halfspaces: the 2k box faces and one per clip() call.
        std::size_t numHalfspaces() const;

        /// \brief Unit normal n_i of halfspace i (zero for a clip() by a == 0); a view valid until the
        /// next clip() or compact(). Throws std::out_of_range if i >= numHalfspaces().
        Eigen::Map<const Eigen::VectorXd> halfspaceNormal(std::size_t i) const;

        /// \brief Offset d_i of halfspace i (n_i·s <= d_i).
        double halfspaceOffset(std::size_t i) const;

        /// \brief Caller's id of halfspace i (box faces -1..-2k).
        int halfspaceId(std::size_t i) const;

        /// \brief Rank of the unit normals of the given recorded halfspaces (their singular values against the
        /// rank threshold), and whether k - 1 of them have rank k - 1 by the screened test that linking a new face
        /// uses. Exposed for the tests; throws std::out_of_range for an index >= numHalfspaces(), and ridge()
        /// std::invalid_argument unless k - 1 indices are given.
        int normalRank(const std::vector<std::uint32_t> &halfspaces) const;
        bool ridge(const std::vector<std::uint32_t> &halfspaces) const;

        /// \brief Henderson bookkeeping: finds a live vertex with norm > r + tolerance() that is not
        /// marked used; returns true and its id (the one with the largest norm), false if none.
        /// Amortised O(log n): a lazily updated max-heap on the vertex norms (mutable, so this const
        /// method is not safe to call concurrently on one polytope). Without the heap
        /// (setOpenVertexHeap(false)) a scan of the live vertices, O(n): the same answer whether one exists,
        /// and an open vertex of the largest norm, but of several with that norm perhaps another one.
        bool findOpenVertex(double r, std::size_t &id) const;

        /// \brief Whether findOpenVertex() keeps its heap (default true; reset() keeps the setting). A caller that
        /// only asks whether an open vertex exists, or picks its vertices with bestOpenVertex(), turns it off: no
        /// heap entry per new vertex (16 bytes, and its push). Turned on again, the heap is made from the live
        /// vertices, so which of several open vertices of equal norm comes first may differ from a polytope that
        /// kept it all along.
        void setOpenVertexHeap(bool on);
        bool openVertexHeap() const
        {
            return heapOn_;
        }

        /// \brief The open vertex (live, norm > r + tolerance(), not marked used) with the smallest score(id);
        /// returns false if none. O(live vertices), no allocation; ties go to the earlier vertex of vertexIds().
        template <class Score>
        bool bestOpenVertex(double r, Score &&score, std::size_t &id, double &best) const
        {
            bool found = false;
            for (const std::uint32_t u : alive_)
            {
                if (!openSlot(slots_[u], r))
                    continue;
                const double f = score(static_cast<std::size_t>(u));
                if (!found || f < best)
                {
                    best = f;
                    id = u;
                    found = true;
                }
            }
            return found;
        }

        /// \brief A number that changes when slot id is freed: (id, generation(id)) names one vertex for the life of
        /// the polytope (ids of cut vertices are reused).
        std::uint32_t generation(std::size_t id) const
        {
            return slots_[id].generation;
        }

        /// \brief Marks a live vertex used (it points at a frontier that was already expanded).
        /// The mark stays while the vertex lives; vertices created by later clips are not used,
        /// even if made on an edge of a used vertex.
        void markUsed(std::size_t id);

        /// \brief true if the live vertex was marked used.
        bool isUsed(std::size_t id) const;

        /// \brief Number of vertex visits (evaluations of a·s - b, at most one per vertex, plus
        /// vertices created) done by the last clip(): a work count, not a time.
        std::size_t lastClipWork() const;

        /// \brief Gives back the storage slack: the pooled tight sets and adjacency lists are repacked
        /// into blocks of the smallest size that fits (the free blocks are dropped) and every array is
        /// shrunk to its size. Nothing observable changes: vertex ids, coordinates, tight sets,
        /// adjacency, used marks, the open-vertex order and the results of every later call are those
        /// without compact() (the polytope stays fully usable; a later clip() grows the arrays again).
        /// Free slots are kept (the ids of later vertices depend on them). Cheap if nothing changed since
        /// the last compact(). Meant for a chart that was closed (findOpenVertex() false).
        void compact();

        /// \brief Heap memory held by this polytope in bytes (capacities of its arrays, not counting the
        /// clip() workspaces shared by the polytopes of a thread).
        std::size_t memoryBytes() const;

        /// \brief Full consistency check for tests and debugging (scans everything, O(n·m·k)):
        /// every vertex satisfies all halfspaces and those in its tight set (within 100·eps), its
        /// tight set has rank k (strict == false: or k - 1 where the halfspaces within eps of the vertex
        /// have rank below k, see "Stacks of near-parallel planes"), adjacency is symmetric and every
        /// edge's shared tight constraints have rank k - 1 (strict) or at least k - 1 (strict == false,
        /// which near-degenerate input needs, see the class documentation). On failure returns false and, if why is given, a
        /// description.
        bool checkInvariants(std::string *why = nullptr, bool strict = true) const;

    private:
        /// the per-slot bookkeeping that clip() does not touch for every visited vertex; the coordinates,
        /// f, stamp and mark live in hot_, the tight set and neighbours in pool_
        struct Slot
        {
            double norm = 0.0;
            std::uint32_t tight = 0;      ///< pool_ offset of the tight set (halfspace indices, sorted)
            std::uint32_t nbrs = 0;       ///< pool_ offset of the adjacency list
            std::uint32_t numTight = 0;
            std::uint32_t numNbrs = 0;
            std::uint32_t alivePos = 0;   ///< position in alive_
            std::uint32_t generation = 0;
            std::uint8_t tightClass = 0;  ///< the tight block holds k·2^tightClass entries
            std::uint8_t nbrsClass = 0;
            bool alive = false;
            bool used = false;
            bool lowRank = false;  ///< tight constraints of rank k - 1 only (linkNewFace tests its keys)
        };

        /// a live slot is an open vertex: beyond the ball of radius r (by more than the tolerance), not used
        bool openSlot(const Slot &v, double r) const
        {
            return !v.used && v.norm > r + tol_;
        }

        struct HeapEntry
        {
            double norm;
            std::uint32_t id;
            std::uint32_t generation;
            bool operator<(const HeapEntry &o) const { return norm < o.norm; }
        };

        static constexpr unsigned int numClasses = 32;
        static constexpr std::uint32_t noBlock = 0xFFFFFFFFu;

        double evaluate(std::size_t v);
        /// hot_ record of slot v: its k coordinates, then f = a·x - b of the current clip (valid if its stamp
        /// is stamp_), then two 32-bit words: stamp (clip in which f was evaluated) and mark (clip in which
        /// the vertex was queued / collected). One cache line for k = 6.
        double *coords(std::size_t v) { return hot_.data() + v * stride_; }
        const double *coords(std::size_t v) const { return hot_.data() + v * stride_; }
        double &fOf(std::size_t v) { return hot_[v * stride_ + k_]; }
        std::uint32_t stampOf(std::size_t v) const { return word(v, 0); }
        std::uint32_t markOf(std::size_t v) const { return word(v, 1); }
        void setStamp(std::size_t v, std::uint32_t s) { setWord(v, 0, s); }
        void setMark(std::size_t v, std::uint32_t s) { setWord(v, 1, s); }
        std::uint32_t word(std::size_t v, int i) const
        {
            std::uint32_t w;
            std::memcpy(&w, reinterpret_cast<const char *>(hot_.data() + v * stride_ + k_ + 1) + 4 * i, 4);
            return w;
        }
        void setWord(std::size_t v, int i, std::uint32_t w)
        {
            std::memcpy(reinterpret_cast<char *>(hot_.data() + v * stride_ + k_ + 1) + 4 * i, &w, 4);
        }
        std::uint32_t *tightOf(const Slot &s) { return pool_.data() + s.tight; }
        const std::uint32_t *tightOf(const Slot &s) const { return pool_.data() + s.tight; }
        std::uint32_t *nbrsOf(const Slot &s) { return pool_.data() + s.nbrs; }
        const std::uint32_t *nbrsOf(const Slot &s) const { return pool_.data() + s.nbrs; }
        /// entries of a block of class c: k·2^c (a simple vertex's tight set and adjacency fit class 0)
        std::size_t blockSize(unsigned int c) const { return std::size_t(k_) << c; }
        /// smallest class whose blocks hold n entries
        unsigned int classFor(std::size_t n) const
        {
            unsigned int c = 0;
            while (blockSize(c) < n)
                ++c;
            return c;
        }
        std::uint32_t allocateBlock(unsigned int cls);
        void releaseBlock(std::uint32_t offset, unsigned int cls);
        void pushEntry(std::size_t v, std::uint32_t Slot::*offset, std::uint32_t Slot::*count,
                       std::uint8_t Slot::*cls, std::uint32_t value);
        void pushTight(std::size_t v, std::uint32_t h);
        void pushNbr(std::size_t v, std::uint32_t w);
        std::size_t allocateVertex();
        void freeVertex(std::size_t v);
        void clearVertices();
        void pushHeap(std::size_t v);
        void connect(std::size_t x, std::size_t y);
        void addTight(std::size_t v, int h);
        int rank(const std::uint32_t *halfspaces, std::size_t n) const;
        /// adds to the tight set of new vertex v (made on edge u-w) the constraints of u and w within eps of v
        void completeTightSet(std::size_t v, std::size_t u, std::size_t w);
        /// rank(halfspaces, k) == k, cheaply in the usual case
        bool fullRank(const std::uint32_t *halfspaces) const;
        /// rank(halfspaces, k - 1) == k - 1 (k - 1 halfspaces), cheaply in the usual case
        bool ridgeRank(const std::uint32_t *halfspaces) const;
        /// throws std::out_of_range (naming `who`) if an index is >= numHalfspaces()
        void checkHalfspaceIndices(const std::vector<std::uint32_t> &halfspaces, const char *who) const;
        void linkNewFace(const std::vector<std::uint32_t> &faceVertices, int h);
        std::size_t startVertex();
        const Slot &live(std::size_t id) const;

        unsigned int k_;
        double relativeTolerance_;
        double tol_;
        double rankTol_;  ///< rank threshold on the singular values of sets of unit normals
        double ridgePivot_ = 0, ridgeDeficient_ = 0;  ///< the bounds of ridgeRank's screen (from rankTol_ and k)
        std::vector<double> normals_;  ///< k per halfspace
        std::vector<double> offsets_;
        std::vector<int> ids_;

        std::vector<Slot> slots_;
        /// 64-byte aligned storage for hot_ (a k = 6 record is one cache line)
        template <class T>
        struct LineAllocator
        {
            using value_type = T;
            LineAllocator() = default;
            template <class U>
            LineAllocator(const LineAllocator<U> &)
            {
            }
            T *allocate(std::size_t n) { return static_cast<T *>(::operator new(n * sizeof(T), std::align_val_t(64))); }
            void deallocate(T *p, std::size_t) { ::operator delete(p, std::align_val_t(64)); }
            bool operator==(const LineAllocator &) const { return true; }
            bool operator!=(const LineAllocator &) const { return false; }
        };
        std::size_t stride_;                            ///< k + 2 doubles per slot in hot_
        std::vector<double, LineAllocator<double>> hot_;  ///< per slot: coordinates, f, stamp and mark
        std::vector<std::uint32_t> pool_;  ///< tight-set and adjacency blocks
        std::uint32_t freeBlocks_[numClasses];  ///< per size class: first free block (linked through its first entry)
        std::vector<std::uint32_t> alive_;
        std::vector<std::uint32_t> free_;
        std::size_t hint_ = 0;
        std::uint32_t stamp_ = 0;
        std::size_t work_ = 0;
        bool compact_ = false;  ///< nothing changed since the last compact()
        Eigen::VectorXd a_;  ///< normal of the clip in progress
        double b_ = 0.0;     ///< offset of the clip in progress

        mutable std::vector<HeapEntry> heap_;
        bool heapOn_ = true;
    };
}  // namespace cablenav::planning
