// The det J sign certificate (issue 9.4): Arb enclosures of the kinematics against the double evaluation, for both
// orientation conventions; the certificate on 2-D, 3-D and 6-D queries of both kinds; every planner answering
// "Infeasible" through solve() and through the benchmark runner; the parameter that turns it off.
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "TestUtil.h"
#include "cablenav/Errors.h"
#include "cablenav/model/ArbKinematics.h"
#include "cablenav/model/DetJCertificate.h"
#include "cablenav/model/Feasibility.h"
#include "cablenav/problem/Benchmark.h"
#include "cablenav/problem/Planning.h"

using namespace cablenav;
using namespace cablenav::problem;

namespace
{
    std::string precheckPath(const std::string &name)
    {
        return std::string(CABLENAV_SOURCE_DIR) + "/benchmarks/precheck/" + name + ".cfg";
    }

    /// the same robot with the other orientation convention
    std::shared_ptr<const model::HexapodModel> withOrientation(const model::HexapodModel &m, model::Orientation o)
    {
        return std::make_shared<model::HexapodModel>(m.base(), m.platform(), m.limits(), o, m.load(), m.loadPoint(),
                                                     m.contact());
    }

    /// |x - ball| beyond the ball's radius, relative to `scale`
    double outside(const arb_t ball, double x, double scale)
    {
        const double mid = arf_get_d(arb_midref(ball), ARF_RND_NEAR);
        const double rad = mag_get_d(arb_radref(ball));
        return std::max(0.0, std::abs(x - mid) - rad) / scale;
    }

    bool contains(const arb_t ball, double x)
    {
        arb_t p;
        arb_init(p);
        arb_set_d(p, x);
        const bool in = arb_contains(ball, p);
        arb_clear(p);
        return in;
    }

    PlanResult plan(const Problem &pb, const std::string &spec, double limit, const ParamMap &params = {})
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
        seedRandom(3);
        PlanningContext ctx(pb, spec, params);
        return solve(ctx, limit);
    }
}  // namespace

TEST(ArbKinematics, EnclosesTheDoubleKinematicsInBothOrientationConventions)
{
    const auto pb = test::loadPaperProblem("robot1_qs_qg");
    std::mt19937 rng(5);
    for (const auto o : {model::Orientation::TiltTorsion, model::Orientation::ZYZ})
    {
        const auto m = withOrientation(*pb.model, o);
        model::ArbKinematics kin(*m);
        model::HexapodData d;
        arb_t det;
        arb_init(det);
        for (int k = 0; k < 50; ++k)
        {
            const Pose q = test::randomPoseNear(rng, pb.start, 80, 1.5);
            model::computeFeasibility(*m, q, d);
            kin.compute(q);
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c)
                    EXPECT_LT(outside(arb_mat_entry(kin.rotation(), r, c), d.R(r, c), 1.0), 1e-14);
            for (int i = 0; i < 6; ++i)
            {
                EXPECT_LT(outside(kin.lengths() + i, d.l[i], d.l[i]), 1e-14);
                for (int r = 0; r < 3; ++r)
                    EXPECT_LT(outside(arb_mat_entry(kin.cableVectors(), r, i), d.d(r, i), d.l[i]), 1e-14);
                for (int r = 0; r < 6; ++r)
                    EXPECT_LT(outside(arb_mat_entry(kin.jacobian(), r, i), d.J(r, i), r < 3 ? 1.0 : 300.0), 1e-14)
                        << "J(" << r << "," << i << ")";
            }
            kin.determinant(det);
            EXPECT_LT(outside(det, d.detJ, std::abs(d.detJ) + 1.0), 1e-9) << model::toString(o);
            // tight: a point pose at 128 bits gives a tiny ball
            EXPECT_LT(mag_get_d(arb_radref(det)), 1e-20 * (std::abs(d.detJ) + 1.0));
        }
        arb_clear(det);
    }
}

