#include "cablenav/planning/Polytope.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <Eigen/QR>
#include <Eigen/SVD>

namespace cablenav::planning
{
    namespace
    {
        /// smallest rank threshold (singular values of unit normals): well above their rounding errors
        constexpr double minRankThreshold = 1e-14;
        /// fullRank(): elimination pivots above this show rank k without a singular value decomposition
        constexpr double screenPivot = 1e-6;
        /// a degenerate face vertex with more (k-2)-subsets than this is linked pairwise instead
        constexpr std::size_t maxSubsets = 256;
        /// number of extra vertices sampled to start the greedy walk
        constexpr std::size_t numStartSamples = 8;

        /// C(n, r), saturated at cap + 1
        std::size_t binomialCapped(std::size_t n, std::size_t r, std::size_t cap)
        {
            if (r > n)
                return 0;
            r = std::min(r, n - r);
            double c = 1.0;
            for (std::size_t i = 1; i <= r; ++i)
            {
                c = c * static_cast<double>(n - r + i) / static_cast<double>(i);
                if (c > static_cast<double>(cap))
                    return cap + 1;
            }
            return static_cast<std::size_t>(std::llround(c));
        }

        /// smallest c with 2^c >= n (n >= 1)
        unsigned int sizeClass(std::size_t n)
        {
            unsigned int c = 0;
            while ((std::size_t(1) << c) < n)
                ++c;
            return c;
        }

        /// a·x in exactly the order of Eigen's vectorised dot product (SSE2: packets of two, two
        /// accumulators), so that vertices and values are bit for bit those of the Eigen expressions
        /// (test_polytope_differential compares them), without Eigen's dynamic-size overhead
        inline double orderedDot(const double *a, const double *x, unsigned int n)
        {
            if (n < 2)
                return n == 1 ? a[0] * x[0] : 0.0;
            const unsigned int n4 = n / 4 * 4, n2 = n / 2 * 2;
            double p0 = a[0] * x[0], p1 = a[1] * x[1];
            if (n2 > 2)
            {
                double q0 = a[2] * x[2], q1 = a[3] * x[3];
                for (unsigned int i = 4; i < n4; i += 4)
                {
                    p0 += a[i] * x[i];
                    p1 += a[i + 1] * x[i + 1];
                    q0 += a[i + 2] * x[i + 2];
                    q1 += a[i + 3] * x[i + 3];
                }
                p0 += q0;
                p1 += q1;
                if (n2 > n4)
                {
                    p0 += a[n4] * x[n4];
                    p1 += a[n4 + 1] * x[n4 + 1];
                }
            }
            double res = p0 + p1;
            for (unsigned int i = n2; i < n; ++i)
                res += a[i] * x[i];
            return res;
        }

        /// sorts v ascending by its low `bits` bits (the others are zero): LSD radix sort, 8 bits a pass
        void radixSort(std::vector<std::uint64_t> &v, unsigned int bits, std::vector<std::uint64_t> &buf)
        {
            if (v.size() < 128)
            {
                std::sort(v.begin(), v.end());
                return;
            }
            buf.resize(v.size());
            std::size_t count[256];
            for (unsigned int shift = 0; shift < bits; shift += 8)
            {
                std::fill(std::begin(count), std::end(count), std::size_t(0));
                for (std::uint64_t x : v)
                    ++count[(x >> shift) & 0xFF];
                std::size_t sum = 0;
                for (std::size_t &c : count)
                {
                    const std::size_t n = c;
                    c = sum;
                    sum += n;
                }
                for (std::uint64_t x : v)
                    buf[count[(x >> shift) & 0xFF]++] = x;
                v.swap(buf);
            }
        }

        /// rank tests of up to maxRankRows normals: fixed-capacity matrices on the stack (no heap allocation), and
        /// not ColPivHouseholderQR<MatrixXd>, whose instances libompl exports (docs/decisions.md, libompl's Eigen
        /// instances)
        constexpr int maxRankRows = 48;
        using RankMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, maxRankRows, 20>;
        using SquareMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 20, 20>;

        /// the workspaces of clip(), shared by the polytopes of a thread (clip() is not re-entrant)
        struct Scratch
        {
            std::vector<std::uint32_t> outside, onPlane, face, heavy, on, common, extra;
            std::vector<std::pair<std::uint32_t, std::uint32_t>> crossing;  ///< (inside, outside)
            std::vector<std::uint64_t> packed, radixBuf;  ///< linkNewFace: key << ownerBits | owner
            std::vector<int> keyBuf, key, test;  ///< linkNewFace: the (k-2)-keys, flat (unpackable case)
            std::vector<std::uint32_t> keyOwner, keyOrder, group;
            std::vector<std::size_t> comb;
        };

        Scratch &scratch()
        {
            thread_local Scratch s;
            return s;
        }

        template <class T, class A>
        std::size_t bytesOf(const std::vector<T, A> &v)
        {
            return v.capacity() * sizeof(T);
        }

        template <class T, class A>
        void shrink(std::vector<T, A> &v)
        {
            if (v.capacity() != v.size())
                v.shrink_to_fit();
        }
    }  // namespace

    Polytope::Polytope(unsigned int k, double halfWidth, double relativeTolerance)
      : k_(k), relativeTolerance_(relativeTolerance), stride_(k + 2)
    {
        if (k == 0 || k > 20)
            throw std::invalid_argument("Polytope: dimension must be in 1..20");
        if (!(relativeTolerance >= 0.0) || !std::isfinite(relativeTolerance))
            throw std::invalid_argument("Polytope: relativeTolerance must be >= 0");
        reset(halfWidth);
    }

