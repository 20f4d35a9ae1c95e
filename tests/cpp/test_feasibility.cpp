// Model layer: kinematics, screw Jacobian, wrench transforms and the closed-form margins, against finite
// differences, an independent formulation and the paper's facts.
#include <cmath>
#include <cstring>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "TestUtil.h"
#include "cablenav/model/Feasibility.h"
#include "cablenav/model/SmallLu.h"
#include "cablenav/model/WrenchEllipsoid.h"

using namespace cablenav;
using namespace cablenav::model;

namespace
{
    HexapodModel generalHexapod(const WrenchEllipsoid *contact = nullptr)
    {
        return *test::generalHexapod(0.6, contact);
    }
}  // namespace

TEST(Rotation, DerivativesMatchFiniteDifferences)
{
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-3, 3);
    for (Orientation o : {Orientation::TiltTorsion, Orientation::ZYZ})
        for (int trial = 0; trial < 20; ++trial)
        {
            double ang[3] = {u(rng), std::abs(u(rng)), u(rng)};
            Mat3 R;
            std::array<Mat3, 3> D;
            rotationWithDerivatives(o, ang[0], ang[1], ang[2], R, &D);
            EXPECT_NEAR((R.transpose() * R - Mat3::Identity()).norm(), 0, 1e-12);
            EXPECT_NEAR(R.determinant(), 1, 1e-12);
            EXPECT_NEAR((R - rotation(o, ang[0], ang[1], ang[2])).norm(), 0, 1e-14);
            for (int k = 0; k < 3; ++k)
            {
                const double h = std::cbrt(1e-16) * std::max(1.0, std::abs(ang[k]));
                double ap[3] = {ang[0], ang[1], ang[2]}, am[3] = {ang[0], ang[1], ang[2]};
                ap[k] += h;
                am[k] -= h;
                const Mat3 fd = (rotation(o, ap[0], ap[1], ap[2]) - rotation(o, am[0], am[1], am[2])) / (2 * h);
                EXPECT_NEAR((fd - D[k]).norm(), 0, 1e-8);
            }
        }
}

TEST(Rotation, TiltTorsionAtThetaZeroIsTorsionOnly)
{
    // theta = 0: every phi gives the same R when sigma is fixed
    const Mat3 R0 = rotation(Orientation::TiltTorsion, 0.0, 0.0, 0.7);
    for (double phi : {-3.0, -1.0, 0.5, 2.9})
        EXPECT_NEAR((rotation(Orientation::TiltTorsion, phi, 0.0, 0.7) - R0).norm(), 0, 1e-14);
    EXPECT_NEAR(rotationDistance(R0, rotation(Orientation::TiltTorsion, 1.0, 0.0, 0.7 + 0.3)), 0.3, 1e-12);
}

TEST(WrenchFrames, LoadAtOriginWithZeroOffsetIsUnchanged)
{
    Vec6 w;
    w << 1, 2, 3, 4, 5, 6;
    Mat6 E = Mat6::Random();
    E = E * E.transpose() + Mat6::Identity();
    EXPECT_EQ(wrenchToBase(w, Vec3::Zero()), w);
    EXPECT_NEAR((shapeToBase(E, Vec3::Zero()) - E).norm(), 0, 0);
}

TEST(WrenchFrames, TransformMapsEllipsoidPointsToEllipsoidPoints)
{
    // a wrench on the boundary of K in F3 is on the boundary of K in F1 after Eq. 20/21
    std::mt19937 rng(2);
    std::normal_distribution<double> n;
    Mat6 E = Mat6::Random();
    E = E * E.transpose() + Mat6::Identity();
    Vec6 w0 = Vec6::Random();
    const Vec3 c(30, -14, 210);
    const Mat6 E1 = shapeToBase(E, c);
    const Vec6 w01 = wrenchToBase(w0, c);
    Eigen::LLT<Mat6> llt(E);
    for (int t = 0; t < 10; ++t)
    {
        Vec6 z;
        for (int i = 0; i < 6; ++i)
            z[i] = n(rng);
        z.normalize();
        const Vec6 w3 = w0 + llt.matrixU().solve(z);  // (w3-w0)ᵀ E (w3-w0) = 1
        const Vec6 w1 = wrenchToBase(w3, c);
        EXPECT_NEAR((w1 - w01).dot(E1 * (w1 - w01)), 1.0, 1e-8);
    }
}

