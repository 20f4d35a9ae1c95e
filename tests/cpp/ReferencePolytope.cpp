// The Polytope of cablenav as it was before its storage was pooled (commit 94a5fdd), kept verbatim under another
// name as the reference of the differential test (test_polytope_differential) and of benchmarks/bench_polytope.
// Not part of the library; do not use it elsewhere.
#include "ReferencePolytope.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <Eigen/QR>

namespace cablenav::reference
{
    namespace
    {
        /// relative rank threshold for sets of unit normals
        constexpr double rankThreshold = 1e-9;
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
    }  // namespace

    ReferencePolytope::ReferencePolytope(unsigned int k, double halfWidth, double relativeTolerance) : k_(k)
    {
        if (k == 0 || k > 20)
            throw std::invalid_argument("Polytope: dimension must be in 1..20");
        if (!(halfWidth > 0.0) || !std::isfinite(halfWidth))
            throw std::invalid_argument("Polytope: halfWidth must be positive");
        if (!(relativeTolerance >= 0.0) || !std::isfinite(relativeTolerance))
            throw std::invalid_argument("Polytope: relativeTolerance must be >= 0");
        tol_ = relativeTolerance * halfWidth;
        a_ = Eigen::VectorXd::Zero(k);

        // box faces: halfspace 2i is s_i <= h (id -(2i+1)), 2i+1 is -s_i <= h (id -(2i+2))
        for (unsigned int i = 0; i < k; ++i)
        {
            for (int sign : {1, -1})
            {
                Eigen::VectorXd n = Eigen::VectorXd::Zero(k);
                n[i] = sign;
                normals_.push_back(n);
                offsets_.push_back(halfWidth);
                ids_.push_back(-static_cast<int>(normals_.size()));
            }
        }

        // corners: bit i of c set <=> s_i = +h; neighbours differ in one bit
        const std::size_t n = std::size_t(1) << k;
        vertices_.resize(n);
        alive_.reserve(n);
        for (std::size_t c = 0; c < n; ++c)
        {
            Vertex &v = vertices_[c];
            v.x.resize(k);
            for (unsigned int i = 0; i < k; ++i)
            {
                const bool up = (c >> i) & 1U;
                v.x[i] = up ? halfWidth : -halfWidth;
                v.tight.push_back(static_cast<int>(2 * i + (up ? 0 : 1)));
                v.nbrs.push_back(c ^ (std::size_t(1) << i));
            }
            for (int h : v.tight)
                v.tightIds.push_back(ids_[h]);
            std::sort(v.tightIds.begin(), v.tightIds.end());
            v.norm = v.x.norm();
            v.alive = true;
            v.alivePos = alive_.size();
            alive_.push_back(c);
            pushHeap(c);
        }
    }

    unsigned int ReferencePolytope::dimension() const
    {
        return k_;
    }

    double ReferencePolytope::tolerance() const
    {
        return tol_;
    }

    std::size_t ReferencePolytope::numVertices() const
    {
        return alive_.size();
    }

    bool ReferencePolytope::empty() const
    {
        return alive_.empty();
    }

    std::vector<std::size_t> ReferencePolytope::vertexIds() const
    {
        return alive_;
    }

    bool ReferencePolytope::isVertex(std::size_t id) const
    {
        return id < vertices_.size() && vertices_[id].alive;
    }

    const ReferencePolytope::Vertex &ReferencePolytope::live(std::size_t id) const
    {
        if (!isVertex(id))
            throw std::out_of_range("Polytope: not a live vertex id");
        return vertices_[id];
    }

    const Eigen::VectorXd &ReferencePolytope::vertex(std::size_t id) const
    {
        return live(id).x;
    }

    const std::vector<int> &ReferencePolytope::tightSet(std::size_t id) const
    {
        return live(id).tightIds;
    }

    const std::vector<int> &ReferencePolytope::tightHalfspaces(std::size_t id) const
    {
        return live(id).tight;
    }

