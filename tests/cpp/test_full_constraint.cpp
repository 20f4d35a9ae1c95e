// The full formulation of the navigation manifold (navigation-manifold.md §4): analytic Jacobian against central
// finite differences (on and off M, near the border of 𝒞), lifting, rank and conditioning of the scaled system,
// agreement with the closed form of §3 and with the reduced formulation, and no allocation in function/jacobian.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "TestUtil.h"
#include "cablenav/Errors.h"
#include "cablenav/manifold/FullNavigationConstraint.h"
#include "cablenav/model/Feasibility.h"

// ---- allocation counter: every malloc of the process goes through here (Eigen's dynamic storage and operator
// new both end in malloc); counting is switched on only around the calls under test.
namespace
{
    std::atomic<bool> countMallocs{false};
    std::atomic<long> mallocCount{0};

    void countOne()
    {
        if (countMallocs.load(std::memory_order_relaxed))
            mallocCount.fetch_add(1, std::memory_order_relaxed);
    }
}  // namespace
#if defined(__SANITIZE_ADDRESS__)
// `make test-sanitize`: a malloc of our own would run (instrumented) before ASan has mapped its shadow memory, and its
// blocks would come from glibc while ASan frees them; the count comes from ASan's allocator hook instead (it sees
// every malloc and operator new too)
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*onMalloc)(const volatile void *, std::size_t),
                                                         void (*onFree)(const volatile void *));
namespace
{
    // (both hooks must be given: ASan refuses a null one)
    const int mallocHookInstalled = __sanitizer_install_malloc_and_free_hooks(
        [](const volatile void *, std::size_t) { countOne(); }, [](const volatile void *) {});
}  // namespace
#else
extern "C" void *__libc_malloc(std::size_t);
extern "C" void *malloc(std::size_t n)
{
    countOne();
    return __libc_malloc(n);
}
#endif

using namespace cablenav;
using namespace cablenav::model;
using cablenav::manifold::Clearance;
using cablenav::manifold::FullNavigationConstraint;
using cablenav::manifold::MotionMap;
using cablenav::manifold::ReducedNavigationConstraint;

namespace
{
    /// the general hexapod of TestUtil.h with the platform anchors spread ±1.5 rad (its feasible C-space is not tiny)
    std::shared_ptr<const HexapodModel> generalHexapod(const WrenchEllipsoid *contact = nullptr)
    {
        return test::generalHexapod(1.5, contact);
    }

    WrenchEllipsoid someContact()
    {
        WrenchEllipsoid contact;
        contact.center << 0.1, 0.2, -0.3, 3, 2, 1;
        contact.shape = Mat6::Identity() * 50;
        contact.shape(3, 3) = contact.shape(4, 4) = contact.shape(5, 5) = 0.5;
        return contact;
    }

    double positionScale(const HexapodModel &m)
    {
        return manifold::magic::defaultPositionScaleFraction * m.characteristicLength();
    }

    /// A test case: a constraint and where to sample poses.
    struct Case
    {
        std::string name;
        std::shared_ptr<FullNavigationConstraint> full;
        std::shared_ptr<ReducedNavigationConstraint> reduced;
        Pose centre;
        double dp = 0, da = 0;  ///< sampling half-widths of random poses around centre (motion-free cases)
        bool sphere = false;
        double dl = 0;          ///< sphere: lambda half-width
    };

    Case makeCase(const std::string &name, std::shared_ptr<const HexapodModel> model, const MotionMap &motion,
                  const Pose &centre, double dp, double da)
    {
        Case c;
        c.name = name;
        const Clearance cl = Clearance::defaults(*model);
        c.full = std::make_shared<FullNavigationConstraint>(model, motion, cl);
        c.reduced = std::make_shared<ReducedNavigationConstraint>(model, motion, cl);
        c.centre = centre;
        c.dp = dp;
        c.da = da;
        c.sphere = motion.kind() == MotionMap::Kind::Sphere;
        c.dl = da;
        return c;
    }

