// The reduced navigation constraint, motion maps and the pose-space motion checker, against finite
// differences and the closed-form oracle.
#include <cmath>
#include <random>

#include "cablenav/manifold/LinearAlgebra.h"
#include <gtest/gtest.h>

#include "TestUtil.h"
#include "cablenav/Errors.h"
#include "cablenav/manifold/NavigationConstraint.h"
#include "cablenav/manifold/ConstrainedSpaces.h"
#include "cablenav/manifold/PoseMotionChecker.h"
#include "cablenav/problem/Planning.h"
#include "cablenav/problem/PlanningContext.h"

using namespace cablenav;
using namespace cablenav::manifold;

namespace
{
    struct Case
    {
        std::string name;
        problem::Problem pb;
        MotionMap motion;
    };

    std::vector<Case> cases()
    {
        std::vector<Case> c;
        for (const char *n : {"robot1_qs_qg", "robot2_q2_q3", "robot2_q2_q3_sigma_free", "robot2_q2_q3_free"})
        {
            auto pb = test::loadPaperProblem(n);
            c.push_back({n, pb, problem::makeMotionMap(pb, problem::defaultPositionScale(pb))});
        }
        // the free 6-D motion of Robot 1
        auto pb = test::loadPaperProblem("robot1_qs_qg");
        c.push_back({"robot1_free", pb, MotionMap::free(problem::defaultPositionScale(pb))});
        return c;
    }

    /// random feasible motion coordinates near the start (by rejection)
    std::vector<Eigen::VectorXd> feasibleSamples(const Case &c, std::mt19937 &rng, int n, double spread)
    {
        std::vector<Eigen::VectorXd> out;
        std::normal_distribution<double> g(0, spread);
        const Eigen::VectorXd y0 = c.motion.coordinates(c.pb.start);
        model::HexapodData d;
        for (int tries = 0; tries < 20000 && static_cast<int>(out.size()) < n; ++tries)
        {
            Eigen::VectorXd y = y0;
            for (int j = 0; j < y.size(); ++j)
                y[j] += g(rng);
            const Pose q = c.motion.pose(y);
            if (q[4] < 0 || q[4] > M_PI)
                continue;
            model::computeFeasibility(*c.pb.model, q, d);
            if (d.feasible && (d.margins.head<12>().array() > problem::makeClearance(c.pb).length).all() &&
                (d.margins.tail<12>().array() > problem::makeClearance(c.pb).tension).all())
                out.push_back(y);
        }
        return out;
    }

    void expectJacobianMatchesFD(const ompl::base::Constraint &con, const Eigen::VectorXd &x, const std::string &where)
    {
        const unsigned int n = con.getAmbientDimension(), m = con.getCoDimension();
        Eigen::MatrixXd J(m, n), fd(m, n);
        con.jacobian(x, J);
        Eigen::VectorXd fp(m), fm(m);
        for (unsigned int j = 0; j < n; ++j)
        {
            const double h = std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(x[j]));
            Eigen::VectorXd xp = x, xm = x;
            xp[j] += h;
            xm[j] -= h;
            con.function(xp, fp);
            con.function(xm, fm);
            fd.col(j) = (fp - fm) / (2 * h);
        }
        for (unsigned int i = 0; i < m; ++i)
            for (unsigned int j = 0; j < n; ++j)
                ASSERT_NEAR(J(i, j), fd(i, j), 1e-5 * (1 + std::abs(fd(i, j)))) << where << " row " << i << " col " << j;
    }
}  // namespace

TEST(MotionMap, JacobianAndInverse)
{
    std::mt19937 rng(11);
    for (const auto &c : cases())
    {
        for (const auto &y : feasibleSamples(c, rng, 10, 0.2))
        {
            EXPECT_NEAR((c.motion.coordinates(c.motion.pose(y)) - y).norm(), 0, 1e-9) << c.name;
            EXPECT_NEAR(c.motion.residual(c.motion.pose(y)), 0, 1e-9) << c.name;
            Eigen::Matrix<double, 6, Eigen::Dynamic> D(6, c.motion.dimension());
            c.motion.jacobian(y, D);
            for (unsigned int k = 0; k < c.motion.dimension(); ++k)
            {
                const double h = 1e-6;
                Eigen::VectorXd yp = y, ym = y;
                yp[k] += h;
                ym[k] -= h;
                const Pose fd = (c.motion.pose(yp) - c.motion.pose(ym)) / (2 * h);
                EXPECT_NEAR((fd - D.col(k)).norm(), 0, 1e-6 * (1 + fd.norm())) << c.name;
            }
        }
    }
}