    const std::vector<std::size_t> &ReferencePolytope::neighbours(std::size_t id) const
    {
        return live(id).nbrs;
    }

    bool ReferencePolytope::contains(const Eigen::Ref<const Eigen::VectorXd> &s, double tol) const
    {
        if (s.size() != static_cast<Eigen::Index>(k_))
            throw std::invalid_argument("ReferencePolytope::contains: wrong dimension");
        for (std::size_t i = 0; i < normals_.size(); ++i)
            if (normals_[i].dot(s) - offsets_[i] > tol)
                return false;
        return true;
    }

    std::size_t ReferencePolytope::numHalfspaces() const
    {
        return normals_.size();
    }

    const Eigen::VectorXd &ReferencePolytope::halfspaceNormal(std::size_t i) const
    {
        return normals_.at(i);
    }

    double ReferencePolytope::halfspaceOffset(std::size_t i) const
    {
        return offsets_.at(i);
    }

    int ReferencePolytope::halfspaceId(std::size_t i) const
    {
        return ids_.at(i);
    }

    std::size_t ReferencePolytope::lastClipWork() const
    {
        return work_;
    }

    void ReferencePolytope::markUsed(std::size_t id)
    {
        live(id);
        vertices_[id].used = true;
    }

    bool ReferencePolytope::isUsed(std::size_t id) const
    {
        return live(id).used;
    }