    Case robot1Free()
    {
        const auto pb = test::loadPaperProblem("robot1_qs_qg");
        return makeCase("robot1 free", pb.model, MotionMap::free(positionScale(*pb.model)), pb.start, 60, 0.4);
    }
    Case robot1Slice()
    {
        const auto pb = test::loadPaperProblem("robot1_qs_qg");
        return makeCase("robot1 slice", pb.model, MotionMap::slice(pb.start, pb.fixed, positionScale(*pb.model)),
                        pb.start, 0, 3.2);
    }
    Case robot2Sphere(bool torsionFree)
    {
        const auto pb = test::loadPaperProblem("robot2_q2_q3");
        return makeCase(torsionFree ? "robot2 sphere+sigma" : "robot2 sphere", pb.model,
                        MotionMap::sphere(pb.sphere.center, pb.sphere.radius, torsionFree), pb.start, 0, 0.6);
    }
    Case generalCase(bool contact)
    {
        const WrenchEllipsoid ct = someContact();
        const auto m = generalHexapod(contact ? &ct : nullptr);
        return makeCase(contact ? "general+contact" : "general", m, MotionMap::free(positionScale(*m)),
                        (Pose() << 0, 0, 250, 0.0, 0.3, -0.25).finished(), 40, 0.25);
    }

    std::vector<Case> allCases()
    {
        return {robot1Free(), robot1Slice(), robot2Sphere(false), robot2Sphere(true), generalCase(false),
                generalCase(true)};
    }

    /// motion coordinates of a random pose of the case, within the motion's bounds (θ in [0, π]); wide: sampling
    /// half-widths times 3 (to meet infeasible poses too)
    Eigen::VectorXd randomY(std::mt19937 &rng, const Case &c, bool wide = false)
    {
        const double w = wide ? 3.0 : 1.0;
        const MotionMap &mm = c.full->motion();
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        Eigen::VectorXd lo, hi;
        mm.bounds(1e4, lo, hi);
        while (true)
        {
            Eigen::VectorXd y = mm.coordinates(c.centre);
            if (c.sphere)
                for (int k = 0; k < y.size(); ++k)
                    y[k] += w * c.dl * u(rng);
            else
                y = mm.coordinates(test::randomPoseNear(rng, c.centre, w * c.dp, w * c.da));
            if ((y.array() >= lo.array()).all() && (y.array() <= hi.array()).all())
                return y;
        }
    }

    /// lifted states at random feasible poses
    std::vector<Eigen::VectorXd> liftedStates(const Case &c, int count, unsigned seed)
    {
        std::mt19937 rng(seed);
        std::vector<Eigen::VectorXd> xs;
        HexapodData d;
        for (int tries = 0; tries < 200 * count && static_cast<int>(xs.size()) < count; ++tries)
        {
            const Eigen::VectorXd y = randomY(rng, c);
            computeFeasibility(c.full->model(), c.full->motion().pose(y), d);
            if (!d.feasible)
                continue;
            Eigen::VectorXd x(c.full->getAmbientDimension());
            c.full->lift(y, x);
            xs.push_back(x);
        }
        return xs;
    }

    Eigen::VectorXd F(const FullNavigationConstraint &c, const Eigen::VectorXd &x)
    {
        Eigen::VectorXd f(c.getCoDimension());
        c.function(x, f);
        return f;
    }

    Eigen::MatrixXd J(const FullNavigationConstraint &c, const Eigen::VectorXd &x)
    {
        Eigen::MatrixXd j(c.getCoDimension(), c.getAmbientDimension());
        c.jacobian(x, j);
        return j;
    }

