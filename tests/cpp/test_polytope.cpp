#include "PolytopeTestUtil.h"
#include "cablenav/planning/Polytope.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <Eigen/LU>

using cablenav::planning::Polytope;

using cablenav::test::randomUnit;
using cablenav::test::nextCombination;

namespace
{
    constexpr double pointTol = 1e-7;  // point-set comparison
    constexpr double tightTol = 1e-8;  // geometric tightness in the brute force

    struct Halfspace
    {
        Eigen::VectorXd a;  // unit normal
        double b;
        int id;
    };

    /// a polytope together with the test's own list of its halfspaces
    struct Tracked
    {
        Polytope poly;
        std::vector<Halfspace> hs;

        Tracked(unsigned int k, double h) : poly(k, h)
        {
            for (unsigned int i = 0; i < k; ++i)
            {
                for (int sign : {1, -1})
                {
                    Eigen::VectorXd a = Eigen::VectorXd::Zero(k);
                    a[i] = sign;
                    hs.push_back({a, h, -static_cast<int>(hs.size()) - 1});
                }
            }
        }

        bool clip(const Eigen::VectorXd &a, double b, int id)
        {
            const double n = a.norm();
            if (n == 0.0)
                hs.push_back({a, b, id});  // 0·s <= b
            else
                hs.push_back({a / n, b / n, id});
            return poly.clip(a, b, id);
        }
    };

    unsigned int dim(const Tracked &t)
    {
        return t.poly.dimension();
    }

