// Polytope on stacks of nearly identical clipping planes (normals agreeing to 1e-6..1e-12 relative, offsets to
// about eps): a recorded planner sequence replayed exactly, and seeded randomized stacks in k = 2, 3, 6 with the
// invariants checked after every clip and the vertex set compared with a brute-force enumeration.

#include "PolytopeTestUtil.h"
#include "cablenav/planning/Polytope.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/LU>

using cablenav::planning::Polytope;

using cablenav::test::randomUnit;
using cablenav::test::nextCombination;

namespace
{
    struct RecordedClip
    {
        int id;
        double b;
        double a[3];
    };

    /// chart 8868 of an experimental planner configuration: a 3-D chart of radius r clipped by the planes of
    /// many neighbour charts made at almost the same place (the planner's own clip(a, b, id) calls, in order)
    constexpr double chart8868Radius = 0.039325083999951937;
    const RecordedClip chart8868[] = {
        {8365, 0.00026013252562595449, {0.013077337578786307, 0.0059788736873034789, 0.0074675766876089204}},
        {8361, 0.00025214801145717429, {0.011068742999911733, 0.0044680576611663327, 0.010989347462326857}},
        {8392, 0.00027695636540241023, {0.015072593915156852, 0.0060400556551683431, 0.0055264195597505006}},
        {8465, 0.00027835911307980826, {0.015405436752191691, 0.0047078266754272229, 0.0064125497003060345}},
        {8469, 0.00027835925141833596, {0.015405446457641277, 0.0047078639943918567, 0.0064125094140366542}},
        {8461, 0.00027835916215213498, {0.015405446234796449, 0.0047077719070526018, 0.0064125891034654313}},
        {8473, 0.00027835939898799916, {0.015405458016002517, 0.0047078861118646977, 0.0064124813901513871}},
        {8483, 0.00027835951349549639, {0.015405467019615402, 0.0047078981899151065, 0.0064124647774755801}},
        {8495, 0.00027835959571858855, {0.015405473276204061, 0.0047079044521374964, 0.0064124558862227541}},
        {8506, 0.00027835965573540201, {0.015405477586050176, 0.0047079076183686418, 0.0064124515300844013}},
        {8539, 0.00027835970259128555, {0.015405480723705735, 0.0047079092408947943, 0.0064124496119054289}},
        {8543, 0.00027835974232763832, {0.015405483220365576, 0.004707910137144335, 0.0064124489192047152}},
        {8547, 0.00027835977846701529, {0.015405485390348073, 0.0047079107109916805, 0.0064124488074473688}},
        {8551, 0.0002783598128930833, {0.015405487403496886, 0.0047079111508019885, 0.0064124489556445629}},
        {8555, 0.00027835984654866748, {0.015405489345546633, 0.0047079115394189673, 0.0064124492129457502}},
        {8559, 0.00027835987987907438, {0.015405491257301875, 0.0047079119108960187, 0.0064124495124670486}},
        {8563, 0.00027835991308260784, {0.015405493157091906, 0.0047079122780346195, 0.0064124498264422096}},
        {8567, 0.00027835994624226114, {0.015405495052649461, 0.0047079126449991243, 0.006412450144286326}},
    };
}  // namespace

TEST(PolytopeDegenerate, RecordedChart8868StackStaysConsistent)
{
    Polytope p(3, 1.1 * chart8868Radius);
    int n = 0;
    for (const RecordedClip &c : chart8868)
    {
        const Eigen::Vector3d a(c.a[0], c.a[1], c.a[2]);
        p.clip(a, c.b, c.id);
        std::string why;
        ASSERT_TRUE(p.checkInvariants(&why, false)) << "after clip " << n << " (id " << c.id << "): " << why;
        ++n;
    }
    EXPECT_FALSE(p.empty());
}

namespace
{
    /// max of c·x over the polytope { n_i·x <= d_i } by brute force: every k-subset of the (unit) halfspaces that
    /// has a well-conditioned solution feasible within tol
    double bruteForceSupport(const std::vector<Eigen::VectorXd> &n, const std::vector<double> &d,
                             const std::vector<Eigen::VectorXd> &dirs, unsigned int k, std::vector<double> &best)
    {
        best.assign(dirs.size(), -1e300);
        const std::size_t m = n.size();
        std::vector<std::size_t> c(k);
        for (std::size_t i = 0; i < k; ++i)
            c[i] = i;
        Eigen::MatrixXd A(k, k);
        Eigen::VectorXd rhs(k);
        std::size_t found = 0;
        while (true)
        {
            for (std::size_t i = 0; i < k; ++i)
            {
                A.row(static_cast<Eigen::Index>(i)) = n[c[i]].transpose();
                rhs[static_cast<Eigen::Index>(i)] = d[c[i]];
            }
            const Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
            if (std::abs(lu.determinant()) > 1e-6)
            {
                const Eigen::VectorXd x = lu.solve(rhs);
                bool ok = true;
                for (std::size_t i = 0; i < m && ok; ++i)
                    ok = n[i].dot(x) - d[i] <= 1e-9;
                if (ok)
                {
                    ++found;
                    for (std::size_t j = 0; j < dirs.size(); ++j)
                        best[j] = std::max(best[j], dirs[j].dot(x));
                }
            }
            if (!nextCombination(c, m))
                break;
        }
        return static_cast<double>(found);
    }