    Eigen::MatrixXd finiteDifferences(const FullNavigationConstraint &c, const Eigen::VectorXd &x)
    {
        Eigen::MatrixXd j(c.getCoDimension(), c.getAmbientDimension());
        for (unsigned int k = 0; k < c.getAmbientDimension(); ++k)
        {
            const double h = std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(x[k]));
            Eigen::VectorXd xp = x, xm = x;
            xp[k] += h;
            xm[k] -= h;
            j.col(k) = (F(c, xp) - F(c, xm)) / (xp[k] - xm[k]);
        }
        return j;
    }

    /// largest |analytic − FD| / (atol + rtol · (|FD| + row scale)), ≤ 1 passes
    double jacobianError(const FullNavigationConstraint &c, const Eigen::VectorXd &x, std::string *where = nullptr)
    {
        const Eigen::MatrixXd A = J(c, x), D = finiteDifferences(c, x);
        const double atol = 1e-6, rtol = 1e-6;
        double worst = 0;
        for (int r = 0; r < A.rows(); ++r)
        {
            const double rowScale = 1e-3 * A.row(r).cwiseAbs().maxCoeff();
            for (int k = 0; k < A.cols(); ++k)
            {
                const double e = std::abs(A(r, k) - D(r, k)) / (atol + rtol * (std::abs(D(r, k)) + rowScale));
                if (e > worst)
                {
                    worst = e;
                    if (where)
                        *where = "row " + std::to_string(r) + " col " + std::to_string(k) + ": analytic " +
                                 std::to_string(A(r, k)) + " fd " + std::to_string(D(r, k));
                }
            }
        }
        return worst;
    }

    // NB: not JacobiSVD<MatrixXd> with its default preconditioner: libompl.so (Debian's OMPL 1.5.2, built with Eigen
    // 3.3) has its own instances of JacobiSVD<MatrixXd, ColPivHouseholderQRPreconditioner> (used by
    // Constraint::project), and an executable that instantiates the same template with Eigen 3.4 (whose SVD object
    // layout differs) interposes them: project() then aborts ("SVD::solve() requires both unitaries U and V").
    using TestSVD = Eigen::JacobiSVD<Eigen::MatrixXd, Eigen::FullPivHouseholderQRPreconditioner>;

    double conditionNumber(const Eigen::MatrixXd &A, Eigen::Index *rank = nullptr)
    {
        TestSVD svd(A);
        const auto &s = svd.singularValues();
        if (rank)
        {
            svd.setThreshold(1e-12);
            *rank = svd.rank();
        }
        return s[0] / s[s.size() - 1];
    }

    /// perturb every coordinate (relative 2 %, absolute 2e-3)
    Eigen::VectorXd perturbed(std::mt19937 &rng, const Eigen::VectorXd &x, double rel, double abs)
    {
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        Eigen::VectorXd p = x;
        for (int k = 0; k < p.size(); ++k)
            p[k] += rel * std::abs(x[k]) * u(rng) + abs * u(rng);
        return p;
    }

    /// smallest tension margin of a pose (N), or -inf when singular
    double minTensionMargin(const HexapodModel &m, const Pose &q)
    {
        HexapodData d;
        computeFeasibility(m, q, d);
        if (d.singular)
            return -std::numeric_limits<double>::infinity();
        return std::min(d.margins.segment<12>(12).minCoeff(), d.feasible ? 1e300 : -1.0);
    }

    /// Poses on random rays from feasible poses, where the smallest tension margin is between 0.5 and 3
    /// clearances (by bisection on the ray), lifted.
    std::vector<Eigen::VectorXd> borderStates(const Case &c, int count, unsigned seed)
    {
        std::mt19937 rng(seed);
        const auto &model = c.full->model();
        const double ct = c.full->clearance().tension;
        const unsigned int m = c.full->motion().dimension();
        std::normal_distribution<double> n;
        std::vector<Eigen::VectorXd> out;
        const auto starts = liftedStates(c, 4 * count, seed + 1);
        for (const auto &x0 : starts)
        {
            if (static_cast<int>(out.size()) >= count)
                break;
            const Eigen::VectorXd y0 = x0.head(m);
            Eigen::VectorXd dir(m);
            for (unsigned int k = 0; k < m; ++k)
                dir[k] = n(rng);
            dir *= 0.01 / dir.norm();
            // march until the margin is small or the pose infeasible
            double lo = 0, hi = -1;
            for (int step = 1; step <= 400; ++step)
            {
                const double mt = minTensionMargin(model, c.full->motion().pose(y0 + step * dir));
                if (mt < 3 * ct)
                {
                    hi = step;
                    break;
                }
                lo = step;
            }
            if (hi < 0)
                continue;
            // bisection: margin(lo) >= 3 ct, margin(hi) < 3 ct (or infeasible)
            Eigen::VectorXd y;
            bool found = false;
            for (int it = 0; it < 60 && !found; ++it)
            {
                const double mid = 0.5 * (lo + hi);
                y = y0 + mid * dir;
                const double mt = minTensionMargin(model, c.full->motion().pose(y));
                if (mt >= 0.5 * ct && mt < 3 * ct)
                    found = true;
                else if (mt >= 3 * ct)
                    lo = mid;
                else
                    hi = mid;
            }
            if (!found)
                continue;
            HexapodData d;
            computeFeasibility(model, c.full->motion().pose(y), d);
            if (!d.feasible || d.margins.head<12>().minCoeff() < 3 * c.full->clearance().length)
                continue;  // a length margin is the small one: not what this is about
            Eigen::VectorXd x(c.full->getAmbientDimension());
            c.full->lift(y, x);
            out.push_back(x);
        }
        return out;
    }
}  // namespace