TEST(ArbKinematics, AWideBallEnclosesEveryPoseInIt)
{
    // a ball of poses (a piece of a segment): every point evaluation must lie in the enclosure
    const auto pb = test::loadPaperProblem("robot1_qs_qg");
    const Pose q0 = pb.start;
    const Pose r = (Pose() << 2.0, 1.0, 3.0, 0.02, 0.01, 0.03).finished();
    model::ArbKinematics wide(*pb.model);
    arb_ptr balls = _arb_vec_init(6);
    for (int j = 0; j < 6; ++j)
    {
        arb_set_d(balls + j, q0[j]);
        mag_set_d(arb_radref(balls + j), r[j]);
    }
    wide.compute(balls);
    arb_t det;
    arb_init(det);
    wide.determinant(det);
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(-1, 1);
    model::HexapodData d;
    for (int k = 0; k < 200; ++k)
    {
        Pose q = q0;
        for (int j = 0; j < 6; ++j)
            q[j] += r[j] * u(rng);
        model::computeKinematics(*pb.model, q, d);
        for (int i = 0; i < 6; ++i)
            for (int row = 0; row < 6; ++row)
                EXPECT_TRUE(contains(arb_mat_entry(wide.jacobian(), row, i), d.J(row, i)));
        EXPECT_TRUE(contains(det, d.J.determinant()));
    }
    arb_clear(det);
    _arb_vec_clear(balls, 6);
}

TEST(DetJCertificate, ProvesTheNoPathQueriesIn2D3DAnd6D)
{
    for (const std::string &file :
         {test::problemPath("robot1_nopath"), precheckPath("robot2_sphere_detj"), precheckPath("robot2_free_detj")})
    {
        const auto pb = loadProblem(file);
        const model::DetJCertificate c(*pb.model, pb.start, pb.goal);
        EXPECT_TRUE(c.provesInfeasible()) << file << ": " << c.message();
        EXPECT_EQ(c.start().sign, -c.goal().sign) << file;
        // the enclosures exclude 0 and contain the double determinants
        for (const auto &[e, q] : {std::pair{c.start(), pb.start}, std::pair{c.goal(), pb.goal}})
        {
            model::HexapodData d;
            model::computeFeasibility(*pb.model, q, d);
            EXPECT_TRUE(d.feasible) << file;
            EXPECT_TRUE(e.lower > 0 || e.upper < 0) << file;
            EXPECT_LE(e.lower, e.upper);
            EXPECT_NEAR(e.mid, d.detJ, 1e-9 * std::abs(d.detJ)) << file;
        }
        EXPECT_NE(c.message().find("opposite signs"), std::string::npos);
        EXPECT_NE(c.message().find(c.start().toString()), std::string::npos);
        EXPECT_NE(c.message().find(c.goal().toString()), std::string::npos);
    }
}

TEST(DetJCertificate, DoesNotFireOnSameSignQueries)
{
    for (const char *name : {"robot1_qs_qg", "robot2_q2_q3_sigma_free", "robot2_q2_q3_free", "robot2_q1_q2"})
    {
        const auto pb = test::loadPaperProblem(name);
        const model::DetJCertificate c(*pb.model, pb.start, pb.goal);
        EXPECT_FALSE(c.provesInfeasible()) << name;
        EXPECT_NE(c.start().sign, 0) << name;
        EXPECT_EQ(c.start().sign, c.goal().sign) << name;
        EXPECT_NE(c.message().find("same sign"), std::string::npos) << c.message();
    }
}

TEST(DetJCertificate, AnEnclosureContainingZeroDecidesNothing)
{
    // Robot 1's anchors coincide in pairs: with the platform anchors folded onto the base (a degenerate pose,
    // lengths 0) the determinant cannot be bounded away from 0; the certificate must not fire
    const auto pb = test::loadPaperProblem("robot1_nopath");
    Pose singular = pb.start;
    singular.head<3>().setZero();
    singular.tail<3>().setZero();  // every d_i lies in the plane z = 0: the u_i are coplanar, det J = 0
    const model::DetJCertificate c(*pb.model, singular, pb.goal);
    EXPECT_EQ(c.start().sign, 0) << c.start().toString();
    EXPECT_FALSE(c.provesInfeasible());
    EXPECT_NE(c.message().find("does not apply"), std::string::npos);
}