    int numericalRank(const std::vector<Eigen::VectorXd> &rows, unsigned int k)
    {
        if (rows.empty())
            return 0;
        Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(k));
        for (std::size_t i = 0; i < rows.size(); ++i)
            m.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
        Eigen::FullPivLU<Eigen::MatrixXd> lu(m);
        lu.setThreshold(1e-8);
        return static_cast<int>(lu.rank());
    }

    /// indices of the halfspaces tight at x (geometrically)
    std::vector<std::size_t> geometricTight(const std::vector<Halfspace> &hs, const Eigen::VectorXd &x)
    {
        std::vector<std::size_t> t;
        for (std::size_t i = 0; i < hs.size(); ++i)
            if (std::abs(hs[i].a.dot(x) - hs[i].b) <= tightTol)
                t.push_back(i);
        return t;
    }

    bool feasible(const std::vector<Halfspace> &hs, const Eigen::VectorXd &x, double tol)
    {
        for (const Halfspace &h : hs)
            if (h.a.dot(x) - h.b > tol)
                return false;
        return true;
    }

    /// solves the k x k system m x = rhs (row-major, overwritten) by Gaussian elimination with
    /// partial pivoting; false if a pivot is below 1e-10 (rows are unit normals)
    bool solveSmall(std::vector<double> &m, std::vector<double> &rhs, unsigned int k, std::vector<double> &x)
    {
        for (unsigned int c = 0; c < k; ++c)
        {
            unsigned int piv = c;
            for (unsigned int r = c + 1; r < k; ++r)
                if (std::abs(m[r * k + c]) > std::abs(m[piv * k + c]))
                    piv = r;
            if (std::abs(m[piv * k + c]) < 1e-10)
                return false;
            if (piv != c)
            {
                for (unsigned int j = 0; j < k; ++j)
                    std::swap(m[c * k + j], m[piv * k + j]);
                std::swap(rhs[c], rhs[piv]);
            }
            for (unsigned int r = c + 1; r < k; ++r)
            {
                const double f = m[r * k + c] / m[c * k + c];
                for (unsigned int j = c; j < k; ++j)
                    m[r * k + j] -= f * m[c * k + j];
                rhs[r] -= f * rhs[c];
            }
        }
        x.assign(k, 0.0);
        for (unsigned int c = k; c-- > 0;)
        {
            double v = rhs[c];
            for (unsigned int j = c + 1; j < k; ++j)
                v -= m[c * k + j] * x[j];
            x[c] = v / m[c * k + c];
        }
        return true;
    }

    /// every k-subset of the halfspaces: solve, keep feasible points, deduplicate
    std::vector<Eigen::VectorXd> bruteForceVertices(const std::vector<Halfspace> &hs, unsigned int k)
    {
        std::vector<Eigen::VectorXd> out;
        const std::size_t n = hs.size();
        if (n < k)
            return out;
        // plain arrays: this is the hot loop of the tests, also in unoptimised builds
        std::vector<double> A(n * k), B(n);
        for (std::size_t i = 0; i < n; ++i)
        {
            for (unsigned int j = 0; j < k; ++j)
                A[i * k + j] = hs[i].a[j];
            B[i] = hs[i].b;
        }
        std::vector<std::size_t> c(k);
        for (std::size_t i = 0; i < k; ++i)
            c[i] = i;
        std::vector<double> m(k * k), rhs(k), x(k);
        while (true)
        {
            for (std::size_t i = 0; i < k; ++i)
            {
                for (unsigned int j = 0; j < k; ++j)
                    m[i * k + j] = A[c[i] * k + j];
                rhs[i] = B[c[i]];
            }
            if (solveSmall(m, rhs, k, x))
            {
                bool ok = true;
                for (std::size_t i = 0; i < n && ok; ++i)
                {
                    double f = -B[i];
                    for (unsigned int j = 0; j < k; ++j)
                        f += A[i * k + j] * x[j];
                    ok = f <= tightTol;
                }
                if (ok)
                {
                    const Eigen::VectorXd p = Eigen::Map<const Eigen::VectorXd>(x.data(), k);
                    bool dup = false;
                    for (const Eigen::VectorXd &y : out)
                        if ((y - p).norm() < pointTol)
                        {
                            dup = true;
                            break;
                        }
                    if (!dup)
                        out.push_back(p);
                }
            }
            if (!nextCombination(c, n))
                break;
        }
        return out;
    }

    std::vector<int> idsOf(const std::vector<Halfspace> &hs, const std::vector<std::size_t> &idx)
    {
        std::vector<int> ids;
        for (std::size_t i : idx)
            ids.push_back(hs[i].id);
        std::sort(ids.begin(), ids.end());
        return ids;
    }

    /// checks one reported edge: common tight constraints of rank k-1, midpoint on the boundary
    void expectValidEdge(const Tracked &t, std::size_t u, std::size_t v)
    {
        const unsigned int k = dim(t);
        const Eigen::VectorXd mid = 0.5 * (t.poly.vertex(u) + t.poly.vertex(v));
        EXPECT_TRUE(feasible(t.hs, mid, tightTol)) << "edge midpoint outside";
        std::vector<Eigen::VectorXd> rows;
        for (std::size_t i : geometricTight(t.hs, mid))
            rows.push_back(t.hs[i].a);
        EXPECT_EQ(numericalRank(rows, k), static_cast<int>(k) - 1) << "edge " << u << "-" << v;
    }

    /// Full comparison against brute force: vertex set, tight sets, adjacency (both directions).
    void expectMatchesBruteForce(const Tracked &t, const std::string &where)
    {
        SCOPED_TRACE(where);
        const unsigned int k = dim(t);
        std::string why;
        EXPECT_TRUE(t.poly.checkInvariants(&why)) << why;

        const std::vector<Eigen::VectorXd> brute = bruteForceVertices(t.hs, k);
        const std::vector<std::size_t> ids = t.poly.vertexIds();
        ASSERT_EQ(ids.size(), t.poly.numVertices());
        EXPECT_EQ(ids.size(), brute.size()) << "vertex count differs from brute force";
        EXPECT_EQ(t.poly.empty(), brute.empty());

        // reported vertices are distinct and each is a brute-force vertex, and vice versa
        for (std::size_t i = 0; i < ids.size(); ++i)
            for (std::size_t j = i + 1; j < ids.size(); ++j)
                EXPECT_GT((t.poly.vertex(ids[i]) - t.poly.vertex(ids[j])).norm(), pointTol) << "duplicate vertex";
        for (const Eigen::VectorXd &x : brute)
        {
            bool found = false;
            for (std::size_t v : ids)
                found = found || (t.poly.vertex(v) - x).norm() < pointTol;
            EXPECT_TRUE(found) << "missing vertex " << x.transpose();
        }
        for (std::size_t v : ids)
        {
            bool found = false;
            for (const Eigen::VectorXd &x : brute)
                found = found || (t.poly.vertex(v) - x).norm() < pointTol;
            EXPECT_TRUE(found) << "spurious vertex " << t.poly.vertex(v).transpose();
        }

        // tight sets are the geometric ones
        std::map<std::size_t, std::vector<std::size_t>> tight;
        for (std::size_t v : ids)
        {
            tight[v] = geometricTight(t.hs, t.poly.vertex(v));
            EXPECT_EQ(t.poly.tightSet(v), idsOf(t.hs, tight[v])) << "tight set of vertex " << v;
            EXPECT_EQ(t.poly.tightHalfspaces(v).size(), tight[v].size());
        }

        // adjacency: u ~ v iff the constraints tight at both have rank k-1
        for (std::size_t i = 0; i < ids.size(); ++i)
        {
            for (std::size_t j = i + 1; j < ids.size(); ++j)
            {
                const std::size_t u = ids[i], v = ids[j];
                std::vector<std::size_t> common;
                std::set_intersection(tight[u].begin(), tight[u].end(), tight[v].begin(), tight[v].end(),
                                      std::back_inserter(common));
                bool expected = false;
                if (common.size() + 1 >= k)
                {
                    std::vector<Eigen::VectorXd> rows;
                    for (std::size_t c : common)
                        rows.push_back(t.hs[c].a);
                    expected = numericalRank(rows, k) == static_cast<int>(k) - 1;
                }
                const std::vector<std::size_t> &nu = t.poly.neighbours(u);
                const bool reported = std::find(nu.begin(), nu.end(), v) != nu.end();
                EXPECT_EQ(reported, expected) << "adjacency of " << u << " and " << v;
                if (reported)
                    expectValidEdge(t, u, v);
            }
        }
    }

    /// Check for large simple polytopes, without vertex enumeration: every vertex is feasible with
    /// exactly k tight constraints (its reported tight set), tight sets are unique, every vertex has
    /// k valid edges. In a simple polytope the vertex graph is k-regular and connected, so a set of
    /// true vertices closed under its k edges is all vertices.
    void expectSimpleAndClosed(const Tracked &t)
    {
        const unsigned int k = dim(t);
        std::string why;
        EXPECT_TRUE(t.poly.checkInvariants(&why)) << why;
        std::set<std::vector<int>> seen;
        for (std::size_t v : t.poly.vertexIds())
        {
            const Eigen::VectorXd &x = t.poly.vertex(v);
            ASSERT_TRUE(feasible(t.hs, x, tightTol));
            const std::vector<std::size_t> g = geometricTight(t.hs, x);
            ASSERT_EQ(g.size(), k) << "instance is not simple";
            ASSERT_EQ(t.poly.tightSet(v), idsOf(t.hs, g));
            EXPECT_TRUE(seen.insert(t.poly.tightSet(v)).second) << "duplicate vertex";
            ASSERT_EQ(t.poly.neighbours(v).size(), k);
            for (std::size_t w : t.poly.neighbours(v))
            {
                std::vector<int> common;
                const std::vector<int> &a = t.poly.tightSet(v), &b = t.poly.tightSet(w);
                std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(common));
                EXPECT_EQ(common.size(), k - 1);
            }
        }
    }

    /// plane with random normal tangent to the sphere of radius in [lo, hi] (origin stays inside)
    void clipTangent(Tracked &t, std::mt19937 &rng, double lo, double hi, int id)
    {
        std::uniform_real_distribution<double> u(lo, hi);
        const Eigen::VectorXd a = randomUnit(rng, dim(t));
        t.clip(a, u(rng), id);
    }

    /// plane through `through` random live vertices (1..k-1) with otherwise random normal,
    /// oriented so that the origin is inside
    void clipThroughVertices(Tracked &t, std::mt19937 &rng, unsigned int through, int id)
    {
        const unsigned int k = dim(t);
        const std::vector<std::size_t> ids = t.poly.vertexIds();
        std::uniform_int_distribution<std::size_t> pick(0, ids.size() - 1);
        std::vector<Eigen::VectorXd> pts;
        for (unsigned int i = 0; i < through; ++i)
            pts.push_back(t.poly.vertex(ids[pick(rng)]));
        Eigen::VectorXd a = randomUnit(rng, k);
        // make a orthogonal to pts[i] - pts[0] (Gram-Schmidt)
        std::vector<Eigen::VectorXd> basis;
        for (std::size_t i = 1; i < pts.size(); ++i)
        {
            Eigen::VectorXd d = pts[i] - pts[0];
            for (const Eigen::VectorXd &q : basis)
                d -= d.dot(q) * q;
            if (d.norm() > 1e-9)
                basis.push_back(d.normalized());
        }
        for (const Eigen::VectorXd &q : basis)
            a -= a.dot(q) * q;
        a.normalize();
        double b = a.dot(pts[0]);
        if (b < 0)
        {
            a = -a;
            b = -b;
        }
        t.clip(a, b, id);
    }
}  // namespace