TEST(ReducedConstraint, JacobianMatchesFiniteDifferencesOnAndOffTheManifold)
{
    std::mt19937 rng(12);
    std::normal_distribution<double> g(0, 1);
    for (const auto &c : cases())
    {
        ReducedNavigationConstraint con(c.pb.model, c.motion, problem::makeClearance(c.pb));
        for (const auto &y : feasibleSamples(c, rng, 8, 0.2))
        {
            Eigen::VectorXd x(con.getAmbientDimension());
            con.lift(y, x);
            expectJacobianMatchesFD(con, x, c.name + " on M");
            Eigen::VectorXd xo = x;
            for (int j = 0; j < xo.size(); ++j)
                xo[j] += 0.01 * g(rng) * (j < static_cast<int>(c.motion.dimension()) ? 1.0 : x[j]);
            expectJacobianMatchesFD(con, xo, c.name + " off M");
        }
    }
}

TEST(ReducedConstraint, InterleavedEvaluationsEqualFreshOnes)
{
    // the constraint keeps the kinematics of the last pose it evaluated (ψ evaluates F and J at one point after
    // the other): any order of F and J calls at repeated and new points gives a fresh constraint's values, bit
    // for bit
    std::mt19937 rng(21);
    std::uniform_int_distribution<int> pick(0, 3);
    for (const auto &c : cases())
    {
        ReducedNavigationConstraint con(c.pb.model, c.motion, problem::makeClearance(c.pb));
        std::vector<Eigen::VectorXd> xs;
        for (const auto &y : feasibleSamples(c, rng, 4, 0.2))
        {
            Eigen::VectorXd x(con.getAmbientDimension());
            con.lift(y, x);
            xs.push_back(x);
            x.head(c.motion.dimension()) += Eigen::VectorXd::Constant(c.motion.dimension(), 0.05);
            xs.push_back(x);  // off M, and a pose the lift did not see
        }
        const auto n = con.getAmbientDimension(), co = con.getCoDimension();
        for (int t = 0; t < 200; ++t)
        {
            const Eigen::VectorXd &x = xs[(t * 7 + pick(rng)) % xs.size()];
            ReducedNavigationConstraint fresh(c.pb.model, c.motion, problem::makeClearance(c.pb));
            if (t % 2 == 0)
            {
                Eigen::VectorXd f(co), g(co);
                con.function(x, f);
                fresh.function(x, g);
                ASSERT_TRUE(f == g) << c.name << " F at evaluation " << t;
            }
            else
            {
                Eigen::MatrixXd J(co, n), K(co, n);
                con.jacobian(x, J);
                fresh.jacobian(x, K);
                ASSERT_TRUE(J == K) << c.name << " J at evaluation " << t;
            }
        }
    }
}

TEST(ReducedConstraint, NearTheBorderJacobianStillMatchesAndHasFullRank)
{
    // walk from qs towards qg (the straight segment leaves C) until the smallest tension margin is a few clearances
    const auto pb = test::loadPaperProblem("robot1_qs_qg");
    const auto motion = problem::makeMotionMap(pb, problem::defaultPositionScale(pb));
    const Clearance cl = problem::makeClearance(pb);
    ReducedNavigationConstraint con(pb.model, motion, cl);
    model::HexapodData d;
    int found = 0;
    for (int k = 0; k <= 2000 && found < 5; ++k)
    {
        const Pose q = pb.start + (pb.goal - pb.start) * (k / 2000.0);
        model::computeFeasibility(*pb.model, q, d);
        if (!d.feasible)
            break;
        if (d.margins.tail<12>().minCoeff() < 3 * cl.tension && d.margins.tail<12>().minCoeff() > cl.tension)
        {
            ++found;
            const Eigen::VectorXd x = con.liftPose(q);
            expectJacobianMatchesFD(con, x, "near border");
            Eigen::MatrixXd J(con.getCoDimension(), con.getAmbientDimension());
            con.jacobian(x, J);
            const Eigen::VectorXd sv = singularValues(J);
            EXPECT_GT(sv.minCoeff() / sv.maxCoeff(), 1e-8);
        }
    }
    EXPECT_GT(found, 0);
}