TEST(WrenchFrames, MinkowskiOfTwoIdenticalEllipsoidsDoublesRadii)
{
    Mat6 E = Mat6::Random();
    E = E * E.transpose() + Mat6::Identity();
    WrenchEllipsoid a{Vec6::Random(), E};
    const WrenchEllipsoid m = minkowskiBound(a, a);
    EXPECT_NEAR((m.center - 2 * a.center).norm(), 0, 1e-14);
    // radii double: shape divided by 4
    EXPECT_NEAR((m.shape - E / 4).norm() / E.norm(), 0, 1e-12);
    Eigen::SelfAdjointEigenSolver<Mat6> ea(E), em(m.shape);
    for (int i = 0; i < 6; ++i)
        EXPECT_NEAR(1 / std::sqrt(em.eigenvalues()[i]), 2 / std::sqrt(ea.eigenvalues()[i]), 1e-9);
}

TEST(Feasibility, ScrewJacobianBalancesWrenchIndependently)
{
    // J f0 = w0 solved directly, and v_ii from the extreme points of the tension ellipsoid, vs. the closed form
    const HexapodModel m = generalHexapod();
    std::mt19937 rng(3);
    HexapodData d;
    const Pose centre = (Pose() << 10, -20, 400, 0.3, 0.4, -0.2).finished();
    for (int t = 0; t < 50; ++t)
    {
        const Pose q = test::randomPoseNear(rng, centre, 80, 0.5);
        computeFeasibility(m, q, d);
        ASSERT_FALSE(d.singular);
        // independent: build J from the geometry directly
        const Mat3 R = rotation(m.orientation(), q[3], q[4], q[5]);
        Mat6 J;
        for (int i = 0; i < 6; ++i)
        {
            const Vec3 dvec = q.head<3>() + R * m.platform()[i] - m.base()[i];
            const Vec3 uvec = dvec.normalized();
            // moment about O of a force along u through B_i equals that through A_i
            const Vec3 Bi = q.head<3>() + R * m.platform()[i];
            J.col(i) << uvec, Bi.cross(uvec);
        }
        EXPECT_NEAR((J - d.J).norm(), 0, 1e-9 * J.norm());
        const Vec3 c = q.head<3>() + R * m.loadPoint();
        Vec6 w0 = m.load().center;
        w0.tail<3>() += c.cross(w0.head<3>());
        const Vec6 f0 = J.fullPivLu().solve(w0);
        EXPECT_NEAR((f0 - d.f0).norm(), 0, 1e-9 * (1 + f0.norm()));
        // extreme of f_i over {w : (w-w0)ᵀE(w-w0) <= 1}: max of e_iᵀ J⁻¹ (w - w0) = sqrt(e_iᵀ J⁻¹ E⁻¹ J⁻ᵀ e_i)
        const Mat6 E1 = shapeToBase(m.load().shape, c);
        for (int i = 0; i < 6; ++i)
        {
            const Vec6 row = J.transpose().fullPivLu().solve(Vec6::Unit(i));  // J⁻ᵀ e_i
            const Vec6 wstar = E1.ldlt().solve(row);                            // maximiser direction
            const double vi = row.dot(wstar) / std::sqrt(wstar.dot(E1 * wstar));
            EXPECT_NEAR(vi, d.v[i], 1e-9 * (1 + vi));
        }
    }
}