    void Polytope::reset(double halfWidth)
    {
        if (!(halfWidth > 0.0) || !std::isfinite(halfWidth))
            throw std::invalid_argument("Polytope: halfWidth must be positive");
        const unsigned int k = k_;
        const double relativeTolerance = relativeTolerance_;
        tol_ = relativeTolerance * halfWidth;
        // two unit normals closer than rankTol_ differ by at most tol_ / 4 over the box (diameter 2 sqrt(k) h), so
        // planes that the rank tests call parallel cannot cut each other's faces by more than eps
        rankTol_ = std::max(relativeTolerance / (8.0 * std::sqrt(static_cast<double>(k))), minRankThreshold);
        if (k >= 2)
        {
            // ridgeRank's screen on k - 1 normals (see ridgeElimination): pivots above ridgePivot_ prove rank k - 1,
            // entries left below ridgeDeficient_ prove less
            const double m = k - 1.0;
            ridgePivot_ = std::max(screenPivot, 2.0 * m * std::pow(4.0, m - 1.0) * rankTol_);
            ridgeDeficient_ = 0.5 * rankTol_ / (m * std::sqrt(m * k));
        }
        a_.setZero(k);
        b_ = 0.0;
        std::fill(std::begin(freeBlocks_), std::end(freeBlocks_), noBlock);
        // everything a clip or a vertex left behind (a reset polytope is a new one that keeps its arrays' storage)
        offsets_.clear();
        ids_.clear();
        slots_.clear();
        hot_.clear();
        pool_.clear();
        alive_.clear();
        free_.clear();
        heap_.clear();
        hint_ = 0;
        stamp_ = 0;
        work_ = 0;
        compact_ = false;

        // box faces: halfspace 2i is s_i <= h (id -(2i+1)), 2i+1 is -s_i <= h (id -(2i+2))
        normals_.assign(2 * std::size_t(k) * k, 0.0);
        for (unsigned int i = 0; i < k; ++i)
        {
            for (int sign : {1, -1})
            {
                normals_[offsets_.size() * k + i] = sign;
                offsets_.push_back(halfWidth);
                ids_.push_back(-static_cast<int>(offsets_.size()));
            }
        }

        // corners: bit i of c set <=> s_i = +h; neighbours differ in one bit
        const std::size_t n = std::size_t(1) << k;
        slots_.resize(n);
        hot_.resize(n * stride_);
        pool_.reserve(n * 2 * blockSize(0));
        alive_.reserve(n);
        for (std::size_t c = 0; c < n; ++c)
        {
            Slot &v = slots_[c];
            v.tight = allocateBlock(0U);
            v.tightClass = static_cast<std::uint8_t>(0U);
            v.nbrs = allocateBlock(0U);
            v.nbrsClass = static_cast<std::uint8_t>(0U);
            double *x = coords(c);
            std::uint32_t *t = tightOf(v), *nb = nbrsOf(v);
            for (unsigned int i = 0; i < k; ++i)
            {
                const bool up = (c >> i) & 1U;
                x[i] = up ? halfWidth : -halfWidth;
                t[i] = 2 * i + (up ? 0 : 1);
                nb[i] = static_cast<std::uint32_t>(c ^ (std::size_t(1) << i));
            }
            v.numTight = k;
            v.numNbrs = k;
            v.norm = std::sqrt(orderedDot(x, x, k));
            v.alive = true;
            v.alivePos = static_cast<std::uint32_t>(alive_.size());
            alive_.push_back(static_cast<std::uint32_t>(c));
            pushHeap(c);
        }
    }

    unsigned int Polytope::dimension() const
    {
        return k_;
    }

    double Polytope::tolerance() const
    {
        return tol_;
    }

    std::size_t Polytope::numVertices() const
    {
        return alive_.size();
    }

    bool Polytope::empty() const
    {
        return alive_.empty();
    }

    std::vector<std::size_t> Polytope::vertexIds() const
    {
        return std::vector<std::size_t>(alive_.begin(), alive_.end());
    }

    bool Polytope::isVertex(std::size_t id) const
    {
        return id < slots_.size() && slots_[id].alive;
    }

    const Polytope::Slot &Polytope::live(std::size_t id) const
    {
        if (!isVertex(id))
            throw std::out_of_range("Polytope: not a live vertex id");
        return slots_[id];
    }

    Eigen::Map<const Eigen::VectorXd> Polytope::vertex(std::size_t id) const
    {
        live(id);
        return Eigen::Map<const Eigen::VectorXd>(coords(id), k_);
    }

    std::vector<int> Polytope::tightSet(std::size_t id) const
    {
        const Slot &s = live(id);
        const std::uint32_t *t = tightOf(s);
        std::vector<int> out(s.numTight);
        for (std::size_t i = 0; i < s.numTight; ++i)
            out[i] = ids_[t[i]];
        std::sort(out.begin(), out.end());
        return out;
    }

    std::vector<int> Polytope::tightHalfspaces(std::size_t id) const
    {
        const Slot &s = live(id);
        const std::uint32_t *t = tightOf(s);
        return std::vector<int>(t, t + s.numTight);
    }

    std::vector<std::size_t> Polytope::neighbours(std::size_t id) const
    {
        const Slot &s = live(id);
        const std::uint32_t *nb = nbrsOf(s);
        return std::vector<std::size_t>(nb, nb + s.numNbrs);
    }

    bool Polytope::contains(const Eigen::Ref<const Eigen::VectorXd> &s, double tol) const
    {
        if (s.size() != static_cast<Eigen::Index>(k_))
            throw std::invalid_argument("Polytope::contains: wrong dimension");
        for (std::size_t i = 0; i < offsets_.size(); ++i)
            if (Eigen::Map<const Eigen::VectorXd>(normals_.data() + i * k_, k_).dot(s) - offsets_[i] > tol)
                return false;
        return true;
    }

    bool Polytope::isTight(int id) const
    {
        std::uint32_t first = noBlock;
        for (std::size_t i = 0; i < ids_.size(); ++i)
            if (ids_[i] == id)
            {
                first = static_cast<std::uint32_t>(i);
                break;
            }
        if (first == noBlock)
            return false;
        for (const std::uint32_t u : alive_)
        {
            const Slot &v = slots_[u];
            const std::uint32_t *t = tightOf(v);
            // a tight set holds halfspace indices in ascending order
            for (std::uint32_t j = v.numTight; j-- > 0 && t[j] >= first;)
                if (ids_[t[j]] == id)
                    return true;
        }
        return false;
    }

    std::size_t Polytope::numHalfspaces() const
    {
        return offsets_.size();
    }

    Eigen::Map<const Eigen::VectorXd> Polytope::halfspaceNormal(std::size_t i) const
    {
        if (i >= offsets_.size())
            throw std::out_of_range("Polytope::halfspaceNormal: no such halfspace");
        return Eigen::Map<const Eigen::VectorXd>(normals_.data() + i * k_, k_);
    }

    double Polytope::halfspaceOffset(std::size_t i) const
    {
        return offsets_.at(i);
    }

    int Polytope::halfspaceId(std::size_t i) const
    {
        return ids_.at(i);
    }

    std::size_t Polytope::lastClipWork() const
    {
        return work_;
    }

    void Polytope::markUsed(std::size_t id)
    {
        live(id);
        slots_[id].used = true;
    }

    bool Polytope::isUsed(std::size_t id) const
    {
        return live(id).used;
    }

    bool Polytope::findOpenVertex(double r, std::size_t &id) const
    {
        if (!heapOn_)
        {
            bool found = false;
            double best = 0;
            for (const std::uint32_t u : alive_)
            {
                const Slot &v = slots_[u];
                if (!v.used && v.norm > r + tol_ && (!found || v.norm > best))
                {
                    best = v.norm;
                    id = u;
                    found = true;
                }
            }
            return found;
        }
        while (!heap_.empty())
        {
            const HeapEntry top = heap_.front();
            const Slot &v = slots_[top.id];
            if (!v.alive || v.generation != top.generation || v.used)
            {
                std::pop_heap(heap_.begin(), heap_.end());
                heap_.pop_back();
                continue;
            }
            if (top.norm > r + tol_)
            {
                id = top.id;
                return true;
            }
            return false;
        }
        return false;
    }

    void Polytope::setOpenVertexHeap(bool on)
    {
        if (on == heapOn_)
            return;
        heapOn_ = on;
        heap_.clear();
        if (!on)
        {
            std::vector<HeapEntry>().swap(heap_);
            return;
        }
        for (const std::uint32_t u : alive_)
            if (!slots_[u].used)
                heap_.push_back({slots_[u].norm, u, slots_[u].generation});
        std::make_heap(heap_.begin(), heap_.end());
    }