TEST(ReducedConstraint, FullRankOnSampledStates)
{
    std::mt19937 rng(13);
    double worst = 0;
    for (const auto &c : cases())
    {
        ReducedNavigationConstraint con(c.pb.model, c.motion, problem::makeClearance(c.pb));
        for (const auto &y : feasibleSamples(c, rng, 20, 0.3))
        {
            Eigen::VectorXd x(con.getAmbientDimension());
            con.lift(y, x);
            Eigen::MatrixXd J(con.getCoDimension(), con.getAmbientDimension());
            con.jacobian(x, J);
            const Eigen::VectorXd sv = singularValues(J);
            worst = std::max(worst, sv.maxCoeff() / sv.minCoeff());
            EXPECT_GT(sv.minCoeff(), 0.5) << c.name;  // the barrier columns alone give singular values >= 1
        }
    }
    RecordProperty("worst_condition_number", std::to_string(worst));
}

TEST(ReducedConstraint, LiftedStatesAreOnMAndValidityAgreesWithTheOracle)
{
    std::mt19937 rng(14);
    std::normal_distribution<double> g(0, 0.6);
    for (const auto &c : cases())
    {
        const Clearance cl = problem::makeClearance(c.pb);
        ReducedNavigationConstraint con(c.pb.model, c.motion, cl);
        const double bound = c.pb.model->limits().lengthHi.maxCoeff();
        model::HexapodData d;
        int agreeFeasible = 0, agreeInfeasible = 0;
        const Eigen::VectorXd y0 = c.motion.coordinates(c.pb.start);
        for (int t = 0; t < 300; ++t)
        {
            Eigen::VectorXd y = y0;
            for (int j = 0; j < y.size(); ++j)
                y[j] += g(rng);
            const Pose q = c.motion.pose(y);
            model::computeFeasibility(*c.pb.model, q, d);
            Eigen::VectorXd lo, hi;
            c.motion.bounds(bound, lo, hi);
            const bool inBounds = ((y.array() >= lo.array()) && (y.array() <= hi.array())).all();
            const bool oracle = inBounds && d.feasible && (d.margins.head<12>().array() >= cl.length).all() &&
                                (d.margins.tail<12>().array() >= cl.tension).all();
            Eigen::VectorXd x(con.getAmbientDimension());
            if (con.liftFailure(q).empty())
            {
                con.lift(y, x);
                Eigen::VectorXd F(con.getCoDimension());
                con.function(x, F);
                EXPECT_LT(F.norm(), 1e-10);
                EXPECT_TRUE(con.inPositiveBranch(x));
                EXPECT_EQ(con.isValidState(x, bound), oracle) << c.name;
                ++agreeFeasible;
            }
            else
            {
                // liftFailure also names margins below the clearance; lift itself refuses infeasible poses only
                EXPECT_FALSE(oracle);
                if (!d.feasible)
                {
                    EXPECT_THROW(con.lift(y, x), InputError);
                }
                // a state with the pose's barrier values flipped in sign is on M but on another branch
                if (d.feasible)
                    continue;
                if (!d.singular && (d.margins.array() != 0).all())
                {
                    x.head(c.motion.dimension()) = y;
                    for (int k = 0; k < 24; ++k)
                        x[c.motion.dimension() + k] = 1.0 / (con.barrierScale()[k] * d.margins[k]);
                    Eigen::VectorXd F(con.getCoDimension());
                    con.function(x, F);
                    EXPECT_LT(F.norm(), 1e-8);           // on M ...
                    EXPECT_FALSE(con.inPositiveBranch(x));  // ... but not on M+
                    EXPECT_FALSE(con.isValidState(x, bound));
                    ++agreeInfeasible;
                }
            }
        }
        EXPECT_GT(agreeFeasible, 5) << c.name;
        EXPECT_GT(agreeInfeasible, 5) << c.name;
    }
}

TEST(ReducedConstraint, LiftingAnInfeasiblePoseNamesTheMargins)
{
    const auto pb = test::loadPaperProblem("robot1_qs_qg");
    const auto motion = problem::makeMotionMap(pb, problem::defaultPositionScale(pb));
    ReducedNavigationConstraint con(pb.model, motion, problem::makeClearance(pb));
    const Pose mid = 0.5 * (pb.start + pb.goal);  // on the straight segment, outside C
    try
    {
        con.liftPose(mid);
        FAIL();
    }
    catch (const InputError &e)
    {
        EXPECT_NE(std::string(e.what()).find("fmin"), std::string::npos) << e.what();
    }
}