TEST(FullConstraint, Dimensions)
{
    for (const Case &c : allCases())
    {
        const unsigned int m = c.full->motion().dimension();
        EXPECT_EQ(c.full->getAmbientDimension(), m + 84) << c.name;
        EXPECT_EQ(c.full->getCoDimension(), 84u) << c.name;
        EXPECT_EQ(c.full->getManifoldDimension(), m) << c.name;
        EXPECT_EQ(c.full->formulation(), "full");
    }
}

TEST(FullConstraint, LiftIsOnManifoldInPositiveBranchAndMatchesClosedForm)
{
    for (const Case &c : allCases())
    {
        const auto xs = liftedStates(c, 20, 21);
        ASSERT_GE(xs.size(), 10u) << c.name;
        HexapodData d;
        for (const auto &x : xs)
        {
            EXPECT_LE(F(*c.full, x).norm(), 1e-10) << c.name;
            EXPECT_TRUE(c.full->inPositiveBranch(x)) << c.name;
            const Pose q = c.full->pose(x);
            computeFeasibility(c.full->model(), q, d);
            ASSERT_TRUE(d.feasible);
            EXPECT_NEAR((c.full->tensions(x) - d.f0).norm(), 0, 1e-9 * (1 + d.f0.norm())) << c.name;
            EXPECT_NEAR((c.full->halfWidths(x) - d.v).norm(), 0, 1e-9 * (1 + d.v.norm())) << c.name;
            // cable vectors and lengths unscaled
            const unsigned int m = c.full->motion().dimension();
            const double L = c.full->lengthScale();
            for (int i = 0; i < 6; ++i)
            {
                EXPECT_NEAR((L * x.segment<3>(m + 3 * i) - d.d.col(i)).norm(), 0, 1e-9 * d.l[i]);
                EXPECT_NEAR(L * x[m + 18 + i], d.l[i], 1e-9 * d.l[i]);
            }
            // the lifted state is a valid state of the constraint (bounds include the clearance)
            if (d.margins.head<12>().minCoeff() > 2 * c.full->clearance().length &&
                d.margins.tail<12>().minCoeff() > c.full->clearance().tension)
            {
                EXPECT_TRUE(c.full->isValidState(x, 1e4)) << c.name;
            }
        }
    }
}