    void Polytope::pushHeap(std::size_t v)
    {
        if (!heapOn_)
            return;
        if (heap_.size() > 2 * alive_.size() + 64)
        {
            // drop stale entries (cut or used vertices) so the heap stays O(live vertices)
            heap_.clear();
            for (std::uint32_t u : alive_)
                if (!slots_[u].used && u != v)
                    heap_.push_back({slots_[u].norm, u, slots_[u].generation});
            std::make_heap(heap_.begin(), heap_.end());
        }
        heap_.push_back({slots_[v].norm, static_cast<std::uint32_t>(v), slots_[v].generation});
        std::push_heap(heap_.begin(), heap_.end());
    }

    std::uint32_t Polytope::allocateBlock(unsigned int cls)
    {
        if (cls >= numClasses)
            throw std::length_error("Polytope: tight set or adjacency list too large");
        std::uint32_t off = freeBlocks_[cls];
        if (off != noBlock)
        {
            freeBlocks_[cls] = pool_[off];
            return off;
        }
        const std::size_t size = pool_.size() + blockSize(cls);
        if (size >= noBlock)
            throw std::length_error("Polytope: storage exhausted");
        off = static_cast<std::uint32_t>(pool_.size());
        if (size > pool_.capacity())
            pool_.reserve(size + size / 4 + 64);  // grown by a quarter (see allocateVertex)
        pool_.resize(size);
        return off;
    }

    void Polytope::releaseBlock(std::uint32_t offset, unsigned int cls)
    {
        pool_[offset] = freeBlocks_[cls];
        freeBlocks_[cls] = offset;
    }

    void Polytope::pushEntry(std::size_t v, std::uint32_t Slot::*offset, std::uint32_t Slot::*count,
                             std::uint8_t Slot::*cls, std::uint32_t value)
    {
        // one of a slot's two pooled lists (tight set, adjacency): grown into the next block class when full
        if (slots_[v].*count == blockSize(slots_[v].*cls))
        {
            const unsigned int next = slots_[v].*cls + 1U;
            const std::uint32_t off = allocateBlock(next);  // may move pool_
            Slot &s = slots_[v];
            std::copy(pool_.data() + s.*offset, pool_.data() + s.*offset + s.*count, pool_.data() + off);
            releaseBlock(s.*offset, s.*cls);
            s.*offset = off;
            s.*cls = static_cast<std::uint8_t>(next);
        }
        Slot &s = slots_[v];
        pool_[s.*offset + s.*count] = value;
        ++(s.*count);
    }

    void Polytope::pushTight(std::size_t v, std::uint32_t h)
    {
        pushEntry(v, &Slot::tight, &Slot::numTight, &Slot::tightClass, h);
    }

    void Polytope::pushNbr(std::size_t v, std::uint32_t w)
    {
        pushEntry(v, &Slot::nbrs, &Slot::numNbrs, &Slot::nbrsClass, w);
    }

    std::size_t Polytope::allocateVertex()
    {
        std::size_t v;
        if (!free_.empty())
        {
            v = free_.back();
            free_.pop_back();
        }
        else
        {
            v = slots_.size();
            if (v >= noBlock)
                throw std::length_error("Polytope: too many vertices");
            if (v == slots_.capacity())
            {
                // grown by a quarter, not doubled: a 6-D polytope holds thousands of slots, and the atlas hundreds of
                // polytopes
                const std::size_t cap = v + v / 4 + 16;
                slots_.reserve(cap);
                hot_.reserve(cap * stride_);
            }
            slots_.emplace_back();
            hot_.resize(hot_.size() + stride_);
        }
        Slot &s = slots_[v];
        s.alive = true;
        s.used = false;
        s.numTight = 0;
        s.numNbrs = 0;
        s.lowRank = false;
        s.alivePos = static_cast<std::uint32_t>(alive_.size());
        alive_.push_back(static_cast<std::uint32_t>(v));
        return v;
    }

    void Polytope::freeVertex(std::size_t v)
    {
        Slot &s = slots_[v];
        s.alive = false;
        ++s.generation;
        releaseBlock(s.tight, s.tightClass);
        releaseBlock(s.nbrs, s.nbrsClass);
        s.numTight = 0;
        s.numNbrs = 0;
        const std::uint32_t last = alive_.back();
        alive_[s.alivePos] = last;
        slots_[last].alivePos = s.alivePos;
        alive_.pop_back();
        free_.push_back(static_cast<std::uint32_t>(v));
    }

    void Polytope::clearVertices()
    {
        while (!alive_.empty())
            freeVertex(alive_.back());
        heap_.clear();
    }

    double Polytope::evaluate(std::size_t v)
    {
        double *x = coords(v);
        if (stampOf(v) != stamp_)
        {
            setStamp(v, stamp_);
            x[k_] = orderedDot(a_.data(), x, k_) - b_;
            ++work_;
        }
        return x[k_];
    }

    void Polytope::connect(std::size_t x, std::size_t y)
    {
        if (x == y)
            return;
        const Slot &sx = slots_[x];
        const std::uint32_t *nx = nbrsOf(sx);
        if (std::find(nx, nx + sx.numNbrs, static_cast<std::uint32_t>(y)) != nx + sx.numNbrs)
            return;
        pushNbr(x, static_cast<std::uint32_t>(y));
        pushNbr(y, static_cast<std::uint32_t>(x));
    }

    void Polytope::addTight(std::size_t v, int h)
    {
        const Slot &s = slots_[v];
        // h is the newest halfspace, so it has the largest index
        if (s.numTight > 0 && tightOf(s)[s.numTight - 1] == static_cast<std::uint32_t>(h))
            return;
        pushTight(v, static_cast<std::uint32_t>(h));
    }

    int Polytope::rank(const std::uint32_t *halfspaces, std::size_t n) const
    {
        if (n == 0)
            return 0;
        auto normal = [&](std::size_t i) {
            return Eigen::Map<const Eigen::VectorXd>(normals_.data() + std::size_t(halfspaces[i]) * k_, k_).transpose();
        };
        // the singular values of the n x k matrix of unit normals, counted against an absolute threshold: so the
        // rank of a set is never below that of a subset (singular values can only grow when rows are added), which a
        // threshold relative to the largest pivot (it grows with n) does not give. A QR reduces the rows to k first.
        SquareMatrix r = SquareMatrix::Zero(static_cast<Eigen::Index>(k_), static_cast<Eigen::Index>(k_));
        const Eigen::Index rows = static_cast<Eigen::Index>(std::min<std::size_t>(n, k_));
        if (n <= k_)
        {
            for (std::size_t i = 0; i < n; ++i)
                r.row(static_cast<Eigen::Index>(i)) = normal(i);
        }
        else if (n <= static_cast<std::size_t>(maxRankRows))
        {
            RankMatrix m(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(k_));
            for (std::size_t i = 0; i < n; ++i)
                m.row(static_cast<Eigen::Index>(i)) = normal(i);
            const Eigen::HouseholderQR<RankMatrix> qr(m);
            r.topRows(rows) = qr.matrixQR().topRows(rows).template triangularView<Eigen::Upper>();
        }
        else
        {
            // a very degenerate vertex: heap matrices (rare)
            Eigen::MatrixXd m(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(k_));
            for (std::size_t i = 0; i < n; ++i)
                m.row(static_cast<Eigen::Index>(i)) = normal(i);
            const Eigen::HouseholderQR<Eigen::MatrixXd> qr(m);
            r.topRows(rows) = qr.matrixQR().topRows(rows).template triangularView<Eigen::Upper>();
        }
        const Eigen::JacobiSVD<SquareMatrix, Eigen::NoQRPreconditioner> svd(r);
        return static_cast<int>((svd.singularValues().array() > rankTol_).count());
    }