TEST(PoseMotionChecker, RejectsTheStraightSegmentAndAcceptsShortFeasibleOnes)
{
    const auto pb = test::loadPaperProblem("robot1_qs_qg");
    const auto motion = problem::makeMotionMap(pb, problem::defaultPositionScale(pb));
    PoseMotionChecker checker(pb.model, motion);
    const auto r = checker.checkPoses(pb.start, pb.goal);
    EXPECT_FALSE(r.valid);
    EXPECT_GT(r.firstViolationAt, 0);
    EXPECT_LT(r.firstViolationAt, 1);
    Pose q = pb.start;
    q[3] += 0.05;
    const auto ok = checker.checkPoses(pb.start, q);
    EXPECT_TRUE(ok.valid);
    EXPECT_GT(ok.minMargin, 0);
    // phi wraps: -3.1 to 3.1 is a 0.083 rad motion through ±pi, not 6.2 rad
    Pose a = pb.start, b = pb.start;
    a[3] = -3.1;
    b[3] = 3.1;
    EXPECT_NEAR(PoseMotionChecker::poseDifference(a, b)[3], 6.2 - 2 * M_PI, 1e-12);
}

TEST(PoseMotionChecker, DoesNotJumpTheBandAlongASingularityCurve)
{
    // On the segment from qs to (-1.2, 2.0) det J changes sign. From each sign change, walk out along the segment
    // over the feasible poses on either side and take the one with the largest smallest margin (well inside, not
    // on the border, where the first steps would be tiny anyway): the motion between the two crosses the band.
    // The checker must reject it at every resolution; a plain discretisation with equal steps must accept it at
    // some of those resolutions, or the pair would not be a band a checker can jump.
    const auto pb = test::loadPaperProblem("robot1_nopath");
    const auto motion = problem::makeMotionMap(pb, problem::defaultPositionScale(pb));
    model::HexapodData d;
    const int n = 20000;
    auto poseAt = [&](int i) { return Pose(pb.start + (pb.goal - pb.start) * (static_cast<double>(i) / n)); };
    auto marginAt = [&](int i) {
        model::computeFeasibility(*pb.model, poseAt(i), d);
        return d.feasible ? d.minMargin : -1.0;
    };
    double prevDet = 0;
    int crossings = 0, jumpedBySamples = 0;
    for (int k = 0; k <= n; ++k)
    {
        model::computeFeasibility(*pb.model, poseAt(k), d);
        const double det = d.detJ;
        if (k > 0 && prevDet * det < 0)
        {
            // the best-margin feasible pose within 0.2 of the segment on each side, past the band
            auto bestFrom = [&](int from, int dir) {
                int i = from, best = -1;
                double bestMargin = 0;
                while (i >= 0 && i <= n && marginAt(i) <= 0 && std::abs(i - from) < n / 5)
                    i += dir;
                for (; i >= 0 && i <= n && std::abs(i - from) < n / 5; i += dir)
                {
                    const double m = marginAt(i);
                    if (m <= 0)
                        break;
                    if (m > bestMargin)
                    {
                        bestMargin = m;
                        best = i;
                    }
                }
                return best;
            };
            const int lo = bestFrom(k - 1, -1), hi = bestFrom(k, +1);
            ASSERT_GE(lo, 0);
            ASSERT_GE(hi, 0);
            ++crossings;
            const Pose a = poseAt(lo), b = poseAt(hi);
            ASSERT_GT(marginAt(lo), 0.01);
            ASSERT_GT(marginAt(hi), 0.01);
            for (double res : {0.005, 0.05, 0.5, 2.0})
            {
                PoseMotionChecker checker(pb.model, motion, res);
                EXPECT_FALSE(checker.checkPoses(a, b).valid)
                    << "band between margins " << marginAt(lo) << " and " << marginAt(hi) << " jumped at resolution " << res;
                // a plain discretisation at this resolution (equal steps, no step rule): does it see the band?
                const Pose dq = PoseMotionChecker::poseDifference(a, b);
                const int steps = std::max(1, static_cast<int>(std::ceil(checker.poseStepLength(dq) / res)));
                bool allFeasible = true;
                for (int j = 0; j <= steps; ++j)
                {
                    model::computeFeasibility(*pb.model, Pose(a + dq * (static_cast<double>(j) / steps)), d);
                    allFeasible = allFeasible && d.feasible;
                }
                if (allFeasible)
                    ++jumpedBySamples;
            }
        }
        prevDet = det;
    }
    EXPECT_GT(crossings, 0);
    EXPECT_GT(jumpedBySamples, 0) << "equal steps see every band: the pairs do not test a jump";
}