    bool ReferencePolytope::findOpenVertex(double r, std::size_t &id) const
    {
        while (!heap_.empty())
        {
            const HeapEntry top = heap_.front();
            const Vertex &v = vertices_[top.id];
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

    void ReferencePolytope::pushHeap(std::size_t v)
    {
        if (heap_.size() > 2 * alive_.size() + 64)
        {
            // drop stale entries (cut or used vertices) so the heap stays O(live vertices)
            heap_.clear();
            for (std::size_t u : alive_)
                if (!vertices_[u].used && u != v)
                    heap_.push_back({vertices_[u].norm, u, vertices_[u].generation});
            std::make_heap(heap_.begin(), heap_.end());
        }
        heap_.push_back({vertices_[v].norm, v, vertices_[v].generation});
        std::push_heap(heap_.begin(), heap_.end());
    }

    std::size_t ReferencePolytope::allocateVertex()
    {
        std::size_t v;
        if (!free_.empty())
        {
            v = free_.back();
            free_.pop_back();
        }
        else
        {
            v = vertices_.size();
            vertices_.emplace_back();
        }
        Vertex &vx = vertices_[v];
        vx.alive = true;
        vx.used = false;
        vx.tight.clear();
        vx.tightIds.clear();
        vx.nbrs.clear();
        vx.alivePos = alive_.size();
        alive_.push_back(v);
        return v;
    }

    void ReferencePolytope::freeVertex(std::size_t v)
    {
        Vertex &vx = vertices_[v];
        vx.alive = false;
        ++vx.generation;
        vx.tight.clear();
        vx.tightIds.clear();
        vx.nbrs.clear();
        const std::size_t last = alive_.back();
        alive_[vx.alivePos] = last;
        vertices_[last].alivePos = vx.alivePos;
        alive_.pop_back();
        free_.push_back(v);
    }

    void ReferencePolytope::clearVertices()
    {
        while (!alive_.empty())
            freeVertex(alive_.back());
        heap_.clear();
    }

    double ReferencePolytope::evaluate(std::size_t v)
    {
        Vertex &vx = vertices_[v];
        if (vx.stamp != stamp_)
        {
            vx.stamp = stamp_;
            vx.f = a_.dot(vx.x) - b_;
            ++work_;
        }
        return vx.f;
    }

    void ReferencePolytope::connect(std::size_t x, std::size_t y)
    {
        if (x == y)
            return;
        std::vector<std::size_t> &nx = vertices_[x].nbrs;
        if (std::find(nx.begin(), nx.end(), y) != nx.end())
            return;
        nx.push_back(y);
        vertices_[y].nbrs.push_back(x);
    }

    void ReferencePolytope::addTight(std::size_t v, int h)
    {
        Vertex &vx = vertices_[v];
        // h is the newest halfspace, so it has the largest index
        if (!vx.tight.empty() && vx.tight.back() == h)
            return;
        vx.tight.push_back(h);
        vx.tightIds.insert(std::upper_bound(vx.tightIds.begin(), vx.tightIds.end(), ids_[h]), ids_[h]);
    }

    int ReferencePolytope::rank(const std::vector<int> &halfspaces) const
    {
        if (halfspaces.empty())
            return 0;
        Eigen::MatrixXd m(static_cast<Eigen::Index>(halfspaces.size()), static_cast<Eigen::Index>(k_));
        for (std::size_t i = 0; i < halfspaces.size(); ++i)
            m.row(static_cast<Eigen::Index>(i)) = normals_[static_cast<std::size_t>(halfspaces[i])].transpose();
        Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(m);
        qr.setThreshold(rankThreshold);
        return static_cast<int>(qr.rank());
    }

    std::size_t ReferencePolytope::startVertex()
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

    bool ReferencePolytope::clip(const Eigen::Ref<const Eigen::VectorXd> &a, double b, int id)
    {
        if (a.size() != static_cast<Eigen::Index>(k_))
            throw std::invalid_argument("ReferencePolytope::clip: normal has the wrong dimension");
        if (!a.allFinite() || !std::isfinite(b))
            throw std::invalid_argument("ReferencePolytope::clip: non-finite halfspace");
        ++stamp_;
        work_ = 0;

        const double na = a.norm();
        if (na == 0.0)
        {
            // 0·s <= b: everything or nothing
            normals_.push_back(Eigen::VectorXd::Zero(k_));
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
        const int h = static_cast<int>(normals_.size());
        normals_.push_back(a_);
        offsets_.push_back(b_);
        ids_.push_back(id);
        if (alive_.empty())
            return false;

        // 1. greedy walk on the vertex graph increasing f = a·s - b until a vertex is outside, or a
        // vertex without a better neighbour (the maximum of f over P: on a polytope a vertex
        // without an improving edge is a global maximiser) shows that none is.
        std::size_t cur = startVertex();
        double fc = evaluate(cur);
        while (fc <= tol_)
        {
            std::size_t best = cur;
            double fb = fc;
            for (std::size_t nb : vertices_[cur].nbrs)
            {
                const double f = evaluate(nb);
                if (f > fb)
                {
                    fb = f;
                    best = nb;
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
                std::vector<std::size_t> &on = on_;
                on.assign(1, cur);
                vertices_[cur].mark = stamp_;
                for (std::size_t i = 0; i < on.size(); ++i)
                {
                    for (std::size_t nb : vertices_[on[i]].nbrs)
                    {
                        if (vertices_[nb].mark == stamp_)
                            continue;
                        if (evaluate(nb) >= -tol_)
                        {
                            vertices_[nb].mark = stamp_;
                            on.push_back(nb);
                        }
                    }
                }
                for (std::size_t v : on)
                    addTight(v, h);
            }
            return false;
        }

        // 2. the outside vertices are connected in the vertex graph (an upper level set of a linear
        // function on a polytope): breadth-first search from cur. Record the edges leaving the set
        // towards strictly inside vertices and the vertices on the plane adjacent to it.
        std::vector<std::size_t> &outside = outside_;
        outside.assign(1, cur);
        std::vector<std::size_t> &onPlane = onPlane_;  // on-plane vertices adjacent to an outside vertex first
        onPlane.clear();
        std::vector<std::pair<std::size_t, std::size_t>> &crossing = crossing_;  // (inside, outside)
        crossing.clear();
        vertices_[cur].mark = stamp_;
        for (std::size_t i = 0; i < outside.size(); ++i)
        {
            const std::size_t w = outside[i];
            for (std::size_t nb : vertices_[w].nbrs)
            {
                const double f = evaluate(nb);
                if (f >= -tol_)  // outside or on the plane
                {
                    if (vertices_[nb].mark != stamp_)
                    {
                        vertices_[nb].mark = stamp_;
                        (f > tol_ ? outside : onPlane).push_back(nb);
                    }
                }
                else
                    crossing.emplace_back(nb, w);
            }
        }

        if (onPlane.empty() && crossing.empty())
        {
            // the search saw the whole (connected) graph: everything is cut
            clearVertices();
            return true;
        }

        // 3. all vertices on the plane get the new constraint. Those not adjacent to an outside
        // vertex keep all their edges; they are reached from the others through edges in the plane.
        const std::size_t numAdjacentOnPlane = onPlane.size();
        for (std::size_t i = 0; i < onPlane.size(); ++i)
        {
            for (std::size_t nb : vertices_[onPlane[i]].nbrs)
            {
                if (vertices_[nb].mark == stamp_)
                    continue;
                const double f = evaluate(nb);
                if (f >= -tol_ && f <= tol_)
                {
                    vertices_[nb].mark = stamp_;
                    onPlane.push_back(nb);
                }
            }
        }
        for (std::size_t v : onPlane)
            addTight(v, h);

        // 4. a new vertex on every edge (strictly inside u, outside w); its tight set is the
        // constraints tight on the edge (shared by u and w) plus the new one.
        std::vector<std::size_t> &face = face_;
        face.clear();
        for (const auto &[u, w] : crossing)
        {
            const std::size_t nv = allocateVertex();  // may reallocate vertices_
            Vertex &U = vertices_[u];
            const Vertex &W = vertices_[w];
            Vertex &V = vertices_[nv];
            const double t = U.f / (U.f - W.f);
            V.x = U.x + t * (W.x - U.x);
            V.norm = V.x.norm();
            std::set_intersection(U.tight.begin(), U.tight.end(), W.tight.begin(), W.tight.end(),
                                  std::back_inserter(V.tight));
            V.tight.push_back(h);
            for (int hs : V.tight)
                V.tightIds.push_back(ids_[static_cast<std::size_t>(hs)]);
            std::sort(V.tightIds.begin(), V.tightIds.end());
            V.nbrs.push_back(u);
            V.stamp = stamp_;
            V.f = 0.0;
            V.mark = stamp_;
            *std::find(U.nbrs.begin(), U.nbrs.end(), w) = nv;
            ++work_;
            pushHeap(nv);
            face.push_back(nv);
        }

        // 5. drop the edges to outside vertices from the on-plane vertices, then delete those.
        for (std::size_t i = 0; i < numAdjacentOnPlane; ++i)
        {
            std::vector<std::size_t> &nbrs = vertices_[onPlane[i]].nbrs;
            nbrs.erase(std::remove_if(nbrs.begin(), nbrs.end(),
                                      [&](std::size_t nb)
                                      {
                                          const Vertex &x = vertices_[nb];
                                          return x.stamp == stamp_ && x.f > tol_;
                                      }),
                       nbrs.end());
            face.push_back(onPlane[i]);
        }
        for (std::size_t w : outside)
            freeVertex(w);

        // 6. edges of the new face
        linkNewFace(face, h);
        hint_ = face.front();
        return true;
    }

    void ReferencePolytope::linkNewFace(const std::vector<std::size_t> &faceVertices, int h)
    {
        // New edges lie in the plane of halfspace h and join two vertices of the new face whose
        // common tight constraints have rank k-1; such a set always contains h and a (k-2)-subset S
        // of the other common constraints with rank(S ∪ {h}) = k-1. Key every face vertex by each such
        // S: a key's constraints define a line, which holds at most two vertices (the ends of the
        // edge). Vertices with exactly k tight constraints (the usual case) have k-1 keys and need
        // no rank test. Only the vertices adjacent to the cut take part: the other on-plane vertices
        // keep their edges, which all lie in old faces. The keys are stored flat and sorted (no hash
        // map of vectors: nothing is allocated once the workspaces have grown).
        if (k_ < 2)
            return;
        const std::size_t r = k_ - 2;
        keyBuf_.clear();
        keyOwner_.clear();
        heavy_.clear();
        key_.resize(r);
        auto addKey = [&](std::size_t x) {
            keyBuf_.insert(keyBuf_.end(), key_.begin(), key_.end());
            keyOwner_.push_back(x);
        };
        for (std::size_t x : faceVertices)
        {
            const std::vector<int> &tight = vertices_[x].tight;
            const std::size_t m = tight.size() - 1;  // tight.back() == h
            if (m < r)
                continue;
            if (m == k_ - 1)
            {
                for (std::size_t drop = 0; drop < m; ++drop)
                {
                    std::size_t j = 0;
                    for (std::size_t i = 0; i < m; ++i)
                        if (i != drop)
                            key_[j++] = tight[i];
                    addKey(x);
                }
                continue;
            }
            if (binomialCapped(m, r, maxSubsets) > maxSubsets)
            {
                heavy_.push_back(x);
                continue;
            }
            comb_.resize(r);
            for (std::size_t i = 0; i < r; ++i)
                comb_[i] = i;
            while (true)
            {
                test_.clear();
                for (std::size_t i = 0; i < r; ++i)
                {
                    key_[i] = tight[comb_[i]];
                    test_.push_back(key_[i]);
                }
                test_.push_back(h);
                if (rank(test_) == static_cast<int>(k_) - 1)
                    addKey(x);
                // next combination
                std::size_t i = r;
                while (i > 0 && comb_[i - 1] == m - r + i - 1)
                    --i;
                if (i == 0)
                    break;
                ++comb_[i - 1];
                for (std::size_t j = i; j < r; ++j)
                    comb_[j] = comb_[j - 1] + 1;
            }
        }

        // group equal keys: sort the key indices lexicographically
        const std::size_t numKeys = keyOwner_.size();
        keyOrder_.resize(numKeys);
        for (std::size_t i = 0; i < numKeys; ++i)
            keyOrder_[i] = i;
        const int *kb = keyBuf_.data();
        auto keyLess = [kb, r](std::size_t p, std::size_t q) {
            return std::lexicographical_compare(kb + p * r, kb + p * r + r, kb + q * r, kb + q * r + r);
        };
        std::sort(keyOrder_.begin(), keyOrder_.end(), keyLess);
        for (std::size_t lo = 0; lo < numKeys;)
        {
            std::size_t hi = lo + 1;
            while (hi < numKeys && !keyLess(keyOrder_[lo], keyOrder_[hi]))
                ++hi;
            if (hi - lo >= 2)
            {
                group_.clear();
                for (std::size_t i = lo; i < hi; ++i)
                    group_.push_back(keyOwner_[keyOrder_[i]]);
                std::sort(group_.begin(), group_.end());
                group_.erase(std::unique(group_.begin(), group_.end()), group_.end());
                std::vector<std::size_t> &vs = group_;
                if (vs.size() == 2)
                    connect(vs[0], vs[1]);
                else if (vs.size() > 2)
                {
                    // cannot happen with exact tight sets (a line holds at most two vertices of a
                    // polytope); with near-duplicate vertices chain them along the line instead
                    const Eigen::VectorXd &p0 = vertices_[vs[0]].x;
                    std::size_t far = vs[1];
                    for (std::size_t v : vs)
                        if ((vertices_[v].x - p0).squaredNorm() > (vertices_[far].x - p0).squaredNorm())
                            far = v;
                    const Eigen::VectorXd dir = vertices_[far].x - p0;
                    std::sort(vs.begin(), vs.end(), [&](std::size_t p, std::size_t q)
                              { return dir.dot(vertices_[p].x) < dir.dot(vertices_[q].x); });
                    for (std::size_t i = 0; i + 1 < vs.size(); ++i)
                        connect(vs[i], vs[i + 1]);
                }
            }
            lo = hi;
        }

        for (std::size_t x : heavy_)
        {
            for (std::size_t y : faceVertices)
            {
                if (y == x)
                    continue;
                common_.clear();
                const std::vector<int> &tx = vertices_[x].tight;
                const std::vector<int> &ty = vertices_[y].tight;
                std::set_intersection(tx.begin(), tx.end(), ty.begin(), ty.end(), std::back_inserter(common_));
                if (common_.size() + 1 >= k_ && rank(common_) == static_cast<int>(k_) - 1)
                    connect(x, y);
            }
        }
    }

    bool ReferencePolytope::checkInvariants(std::string *why, bool strict) const
    {
        std::ostringstream msg;
        const double slack = 100.0 * tol_ + 1e-12;
        std::size_t numAlive = 0;
        for (std::size_t v = 0; v < vertices_.size(); ++v)
        {
            const Vertex &vx = vertices_[v];
            if (!vx.alive)
                continue;
            ++numAlive;
            if (vx.alivePos >= alive_.size() || alive_[vx.alivePos] != v)
                msg << "vertex " << v << ": bad alive list position\n";
            for (std::size_t i = 0; i < normals_.size(); ++i)
            {
                const double f = normals_[i].dot(vx.x) - offsets_[i];
                const bool isTight = std::binary_search(vx.tight.begin(), vx.tight.end(), static_cast<int>(i));
                if (f > slack)
                    msg << "vertex " << v << " violates halfspace " << i << " by " << f << "\n";
                if (isTight && std::abs(f) > slack)
                    msg << "vertex " << v << ": halfspace " << i << " in tight set but off by " << f << "\n";
            }
            if (!std::is_sorted(vx.tight.begin(), vx.tight.end()) ||
                std::adjacent_find(vx.tight.begin(), vx.tight.end()) != vx.tight.end())
                msg << "vertex " << v << ": tight set not sorted/unique\n";
            if (!std::is_sorted(vx.tightIds.begin(), vx.tightIds.end()) || vx.tightIds.size() != vx.tight.size())
                msg << "vertex " << v << ": tight id list inconsistent\n";
            if (rank(vx.tight) != static_cast<int>(k_))
                msg << "vertex " << v << ": tight set has rank " << rank(vx.tight) << "\n";
            for (std::size_t nb : vx.nbrs)
            {
                if (nb >= vertices_.size() || !vertices_[nb].alive)
                {
                    msg << "vertex " << v << ": dead neighbour " << nb << "\n";
                    continue;
                }
                const std::vector<std::size_t> &back = vertices_[nb].nbrs;
                if (std::count(back.begin(), back.end(), v) != 1)
                    msg << "edge " << v << "-" << nb << " not symmetric\n";
                if (std::count(vx.nbrs.begin(), vx.nbrs.end(), nb) != 1 || nb == v)
                    msg << "vertex " << v << ": repeated/self neighbour " << nb << "\n";
                std::vector<int> common;
                std::set_intersection(vx.tight.begin(), vx.tight.end(), vertices_[nb].tight.begin(),
                                      vertices_[nb].tight.end(), std::back_inserter(common));
                const int rc = rank(common);
                if (rc < static_cast<int>(k_) - 1 || (strict && rc != static_cast<int>(k_) - 1))
                    msg << "edge " << v << "-" << nb << ": common tight set has rank " << rc << "\n";
            }
        }
        if (numAlive != alive_.size())
            msg << "alive count mismatch\n";
        const std::string s = msg.str();
        if (why)
            *why = s;
        return s.empty();
    }
}  // namespace cablenav::reference