TEST(Polytope, BoxCornersFaceIdsAndNeighbours)
{
    for (unsigned int k : {1u, 2u, 3u, 6u})
    {
        const double h = 1.1;
        Polytope p(k, h);
        EXPECT_EQ(p.dimension(), k);
        EXPECT_EQ(p.numVertices(), std::size_t(1) << k);
        EXPECT_EQ(p.numHalfspaces(), 2 * k);
        EXPECT_FALSE(p.empty());
        for (std::size_t v : p.vertexIds())
        {
            const Eigen::VectorXd &x = p.vertex(v);
            std::vector<int> expected;
            for (unsigned int i = 0; i < k; ++i)
            {
                ASSERT_DOUBLE_EQ(std::abs(x[i]), h);
                expected.push_back(x[i] > 0 ? -static_cast<int>(2 * i + 1) : -static_cast<int>(2 * i + 2));
            }
            std::sort(expected.begin(), expected.end());
            EXPECT_EQ(p.tightSet(v), expected);
            ASSERT_EQ(p.neighbours(v).size(), k);
            for (std::size_t w : p.neighbours(v))
                EXPECT_DOUBLE_EQ((p.vertex(w) - x).norm(), 2 * h);  // differ in one coordinate
        }
        for (std::size_t i = 0; i < 2 * k; ++i)
        {
            EXPECT_EQ(p.halfspaceId(i), -static_cast<int>(i) - 1);
            EXPECT_DOUBLE_EQ(p.halfspaceNormal(i)[i / 2], i % 2 == 0 ? 1.0 : -1.0);
            EXPECT_DOUBLE_EQ(p.halfspaceOffset(i), h);
        }
        std::string why;
        EXPECT_TRUE(p.checkInvariants(&why)) << why;
    }
}

TEST(Polytope, RandomClipsMatchBruteForce2D)
{
    std::mt19937 rng(12345);
    for (int trial = 0; trial < 5; ++trial)
    {
        Tracked t(2, 1.1);
        for (int c = 0; c < 40; ++c)
        {
            if (c % 4 == 3)
                clipTangent(t, rng, 0.2, 0.6, c);
            else
                clipTangent(t, rng, 0.6, 1.0, c);
            expectMatchesBruteForce(t, "2D trial " + std::to_string(trial) + " clip " + std::to_string(c));
            ASSERT_FALSE(testing::Test::HasFailure());
        }
    }
}

TEST(Polytope, RandomClipsMatchBruteForce3D)
{
    std::mt19937 rng(777);
    for (int trial = 0; trial < 3; ++trial)
    {
        Tracked t(3, 1.1);
        for (int c = 0; c < 30; ++c)
        {
            if (c % 5 == 4)
                clipTangent(t, rng, 0.3, 0.6, c);
            else
                clipTangent(t, rng, 0.6, 1.0, c);
            expectMatchesBruteForce(t, "3D trial " + std::to_string(trial) + " clip " + std::to_string(c));
            ASSERT_FALSE(testing::Test::HasFailure());
        }
    }
}

TEST(Polytope, RandomClipsMatchBruteForce6D)
{
    std::mt19937 rng(2024);
    Tracked t(6, 1.1);
    for (int c = 0; c < 18; ++c)
    {
        if (c % 5 == 4)
            clipTangent(t, rng, 0.5, 0.7, c);
        else
            clipTangent(t, rng, 0.7, 1.0, c);
        if (c == 3 || c == 7 || c == 12 || c == 17)
        {
            expectMatchesBruteForce(t, "6D clip " + std::to_string(c));
            ASSERT_FALSE(testing::Test::HasFailure());
            std::cout << "[          ] 6D after " << c + 1 << " clips: " << t.poly.numVertices() << " vertices\n";
        }
        else
            expectSimpleAndClosed(t);
    }
}

TEST(Polytope, PlanesThroughExistingVerticesMatchBruteForce)
{
    // degenerate: planes through 1..k-1 existing vertices (vertices on the plane, more than k tight
    // constraints, whole edges/faces in the plane), mixed with ordinary clips
    for (unsigned int k : {2u, 3u, 6u})
    {
        std::mt19937 rng(99 + k);
        Tracked t(k, 1.1);
        const int n = k == 6 ? 12 : 30;
        for (int c = 0; c < n; ++c)
        {
            if (c % 3 == 0)
                clipTangent(t, rng, 0.7, 1.0, c);
            else
                clipThroughVertices(t, rng, 1 + static_cast<unsigned int>(c) % (k - 1 + (k == 2)), c);
            if (k < 6 || c % 4 == 3 || c == n - 1)
            {
                expectMatchesBruteForce(t, "k=" + std::to_string(k) + " clip " + std::to_string(c));
                ASSERT_FALSE(testing::Test::HasFailure());
            }
            else
            {
                std::string why;
                EXPECT_TRUE(t.poly.checkInvariants(&why)) << why;
            }
        }
    }
}