TEST(FullConstraint, LiftingAnInfeasiblePoseThrowsNamingAMargin)
{
    for (const Case &c : allCases())
    {
        std::mt19937 rng(31);
        HexapodData d;
        int tested = 0;
        for (int tries = 0; tries < 2000 && tested < 5; ++tries)
        {
            const Eigen::VectorXd y = randomY(rng, c, true);
            computeFeasibility(c.full->model(), c.full->motion().pose(y), d);
            if (d.feasible || d.singular)
                continue;
            ++tested;
            Eigen::VectorXd x(c.full->getAmbientDimension());
            try
            {
                c.full->lift(y, x);
                ADD_FAILURE() << c.name << ": lifting an infeasible pose did not throw";
            }
            catch (const InputError &err)
            {
                const std::string msg = err.what();
                bool names = false;
                for (int k = 0; k < 24; ++k)
                    names = names || (d.margins[k] <= 0 && msg.find(marginName(k)) != std::string::npos);
                EXPECT_TRUE(names) << msg;
                EXPECT_NE(msg.find("not wrench-feasible"), std::string::npos) << msg;
            }
        }
        EXPECT_GT(tested, 0) << c.name;
    }
}

TEST(FullConstraint, JacobianMatchesFiniteDifferencesOnAndOffTheManifold)
{
    for (const Case &c : allCases())
    {
        std::mt19937 rng(41);
        const auto xs = liftedStates(c, 8, 42);
        ASSERT_GE(xs.size(), 5u) << c.name;
        double worstOn = 0, worstOff = 0;
        for (const auto &x : xs)
        {
            std::string where;
            const double eOn = jacobianError(*c.full, x, &where);
            EXPECT_LE(eOn, 1.0) << c.name << " on M, " << where;
            const Eigen::VectorXd xp = perturbed(rng, x, 0.02, 2e-3);
            const double eOff = jacobianError(*c.full, xp, &where);
            EXPECT_GT(F(*c.full, xp).norm(), 1e-4) << "the perturbed point is off M";
            EXPECT_LE(eOff, 1.0) << c.name << " off M, " << where;
            worstOn = std::max(worstOn, eOn);
            worstOff = std::max(worstOff, eOff);
        }
        std::cout << "[ info ] " << c.name << ": worst FD error ratio on M " << worstOn << ", off M " << worstOff
                  << "\n";
    }
}

TEST(FullConstraint, NearTheBorderJacobianMatchesAndIsFullRank)
{
    for (const Case &c : {robot1Free(), robot1Slice(), robot2Sphere(false), generalCase(true)})
    {
        const auto xs = borderStates(c, 6, 51);
        ASSERT_GE(xs.size(), 3u) << c.name;
        double worstCond = 0;
        for (const auto &x : xs)
        {
            std::string where;
            EXPECT_LE(jacobianError(*c.full, x, &where), 1.0) << c.name << " " << where;
            EXPECT_LE(F(*c.full, x).norm(), 1e-10);
            Eigen::Index rank = 0;
            const double cond = conditionNumber(J(*c.full, x), &rank);
            EXPECT_EQ(rank, 84) << c.name;
            EXPECT_LE(cond, 1e8) << c.name;
            worstCond = std::max(worstCond, cond);
            // some barrier is large: the state is near the border
            const unsigned int m = c.full->motion().dimension();
            EXPECT_GT(x.segment<12>(m + 72).maxCoeff(), 1.0 / 3.0 - 1e-9) << c.name;
        }
        std::cout << "[ info ] " << c.name << ": " << xs.size() << " border states, worst condition number "
                  << worstCond << "\n";
    }
}