    void Polytope::completeTightSet(std::size_t v, std::size_t u, std::size_t w)
    {
        Scratch &ws = scratch();
        std::vector<std::uint32_t> &t = ws.extra;
        t.clear();
        const double *x = coords(v);
        for (std::size_t end : {u, w})
        {
            const Slot &se = slots_[end];
            for (std::uint32_t i = 0; i < se.numTight; ++i)
            {
                const std::uint32_t c = tightOf(se)[i];
                if (std::abs(orderedDot(normals_.data() + std::size_t(c) * k_, x, k_) - offsets_[c]) <= tol_)
                    t.push_back(c);
            }
        }
        const Slot &sv = slots_[v];
        t.insert(t.end(), tightOf(sv), tightOf(sv) + sv.numTight);
        std::sort(t.begin(), t.end());
        t.erase(std::unique(t.begin(), t.end()), t.end());
        if (t.size() == sv.numTight)
            return;
        const unsigned int cls = classFor(t.size());
        const std::uint32_t block = allocateBlock(cls);  // may move pool_
        Slot &s = slots_[v];
        releaseBlock(s.tight, s.tightClass);
        s.tight = block;
        s.tightClass = static_cast<std::uint8_t>(cls);
        std::copy(t.begin(), t.end(), pool_.data() + block);
        s.numTight = static_cast<std::uint32_t>(t.size());
        s.lowRank = rank(tightOf(s), s.numTight) < static_cast<int>(k_);
    }

    namespace
    {
        /// The elimination screen of Polytope::fullRank on the k x k matrix of the unit normals of the given
        /// halfspaces: false as soon as a pivot is below screenPivot. K > 0 fixes k at compile time (unrolled
        /// loops, the same operations in the same order: the same answer to the last bit); K = 0 reads k.
        template <unsigned int K>
        bool eliminationClear(const double *normals, const std::uint32_t *halfspaces, unsigned int k)
        {
            if constexpr (K > 0)
                k = K;
            // the matrix by columns, m[j * k + i] = entry (i, j): step c's update runs down contiguous columns. Step c
            // reads only columns c.. of rows c..: the columns before c are neither swapped nor eliminated (the
            // entries read are those of the full row-by-row elimination, to the last bit)
            double m[20 * 20], f[20];
            for (unsigned int i = 0; i < k; ++i)
            {
                const double *n = normals + std::size_t(halfspaces[i]) * k;
                for (unsigned int j = 0; j < k; ++j)
                    m[j * k + i] = n[j];
            }
            for (unsigned int c = 0; c < k; ++c)
            {
                const double *col = m + c * k;
                unsigned int piv = c;
                double best = std::abs(col[c]);
                for (unsigned int r = c + 1; r < k; ++r)
                    if (const double a = std::abs(col[r]); a > best)
                    {
                        best = a;
                        piv = r;
                    }
                if (best < screenPivot)
                    return false;
                if (piv != c)
                    for (unsigned int j = c; j < k; ++j)
                        std::swap(m[j * k + c], m[j * k + piv]);
                const double p = col[c];
                for (unsigned int r = c + 1; r < k; ++r)
                    f[r] = col[r] / p;
                for (unsigned int j = c + 1; j < k; ++j)
                {
                    double *mj = m + j * k;
                    const double top = mj[c];
                    for (unsigned int r = c + 1; r < k; ++r)
                        mj[r] -= f[r] * top;
                }
            }
            return true;
        }
    }  // namespace

    namespace
    {
        /// The screen of Polytope::ridgeRank: Gaussian elimination with complete pivoting on the m x k matrix of the
        /// unit normals (m = k - 1); false as soon as the largest entry left is below `pivot`. With complete
        /// pivoting P A Q = L [U V], L unit lower and U upper triangular with every entry at most its row's pivot,
        /// so the m-th singular value of A is at least the smallest pivot / (m 4^(m-1)) (||L⁻¹|| and ||Ũ⁻¹|| are at
        /// most sqrt(m) 2^(m-1) each); ridgeRank passes a pivot that puts this above twice the rank threshold, so
        /// "clear" never disagrees with the singular values. The other way round, when every entry left after c
        /// steps is below `deficient`, A is within m sqrt(m k) · that entry of a matrix of rank c (||L|| <= m): the
        /// m-th singular value is below the rank threshold, and the answer is "rank < m" without the singular
        /// values either. Returns 1 (rank m), 0 (rank < m), -1 (undecided: the singular values decide).
        template <unsigned int K>
        int ridgeElimination(const double *normals, const std::uint32_t *halfspaces, unsigned int k, double pivot,
                             double deficient)
        {
            if constexpr (K > 0)
                k = K;
            const unsigned int rows = k - 1;
            double m[20 * 20];
            for (unsigned int i = 0; i < rows; ++i)
                std::copy(normals + std::size_t(halfspaces[i]) * k, normals + std::size_t(halfspaces[i]) * k + k,
                          m + i * k);
            for (unsigned int c = 0; c < rows; ++c)
            {
                unsigned int pr = c, pc = c;
                for (unsigned int r = c; r < rows; ++r)
                    for (unsigned int j = c; j < k; ++j)
                        if (std::abs(m[r * k + j]) > std::abs(m[pr * k + pc]))
                        {
                            pr = r;
                            pc = j;
                        }
                const double largest = std::abs(m[pr * k + pc]);
                if (largest < deficient)
                    return 0;
                if (!(largest >= pivot))
                    return -1;
                if (pr != c)
                    std::swap_ranges(m + c * k, m + c * k + k, m + pr * k);
                if (pc != c)
                    for (unsigned int r = 0; r < rows; ++r)
                        std::swap(m[r * k + c], m[r * k + pc]);
                for (unsigned int r = c + 1; r < rows; ++r)
                {
                    const double f = m[r * k + c] / m[c * k + c];
                    for (unsigned int j = c; j < k; ++j)
                        m[r * k + j] -= f * m[c * k + j];
                }
            }
            return 1;
        }
    }  // namespace