TEST(Polytope, PlaneThroughThreeCorners)
{
    // 3-D: the plane x + y - z = h passes through three corners and cuts off (h, h, -h) exactly:
    // no new vertex, three degenerate vertices with 4 tight constraints, new triangular face
    const double h = 1.0;
    Tracked t(3, h);
    EXPECT_TRUE(t.clip(Eigen::Vector3d(1, 1, -1), h, 0));
    EXPECT_EQ(t.poly.numVertices(), 7u);
    expectMatchesBruteForce(t, "through three corners");
    int degenerate = 0;
    for (std::size_t v : t.poly.vertexIds())
        degenerate += t.poly.tightSet(v).size() == 4;
    EXPECT_EQ(degenerate, 3);
    // clip again near the degenerate vertices
    EXPECT_TRUE(t.clip(Eigen::Vector3d(1, 0.2, -0.1), 0.8, 1));
    expectMatchesBruteForce(t, "after second clip");
    EXPECT_TRUE(t.clip(Eigen::Vector3d(0.1, 1, -1), 1.3, 2));
    expectMatchesBruteForce(t, "after third clip");
}

TEST(Polytope, PlaneTouchingOneVertexCutsNothing)
{
    const double h = 1.0;
    Tracked t(3, h);
    EXPECT_FALSE(t.clip(Eigen::Vector3d(1, 1, 1), 3 * h, 5));  // touches (h, h, h) only
    EXPECT_EQ(t.poly.numVertices(), 8u);
    expectMatchesBruteForce(t, "touching a corner");
    int withFive = 0;
    for (std::size_t v : t.poly.vertexIds())
    {
        const std::vector<int> &ts = t.poly.tightSet(v);
        if (std::find(ts.begin(), ts.end(), 5) != ts.end())
        {
            ++withFive;
            EXPECT_TRUE(t.poly.vertex(v).isApprox(Eigen::Vector3d(h, h, h)));
        }
    }
    EXPECT_EQ(withFive, 1);
    // now cut through that degenerate corner
    EXPECT_TRUE(t.clip(Eigen::Vector3d(1, 1, -0.5), 1.5 * h, 6));
    expectMatchesBruteForce(t, "cut through the touched corner");
}

TEST(Polytope, PlaneContainingFace)
{
    for (unsigned int k : {2u, 3u, 6u})
    {
        SCOPED_TRACE(k);
        const double h = 1.0;
        Tracked t(k, h);
        Eigen::VectorXd e0 = Eigen::VectorXd::Zero(k);
        e0[0] = 1;
        // the face s_0 = h lies in the plane: nothing is cut, its vertices get the id
        EXPECT_FALSE(t.clip(e0, h, 10));
        EXPECT_EQ(t.poly.numVertices(), std::size_t(1) << k);
        expectMatchesBruteForce(t, "face in plane");
        // a clip through that face
        Eigen::VectorXd a = Eigen::VectorXd::Ones(k);
        EXPECT_TRUE(t.clip(a, 0.5 * static_cast<double>(k) * h, 11));
        expectMatchesBruteForce(t, "clip through the doubled face");
        // keeping only the face s_0 = h (opposite orientation): a lower-dimensional polytope
        EXPECT_TRUE(t.clip(-e0, -h, 12));
        expectMatchesBruteForce(t, "only the face is left");
        for (std::size_t v : t.poly.vertexIds())
            EXPECT_NEAR(t.poly.vertex(v)[0], h, 1e-12);
        if (k >= 3)
        {
            Eigen::VectorXd c = Eigen::VectorXd::Zero(k);
            c[1] = 1;
            c[2] = -1;
            EXPECT_TRUE(t.clip(c, 0.5, 13));
            expectMatchesBruteForce(t, "clip of the lower-dimensional polytope");
        }
    }
}

TEST(Polytope, SamePlaneTwice)
{
    for (unsigned int k : {2u, 3u, 6u})
    {
        SCOPED_TRACE(k);
        std::mt19937 rng(5 + k);
        Tracked t(k, 1.1);
        for (int c = 0; c < (k == 6 ? 6 : 10); ++c)
        {
            const Eigen::VectorXd a = randomUnit(rng, k);
            const double b = 0.8;
            EXPECT_TRUE(t.clip(a, b, 2 * c));
            EXPECT_FALSE(t.clip(2.0 * a, 2.0 * b, 2 * c + 1));  // same plane, scaled, new id
            if (k < 6 || c == 5)
                expectMatchesBruteForce(t, "same plane twice " + std::to_string(c));
        }
        // vertices on a doubled plane list both ids
        bool sawBoth = false;
        for (std::size_t v : t.poly.vertexIds())
        {
            const std::vector<int> &ts = t.poly.tightSet(v);
            for (int c = 0; c < 6; ++c)
                sawBoth = sawBoth || (std::count(ts.begin(), ts.end(), 2 * c) == 1 &&
                                      std::count(ts.begin(), ts.end(), 2 * c + 1) == 1);
        }
        EXPECT_TRUE(sawBoth);
    }
}

TEST(Polytope, RepeatedIdForShrunkBox)
{
    // the chart radius shrinks: box faces clipped again with their old ids
    std::mt19937 rng(31);
    Tracked t(3, 1.1);
    for (int c = 0; c < 8; ++c)
        clipTangent(t, rng, 0.7, 1.0, c);
    for (unsigned int i = 0; i < 3; ++i)
    {
        Eigen::VectorXd e = Eigen::VectorXd::Zero(3);
        e[i] = 1;
        t.clip(e, 0.77, -static_cast<int>(2 * i + 1));
        t.clip(-e, 0.77, -static_cast<int>(2 * i + 2));
    }
    expectMatchesBruteForce(t, "shrunk box");
}