TEST(FullConstraint, FullRankAndConditioningOnSampledStates)
{
    // The v_i block of the Jacobian contains B = Jᵀ E J (Eq. 6), so cond(B) — a property of the robot and its load
    // at the pose, independent of any diagonal scaling — bounds what scaling can reach. Check that the scaled system
    // is full rank, stays within a small factor of that bound, and report the numbers.
    for (const Case &c : allCases())
    {
        const auto xs = liftedStates(c, 100, 61);
        ASSERT_GE(xs.size(), 50u) << c.name;
        std::vector<double> conds, raws, ratios;
        const Eigen::VectorXd units = c.full->variableUnits(), weights = c.full->equationWeights();
        HexapodData d;
        for (const auto &x : xs)
        {
            const Eigen::MatrixXd A = J(*c.full, x);
            Eigen::Index rank = 0;
            const double cond = conditionNumber(A, &rank);
            EXPECT_EQ(rank, 84) << c.name;
            EXPECT_GE(1.0 / cond, 1e-8) << c.name;
            conds.push_back(cond);
            computeFeasibility(c.full->model(), c.full->pose(x), d);
            const Mat6 &Binv = d.Binv;
            Eigen::SelfAdjointEigenSolver<Mat6> es(0.5 * (Binv + Binv.transpose()));
            const double condB = es.eigenvalues()[5] / es.eigenvalues()[0];
            ratios.push_back(cond / condB);
            const bool aboveClearance = (c.full->barrierScale().cwiseProduct(d.margins).array() >= 1).all();
            if (aboveClearance)
            {
                EXPECT_LE(cond, 3 * condB) << c.name;
            }
            if (!c.sphere)
                raws.push_back(conditionNumber(weights.cwiseInverse().asDiagonal() * A *
                                               units.cwiseInverse().asDiagonal()));
        }
        auto quantile = [](std::vector<double> v, double p) {
            std::sort(v.begin(), v.end());
            return v[static_cast<std::size_t>(p * (v.size() - 1))];
        };
        if (c.name.rfind("robot1", 0) == 0)
        {
            EXPECT_LE(quantile(conds, 0.5), 1e6) << c.name;
        }
        std::cout << "[ info ] " << c.name << ": " << xs.size() << " states, condition number median "
                  << quantile(conds, 0.5) << ", 90 % " << quantile(conds, 0.9) << ", max " << quantile(conds, 1.0)
                  << "; cond / cond(B) max " << quantile(ratios, 1.0);
        if (!c.sphere)
            std::cout << "; raw system median " << quantile(raws, 0.5) << ", max " << quantile(raws, 1.0);
        std::cout << "\n";
    }
}

TEST(FullConstraint, RawJacobianIsTheUnscaledSystem)
{
    // J_raw = diag(1/w) J diag(1/u) is the Jacobian of the paper's equations in user units: check two entries
    // that are easy to write down (d Eq. 2 / d l = 2 l in mm; d Eq. 11 / d s_raw = margin in N)
    const Case c = robot1Free();
    const auto xs = liftedStates(c, 3, 71);
    ASSERT_FALSE(xs.empty());
    const Eigen::VectorXd units = c.full->variableUnits(), weights = c.full->equationWeights();
    HexapodData d;
    for (const auto &x : xs)
    {
        const Eigen::MatrixXd raw = weights.cwiseInverse().asDiagonal() * J(*c.full, x) * units.cwiseInverse().asDiagonal();
        computeFeasibility(c.full->model(), c.full->pose(x), d);
        const unsigned int m = 6;
        for (int i = 0; i < 6; ++i)
        {
            EXPECT_NEAR(raw(18 + i, m + 18 + i), 2 * d.l[i], 1e-9 * d.l[i]);
            EXPECT_NEAR(raw(72 + i, m + 72 + i), d.margins[12 + i], 1e-9);
            EXPECT_NEAR(raw(30 + i, m + 30 + i), d.J(i, i), 1e-9 * (1 + std::abs(d.J(i, i))));
        }
        EXPECT_NEAR(raw(0, 0), -1.0, 1e-12);  // d(d_1x - x)/dx
    }
}