namespace
{
    /// the reduced constraint with one Jacobian entry 1 % off: what a sanity check has to catch
    class OneEntryOff : public ReducedNavigationConstraint
    {
    public:
        using ReducedNavigationConstraint::ReducedNavigationConstraint;
        void jacobian(const Eigen::Ref<const Eigen::VectorXd> &x, Eigen::Ref<Eigen::MatrixXd> out) const override
        {
            ReducedNavigationConstraint::jacobian(x, out);
            out(14, 1) *= 1.01;
        }
    };
}  // namespace

TEST(ConstrainedSpaces, TheJacobianCheckPassesTheAnalyticJacobianAndCatchesAWrongEntry)
{
    // OMPL 1.5.2's check (|J - N|_F against the projection tolerance 1e-8) fails for every Jacobian of this size:
    // its difference quotients are off by about 1e-7 of an entry. jacobianDeviation compares entry by entry, with
    // the best of six steps.
    std::mt19937 rng(31);
    for (const auto &c : cases())
    {
        ReducedNavigationConstraint con(c.pb.model, c.motion, problem::makeClearance(c.pb));
        OneEntryOff wrong(c.pb.model, c.motion, problem::makeClearance(c.pb));
        for (const auto &y : feasibleSamples(c, rng, 4, 0.2))
        {
            Eigen::VectorXd x(con.getAmbientDimension());
            con.lift(y, x);
            Eigen::MatrixXd a(con.getCoDimension(), con.getAmbientDimension()), n = a;
            con.jacobian(x, a);
            con.ompl::base::Constraint::jacobian(x, n);
            EXPECT_GT((a - n).norm(), con.getTolerance()) << c.name << ": OMPL's own check would pass here";
            EXPECT_LE(jacobianDeviation(con, x), jacobianCheckTolerance) << c.name;
            std::string where;
            EXPECT_GT(jacobianDeviation(wrong, x, &where), 1e-3) << c.name;
            EXPECT_EQ(where.rfind("row 14, column 1 ", 0), 0u) << where;
        }
    }
    // a state OMPL's atlas sampler returned on Robot 1 (clamped to the bounds θ = π and s = 1, |F| ≈ 7e6 next to
    // a singularity): the smallest steps are noise there (the φ column's quotient with h = 1e-8 is off by 1.6 %),
    // the larger ones agree to 1e-6
    auto c = cases()[0];
    ReducedNavigationConstraint con(c.pb.model, c.motion, problem::makeClearance(c.pb));
    Eigen::VectorXd x(26);
    x << 3.46358, M_PI, 0.00279767, 0.00344553, 0.00294177, 0.00386598, 0.0023389, 0.00262933, 0.00701463,
        0.00476714, 0.00624733, 0.00414364, 0.013803, 0.008356, 0.0204964, 0.00839658, 0.00616546, 0.00278109, 1,
        0.00509406, 0.00227743, 0.00272564, 0.00313041, 0.00813999, 0.00210323, 0.00346424;
    EXPECT_LE(jacobianDeviation(con, x), jacobianCheckTolerance);
}

TEST(ConstrainedSpaces, EverySpaceChecksItsJacobianEntryByEntry)
{
    // the spaces the contexts make run the check above in sanityChecks(), which OMPL's printProperties (every
    // benchmark log) calls; OMPL's other checks follow it
    problem::seedRandom(5);
    const auto pb = test::loadPaperProblem("robot1_qs_qg");
    for (const char *spec : {"rrtconnect:atlas", "rrtconnect:projected", "rrtconnect:tangent-bundle"})
    {
        problem::PlanningContext ctx(pb, spec);
        const auto &space = *ctx.setup()->getStateSpace()->as<ompl::base::ConstrainedStateSpace>();
        EXPECT_NO_THROW(checkJacobianOnSamples(space, 100)) << spec;
        try
        {
            space.sanityChecks();
        }
        catch (const ompl::Exception &e)
        {
            // OMPL's samplers clamp to the bounds after projecting (docs/decisions.md): that check may fail
            EXPECT_EQ(std::string(e.what()).find("Jacobian"), std::string::npos) << spec << ": " << e.what();
        }
    }
}