    /// One seeded sequence: neighbour planes (Henderson's a = s, b = |s|^2 / 2), each followed by stacks of copies
    /// perturbed by 1e-6..1e-12 relative in normal and offset, and planes through existing vertices (up to
    /// rounding), with the stack's normal perturbed or a random one. Invariants after every clip; for k < 6 the
    /// support function in random directions against a brute-force enumeration at the end.
    void runStack(unsigned int k, unsigned int seed, int numClips, bool bruteForce)
    {
        SCOPED_TRACE("k " + std::to_string(k) + " seed " + std::to_string(seed));
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> uni(0.0, 1.0);
        const double r = 0.01 + uni(rng);
        Polytope p(k, 1.1 * r);
        Eigen::VectorXd base;
        double baseB = 0.0;
        auto perturbation = [&]() { return std::pow(10.0, -6.0 - 6.0 * uni(rng)); };
        for (int c = 0; c < numClips && !p.empty(); ++c)
        {
            Eigen::VectorXd a(k);
            double b = 0.0;
            const double kind = uni(rng);
            const std::vector<std::size_t> ids = p.vertexIds();
            if (c == 0 || kind < 0.15)
            {
                const double d = r * (0.6 + 1.2 * uni(rng));
                a = d * randomUnit(rng, k);
                b = 0.5 * a.squaredNorm();
                base = a;
                baseB = b;
            }
            else if (kind < 0.7)
            {
                a = base + perturbation() * base.norm() * randomUnit(rng, k);
                b = baseB * (1.0 + perturbation() * (2.0 * uni(rng) - 1.0));
            }
            else
            {
                const Eigen::VectorXd x = p.vertex(ids[rng() % ids.size()]);
                a = uni(rng) < 0.5 ? Eigen::VectorXd(base + perturbation() * base.norm() * randomUnit(rng, k))
                                   : randomUnit(rng, k);
                b = a.dot(x);
                if (b < 0.0)
                {
                    a = -a;
                    b = -b;
                }
            }
            ASSERT_NO_THROW(p.clip(a, b, c)) << "clip " << c;
            std::string why;
            ASSERT_TRUE(p.checkInvariants(&why, false)) << "after clip " << c << ": " << why;
        }
        if (!bruteForce || k >= 6 || p.empty())
            return;
        std::vector<Eigen::VectorXd> n, dirs;
        std::vector<double> d;
        for (std::size_t i = 0; i < p.numHalfspaces(); ++i)
        {
            n.push_back(p.halfspaceNormal(i));
            d.push_back(p.halfspaceOffset(i));
        }
        for (int j = 0; j < 40; ++j)
            dirs.push_back(randomUnit(rng, k));
        std::vector<double> best;
        ASSERT_GT(bruteForceSupport(n, d, dirs, k, best), 0.0);
        for (std::size_t j = 0; j < dirs.size(); ++j)
        {
            double mine = -1e300;
            for (std::size_t v : p.vertexIds())
                mine = std::max(mine, dirs[j].dot(p.vertex(v)));
            EXPECT_NEAR(mine, best[j], 1e-6 * r) << "support in direction " << j;
        }
    }
}  // namespace

TEST(PolytopeDegenerate, RandomNearParallelStacksStayConsistent)
{
    // (k, seeds, clips per sequence): bounded so that the test takes a few seconds
    const struct
    {
        unsigned int k;
        unsigned int seeds;
        int clips;
    } plan[] = {{2, 40, 80}, {3, 40, 60}, {6, 8, 30}};
    for (const auto &c : plan)
        for (unsigned int s = 0; s < c.seeds; ++s)
        {
            runStack(c.k, 1000 * c.k + s, c.clips, s % 8 == 0);
            if (HasFatalFailure())
                return;
        }
}

TEST(PolytopeDegenerate, TheScreenedRidgeTestAgreesWithTheSingularValues)
{
    // k - 1 normals of rank k - 1 (linkNewFace's keys): the elimination screen decides clear and clearly deficient
    // sets without the singular values; on random planes, exact copies and near-parallel stacks (1e-4..1e-13) it
    // must answer as the singular values do
    for (const unsigned int k : {2u, 3u, 6u})
    {
        std::mt19937 rng(700 + k);
        Polytope p(k, 1.0);
        std::vector<Eigen::VectorXd> normals;
        for (int c = 0; c < 24; ++c)
        {
            Eigen::VectorXd a = randomUnit(rng, k);
            if (c % 3 == 1)
                a = normals[rng() % normals.size()];  // an exact copy
            else if (c % 3 == 2)
            {
                const double scale = std::pow(10.0, -4.0 - static_cast<double>(rng() % 10));
                a = normals[rng() % normals.size()] + scale * randomUnit(rng, k);  // near-parallel
            }
            normals.push_back(a);
            p.clip(a, 2.0, c);  // far out: recorded, nothing cut
        }
        ASSERT_EQ(p.numHalfspaces(), 2 * k + 24);
        std::uniform_int_distribution<std::uint32_t> pick(0, static_cast<std::uint32_t>(p.numHalfspaces()) - 1);
        int full = 0, deficient = 0;
        for (int t = 0; t < 4000; ++t)
        {
            std::vector<std::uint32_t> set(k - 1);
            for (auto &h : set)
                h = pick(rng);
            const bool expected = p.normalRank(set) == static_cast<int>(k) - 1;
            ASSERT_EQ(p.ridge(set), expected) << "k " << k << " trial " << t;
            (expected ? full : deficient) += 1;
        }
        EXPECT_GT(full, 100) << k;
        if (k > 2)
        {
            EXPECT_GT(deficient, 20) << k;
        }
    }
    Polytope p(3, 1.0);
    EXPECT_THROW(p.ridge({0}), std::invalid_argument);
    EXPECT_THROW(p.ridge({0, 99}), std::out_of_range);
}