TEST(FullConstraint, AgreesWithTheReducedFormulation)
{
    for (const Case &c : allCases())
    {
        std::mt19937 rng(81);
        int both = 0, neither = 0;
        for (int t = 0; t < 300; ++t)
        {
            const Eigen::VectorXd y = randomY(rng, c, true);
            Eigen::VectorXd xf(c.full->getAmbientDimension()), xr(c.reduced->getAmbientDimension());
            bool okF = true, okR = true;
            try
            {
                c.full->lift(y, xf);
            }
            catch (const InputError &)
            {
                okF = false;
            }
            try
            {
                c.reduced->lift(y, xr);
            }
            catch (const InputError &)
            {
                okR = false;
            }
            EXPECT_EQ(okF, okR) << c.name << " at y = " << y.transpose();
            both += okF && okR;
            neither += !okF && !okR;
            if (okF && okR)
            {
                // same pose, and the tension barriers agree with the reduced ones (same K, same margins)
                const unsigned int m = c.full->motion().dimension();
                EXPECT_NEAR((c.full->pose(xf) - c.reduced->pose(xr)).norm(), 0, 1e-14);
                EXPECT_NEAR((xf.segment<12>(m + 72) - xr.segment<12>(m + 12)).norm(), 0,
                            1e-8 * (1 + xr.segment<12>(m + 12).norm()));
            }
        }
        EXPECT_GT(both, 5) << c.name;
        EXPECT_GT(neither, 5) << c.name;
    }
}

TEST(FullConstraint, ProjectionOfAPerturbedStateReturnsToTheManifold)
{
    // OMPL's Newton projection (ompl::base::Constraint::project) from a point off M as an atlas makes them: a step in
    // the tangent space (ambient length 0.02) plus isotropic noise. (Isotropic noise alone must stay small: the
    // v_i ellipsoid vᵀ B̂ v = 1 has semi-axes from about 1e-5 to 1e-1 ambient units, cond(B) being 1e4..1e6.)
    for (const Case &c : allCases())
    {
        std::mt19937 rng(91);
        std::normal_distribution<double> n;
        const unsigned int m = c.full->motion().dimension();
        const auto xs = liftedStates(c, 10, 92);
        ASSERT_GE(xs.size(), 5u);
        HexapodData d;
        int converged = 0;
        for (const auto &x0 : xs)
        {
            const TestSVD svd(J(*c.full, x0), Eigen::ComputeFullV);
            Eigen::VectorXd xi(m);
            for (unsigned int k = 0; k < m; ++k)
                xi[k] = n(rng);
            Eigen::VectorXd x = perturbed(rng, x0 + 0.02 * svd.matrixV().rightCols(m) * xi.normalized(), 0, 1e-6);
            ASSERT_GT(F(*c.full, x).norm(), 1e-6);
            const bool ok = c.full->project(x);
            EXPECT_TRUE(ok) << c.name;
            if (!ok)
                continue;
            ++converged;
            EXPECT_LE(F(*c.full, x).norm(), c.full->getTolerance());
            EXPECT_TRUE(c.full->inPositiveBranch(x)) << c.name;
            computeFeasibility(c.full->model(), c.full->pose(x), d);
            EXPECT_TRUE(d.feasible) << c.name;
            // and the projected state is the lift of its pose
            Eigen::VectorXd xl(x.size());
            c.full->lift(x.head(m), xl);
            EXPECT_LE((xl - x).cwiseAbs().maxCoeff(), 1e-6 * (1 + x.cwiseAbs().maxCoeff())) << c.name;
            EXPECT_NEAR((c.full->tensions(x) - d.f0).norm(), 0, 1e-7 * (1 + d.f0.norm())) << c.name;
            EXPECT_NEAR((c.full->halfWidths(x) - d.v).norm(), 0, 1e-7 * (1 + d.v.norm())) << c.name;
        }
        EXPECT_EQ(converged, static_cast<int>(xs.size())) << c.name;
    }
}

TEST(FullConstraint, ProjectionFromLongerTangentSteps)
{
    // information only (the rate depends on the robot): how often OMPL's plain Newton projection converges, onto
    // M⁺ with a feasible pose, from tangent steps of 0.05 and 0.1
    for (const Case &c : {robot1Free(), robot1Slice(), robot2Sphere(false)})
    {
        std::mt19937 rng(93);
        std::normal_distribution<double> n;
        const unsigned int m = c.full->motion().dimension();
        const auto xs = liftedStates(c, 30, 94);
        HexapodData d;
        for (double step : {0.05, 0.1})
        {
            int ok = 0;
            for (const auto &x0 : xs)
            {
                const TestSVD svd(J(*c.full, x0), Eigen::ComputeFullV);
                Eigen::VectorXd xi(m);
                for (unsigned int k = 0; k < m; ++k)
                    xi[k] = n(rng);
                Eigen::VectorXd x = x0 + step * svd.matrixV().rightCols(m) * xi.normalized();
                if (!c.full->project(x))
                    continue;
                computeFeasibility(c.full->model(), c.full->pose(x), d);
                ok += d.feasible && c.full->inPositiveBranch(x);
            }
            std::cout << "[ info ] " << c.name << ": tangent step " << step << ": " << ok << " / " << xs.size()
                      << " projections converged onto M+ at a feasible pose\n";
        }
    }
}