    bool Polytope::ridgeRank(const std::uint32_t *halfspaces) const
    {
        // rank(halfspaces, k - 1) == k - 1: the k - 1 planes meet in a line (an edge of a degenerate face vertex's
        // keys in linkNewFace, thousands of times per 6-D clip); the screen decides the usual case, the singular
        // values the rest
        if (k_ < 2)
            return rank(halfspaces, k_ - 1) == static_cast<int>(k_) - 1;
        const double pivot = ridgePivot_, deficient = ridgeDeficient_;
        const double *n = normals_.data();
        int screen;
        switch (k_)
        {
        case 2: screen = ridgeElimination<2>(n, halfspaces, k_, pivot, deficient); break;
        case 3: screen = ridgeElimination<3>(n, halfspaces, k_, pivot, deficient); break;
        case 6: screen = ridgeElimination<6>(n, halfspaces, k_, pivot, deficient); break;
        default: screen = ridgeElimination<0>(n, halfspaces, k_, pivot, deficient); break;
        }
        if (screen >= 0)
            return screen == 1;
        return rank(halfspaces, k_ - 1) == static_cast<int>(k_) - 1;
    }

    void Polytope::checkHalfspaceIndices(const std::vector<std::uint32_t> &halfspaces, const char *who) const
    {
        for (std::uint32_t h : halfspaces)
            if (h >= numHalfspaces())
                throw std::out_of_range(std::string("Polytope::") + who + ": no such halfspace");
    }

    int Polytope::normalRank(const std::vector<std::uint32_t> &halfspaces) const
    {
        checkHalfspaceIndices(halfspaces, "normalRank");
        return rank(halfspaces.data(), halfspaces.size());
    }

    bool Polytope::ridge(const std::vector<std::uint32_t> &halfspaces) const
    {
        if (halfspaces.size() + 1 != k_)
            throw std::invalid_argument("Polytope::ridge: expected k - 1 halfspaces");
        checkHalfspaceIndices(halfspaces, "ridge");
        return ridgeRank(halfspaces.data());
    }

    bool Polytope::fullRank(const std::uint32_t *halfspaces) const
    {
        // Gaussian elimination with partial pivoting on the k x k matrix of unit normals: pivots far above the rank
        // threshold show rank k at once (the usual case); otherwise the singular values decide. Called for every
        // new vertex: the dimensions of the planner's charts get unrolled loops.
        const double *n = normals_.data();
        bool clear;
        switch (k_)
        {
        case 2: clear = eliminationClear<2>(n, halfspaces, k_); break;
        case 3: clear = eliminationClear<3>(n, halfspaces, k_); break;
        case 6: clear = eliminationClear<6>(n, halfspaces, k_); break;
        default: clear = eliminationClear<0>(n, halfspaces, k_); break;
        }
        return clear || rank(halfspaces, k_) == static_cast<int>(k_);
    }

    std::size_t Polytope::startVertex()
    {
        std::size_t best = isVertex(hint_) ? hint_ : alive_.front();
        double fb = evaluate(best);
        const std::size_t n = alive_.size();
        const std::size_t samples = std::min(numStartSamples, n);
        for (std::size_t i = 0; i < samples; ++i)
        {
            const std::size_t v = alive_[(i * n) / samples];
            const double f = evaluate(v);
            if (f > fb)
            {
                fb = f;
                best = v;
            }
        }
        return best;
    }

