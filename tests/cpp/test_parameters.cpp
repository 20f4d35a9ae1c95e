// The declared parameter table: resolution of owner.name and bare names, values reaching their owner
// (continuation.epsilon / alpha change the atlas), the task space shared by planner, verifier and costs
// (position scale, the SO(3) cost in every orientation convention), and the README's parameter table.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "TestUtil.h"
#include "cablenav/Errors.h"
#include "cablenav/problem/Planning.h"

using namespace cablenav;
using namespace cablenav::problem;

namespace
{
    std::string errorOf(const Problem &pb, const std::string &spec, const ParamMap &params)
    {
        try
        {
            PlanningContext ctx(pb, spec, params);
        }
        catch (const InputError &e)
        {
            return e.what();
        }
        return "";
    }

    std::size_t chartsOf(const Problem &pb, const ParamMap &params)
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
        seedRandom(1);
        PlanningContext ctx(pb, "atlas-astar", params);
        const PlanResult r = solve(ctx, 60);
        EXPECT_TRUE(r.verified) << r.status << " " << r.message;
        return r.charts;
    }
}  // namespace

TEST(Parameters, QualifiedAndBareNames)
{
    const auto table = parametersFor("atlas-astar");
    EXPECT_EQ(resolveParameter(table, "continuation.epsilon", "atlas-astar").owner, "continuation");
    EXPECT_EQ(resolveParameter(table, "space.epsilon", "atlas-astar").owner, "space");
    EXPECT_EQ(resolveParameter(table, "beta", "atlas-astar").qualifiedName(), "continuation.beta");
    EXPECT_EQ(resolveParameter(table, "clearance.tension", "atlas-astar").qualifiedName(), "problem.clearance.tension");
    // bare epsilon is ambiguous on the atlas: the error names both candidates
    try
    {
        resolveParameter(table, "epsilon", "atlas-astar");
        FAIL() << "no error for an ambiguous name";
    }
    catch (const InputError &e)
    {
        const std::string m = e.what();
        EXPECT_NE(m.find("continuation.epsilon"), std::string::npos) << m;
        EXPECT_NE(m.find("space.epsilon"), std::string::npos) << m;
    }
    // on rrtconnect:atlas only the space has epsilon; OMPL's planner parameters come from its ParamSet
    const auto rrt = parametersFor("rrtconnect:atlas");
    EXPECT_EQ(resolveParameter(rrt, "epsilon", "rrtconnect:atlas").qualifiedName(), "space.epsilon");
    EXPECT_EQ(resolveParameter(rrt, "range", "rrtconnect:atlas").qualifiedName(), "rrtconnect.range");
    // atlas parameters are not offered on the pose spaces
    for (const auto &p : parametersFor("rrtconnect:pointwise"))
        EXPECT_NE(p.name, "rho");
}

TEST(Parameters, ValuesAreTypeAndRangeChecked)
{
    const auto pb = test::loadPaperProblem("robot1_qs1_qg");
    EXPECT_NE(errorOf(pb, "atlas-astar", {{"continuation.epsilon", "-1"}}).find("expected a number in"), std::string::npos);
    EXPECT_NE(errorOf(pb, "atlas-astar", {{"continuation.max_charts", "2.5"}}).find("integer"), std::string::npos);
    EXPECT_NE(errorOf(pb, "atlas-astar", {{"continuation.smoothing", "maybe"}}).find("true or false"), std::string::npos);
    EXPECT_NE(errorOf(pb, "atlas-astar", {{"space.motion_resolution", "0"}}).find("[1e-06, inf)"), std::string::npos);
    EXPECT_NE(errorOf(pb, "atlas-astar", {{"epsilon", "0.01"}}).find("ambiguous"), std::string::npos);
    Problem bad = pb;
    bad.sections["space.rho"] = "abc";
    EXPECT_NE(errorOf(bad, "rrtconnect:atlas", {}).find(pb.file + ": space.rho"), std::string::npos);
}

TEST(Parameters, ContinuationEpsilonAndAlphaChangeTheAtlas)
{
    // before the parameter table, epsilon and alpha went to OMPL's atlas space and the continuation planner
    // built the same atlas whatever they were
    const auto pb = test::loadPaperProblem("robot1_qs1_qg");
    const std::size_t base = chartsOf(pb, {});
    EXPECT_NE(chartsOf(pb, {{"continuation.epsilon", "0.002"}}), base);
    EXPECT_NE(chartsOf(pb, {{"continuation.alpha", "0.05"}}), base);
    PlanningContext ctx(pb, "atlas-astar", {{"continuation.epsilon", "0.002"}});
    std::string v;
    ASSERT_TRUE(ctx.setup()->getPlanner()->params().getParam("epsilon", v));
    EXPECT_DOUBLE_EQ(std::stod(v), 0.002);
}

TEST(Parameters, ProjectionToleranceReachesTheConstraint)
{
    const auto pb = test::loadPaperProblem("robot1_qs1_qg");
    PlanningContext defaults(pb, "atlas-astar", {});
    EXPECT_DOUBLE_EQ(defaults.constraint()->getTolerance(), 1e-8);
    for (const std::string spec : {"atlas-astar", "rrtconnect:projected"})
    {
        PlanningContext ctx(pb, spec, {{"space.projection_tolerance", "5e-9"}});
        EXPECT_DOUBLE_EQ(ctx.constraint()->getTolerance(), 5e-9) << spec;
    }
    EXPECT_THROW(PlanningContext(pb, "atlas-astar", {{"projection_tolerance", "0"}}), InputError);
}