TEST(Polytope, ClipThatCutsNothing)
{
    for (unsigned int k : {2u, 3u, 6u})
    {
        Tracked t(k, 1.0);
        std::mt19937 rng(8);
        for (int c = 0; c < 5; ++c)
            clipTangent(t, rng, 0.8, 0.9, c);
        const std::size_t before = t.poly.numVertices();
        const std::vector<std::size_t> ids = t.poly.vertexIds();
        Eigen::VectorXd a = randomUnit(rng, k);
        EXPECT_FALSE(t.clip(a, 5.0, 100));
        EXPECT_EQ(t.poly.numVertices(), before);
        EXPECT_EQ(t.poly.vertexIds(), ids);
        EXPECT_FALSE(t.clip(Eigen::VectorXd::Zero(k), 1.0, 101));  // 0·s <= 1
        EXPECT_EQ(t.poly.numVertices(), before);
        if (k < 6)
            expectMatchesBruteForce(t, "cut nothing");
    }
}

TEST(Polytope, ClipThatCutsEverything)
{
    for (unsigned int k : {1u, 2u, 3u, 6u})
    {
        SCOPED_TRACE(k);
        Polytope p(k, 1.0);
        Eigen::VectorXd e0 = Eigen::VectorXd::Zero(k);
        e0[0] = 1;
        EXPECT_TRUE(p.clip(Eigen::VectorXd::Ones(k), 0.3, 0));
        EXPECT_TRUE(p.clip(e0, -2.0, 1));
        EXPECT_TRUE(p.empty());
        EXPECT_EQ(p.numVertices(), 0u);
        EXPECT_TRUE(p.vertexIds().empty());
        EXPECT_FALSE(p.clip(-e0, 0.5, 2));  // nothing left to cut
        std::size_t id;
        EXPECT_FALSE(p.findOpenVertex(0.0, id));
        EXPECT_FALSE(p.contains(Eigen::VectorXd::Zero(k)));
        std::string why;
        EXPECT_TRUE(p.checkInvariants(&why)) << why;

        Polytope q(k, 1.0);
        EXPECT_TRUE(q.clip(Eigen::VectorXd::Zero(k), -1.0, 0));  // 0·s <= -1
        EXPECT_TRUE(q.empty());
    }
}

TEST(Polytope, ClipLeavingSingleVertex)
{
    for (unsigned int k : {2u, 3u, 6u})
    {
        Tracked t(k, 1.0);
        // -sum(s) <= -k keeps only the corner (1, ..., 1)
        EXPECT_TRUE(t.clip(-Eigen::VectorXd::Ones(k), -static_cast<double>(k), 0));
        ASSERT_EQ(t.poly.numVertices(), 1u);
        const std::size_t v = t.poly.vertexIds().front();
        EXPECT_TRUE(t.poly.vertex(v).isApprox(Eigen::VectorXd::Ones(k)));
        EXPECT_TRUE(t.poly.neighbours(v).empty());
        EXPECT_EQ(t.poly.tightSet(v).size(), k + 1);
        expectMatchesBruteForce(t, "single vertex");
    }
}

TEST(Polytope, SixDimensionalSlabThroughHalfTheCorners)
{
    // massive degeneracy: s_0 + s_1 <= 0 passes through 32 of the 64 corners
    Tracked t(6, 1.0);
    Eigen::VectorXd a = Eigen::VectorXd::Zero(6);
    a[0] = a[1] = 1;
    EXPECT_TRUE(t.clip(a, 0.0, 0));
    EXPECT_EQ(t.poly.numVertices(), 48u);  // prism: triangle x 4-cube = 3 * 16
    expectMatchesBruteForce(t, "slab");
    std::mt19937 rng(3);
    for (int c = 1; c < 6; ++c)
        clipTangent(t, rng, 0.5, 0.9, c);
    expectMatchesBruteForce(t, "slab then random");
}

TEST(Polytope, ManyPlanesThroughOnePoint)
{
    // an apex with many tight constraints (up to 16 in 6-D), then ordinary clips around it
    for (unsigned int k : {3u, 6u})
    {
        SCOPED_TRACE(k);
        std::mt19937 rng(11 * k);
        Tracked t(k, 1.0);
        const Eigen::VectorXd p = Eigen::VectorXd::Ones(k);  // a corner
        const int n = k == 6 ? 10 : 12;
        for (int c = 0; c < n; ++c)
        {
            Eigen::VectorXd a = randomUnit(rng, k);
            if (a.dot(p) < 0)
                a = -a;
            a = (a + 0.5 * p.normalized()).normalized();  // keep a sizeable cell
            t.clip(a, a.dot(p), c);
            if (k == 3 || c == n - 1)
                expectMatchesBruteForce(t, "apex, plane " + std::to_string(c));
        }
        std::size_t maxTight = 0;
        for (std::size_t v : t.poly.vertexIds())
            maxTight = std::max(maxTight, t.poly.tightSet(v).size());
        EXPECT_EQ(maxTight, k + static_cast<unsigned int>(n));
        for (int c = 0; c < 4; ++c)
            clipTangent(t, rng, 0.3, 0.9, 100 + c);
        expectMatchesBruteForce(t, "apex then random");
    }
}