    bool Polytope::clip(const Eigen::Ref<const Eigen::VectorXd> &a, double b, int id)
    {
        if (a.size() != static_cast<Eigen::Index>(k_))
            throw std::invalid_argument("Polytope::clip: normal has the wrong dimension");
        if (!a.allFinite() || !std::isfinite(b))
            throw std::invalid_argument("Polytope::clip: non-finite halfspace");
        if (++stamp_ == 0)
        {
            // the 32-bit clip counter wrapped: forget all stamps
            for (std::size_t v = 0; v < slots_.size(); ++v)
            {
                setStamp(v, 0);
                setMark(v, 0);
            }
            stamp_ = 1;
        }
        work_ = 0;
        compact_ = false;

        const double na = a.norm();
        if (na == 0.0)
        {
            // 0·s <= b: everything or nothing
            normals_.resize(normals_.size() + k_, 0.0);
            offsets_.push_back(b);
            ids_.push_back(id);
            if (b >= -tol_ || alive_.empty())
                return false;
            work_ = alive_.size();
            clearVertices();
            return true;
        }
        a_ = a / na;
        b_ = b / na;
        const int h = static_cast<int>(offsets_.size());
        normals_.insert(normals_.end(), a_.data(), a_.data() + k_);
        offsets_.push_back(b_);
        ids_.push_back(id);
        if (alive_.empty())
            return false;
        Scratch &ws = scratch();

        // 1. greedy walk on the vertex graph increasing f = a·s - b until a vertex is outside, or a
        // vertex without a better neighbour (the maximum of f over P: on a polytope a vertex
        // without an improving edge is a global maximiser) shows that none is.
        std::size_t cur = startVertex();
        double fc = evaluate(cur);
        while (fc <= tol_)
        {
            std::size_t best = cur;
            double fb = fc;
            const Slot &sc = slots_[cur];
            const std::uint32_t *nb = nbrsOf(sc);
            for (std::uint32_t i = 0; i < sc.numNbrs; ++i)
            {
                const double f = evaluate(nb[i]);
                if (f > fb)
                {
                    fb = f;
                    best = nb[i];
                    if (f > tol_)
                        break;
                }
            }
            if (best == cur)
                break;
            cur = best;
            fc = fb;
        }

        if (fc <= tol_)
        {
            // nothing is cut. The vertices on the plane (f >= -eps) form a face (connected,
            // containing the maximiser): they get the new constraint in their tight sets.
            hint_ = cur;
            if (fc >= -tol_)
            {
                std::vector<std::uint32_t> &on = ws.on;
                on.assign(1, static_cast<std::uint32_t>(cur));
                setMark(cur, stamp_);
                for (std::size_t i = 0; i < on.size(); ++i)
                {
                    const Slot &so = slots_[on[i]];
                    const std::uint32_t *nb = nbrsOf(so);
                    for (std::uint32_t j = 0; j < so.numNbrs; ++j)
                    {
                        const std::uint32_t w = nb[j];
                        if (markOf(w) == stamp_)
                            continue;
                        if (evaluate(w) >= -tol_)
                        {
                            setMark(w, stamp_);
                            on.push_back(w);
                        }
                    }
                }
                for (std::uint32_t v : on)
                    addTight(v, h);
            }
            return false;
        }

        // 2. the outside vertices are connected in the vertex graph (an upper level set of a linear
        // function on a polytope): breadth-first search from cur. Record the edges leaving the set
        // towards strictly inside vertices and the vertices on the plane adjacent to it.
        std::vector<std::uint32_t> &outside = ws.outside;
        outside.assign(1, static_cast<std::uint32_t>(cur));
        std::vector<std::uint32_t> &onPlane = ws.onPlane;  // on-plane vertices adjacent to an outside vertex first
        onPlane.clear();
        auto &crossing = ws.crossing;  // (inside, outside)
        crossing.clear();
        setMark(cur, stamp_);
        auto expandOutside = [&](std::size_t from)
        {
            for (std::size_t i = from; i < outside.size(); ++i)
            {
                const std::uint32_t w = outside[i];
                const Slot &sw = slots_[w];
                const std::uint32_t *nbw = nbrsOf(sw);
                for (std::uint32_t j = 0; j < sw.numNbrs; ++j)
                {
                    const std::uint32_t nb = nbw[j];
                    const double f = evaluate(nb);
                    if (f >= -tol_)  // outside or on the plane
                    {
                        if (markOf(nb) != stamp_)
                        {
                            setMark(nb, stamp_);
                            (f > tol_ ? outside : onPlane).push_back(nb);
                        }
                    }
                    else
                        crossing.emplace_back(nb, w);
                }
            }
        };
        expandOutside(0);

        if (onPlane.empty() && crossing.empty())
        {
            // the search saw the whole (connected) graph: everything is cut
            clearVertices();
            return true;
        }

        // 3. all vertices on the plane get the new constraint. Those not adjacent to an outside
        // vertex keep all their edges; they are reached from the others through edges in the plane.
        // An outside vertex met here is adjacent to the cut only through vertices on the plane (possible
        // with near-degenerate input, where the graph is that of a polytope only up to eps): it is cut too,
        // and the search goes on from it, so that every edge to a cut vertex is seen from both ends.
        const std::size_t numAdjacentOnPlane = onPlane.size();
        bool stray = false;
        for (std::size_t i = 0; i < onPlane.size(); ++i)
        {
            const std::uint32_t *nbo = nbrsOf(slots_[onPlane[i]]);
            const std::uint32_t numNbrs = slots_[onPlane[i]].numNbrs;
            for (std::uint32_t j = 0; j < numNbrs; ++j)
            {
                const std::uint32_t nb = nbo[j];
                if (markOf(nb) == stamp_)
                    continue;
                const double f = evaluate(nb);
                if (f >= -tol_ && f <= tol_)
                {
                    setMark(nb, stamp_);
                    onPlane.push_back(nb);
                }
                else if (f > tol_)
                {
                    setMark(nb, stamp_);
                    outside.push_back(nb);
                    expandOutside(outside.size() - 1);
                    stray = true;
                }
            }
        }
        for (std::uint32_t v : onPlane)
            addTight(v, h);

        // 4. a new vertex on every edge (strictly inside u, outside w); its tight set is the
        // constraints tight on the edge (shared by u and w) plus the new one.
        std::vector<std::uint32_t> &face = ws.face;
        face.clear();
        std::vector<std::uint32_t> &common = ws.common;
        for (const auto &[u, w] : crossing)
        {
            // the shared constraints first (the allocations below may move pool_)
            {
                const Slot &U = slots_[u], &W = slots_[w];
                common.clear();
                std::set_intersection(tightOf(U), tightOf(U) + U.numTight, tightOf(W), tightOf(W) + W.numTight,
                                      std::back_inserter(common));
                common.push_back(static_cast<std::uint32_t>(h));
            }
            const std::size_t nv = allocateVertex();  // may reallocate slots_ and hot_
            const unsigned int tc = classFor(common.size());
            const std::uint32_t tightBlock = allocateBlock(tc);
            const std::uint32_t nbrsBlock = allocateBlock(0U);
            Slot &U = slots_[u];
            Slot &V = slots_[nv];
            const double t = fOf(u) / (fOf(u) - fOf(w));
            const double *xu = coords(u), *xw = coords(w);
            double *xv = coords(nv);
            for (unsigned int i = 0; i < k_; ++i)
                xv[i] = xu[i] + t * (xw[i] - xu[i]);
            V.norm = std::sqrt(orderedDot(xv, xv, k_));
            V.tight = tightBlock;
            V.tightClass = static_cast<std::uint8_t>(tc);
            std::copy(common.begin(), common.end(), pool_.data() + tightBlock);
            V.numTight = static_cast<std::uint32_t>(common.size());
            // With a stack of near-parallel planes the constraints of the edge and the new one can have rank k - 1
            // only (rare: the elimination screen of fullRank() decides at once otherwise). Then the constraints of
            // the edge's ends that pass within eps of the new vertex join its tight set, and if that is still not
            // rank k, linkNewFace tests the vertex's keys.
            V.lowRank = common.size() == k_ ? !fullRank(pool_.data() + tightBlock)
                                            : rank(pool_.data() + tightBlock, common.size()) < static_cast<int>(k_);
            if (V.lowRank)
                completeTightSet(nv, u, w);
            V.nbrs = nbrsBlock;
            V.nbrsClass = static_cast<std::uint8_t>(0U);
            pool_[nbrsBlock] = u;
            V.numNbrs = 1;
            setStamp(nv, stamp_);
            fOf(nv) = 0.0;
            setMark(nv, stamp_);
            std::uint32_t *nbu = nbrsOf(U);
            std::uint32_t *edge = std::find(nbu, nbu + U.numNbrs, w);
            if (edge == nbu + U.numNbrs)
                throw std::logic_error("Polytope::clip: adjacency not symmetric");
            *edge = static_cast<std::uint32_t>(nv);
            ++work_;
            pushHeap(nv);
            face.push_back(static_cast<std::uint32_t>(nv));
        }

        // 5. drop the edges to outside vertices from the on-plane vertices, then delete those.
        // (Without stray outside vertices exactly the first numAdjacentOnPlane have such edges.)
        for (std::size_t i = 0; i < (stray ? onPlane.size() : numAdjacentOnPlane); ++i)
        {
            Slot &so = slots_[onPlane[i]];
            std::uint32_t *nbo = nbrsOf(so);
            std::uint32_t *end = std::remove_if(nbo, nbo + so.numNbrs,
                                                [&](std::uint32_t nb)
                                                { return stampOf(nb) == stamp_ && fOf(nb) > tol_; });
            if (end != nbo + so.numNbrs || i < numAdjacentOnPlane)
                face.push_back(onPlane[i]);
            so.numNbrs = static_cast<std::uint32_t>(end - nbo);
        }
        for (std::uint32_t w : outside)
            freeVertex(w);

        // 6. edges of the new face
        linkNewFace(face, h);
        hint_ = face.front();
        return true;
    }