TEST(Parameters, ContinuationDeclarationsMatchThePlanner)
{
    const auto pb = test::loadPaperProblem("robot1_qs1_qg");
    PlanningContext ctx(pb, "atlas-gbf");
    std::vector<std::string> names;
    ctx.setup()->getPlanner()->params().getParamNames(names);
    std::size_t declared = 0;
    for (const auto &p : parametersFor("atlas-gbf"))
    {
        if (p.owner != "continuation")
            continue;
        ++declared;
        std::string value;
        ASSERT_TRUE(ctx.setup()->getPlanner()->params().getParam(p.name, value)) << p.name;
        if (p.type == ParameterInfo::Type::Number || p.type == ParameterInfo::Type::Integer)
        {
            EXPECT_DOUBLE_EQ(std::stod(value), std::stod(p.defaultValue)) << p.name;
        }
        else if (p.type == ParameterInfo::Type::Boolean)
        {
            EXPECT_EQ(value == "1", p.defaultValue == "true") << p.name;
        }
    }
    EXPECT_EQ(declared, names.size());
}

TEST(TaskSpace, VerifierStepsPositionsWithTheProblemsPositionScale)
{
    auto pb = test::loadPaperProblem("robot2_q2_q3_free");
    // a pure translation of 10 mm: the sampled check steps positions in units of the position scale
    Pose a = pb.start, b = pb.start;
    b[0] += 10;
    const auto plain = verifyPath(pb, {a, b});
    pb.sections["space.position_scale"] = "0.5";
    const auto scaled = verifyPath(pb, {a, b});
    PlanningContext ctx(pb, "rrtconnect:pointwise");
    const auto viaContext = verifyPath(ctx.taskSpace(), {a, b});
    EXPECT_EQ(scaled.check.samples, viaContext.check.samples);
    EXPECT_GT(scaled.check.samples, plain.check.samples);
    EXPECT_DOUBLE_EQ(scaled.resolution, ctx.checker()->resolution());
}

TEST(PoseCost, SO3CostIsTheRotationAngleInEveryConvention)
{
    // φ 0 → 0.3 at θ = 0: with zyz that is a rotation by 0.3 about z (it used to cost 1e-16: the cost read the
    // angles as tilt-and-torsion)
    Pose a = Pose::Zero(), b = Pose::Zero();
    b[3] = 0.3;
    const model::PoseCost zyz(model::CostType::SO3, model::Orientation::ZYZ, 1.0);
    EXPECT_NEAR(zyz(a, b), 0.3, 1e-12);
    const model::PoseCost tt(model::CostType::SO3, model::Orientation::TiltTorsion, 1.0);
    EXPECT_NEAR(tt(a, b), 0.0, 1e-12);  // tilt-and-torsion: φ is meaningless at θ = 0 with σ fixed
    // random poses against an independent construction of R with Eigen's AngleAxis
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-M_PI, M_PI), t(0, M_PI);
    auto zyzRotation = [](const Pose &q) {
        return (Eigen::AngleAxisd(q[3], Vec3::UnitZ()) * Eigen::AngleAxisd(q[4], Vec3::UnitY()) *
                Eigen::AngleAxisd(q[5], Vec3::UnitZ()))
            .toRotationMatrix();
    };
    for (int k = 0; k < 50; ++k)
    {
        Pose p = Pose::Zero(), q = Pose::Zero();
        p << 0, 0, 0, u(rng), t(rng), u(rng);
        q << 0, 0, 0, u(rng), t(rng), u(rng);
        const double angle = Eigen::AngleAxisd(zyzRotation(p).transpose() * zyzRotation(q)).angle();
        EXPECT_NEAR(zyz(p, q), angle, 1e-9);
    }
}

TEST(PoseCost, PathLengthOfAZyzProblemUsesItsConvention)
{
    auto pb = test::loadPaperProblem("robot2_q2_q3_free");
    pb.cost = model::CostType::SO3;
    std::vector<Pose> path{pb.start, pb.start};
    path[1][4] = 0;
    path[0][4] = 0;
    path[1][3] += 0.3;
    auto tt = pb;
    EXPECT_NEAR(pathLength(tt, path), 0.0, 1e-12);
    // the same file in zyz: the same numbers are a rotation about z by 0.3
    auto zyzModel = std::make_shared<model::HexapodModel>(pb.model->base(), pb.model->platform(), pb.model->limits(),
                                                          model::Orientation::ZYZ, pb.model->load(),
                                                          pb.model->loadPoint());
    auto zyzPb = pb;
    zyzPb.model = zyzModel;
    EXPECT_NEAR(pathLength(zyzPb, path), 0.3, 1e-12);
}

TEST(Parameters, TheReadmeTableListsEveryDeclaredParameter)
{
    std::ifstream in(std::string(CABLENAV_SOURCE_DIR) + "/README.md");
    ASSERT_TRUE(in);
    std::stringstream text;
    text << in.rdbuf();
    const std::string readme = text.str();
    for (const auto &p : declaredParameters())
    {
        const std::string row = "| `" + p.qualifiedName() + "` | " + p.defaultValue + " | " + p.range + " | " + p.doc + " |";
        EXPECT_NE(readme.find(row), std::string::npos) << "README.md lacks the row\n" << row;
    }
}