TEST(Polytope, NearDegeneratePlanesStayConsistent)
{
    // planes passing within +-2 eps of existing vertices (not through them), keeping the ball of
    // radius 0.5: tiny edges appear, so only the relaxed invariants hold; the geometry must stay
    // right (Hausdorff distance to brute force), the graph connected and cuts must be found
    for (unsigned int k : {2u, 3u, 6u})
    {
        SCOPED_TRACE(k);
        std::mt19937 rng(123 + k);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        Tracked t(k, 1.1);
        const double eps = t.poly.tolerance();
        const int n = k == 6 ? 40 : (k == 3 ? 60 : 100);
        for (int c = 0; c < n; ++c)
        {
            const std::vector<std::size_t> ids = t.poly.vertexIds();
            const Eigen::VectorXd v = t.poly.vertex(ids[rng() % ids.size()]);
            Eigen::VectorXd a;
            double b = 0.0;
            for (int tries = 0; tries < 100 && b < 0.5; ++tries)
            {
                a = randomUnit(rng, k);
                if (a.dot(v) < 0)
                    a = -a;
                b = a.dot(v) + (u(rng) - 0.5) * 4.0 * eps;
            }
            if (b < 0.5)
                b = 0.6 + 0.4 * u(rng);
            t.clip(a, b, c);
            if (c % 5 == 4 || c == n - 1)
            {
                std::string why;
                ASSERT_TRUE(t.poly.checkInvariants(&why, false)) << why;
            }
        }
        const std::vector<std::size_t> ids = t.poly.vertexIds();
        // feasibility within eps, degree >= k (the polytope is full-dimensional), connectivity
        std::set<std::size_t> seen{ids.front()};
        std::vector<std::size_t> queue{ids.front()};
        for (std::size_t i = 0; i < queue.size(); ++i)
            for (std::size_t w : t.poly.neighbours(queue[i]))
                if (seen.insert(w).second)
                    queue.push_back(w);
        EXPECT_EQ(seen.size(), ids.size());
        for (std::size_t v : ids)
        {
            EXPECT_TRUE(feasible(t.hs, t.poly.vertex(v), eps * (1 + 1e-6)));
            EXPECT_GE(t.poly.neighbours(v).size(), k);
        }
        if (k < 6)
        {
            const std::vector<Eigen::VectorXd> brute = bruteForceVertices(t.hs, k);
            auto nearest = [](const Eigen::VectorXd &x, const std::vector<Eigen::VectorXd> &ps)
            {
                double d = 1e300;
                for (const Eigen::VectorXd &p : ps)
                    d = std::min(d, (p - x).norm());
                return d;
            };
            std::vector<Eigen::VectorXd> mine;
            for (std::size_t v : ids)
                mine.push_back(t.poly.vertex(v));
            for (const Eigen::VectorXd &x : brute)
                EXPECT_LT(nearest(x, mine), 1e-5);
            for (const Eigen::VectorXd &x : mine)
                EXPECT_LT(nearest(x, brute), 1e-5);
        }
        // the walk still finds every cut: planes just below the maximum over the vertices
        for (int c = 0; c < 20; ++c)
        {
            const Eigen::VectorXd a = randomUnit(rng, k);
            double best = -1e300;
            for (std::size_t v : t.poly.vertexIds())
                best = std::max(best, a.dot(t.poly.vertex(v)));
            EXPECT_TRUE(t.clip(a, best - 1e-6, 1000 + c));
        }
    }
}

TEST(Polytope, ContainsAgreesWithHalfspaces)
{
    for (unsigned int k : {2u, 3u, 6u})
    {
        std::mt19937 rng(17 * k);
        Tracked t(k, 1.1);
        for (int c = 0; c < 20; ++c)
            clipTangent(t, rng, 0.4, 1.0, c);
        std::uniform_real_distribution<double> u(-1.5, 1.5);
        int inside = 0;
        for (int i = 0; i < 3000; ++i)
        {
            Eigen::VectorXd s(k);
            for (unsigned int j = 0; j < k; ++j)
                s[j] = u(rng) * (k == 6 ? 0.5 : 1.0);
            bool direct = true;
            for (const Halfspace &h : t.hs)
                direct = direct && h.a.dot(s) <= h.b + 1e-9;
            EXPECT_EQ(t.poly.contains(s), direct);
            inside += direct;
        }
        EXPECT_GT(inside, 0);
        EXPECT_LT(inside, 3000);
        for (std::size_t v : t.poly.vertexIds())
            EXPECT_TRUE(t.poly.contains(t.poly.vertex(v)));
        EXPECT_TRUE(t.poly.contains(Eigen::VectorXd::Zero(k)));
    }
}

TEST(Polytope, IdsStableAndUsedFlagsKept)
{
    std::mt19937 rng(4);
    Tracked t(3, 1.1);
    for (int c = 0; c < 25; ++c)
    {
        const std::vector<std::size_t> before = t.poly.vertexIds();
        std::map<std::size_t, Eigen::VectorXd> coords;
        for (std::size_t v : before)
        {
            coords[v] = t.poly.vertex(v);
            if (v % 2 == 0 && !t.poly.isUsed(v))
                t.poly.markUsed(v);
        }
        std::map<std::size_t, bool> used;
        for (std::size_t v : before)
            used[v] = t.poly.isUsed(v);
        const Eigen::VectorXd a = randomUnit(rng, 3);
        const double b = 0.8;
        t.clip(a, b, c);
        std::set<std::size_t> survivors;
        for (std::size_t v : before)
        {
            if (a.dot(coords[v]) - b <= t.poly.tolerance())
            {
                ASSERT_TRUE(t.poly.isVertex(v));
                EXPECT_EQ(t.poly.vertex(v), coords[v]);
                EXPECT_EQ(t.poly.isUsed(v), used[v]);
                survivors.insert(v);
            }
        }
        for (std::size_t v : t.poly.vertexIds())
        {
            if (!survivors.count(v))
            {
                EXPECT_FALSE(t.poly.isUsed(v)) << "new vertex inherited used";
            }
        }
        EXPECT_EQ(t.poly.numVertices() >= survivors.size(), true);
    }
    expectMatchesBruteForce(t, "after used bookkeeping");
}