TEST(Feasibility, DerivativesMatchCentralFiniteDifferences)
{
    WrenchEllipsoid contact;
    contact.center << 0.1, 0.2, -0.3, 3, 2, 1;
    contact.shape = Mat6::Identity() * 50;
    contact.shape(3, 3) = contact.shape(4, 4) = contact.shape(5, 5) = 0.5;
    for (bool withContact : {false, true})
    {
        const HexapodModel m = generalHexapod(withContact ? &contact : nullptr);
        std::mt19937 rng(4);
        HexapodData d, dp, dm;
        const Pose centre = (Pose() << 10, -20, 400, 0.3, 0.4, -0.2).finished();
        for (int t = 0; t < 30; ++t)
        {
            const Pose q = test::randomPoseNear(rng, centre, 80, 0.5);
            computeFeasibility(m, q, d);
            computeFeasibilityDerivatives(m, d);
            for (int k = 0; k < 6; ++k)
            {
                const double h = std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(q[k]));
                Pose qp = q, qm = q;
                qp[k] += h;
                qm[k] -= h;
                computeFeasibility(m, qp, dp);
                computeFeasibility(m, qm, dm);
                const Margins fd = (dp.margins - dm.margins) / (2 * h);
                for (int r = 0; r < 24; ++r)
                {
                    const double scale = 1 + std::abs(fd[r]);
                    EXPECT_NEAR(d.Dq_margins(r, k), fd[r], 1e-5 * scale)
                        << "margin " << marginName(r) << " coord " << k << " contact " << withContact;
                }
            }
        }
    }
}

TEST(Feasibility, WithoutTheDerivativesEveryOtherFieldIsTheSameToTheLastBit)
{
    // the motion checks' samples and the validity checker skip dR/dangles: what they read must not change at all
    // (verdicts and step sizes are compared with the margins), and D_R must not be silently stale
    WrenchEllipsoid contact;
    contact.center << 0.1, 0.2, -0.3, 3, 2, 1;
    contact.shape = Mat6::Identity() * 50;
    const HexapodModel general = generalHexapod(&contact);
    const HexapodModel zyz(general.base(), general.platform(), general.limits(), Orientation::ZYZ, general.load(),
                           general.loadPoint(), general.contact());
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> angle(-M_PI, M_PI);
    HexapodData full, lean;
    const Pose centre = (Pose() << 10, -20, 400, 0.3, 0.4, -0.2).finished();
    for (const HexapodModel *m : {&general, &zyz})
        for (int t = 0; t < 200; ++t)
        {
            Pose q = test::randomPoseNear(rng, centre, 80, 0.5);
            if (t % 2)
                q.tail<3>() << angle(rng), t % 4 == 1 ? 0.0 : angle(rng), angle(rng);  // θ = 0 and wide angles
            computeFeasibility(*m, q, full, Derivatives::Rotation);
            lean.D_R.fill(Mat3::Zero());
            lean.Binv.setZero();
            lean.Ey.setZero();
            computeFeasibility(*m, q, lean, Derivatives::None);
            auto same = [](const auto &a, const auto &b) { return std::memcmp(a.data(), b.data(), sizeof(a)) == 0; };
            EXPECT_TRUE(same(full.R, lean.R)) << t;
            EXPECT_TRUE(same(full.J, lean.J)) << t;
            EXPECT_TRUE(same(full.margins, lean.margins)) << t;
            EXPECT_TRUE(same(full.Jinv, lean.Jinv)) << t;
            EXPECT_EQ(full.detJ, lean.detJ);
            EXPECT_EQ(full.rcondJ, lean.rcondJ);
            EXPECT_EQ(full.feasible, lean.feasible);
            EXPECT_TRUE(same(full.v, lean.v)) << t;
            EXPECT_TRUE(same(full.f0, lean.f0)) << t;
            for (const Mat3 &D : lean.D_R)
                EXPECT_TRUE(D.array().isNaN().all());
            EXPECT_TRUE(lean.Binv.array().isNaN().all());
            EXPECT_TRUE(lean.Ey.array().isNaN().all());
        }
}

