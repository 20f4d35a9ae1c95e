// Differential test of Polytope against ReferencePolytope (the implementation before its storage was pooled):
// seeded random clip sequences of several kinds in k = 2, 3, 4, 6, applied to both; after every clip the two must
// agree exactly (return value, work count, vertex ids in order, coordinates bit for bit, tight sets, adjacency
// lists in order, used marks, the open vertex found), with compact() called at random points on the new one.

#include "PolytopeTestUtil.h"
#include "cablenav/planning/Polytope.h"

#include "ReferencePolytope.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using cablenav::planning::Polytope;
using cablenav::reference::ReferencePolytope;

using cablenav::test::randomUnit;

namespace
{
    /// first difference between the two polytopes, empty if none
    std::string difference(const Polytope &p, const ReferencePolytope &q)
    {
        std::ostringstream m;
        if (p.numVertices() != q.numVertices())
        {
            m << "vertex count " << p.numVertices() << " vs " << q.numVertices();
            return m.str();
        }
        if (p.numHalfspaces() != q.numHalfspaces())
            return "halfspace count";
        for (std::size_t i = 0; i < p.numHalfspaces(); ++i)
            if (p.halfspaceOffset(i) != q.halfspaceOffset(i) || p.halfspaceId(i) != q.halfspaceId(i) ||
                !(p.halfspaceNormal(i).array() == q.halfspaceNormal(i).array()).all())
                return "halfspace " + std::to_string(i);
        const std::vector<std::size_t> ids = p.vertexIds();
        if (ids != q.vertexIds())
            return "vertex ids (or their order)";
        for (std::size_t v : ids)
        {
            if (!(p.vertex(v).array() == q.vertex(v).array()).all())
                m << "coordinates of vertex " << v;
            else if (p.tightSet(v) != q.tightSet(v))
                m << "tight set of vertex " << v;
            else if (p.tightHalfspaces(v) != q.tightHalfspaces(v))
                m << "tight halfspaces of vertex " << v;
            else if (p.neighbours(v) != q.neighbours(v))
                m << "neighbours of vertex " << v;
            else if (p.isUsed(v) != q.isUsed(v))
                m << "used mark of vertex " << v;
            if (!m.str().empty())
                return m.str();
        }
        return "";
    }

    struct Stats
    {
        std::size_t clips = 0, maxVertices = 0, degenerate = 0;
    };

    /// one seeded sequence of clips of mixed kinds; every clip compared
    void runSequence(unsigned int k, unsigned int seed, std::size_t numClips, Stats &stats)
    {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> uni(0.0, 1.0);
        const double h = 1.0 + uni(rng);
        Polytope p(k, h);
        ReferencePolytope q(k, h);
        double r = h;  // the "chart radius" of the Henderson-like clips
        for (std::size_t c = 0; c < numClips; ++c)
        {
            Eigen::VectorXd a(k);
            double b = 0.0;
            int id = static_cast<int>(c);
            const double kind = uni(rng);
            const std::vector<std::size_t> ids = q.vertexIds();
            if (kind < 0.45 || ids.empty())
            {
                // a neighbour chart at distance d in direction u: the plane of Henderson's continuation
                const double d = r * (0.4 + 1.4 * uni(rng));
                const double rn = r * (0.7 + 0.6 * uni(rng));
                a = d * randomUnit(rng, k);
                b = std::max(0.5 * (d * d + r * r - rn * rn), 0.05 * d * r);  // the centre stays inside
            }
            else if (kind < 0.6)
            {
                // a plane through an existing vertex (a degenerate vertex)
                a = randomUnit(rng, k);
                b = a.dot(q.vertex(ids[rng() % ids.size()]));
            }
            else if (kind < 0.7)
            {
                // a plane through two or more existing vertices where the dimension allows
                const Eigen::VectorXd x0 = q.vertex(ids[rng() % ids.size()]);
                const Eigen::VectorXd x1 = q.vertex(ids[rng() % ids.size()]);
                a = randomUnit(rng, k);
                const Eigen::VectorXd e = x1 - x0;
                if (e.norm() > 1e-9)
                    a -= a.dot(e) / e.squaredNorm() * e;
                if (a.norm() < 1e-9)
                    a = randomUnit(rng, k);
                b = a.dot(x0);
            }
            else if (kind < 0.78)
            {
                // a plane near a vertex, within a few tolerances (near-degenerate)
                a = randomUnit(rng, k);
                b = a.dot(q.vertex(ids[rng() % ids.size()])) + (uni(rng) - 0.5) * 6.0 * q.tolerance();
            }
            else if (kind < 0.84 && q.numHalfspaces() > 0)
            {
                // a recorded halfspace again (same plane twice), possibly under another id
                const std::size_t i = rng() % q.numHalfspaces();
                a = q.halfspaceNormal(i) * (0.5 + uni(rng));
                b = q.halfspaceOffset(i) * (a.norm() / std::max(1e-300, q.halfspaceNormal(i).norm()));
                if (q.halfspaceNormal(i).norm() == 0.0)
                {
                    a = randomUnit(rng, k);
                    b = 10.0;
                }
                id = q.halfspaceId(i);
            }
            else if (kind < 0.92)
            {
                // a shrunk box: 2k coordinate planes, all with id -1
                r *= 0.8;
                const double hb = 1.1 * r;
                for (unsigned int j = 0; j < k && !q.empty(); ++j)
                {
                    for (int sign : {1, -1})
                    {
                        Eigen::VectorXd s = Eigen::VectorXd::Zero(k);
                        s[j] = sign;
                        const bool cp = p.clip(s, hb, -1), cq = q.clip(s, hb, -1);
                        ASSERT_EQ(cp, cq) << "k " << k << " seed " << seed << " clip " << c << " (box)";
                        ASSERT_EQ(p.lastClipWork(), q.lastClipWork());
                    }
                }
                const std::string diff = difference(p, q);
                ASSERT_TRUE(diff.empty()) << "k " << k << " seed " << seed << " clip " << c << " (box): " << diff;
                continue;
            }
            else if (kind < 0.94)
            {
                // 0·s <= b: keeps everything (b >= 0); rarely it empties the polytope
                a.setZero();
                b = uni(rng) < 0.95 ? 1.0 : -1.0;
            }
            else
            {
                // a plane in general position through the polytope
                a = randomUnit(rng, k) * (0.1 + uni(rng));
                b = a.norm() * (0.05 + 0.9 * uni(rng)) * r;
            }
            if (b < 0.0 && a.norm() > 0.0)
            {
                // planes through vertices: oriented so that the centre stays inside
                a = -a;
                b = -b;
            }
            const bool cp = p.clip(a, b, id), cq = q.clip(a, b, id);
            ++stats.clips;
            stats.maxVertices = std::max(stats.maxVertices, p.numVertices());
            for (std::size_t v : p.vertexIds())
                stats.degenerate += p.tightHalfspaces(v).size() > k;
            ASSERT_EQ(cp, cq) << "k " << k << " seed " << seed << " clip " << c;
            ASSERT_EQ(p.lastClipWork(), q.lastClipWork()) << "k " << k << " seed " << seed << " clip " << c;
            const std::string diff = difference(p, q);
            ASSERT_TRUE(diff.empty()) << "k " << k << " seed " << seed << " clip " << c << ": " << diff;

            // Henderson's bookkeeping on both: open vertex, mark used
            std::size_t vp = 0, vq = 0;
            const double rr = r * (0.5 + uni(rng));
            const bool op = p.findOpenVertex(rr, vp), oq = q.findOpenVertex(rr, vq);
            ASSERT_EQ(op, oq) << "k " << k << " seed " << seed << " clip " << c;
            if (op)
            {
                ASSERT_EQ(vp, vq) << "k " << k << " seed " << seed << " clip " << c;
                if (uni(rng) < 0.5)
                {
                    p.markUsed(vp);
                    q.markUsed(vq);
                }
            }
            if (uni(rng) < 0.1)
            {
                const std::size_t before = p.memoryBytes();
                p.compact();
                EXPECT_LE(p.memoryBytes(), before);
                ASSERT_TRUE(difference(p, q).empty()) << "after compact(): " << difference(p, q);
            }
            if (q.empty())
                break;
        }
        std::string why;
        EXPECT_TRUE(p.checkInvariants(&why, false)) << "k " << k << " seed " << seed << ": " << why;
    }
}  // namespace