TEST(Polytope, FindOpenVertexAndMarkUsed)
{
    for (unsigned int k : {2u, 3u, 6u})
    {
        SCOPED_TRACE(k);
        const double r = 1.0;
        Polytope p(k, 1.1 * r);
        auto countOpen = [&](bool markThem)
        {
            std::size_t n = 0, id = 0;
            std::set<std::size_t> seen;
            while (p.findOpenVertex(r, id))
            {
                EXPECT_TRUE(p.isVertex(id));
                EXPECT_FALSE(p.isUsed(id));
                EXPECT_GT(p.vertex(id).norm(), r);
                // largest norm among the open ones
                for (std::size_t v : p.vertexIds())
                {
                    if (!p.isUsed(v))
                    {
                        EXPECT_LE(p.vertex(v).norm(), p.vertex(id).norm() + 1e-12);
                    }
                }
                EXPECT_TRUE(seen.insert(id).second);
                p.markUsed(id);
                EXPECT_TRUE(p.isUsed(id));
                ++n;
            }
            (void)markThem;
            return n;
        };
        EXPECT_EQ(countOpen(true), std::size_t(1) << k);  // all corners are outside the ball
        std::size_t id;
        EXPECT_FALSE(p.findOpenVertex(r, id));

        // plane at distance r along +s_0: the 2^(k-1) corners with s_0 = 1.1 are cut; the new
        // vertices (s_0 = 1) are outside the ball and open, the old corners stay used
        Eigen::VectorXd e0 = Eigen::VectorXd::Zero(k);
        e0[0] = 1;
        EXPECT_TRUE(p.clip(e0, r, 0));
        std::size_t usedLeft = 0;
        for (std::size_t v : p.vertexIds())
            usedLeft += p.isUsed(v);
        EXPECT_EQ(usedLeft, std::size_t(1) << (k - 1));
        EXPECT_EQ(countOpen(true), std::size_t(1) << (k - 1));

        // a larger radius: nothing open
        EXPECT_FALSE(p.findOpenVertex(10.0, id));

        // shrink to a box inside the ball: no vertex outside
        const double w = 0.99 * r / std::sqrt(static_cast<double>(k));
        for (unsigned int i = 0; i < k; ++i)
        {
            Eigen::VectorXd e = Eigen::VectorXd::Zero(k);
            e[i] = 1;
            p.clip(e, w, -static_cast<int>(2 * i + 1));
            p.clip(-e, w, -static_cast<int>(2 * i + 2));
        }
        EXPECT_EQ(p.numVertices(), std::size_t(1) << k);
        EXPECT_FALSE(p.findOpenVertex(r, id));
        EXPECT_TRUE(p.findOpenVertex(0.5 * w, id));  // smaller radius: the corners are open again
    }
}

TEST(Polytope, ClipCostIsLocal6D)
{
    // a 6-D cell closed by planes tangent to the unit sphere (like neighbouring charts)
    std::mt19937 rng(42);
    Tracked t(6, 1.1);
    std::size_t totalWork = 0, totalTouched = 0;
    const int numPlanes = 60;
    for (int c = 0; c < numPlanes; ++c)
    {
        const std::size_t before = t.poly.numVertices();
        t.clip(randomUnit(rng, 6), 1.0, c);
        totalWork += t.poly.lastClipWork();
        totalTouched += before;
    }
    const std::size_t n = t.poly.numVertices();
    std::cout << "[          ] 6D cell after " << numPlanes << " tangent planes: " << n << " vertices; mean work/clip "
              << totalWork / numPlanes << " vs mean vertex count " << totalTouched / numPlanes << "\n";
    ASSERT_GT(n, 2000u);
    expectSimpleAndClosed(t);

    // small clips near the vertex farthest from the origin and near a few random vertices
    for (int trial = 0; trial < 5; ++trial)
    {
        std::size_t far = t.poly.vertexIds().front();
        if (trial == 0)
        {
            for (std::size_t v : t.poly.vertexIds())
                if (t.poly.vertex(v).norm() > t.poly.vertex(far).norm())
                    far = v;
        }
        else
        {
            const std::vector<std::size_t> ids = t.poly.vertexIds();
            far = ids[std::uniform_int_distribution<std::size_t>(0, ids.size() - 1)(rng)];
        }
        const Eigen::VectorXd x = t.poly.vertex(far);
        // a plane just below the vertex along a direction close to the vertex's own
        const Eigen::VectorXd a = (x.normalized() + 0.2 * randomUnit(rng, 6)).normalized();
        const double b = a.dot(x) - 0.01;
        const std::size_t before = t.poly.numVertices();
        EXPECT_TRUE(t.clip(a, b, 1000 + trial));
        const std::size_t work = t.poly.lastClipWork();
        std::cout << "[          ] small clip " << trial << ": lastClipWork " << work << ", vertices " << before
                  << " -> " << t.poly.numVertices() << "\n";
        EXPECT_LT(work, t.poly.numVertices() / 4);
    }
    expectSimpleAndClosed(t);
}

TEST(Polytope, InvalidArguments)
{
    EXPECT_THROW(Polytope(0, 1.0), std::invalid_argument);
    EXPECT_THROW(Polytope(3, 0.0), std::invalid_argument);
    EXPECT_THROW(Polytope(3, -1.0), std::invalid_argument);
    Polytope p(3, 1.0);
    EXPECT_THROW(p.clip(Eigen::VectorXd::Ones(2), 0.5, 0), std::invalid_argument);
    EXPECT_THROW(p.clip(Eigen::Vector3d(1, std::nan(""), 0), 0.5, 0), std::invalid_argument);
    EXPECT_THROW(p.contains(Eigen::VectorXd::Zero(2)), std::invalid_argument);
    EXPECT_FALSE(p.isVertex(1000));
    EXPECT_THROW(p.vertex(1000), std::out_of_range);
    // a cut vertex is no longer a vertex
    const std::vector<std::size_t> before = p.vertexIds();
    EXPECT_TRUE(p.clip(Eigen::Vector3d(1, 1, 1), 2.5, 0));  // cuts corner (1, 1, 1)
    std::size_t cut = 0;
    for (std::size_t v : before)
        cut += !p.isVertex(v);
    EXPECT_EQ(cut, 1u);
    EXPECT_EQ(p.numVertices(), 10u);
    EXPECT_EQ(p.numHalfspaces(), 7u);
    EXPECT_EQ(p.halfspaceId(6), 0);
    EXPECT_NEAR(p.halfspaceNormal(6).norm(), 1.0, 1e-15);
    EXPECT_NEAR(p.halfspaceOffset(6), 2.5 / std::sqrt(3.0), 1e-15);
}