TEST(Feasibility, SingularJacobianIsInfeasibleNotNaN)
{
    // all platform anchors at one point and the base anchors in a plane through it: J has rank <= 5
    std::array<Vec3, 6> a, b;
    for (int i = 0; i < 6; ++i)
    {
        a[i] = Vec3(200 * std::cos(i), 200 * std::sin(i), 0);
        b[i] = Vec3::Zero();
    }
    CableLimits lim;
    lim.lengthLo.setConstant(1);
    lim.lengthHi.setConstant(1000);
    lim.tensionLo.setConstant(0.01);
    lim.tensionHi.setConstant(10);
    WrenchEllipsoid load;
    load.center << 0, 0, 1, 0, 0, 0;
    load.shape = Mat6::Identity() * 1e4;
    const HexapodModel m(a, b, lim, Orientation::TiltTorsion, load, Vec3::Zero());
    HexapodData d;
    computeFeasibility(m, (Pose() << 0, 0, 300, 0.1, 0.2, 0.3).finished(), d);
    EXPECT_TRUE(d.singular);
    EXPECT_FALSE(d.feasible);
    EXPECT_FALSE(d.margins.hasNaN());
    EXPECT_FALSE(d.f0.hasNaN());
    EXPECT_LT(d.minMargin, 0);
}

TEST(Feasibility, ADiagonalLoadShapeGivesTheNumbersOfTheFullProduct)
{
    // with a diagonal E the closed form multiplies by its diagonal only: v must be the full product's to the last bit
    const HexapodModel general = generalHexapod(nullptr);
    EXPECT_FALSE(general.loadShapeInverseDiagonal());
    WrenchEllipsoid load = general.load();
    load.shape = (Vec6() << 1e4, 2e4, 5e3, 3e2, 1e3, 7e2).finished().asDiagonal();
    const HexapodModel m(general.base(), general.platform(), general.limits(), general.orientation(), load,
                         general.loadPoint(), std::nullopt);
    ASSERT_TRUE(m.loadShapeInverseDiagonal());
    std::mt19937 rng(3);
    HexapodData d;
    const Pose centre = (Pose() << 10, -20, 400, 0.3, 0.4, -0.2).finished();
    int compared = 0;
    for (int t = 0; t < 100; ++t)
    {
        computeFeasibility(m, test::randomPoseNear(rng, centre, 150, 1.2), d);
        if (d.singular)
            continue;
        for (int i = 0; i < 6; ++i)
        {
            const Vec6 r = d.Jinv.row(i).transpose();
            Vec6 y = r;
            y.head<3>() += Vec3(r.tail<3>()).cross(d.c);
            const Vec6 ey = m.loadShapeInverse() * y;  // the full 6 x 6 product
            const double v = std::sqrt(std::max(0.0, y.dot(ey)));
            EXPECT_EQ(std::memcmp(&v, &d.v[i], sizeof v), 0) << "pose " << t << ", cable " << i;
            for (int j = 0; j < 3; ++j)
                EXPECT_EQ(std::memcmp(&ey[j], &d.Ey(j, i), sizeof(double)), 0) << "pose " << t << ", cable " << i;
        }
        ++compared;
    }
    EXPECT_GT(compared, 80);
}