    void Polytope::linkNewFace(const std::vector<std::uint32_t> &faceVertices, int h)
    {
        // New edges lie in the plane of halfspace h and join two vertices of the new face whose
        // common tight constraints have rank k-1; such a set always contains h and a (k-2)-subset S
        // of the other common constraints with rank(S ∪ {h}) = k-1. Key every face vertex by each such
        // S: a key's constraints define a line, which holds at most two vertices (the ends of the
        // edge). Vertices with exactly k tight constraints (the usual case) have k-1 keys and need
        // no rank test. Only the vertices adjacent to the cut take part: the other on-plane vertices
        // keep their edges, which all lie in old faces. Equal keys are grouped by sorting; the groups
        // are linked in the lexicographic order of their keys. A key of k-2 halfspace indices and its
        // owner are packed into one 64-bit integer whenever they fit (for k = 6: 4·12 + 16 bits, e.g.
        // 4,096 halfspaces and 65,536 vertex slots), sorted by a radix sort; otherwise the keys are stored
        // flat and sorted with a lexicographic comparator.
        if (k_ < 2)
            return;
        Scratch &ws = scratch();
        const std::size_t r = k_ - 2;
        // packed keys: the k-2 indices of `bits` bits each, then the owner's slot in the low ownerBits
        const unsigned int bits = std::max(1U, sizeClass(offsets_.size()));
        const unsigned int ownerBits = std::max(1U, sizeClass(slots_.size()));
        const unsigned int totalBits = static_cast<unsigned int>(r) * bits + ownerBits;
        const bool packable = totalBits <= 64;
        ws.heavy.clear();
        ws.key.resize(r);
        ws.packed.clear();
        ws.keyBuf.clear();
        ws.keyOwner.clear();
        auto addKey = [&](std::uint32_t x) {
            if (packable)
            {
                std::uint64_t p = 0;
                for (std::size_t i = 0; i < r; ++i)
                    p = (p << bits) | static_cast<std::uint64_t>(ws.key[i]);
                ws.packed.push_back((p << ownerBits) | x);
            }
            else
            {
                ws.keyBuf.insert(ws.keyBuf.end(), ws.key.begin(), ws.key.end());
                ws.keyOwner.push_back(x);
            }
        };
        for (std::uint32_t x : faceVertices)
        {
            const Slot &sx = slots_[x];
            const std::uint32_t *tight = tightOf(sx);
            const std::size_t m = sx.numTight - 1;  // tight[m] == h
            if (m < r)
                continue;
            if (m == k_ - 1 && !sx.lowRank)
            {
                for (std::size_t drop = 0; drop < m; ++drop)
                {
                    std::size_t j = 0;
                    for (std::size_t i = 0; i < m; ++i)
                        if (i != drop)
                            ws.key[j++] = static_cast<int>(tight[i]);
                    addKey(x);
                }
                continue;
            }
            if (binomialCapped(m, r, maxSubsets) > maxSubsets)
            {
                ws.heavy.push_back(x);
                continue;
            }
            ws.comb.resize(r);
            for (std::size_t i = 0; i < r; ++i)
                ws.comb[i] = i;
            while (true)
            {
                ws.common.clear();
                for (std::size_t i = 0; i < r; ++i)
                {
                    ws.key[i] = static_cast<int>(tightOf(slots_[x])[ws.comb[i]]);
                    ws.common.push_back(static_cast<std::uint32_t>(ws.key[i]));
                }
                ws.common.push_back(static_cast<std::uint32_t>(h));
                if (ridgeRank(ws.common.data()))
                    addKey(x);
                // next combination
                std::size_t i = r;
                while (i > 0 && ws.comb[i - 1] == m - r + i - 1)
                    --i;
                if (i == 0)
                    break;
                ++ws.comb[i - 1];
                for (std::size_t j = i; j < r; ++j)
                    ws.comb[j] = ws.comb[j - 1] + 1;
            }
        }

        // the groups of equal keys, in key order: vertices on one line
        auto linkGroup = [&](std::vector<std::uint32_t> &vs) {
            std::sort(vs.begin(), vs.end());
            vs.erase(std::unique(vs.begin(), vs.end()), vs.end());
            if (vs.size() == 2)
                connect(vs[0], vs[1]);
            else if (vs.size() > 2)
            {
                // cannot happen with exact tight sets (a line holds at most two vertices of a
                // polytope); with near-duplicate vertices chain them along the line instead
                const Eigen::Map<const Eigen::VectorXd> p0(coords(vs[0]), k_);
                auto x = [&](std::uint32_t v) { return Eigen::Map<const Eigen::VectorXd>(coords(v), k_); };
                std::uint32_t far = vs[1];
                for (std::uint32_t v : vs)
                    if ((x(v) - p0).squaredNorm() > (x(far) - p0).squaredNorm())
                        far = v;
                const Eigen::VectorXd dir = x(far) - p0;
                std::sort(vs.begin(), vs.end(),
                          [&](std::uint32_t p, std::uint32_t q) { return dir.dot(x(p)) < dir.dot(x(q)); });
                for (std::size_t i = 0; i + 1 < vs.size(); ++i)
                    connect(vs[i], vs[i + 1]);
            }
        };
        std::vector<std::uint32_t> &group = ws.group;
        if (packable)
        {
            // lexicographic order of the keys = numeric order of the packed integers (owners ascending within a key)
            auto &keys = ws.packed;
            radixSort(keys, totalBits, ws.radixBuf);
            const std::uint64_t ownerMask = (std::uint64_t(1) << ownerBits) - 1;
            const std::size_t numKeys = keys.size();
            for (std::size_t lo = 0; lo < numKeys;)
            {
                const std::uint64_t key = keys[lo] >> ownerBits;
                std::size_t hi = lo + 1;
                while (hi < numKeys && (keys[hi] >> ownerBits) == key)
                    ++hi;
                if (hi - lo == 2)
                {
                    if (keys[lo] != keys[lo + 1])
                        connect(keys[lo] & ownerMask, keys[lo + 1] & ownerMask);
                }
                else if (hi - lo > 2)
                {
                    group.clear();
                    for (std::size_t i = lo; i < hi; ++i)
                        group.push_back(static_cast<std::uint32_t>(keys[i] & ownerMask));
                    linkGroup(group);
                }
                lo = hi;
            }
        }
        else
        {
            const std::size_t numKeys = ws.keyOwner.size();
            ws.keyOrder.resize(numKeys);
            for (std::size_t i = 0; i < numKeys; ++i)
                ws.keyOrder[i] = static_cast<std::uint32_t>(i);
            const int *kb = ws.keyBuf.data();
            auto keyLess = [kb, r](std::uint32_t p, std::uint32_t q) {
                return std::lexicographical_compare(kb + p * r, kb + p * r + r, kb + q * r, kb + q * r + r);
            };
            std::sort(ws.keyOrder.begin(), ws.keyOrder.end(), keyLess);
            for (std::size_t lo = 0; lo < numKeys;)
            {
                std::size_t hi = lo + 1;
                while (hi < numKeys && !keyLess(ws.keyOrder[lo], ws.keyOrder[hi]))
                    ++hi;
                if (hi - lo >= 2)
                {
                    group.clear();
                    for (std::size_t i = lo; i < hi; ++i)
                        group.push_back(ws.keyOwner[ws.keyOrder[i]]);
                    linkGroup(group);
                }
                lo = hi;
            }
        }

        for (std::uint32_t x : ws.heavy)
        {
            for (std::uint32_t y : faceVertices)
            {
                if (y == x)
                    continue;
                ws.common.clear();
                const Slot &sx = slots_[x], &sy = slots_[y];
                std::set_intersection(tightOf(sx), tightOf(sx) + sx.numTight, tightOf(sy), tightOf(sy) + sy.numTight,
                                      std::back_inserter(ws.common));
                if (ws.common.size() + 1 >= k_ && rank(ws.common.data(), ws.common.size()) == static_cast<int>(k_) - 1)
                    connect(x, y);
            }
        }
    }