TEST(Polytope, ResetIsANewPolytopeInTheOldStorage)
{
    // a chart's polytope built again (a shrunk radius) resets the old one: after the same clips it must be the
    // polytope a new one would be, to the last bit (ids, coordinates, tight sets, adjacency, used marks, open vertex)
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> u(0.2, 0.9);
    for (const unsigned int k : {2u, 3u, 6u})
    {
        Polytope reused(k, 1.0);
        for (int i = 0; i < 25; ++i)
            reused.clip(randomUnit(rng, k), u(rng), i);
        for (const std::size_t v : reused.vertexIds())
            if (v % 3 == 0)
                reused.markUsed(v);
        if (k == 3)
            reused.compact();
        EXPECT_THROW(reused.reset(0.0), std::invalid_argument);
        EXPECT_THROW(reused.reset(std::nan("")), std::invalid_argument);
        EXPECT_GT(reused.numHalfspaces(), 2u * k);  // a refused reset leaves the polytope as it was
        reused.reset(0.7);
        Polytope fresh(k, 0.7);
        for (int i = 0; i < 25; ++i)
        {
            const Eigen::VectorXd a = randomUnit(rng, k);
            const double b = 0.7 * u(rng);
            EXPECT_EQ(reused.clip(a, b, 100 + i), fresh.clip(a, b, 100 + i));
            if (i == 12)
                for (const std::size_t v : fresh.vertexIds())
                    if (v % 2 == 0)
                    {
                        fresh.markUsed(v);
                        reused.markUsed(v);
                    }
        }
        ASSERT_EQ(reused.vertexIds(), fresh.vertexIds()) << "k " << k;
        EXPECT_EQ(reused.numHalfspaces(), fresh.numHalfspaces());
        EXPECT_EQ(reused.tolerance(), fresh.tolerance());
        for (const std::size_t v : fresh.vertexIds())
        {
            for (unsigned int j = 0; j < k; ++j)
                EXPECT_EQ(reused.vertex(v)[j], fresh.vertex(v)[j]) << "k " << k << " vertex " << v;
            EXPECT_EQ(reused.tightSet(v), fresh.tightSet(v));
            EXPECT_EQ(reused.neighbours(v), fresh.neighbours(v));
            EXPECT_EQ(reused.isUsed(v), fresh.isUsed(v));
            EXPECT_EQ(reused.generation(v), fresh.generation(v));
        }
        for (const double r : {0.0, 0.3, 0.6})
        {
            std::size_t a = 0, b = 0;
            EXPECT_EQ(reused.findOpenVertex(r, a), fresh.findOpenVertex(r, b));
            EXPECT_EQ(a, b);
        }
        std::string why;
        EXPECT_TRUE(reused.checkInvariants(&why)) << why;
    }
}

TEST(Polytope, WithoutTheHeapFindOpenVertexGivesTheSameAnswer)
{
    // Partial Expansion A* keeps no heap of open vertices: findOpenVertex then scans, and must say the same as with
    // the heap whether an open vertex exists, and give one of the largest norm, after clips, used marks and a reset;
    // turned on again, the heap is made from the live vertices
    std::mt19937 rng(41);
    std::uniform_real_distribution<double> u(0.3, 1.0);
    for (const unsigned int k : {2u, 3u, 6u})
    {
        SCOPED_TRACE(k);
        Polytope with(k, 1.1), without(k, 1.1);
        without.setOpenVertexHeap(false);
        EXPECT_FALSE(without.openVertexHeap());
        auto same = [&](const char *when) {
            for (const double r : {0.0, 0.5, 0.8, 1.0, 1.5})
            {
                std::size_t a = 0, b = 0;
                const bool fa = with.findOpenVertex(r, a), fb = without.findOpenVertex(r, b);
                ASSERT_EQ(fa, fb) << when << " r " << r;
                if (fa)
                {
                    EXPECT_FALSE(without.isUsed(b)) << when;
                    EXPECT_EQ(with.vertex(a).norm(), without.vertex(b).norm()) << when << " r " << r;
                }
            }
        };
        for (int i = 0; i < 40; ++i)
        {
            const Eigen::VectorXd a = randomUnit(rng, k);
            const double b = u(rng);
            EXPECT_EQ(with.clip(a, b, i), without.clip(a, b, i));
            same("after a clip");
            if (i % 5 == 4)
            {
                // mark the open vertex of largest norm used in both (the same vertex: same ids, same clips)
                std::size_t v = 0;
                if (with.findOpenVertex(0.8, v))
                {
                    with.markUsed(v);
                    without.markUsed(v);
                }
                same("after a used mark");
            }
        }
        EXPECT_LT(without.memoryBytes(), with.memoryBytes());
        with.reset(0.9);
        without.reset(0.9);
        EXPECT_FALSE(without.openVertexHeap());  // reset keeps the setting
        same("after a reset");
        for (int i = 0; i < 10; ++i)
        {
            const Eigen::VectorXd a = randomUnit(rng, k);
            const double b = 0.9 * u(rng);
            with.clip(a, b, i);
            without.clip(a, b, i);
        }
        without.setOpenVertexHeap(true);
        same("with the heap made again");
        const Eigen::VectorXd a = randomUnit(rng, k);
        with.clip(a, 0.5, 99);
        without.clip(a, 0.5, 99);
        same("after a clip with the heap made again");
    }
}