TEST(SmallLu, FactorsAPermutationAndADeterminantToTheLastBitOfEigens)
{
    // Lu6 performs Eigen's PartialPivLU operations in Eigen's order: the same bits, whatever the pivoting (random
    // matrices, ties of magnitude, a zero column, scaled rows as J's), and an inverse whose product with A is I
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    int compared = 0;
    for (int t = 0; t < 400; ++t)
    {
        Mat6 a;
        for (int j = 0; j < 6; ++j)
            for (int i = 0; i < 6; ++i)
                a(i, j) = u(rng);
        if (t % 4 == 1)
        {
            a(1, 0) = 2;  // a tie of magnitude for the first pivot (the first of them is Eigen's)
            a(3, 0) = -2;
        }
        if (t % 4 == 2)
            a.bottomRows<3>() *= 1e3;  // moment rows in another unit
        if (t % 16 == 3)
            a.col(2).setZero();  // singular: a zero pivot, the factorization goes on as Eigen's does
        const Eigen::PartialPivLU<Mat6> ref(a);
        Lu6 lu;
        lu.compute(a);
        const Mat6 P = ref.permutationP() * Mat6::Identity();
        for (int i = 0; i < 6; ++i)
        {
            EXPECT_EQ(P(i, lu.perm[static_cast<std::size_t>(i)]), 1.0) << "matrix " << t << ", row " << i;
            for (int j = 0; j < 6; ++j)
                EXPECT_EQ(std::memcmp(&lu.lu(i, j), &ref.matrixLU()(i, j), sizeof(double)), 0)
                    << "matrix " << t << ", entry " << i << ", " << j << ": " << lu.lu(i, j) << " against "
                    << ref.matrixLU()(i, j);
        }
        const double det = lu.determinant(), refDet = ref.determinant();
        EXPECT_EQ(std::memcmp(&det, &refDet, sizeof(double)), 0) << "matrix " << t << ": " << det << " against " << refDet;
        // the inverse: a column-by-column substitution with Eigen's factors, entry by entry the same bits
        Mat6 x = P;
        const Mat6 &f = ref.matrixLU();
        for (int j = 0; j < 6; ++j)
        {
            for (int i = 1; i < 6; ++i)
                for (int k = 0; k < i; ++k)
                    x(i, j) -= f(i, k) * x(k, j);
            for (int i = 5; i >= 0; --i)
            {
                for (int k = i + 1; k < 6; ++k)
                    x(i, j) -= f(i, k) * x(k, j);
                x(i, j) /= f(i, i);
            }
        }
        const Mat6 inv = lu.inverse();
        EXPECT_EQ(std::memcmp(inv.data(), x.data(), sizeof(Mat6)), 0) << "matrix " << t;
        if (t % 16 != 3)
        {
            EXPECT_LT((a * lu.inverse() - Mat6::Identity()).cwiseAbs().maxCoeff(), 1e-8 * (1 + a.cwiseAbs().maxCoeff()))
                << "matrix " << t;
        }
        ++compared;
    }
    EXPECT_EQ(compared, 400);
}

TEST(Feasibility, ConditionNumberIsTheExactOneNormOneOfTheScaledScrewJacobian)
{
    // rcondJ = 1 / (|Js|_1 |Js⁻¹|_1), Js = J with its moment rows divided by the characteristic length: checked
    // against an independent full-pivoting inverse, and against Eigen's estimate, which can only be larger
    // (it under-estimates |Js⁻¹|_1)
    const HexapodModel m = generalHexapod(nullptr);
    std::mt19937 rng(11);
    HexapodData d;
    const Pose centre = (Pose() << 10, -20, 400, 0.3, 0.4, -0.2).finished();
    int checked = 0;
    for (int t = 0; t < 200; ++t)
    {
        const Pose q = test::randomPoseNear(rng, centre, 150, 1.2);
        computeFeasibility(m, q, d);
        if (!d.l.allFinite() || d.l.minCoeff() <= 0)
            continue;
        Mat6 Js = d.J;
        Js.bottomRows<3>() /= m.characteristicLength();
        const Mat6 inv = Eigen::FullPivLU<Mat6>(Js).inverse();
        const double exact = 1.0 / (Js.cwiseAbs().colwise().sum().maxCoeff() * inv.cwiseAbs().colwise().sum().maxCoeff());
        EXPECT_NEAR(d.rcondJ, exact, 1e-8 * exact) << "pose " << t;
        EXPECT_LE(d.rcondJ, Eigen::PartialPivLU<Mat6>(Js).rcond() * (1 + 1e-9)) << "pose " << t;
        EXPECT_EQ(d.singular, !(exact >= magic::singularRcond));
        ++checked;
    }
    EXPECT_GT(checked, 150);
}