    void Polytope::compact()
    {
        if (compact_)
            return;
        // the blocks of the live vertices, repacked in slot order into the smallest classes that fit
        std::size_t need = 0;
        for (const Slot &s : slots_)
            if (s.alive)
                need += blockSize(classFor(s.numTight)) + blockSize(classFor(s.numNbrs));
        std::vector<std::uint32_t> pool;
        pool.reserve(need);
        for (Slot &s : slots_)
        {
            if (!s.alive)
                continue;
            const unsigned int tc = classFor(s.numTight);
            const unsigned int nc = classFor(s.numNbrs);
            const std::uint32_t t = static_cast<std::uint32_t>(pool.size());
            pool.insert(pool.end(), pool_.begin() + s.tight, pool_.begin() + s.tight + s.numTight);
            pool.resize(t + blockSize(tc));
            const std::uint32_t n = static_cast<std::uint32_t>(pool.size());
            pool.insert(pool.end(), pool_.begin() + s.nbrs, pool_.begin() + s.nbrs + s.numNbrs);
            pool.resize(n + blockSize(nc));
            s.tight = t;
            s.tightClass = static_cast<std::uint8_t>(tc);
            s.nbrs = n;
            s.nbrsClass = static_cast<std::uint8_t>(nc);
        }
        pool_.swap(pool);
        std::fill(std::begin(freeBlocks_), std::end(freeBlocks_), noBlock);
        shrink(slots_);
        shrink(hot_);
        shrink(alive_);
        shrink(free_);
        shrink(heap_);
        shrink(normals_);
        shrink(offsets_);
        shrink(ids_);
        compact_ = true;
    }

    std::size_t Polytope::memoryBytes() const
    {
        return bytesOf(slots_) + bytesOf(hot_) + bytesOf(pool_) + bytesOf(alive_) + bytesOf(free_) +
               bytesOf(heap_) + bytesOf(normals_) + bytesOf(offsets_) + bytesOf(ids_) +
               static_cast<std::size_t>(a_.size()) * sizeof(double);
    }

    bool Polytope::checkInvariants(std::string *why, bool strict) const
    {
        std::ostringstream msg;
        const double slack = 100.0 * tol_ + 1e-12;
        std::size_t numAlive = 0;
        std::vector<std::uint32_t> common, near;
        for (std::size_t v = 0; v < slots_.size(); ++v)
        {
            const Slot &sv = slots_[v];
            if (!sv.alive)
                continue;
            ++numAlive;
            if (sv.alivePos >= alive_.size() || alive_[sv.alivePos] != v)
                msg << "vertex " << v << ": bad alive list position\n";
            if (sv.numTight > blockSize(sv.tightClass) || sv.numNbrs > blockSize(sv.nbrsClass) ||
                sv.tight + blockSize(sv.tightClass) > pool_.size() ||
                sv.nbrs + blockSize(sv.nbrsClass) > pool_.size())
            {
                msg << "vertex " << v << ": storage block out of range\n";
                continue;
            }
            const std::uint32_t *tb = tightOf(sv), *te = tb + sv.numTight;
            const Eigen::Map<const Eigen::VectorXd> x(coords(v), k_);
            for (std::size_t i = 0; i < offsets_.size(); ++i)
            {
                const double f = halfspaceNormal(i).dot(x) - offsets_[i];
                const bool isTight = std::binary_search(tb, te, static_cast<std::uint32_t>(i));
                if (f > slack)
                    msg << "vertex " << v << " violates halfspace " << i << " by " << f << "\n";
                if (isTight && std::abs(f) > slack)
                    msg << "vertex " << v << ": halfspace " << i << " in tight set but off by " << f << "\n";
            }
            if (!std::is_sorted(tb, te) || std::adjacent_find(tb, te) != te || (te != tb && te[-1] >= offsets_.size()))
                msg << "vertex " << v << ": tight set not sorted/unique\n";
            const int rv = rank(tb, sv.numTight);
            if (rv != static_cast<int>(k_))
            {
                // non-strict: rank k - 1 where no rank-k set of constraints passes within eps of the vertex (a crossing
                // of an edge by a plane of a near-parallel stack, see the class documentation)
                bool unpinned = false;
                if (!strict && rv == static_cast<int>(k_) - 1)
                {
                    near.clear();
                    for (std::size_t i = 0; i < offsets_.size(); ++i)
                        if (std::abs(halfspaceNormal(i).dot(x) - offsets_[i]) <= tol_ * (1.0 + 1e-6) + 1e-300)
                            near.push_back(static_cast<std::uint32_t>(i));
                    unpinned = rank(near.data(), near.size()) < static_cast<int>(k_);
                }
                if (!unpinned)
                    msg << "vertex " << v << ": tight set has rank " << rv << "\n";
            }
            const std::uint32_t *nb = nbrsOf(sv), *ne = nb + sv.numNbrs;
            for (const std::uint32_t *p = nb; p != ne; ++p)
            {
                const std::uint32_t w = *p;
                if (w >= slots_.size() || !slots_[w].alive)
                {
                    msg << "vertex " << v << ": dead neighbour " << w << "\n";
                    continue;
                }
                const Slot &sw = slots_[w];
                const std::uint32_t *back = nbrsOf(sw);
                if (std::count(back, back + sw.numNbrs, static_cast<std::uint32_t>(v)) != 1)
                    msg << "edge " << v << "-" << w << " not symmetric\n";
                if (std::count(nb, ne, w) != 1 || w == v)
                    msg << "vertex " << v << ": repeated/self neighbour " << w << "\n";
                common.clear();
                std::set_intersection(tb, te, tightOf(sw), tightOf(sw) + sw.numTight, std::back_inserter(common));
                const int rc = rank(common.data(), common.size());
                if (rc < static_cast<int>(k_) - 1 || (strict && rc != static_cast<int>(k_) - 1))
                    msg << "edge " << v << "-" << w << ": common tight set has rank " << rc << "\n";
            }
        }
        if (numAlive != alive_.size())
            msg << "alive count mismatch\n";
        // the free blocks do not overlap the live ones
        std::vector<char> owner(pool_.size(), 0);
        for (const Slot &s : slots_)
        {
            if (!s.alive)
                continue;
            for (const auto &[off, cls] : {std::make_pair(s.tight, s.tightClass), std::make_pair(s.nbrs, s.nbrsClass)})
                for (std::size_t i = off; i < off + blockSize(cls) && i < pool_.size(); ++i)
                    if (owner[i]++)
                        msg << "storage block at " << off << " overlaps another\n";
        }
        for (unsigned int c = 0; c < numClasses; ++c)
        {
            std::size_t steps = 0;
            for (std::uint32_t off = freeBlocks_[c]; off != noBlock && steps <= pool_.size(); off = pool_[off], ++steps)
            {
                if (off + blockSize(c) > pool_.size())
                {
                    msg << "free block at " << off << " out of range\n";
                    break;
                }
                for (std::size_t i = off; i < off + blockSize(c); ++i)
                    if (owner[i]++)
                        msg << "free block at " << off << " overlaps another block\n";
            }
        }
        const std::string s = msg.str();
        if (why)
            *why = s;
        return s.empty();
    }
}  // namespace cablenav::planning