TEST(PolytopeDifferential, MixedClipSequencesAgreeExactly)
{
    // (k, seeds, clips per sequence): bounded so that the test takes about a second
    const struct
    {
        unsigned int k;
        unsigned int seeds;
        std::size_t clips;
    } plan[] = {{2, 60, 60}, {3, 40, 60}, {4, 12, 50}, {6, 6, 45}};
    for (const auto &c : plan)
    {
        Stats stats;
        for (unsigned int s = 0; s < c.seeds; ++s)
        {
            runSequence(c.k, 1000 * c.k + s, c.clips, stats);
            if (HasFatalFailure())
                return;
        }
        std::cout << "[          ] k = " << c.k << ": " << stats.clips << " clips compared, up to " << stats.maxVertices
                  << " vertices, " << stats.degenerate << " degenerate vertex states" << std::endl;
        EXPECT_GT(stats.degenerate, 0U);  // the sequences do reach degenerate vertices
    }
}

TEST(PolytopeDifferential, ContinuationLikeSixDimensionalChartAgreesExactly)
{
    // one 6-D chart clipped by many neighbour planes at the chart's scale (the planner's workload), with
    // the open vertex marked used after each clip as the planner does; compared at the end and checked
    const unsigned int k = 6;
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    const double r = 0.3;
    Polytope p(k, 1.1 * r);
    ReferencePolytope q(k, 1.1 * r);
    for (int c = 0; c < 120; ++c)
    {
        const double d = r * (0.6 + 1.3 * uni(rng));
        const Eigen::VectorXd s = d * randomUnit(rng, k);
        const double b = 0.5 * s.squaredNorm();
        ASSERT_EQ(p.clip(s, b, c), q.clip(s, b, c));
        ASSERT_EQ(p.lastClipWork(), q.lastClipWork());
        std::size_t vp = 0, vq = 0;
        const bool op = p.findOpenVertex(r, vp), oq = q.findOpenVertex(r, vq);
        ASSERT_EQ(op, oq);
        if (op)
        {
            ASSERT_EQ(vp, vq);
            p.markUsed(vp);
            q.markUsed(vq);
        }
    }
    ASSERT_TRUE(difference(p, q).empty()) << difference(p, q);
    const std::size_t before = p.memoryBytes();
    p.compact();
    EXPECT_LT(p.memoryBytes(), before);
    ASSERT_TRUE(difference(p, q).empty()) << "after compact(): " << difference(p, q);
    std::string why;
    EXPECT_TRUE(p.checkInvariants(&why, false)) << why;
    // still usable after compact(): more clips agree
    for (int c = 120; c < 160; ++c)
    {
        const double d = r * (0.6 + 1.3 * uni(rng));
        const Eigen::VectorXd s = d * randomUnit(rng, k);
        const double b = 0.5 * s.squaredNorm();
        ASSERT_EQ(p.clip(s, b, c), q.clip(s, b, c));
    }
    ASSERT_TRUE(difference(p, q).empty()) << difference(p, q);
    EXPECT_TRUE(p.checkInvariants(&why, false)) << why;
}