TEST(PaperFacts, Robot1StartGoalFeasibleSegmentNot)
{
    const auto pb = test::loadPaperProblem("robot1_qs_qg");
    HexapodData d;
    computeFeasibility(*pb.model, pb.start, d);
    EXPECT_TRUE(d.feasible) << d.minMargin;
    computeFeasibility(*pb.model, pb.goal, d);
    EXPECT_TRUE(d.feasible) << d.minMargin;
    bool allFeasible = true;
    for (int k = 0; k <= 200; ++k)
    {
        const Pose q = pb.start + (pb.goal - pb.start) * (k / 200.0);
        computeFeasibility(*pb.model, q, d);
        allFeasible = allFeasible && d.feasible;
    }
    EXPECT_FALSE(allFeasible);
}

TEST(PaperFacts, Robot1NoPathGoalIsFeasibleOnTheOtherSideOfASingularity)
{
    const auto pb = test::loadPaperProblem("robot1_nopath");
    HexapodData ds, dg;
    computeFeasibility(*pb.model, pb.start, ds);
    computeFeasibility(*pb.model, pb.goal, dg);
    EXPECT_TRUE(ds.feasible);
    EXPECT_TRUE(dg.feasible);
    EXPECT_LT(ds.detJ * dg.detJ, 0) << "det J has opposite signs: J must vanish on every path between them";
}

TEST(PaperFacts, Robot2SphereQueriesFeasibleAndLambdaInterpolationLeaves)
{
    const auto p12 = test::loadPaperProblem("robot2_q1_q2");
    const auto p23 = test::loadPaperProblem("robot2_q2_q3");
    HexapodData d;
    for (const Pose &q : {p12.start, p12.goal, p23.start, p23.goal})
    {
        computeFeasibility(*p12.model, q, d);
        EXPECT_TRUE(d.feasible) << q.transpose();
    }
    EXPECT_NEAR((p12.goal - p23.start).norm(), 0, 1e-12);
    // interpolate lambda from q2 = (0.55, 0.75) to q3 = (2.63, 0.75): leaves C at once
    int firstInfeasible = -1;
    for (int k = 1; k <= 100 && firstInfeasible < 0; ++k)
    {
        computeFeasibility(*p23.model, p23.sphere.pose(0.55 + (2.63 - 0.55) * k / 100.0, 0.75), d);
        if (!d.feasible)
            firstInfeasible = k;
    }
    EXPECT_GT(firstInfeasible, 0);
    EXPECT_LE(firstInfeasible, 10);
}

TEST(Feasibility, MarginRateIsTheDirectionalDerivative)
{
    const HexapodModel m = generalHexapod();
    std::mt19937 rng(9);
    std::normal_distribution<double> g;
    HexapodData d;
    const Pose centre = (Pose() << 10, -20, 400, 0.3, 0.4, -0.2).finished();
    for (int t = 0; t < 20; ++t)
    {
        const Pose q = test::randomPoseNear(rng, centre, 80, 0.5);
        Pose dq;
        for (int j = 0; j < 6; ++j)
            dq[j] = g(rng) * (j < 3 ? 10.0 : 0.1);
        computeFeasibility(m, q, d);
        computeFeasibilityDerivatives(m, d);
        Margins rate;
        computeMarginRate(m, d, dq, rate);
        const Margins full = d.Dq_margins * dq;
        EXPECT_NEAR((rate - full).norm(), 0, 1e-9 * (1 + full.norm()));
    }
}