TEST(Precheck, EveryPlannerAnswersInfeasibleInstantlyOnTheNoPathQueries)
{
    const auto nopath = test::loadPaperProblem("robot1_nopath");
    for (const char *spec : {"atlas-astar", "atlas-gbf", "rrtconnect:pointwise", "rrtconnect:atlas"})
    {
        // a time limit the exhaustion proof (seconds) could not meet
        const auto r = plan(nopath, spec, 0.05);
        EXPECT_EQ(r.status, "Infeasible") << spec;
        EXPECT_TRUE(r.certificate) << spec;
        EXPECT_FALSE(r.solved);
        EXPECT_NE(r.message.find("opposite signs"), std::string::npos) << r.message;
        EXPECT_NE(r.message.find("continuous"), std::string::npos) << r.message;
    }
    for (const std::string name : {"robot2_sphere_detj", "robot2_free_detj"})
    {
        const auto pb = loadProblem(precheckPath(name));
        for (const char *spec : {"atlas-astar", "rrtconnect:pointwise"})
        {
            const auto r = plan(pb, spec, 0.05);
            EXPECT_EQ(r.status, "Infeasible") << name << " " << spec;
            EXPECT_TRUE(r.certificate) << name << " " << spec;
        }
    }
}

TEST(Precheck, TheParameterTurnsItOffAndSameSignQueriesSearch)
{
    const auto nopath = test::loadPaperProblem("robot1_nopath");
    const auto off = plan(nopath, "rrtconnect:pointwise", 0.05, {{"precheck", "false"}});
    EXPECT_FALSE(off.certificate);
    EXPECT_NE(off.status, "Infeasible");  // RRTConnect cannot prove anything: it searched until the limit
    EXPECT_THROW(PlanningContext(nopath, "atlas-astar", {{"precheck", "maybe"}}), InputError);
    // a query with the same sign is searched (and solved) with the pre-check on
    const auto same = plan(test::loadPaperProblem("robot1_qs2_qg"), "rrtconnect:atlas", test::searchLimitFactor * 10.0);
    EXPECT_FALSE(same.certificate);
    EXPECT_TRUE(same.solved && same.verified) << same.status;
}

TEST(Precheck, BenchmarkRecordsCertifiedRunsAsInfeasible)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    auto pb = test::loadPaperProblem("robot1_nopath");
    BenchmarkRequest req;
    req.timeLimit = 0.1;
    req.runCount = 1;
    req.planners = {"atlas-gbf", "rrtconnect:pointwise"};
    req.output = ::testing::TempDir() + "/cablenav_precheck_bench";
    auto readAll = [](const std::vector<std::string> &logs) {
        std::string all;
        for (const auto &f : logs)
        {
            std::ifstream in(f);
            std::stringstream s;
            s << in.rdbuf();
            all += s.str();
        }
        return all;
    };
    req.precheck = true;
    const std::string on = readAll(runBenchmark(pb, req));
    EXPECT_NE(on.find("planner status STRING"), std::string::npos);
    EXPECT_NE(on.find("det J certificate BOOLEAN"), std::string::npos);
    // both runs (atlas-gbf's and rrtconnect's) recorded Infeasible by the certificate
    std::size_t n = 0;
    for (auto p = on.find("Infeasible"); p != std::string::npos; p = on.find("Infeasible", p + 1))
        ++n;
    EXPECT_EQ(n, 2u) << on;
    EXPECT_NE(on.find("precheck BOOLEAN = 1"), std::string::npos);

    // off (the benchmark default): the search is timed, nothing is certified
    req.precheck.reset();
    req.planners = {"rrtconnect:pointwise"};
    const std::string off = readAll(runBenchmark(pb, req));
    EXPECT_EQ(off.find("Infeasible"), std::string::npos) << off;
    EXPECT_NE(off.find("precheck BOOLEAN = 0"), std::string::npos);
}