TEST(FullConstraint, BarrierBoundsAreTheClearances)
{
    const Case c = robot1Free();
    Eigen::VectorXd lo, hi;
    c.full->ambientBounds(1e3, lo, hi);
    const unsigned int m = 6;
    ASSERT_EQ(lo.size(), m + 84);
    for (unsigned int off : {24u, 72u, 78u})
        for (int i = 0; i < 6; ++i)
        {
            EXPECT_EQ(lo[m + off + i], 0.0);
            EXPECT_EQ(hi[m + off + i], 1.0);
        }
    const auto &lim = c.full->model().limits();
    for (int i = 0; i < 6; ++i)
    {
        EXPECT_NEAR(lo[m + 18 + i] * c.full->lengthScale(), lim.lengthLo[i], 1e-9);
        EXPECT_NEAR(hi[m + 18 + i] * c.full->lengthScale(), lim.lengthHi[i], 1e-9);
    }
    // every lifted state with margins above twice the clearances is inside the bounds
    for (const auto &x : liftedStates(c, 20, 101))
    {
        HexapodData d;
        computeFeasibility(c.full->model(), c.full->pose(x), d);
        if (d.margins.head<12>().minCoeff() < 2 * c.full->clearance().length ||
            d.margins.tail<12>().minCoeff() < c.full->clearance().tension)
            continue;
        for (unsigned int k = m; k < m + 84; ++k)
        {
            EXPECT_GE(x[k], lo[k]) << k;
            EXPECT_LE(x[k], hi[k]) << k;
        }
    }
}

TEST(FullConstraint, FunctionAndJacobianDoNotAllocate)
{
    for (const Case &c : {robot1Free(), robot2Sphere(true), generalCase(true)})
    {
        const auto xs = liftedStates(c, 2, 111);
        ASSERT_FALSE(xs.empty());
        Eigen::VectorXd f(c.full->getCoDimension());
        Eigen::MatrixXd j(c.full->getCoDimension(), c.full->getAmbientDimension());
        const Eigen::VectorXd &x = xs.front();
        c.full->function(x, f);  // warm up
        c.full->jacobian(x, j);
#if defined(__SANITIZE_ADDRESS__)
        ASSERT_NE(mallocHookInstalled, 0) << "ASan refused the allocation hook";
#endif
        mallocCount = 0;
        countMallocs = true;
        c.full->function(x, f);
        c.full->jacobian(x, j);
        countMallocs = false;
        EXPECT_EQ(mallocCount.load(), 0) << c.name;
        // the counter works
        mallocCount = 0;
        countMallocs = true;
        Eigen::VectorXd *probe = new Eigen::VectorXd(100);
        countMallocs = false;
        delete probe;
        EXPECT_GE(mallocCount.load(), 1);
    }
}

TEST(FullConstraint, DegenerateInputGivesLargeFiniteValues)
{
    const Case c = robot1Free();
    Eigen::VectorXd x = liftedStates(c, 1, 121).front();
    x[6 + 18] = 0;  // l_1 = 0
    const Eigen::VectorXd f = F(*c.full, x);
    EXPECT_TRUE(f.allFinite());
    EXPECT_GT(f.norm(), 1e9);
    EXPECT_TRUE(J(*c.full, x).allFinite());
    EXPECT_FALSE(c.full->inPositiveBranch(x));
}
