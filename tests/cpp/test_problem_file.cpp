// Problem files: the key contract, units, and every bad-input case (exception naming file and key).
#include <sstream>

#include <gtest/gtest.h>

#include "TestUtil.h"
#include "cablenav/Errors.h"
#include "cablenav/model/Feasibility.h"

using namespace cablenav;
using namespace cablenav::problem;

namespace
{
    const char *robot1 = R"([problem]
name = r1
robot.a1 = -200 -115.47 0
robot.a2 = 200 -115.47 0
robot.a3 = 200 -115.47 0
robot.a4 = 0 230.94 0
robot.a5 = 0 230.94 0
robot.a6 = -200 -115.47 0
robot.b1 = 0 -115.47 0
robot.b2 = 0 -115.47 0
robot.b3 = 100 57.74 0
robot.b4 = 100 57.74 0
robot.b5 = -100 57.74 0
robot.b6 = -100 57.74 0
limits.length = 100 550   ; mm
limits.tension = 0.05 0.5 # N
load.wrench = 0 0 1 0 0 0
load.point = 30 14 -21
load.shape = 1e4
start = 0 0 350 -2.3 1.6 0.593411945678
goal  = 0 0 350 1.7 1.7 0.593411945678
motion = slice
slice.fixed = x y z sigma
)";

    Problem parse(const std::string &text)
    {
        std::istringstream in(text);
        return parseProblem(in, "test.cfg");
    }

    std::string replaceLine(const std::string &text, const std::string &key, const std::string &newLine)
    {
        std::istringstream in(text);
        std::ostringstream out;
        std::string line;
        while (std::getline(in, line))
        {
            if (line.rfind(key + " ", 0) == 0 || line.rfind(key + "=", 0) == 0)
            {
                if (!newLine.empty())
                    out << newLine << '\n';
            }
            else
                out << line << '\n';
        }
        return out.str();
    }

    void expectError(const std::string &text, const std::string &key, const std::string &fragment)
    {
        try
        {
            parse(text);
            FAIL() << "no error for key " << key;
        }
        catch (const ProblemFileError &e)
        {
            EXPECT_EQ(e.file(), "test.cfg");
            EXPECT_EQ(e.key(), key) << e.what();
            EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line";
        }
    }
}  // namespace

TEST(ProblemFile, ParsesContractKeys)
{
    const Problem pb = parse(robot1);
    EXPECT_EQ(pb.name, "r1");
    EXPECT_EQ(pb.units, "mm");
    EXPECT_EQ(pb.motion, MotionType::Slice);
    EXPECT_EQ(pb.motionDimension(), 2u);
    EXPECT_TRUE(pb.fixed[0] && pb.fixed[1] && pb.fixed[2] && pb.fixed[5]);
    EXPECT_FALSE(pb.fixed[3] || pb.fixed[4]);
    EXPECT_EQ(pb.cost, CostType::SO3);
    EXPECT_DOUBLE_EQ(pb.model->limits().tensionHi[3], 0.5);
    EXPECT_DOUBLE_EQ(pb.model->load().shape(4, 4), 1e4);
    EXPECT_DOUBLE_EQ(pb.model->loadPoint().z(), -21);
    EXPECT_DOUBLE_EQ(pb.start[3], -2.3);
}

TEST(ProblemFile, PerCableOverridesAndShapes)
{
    std::string t = std::string(robot1) + "limits.length.3 = 120 500\n";
    t = replaceLine(t, "load.shape", "load.shape = 1 2 3 4 5 6");
    const Problem pb = parse(t);
    EXPECT_DOUBLE_EQ(pb.model->limits().lengthLo[2], 120);
    EXPECT_DOUBLE_EQ(pb.model->limits().lengthLo[1], 100);
    EXPECT_DOUBLE_EQ(pb.model->load().shape(5, 5), 6);
    std::ostringstream full;
    full << "load.shape =";
    for (int i = 0; i < 36; ++i)
        full << ' ' << (i / 6 == i % 6 ? 10.0 : 0.5);
    const Problem p36 = parse(replaceLine(robot1, "load.shape", full.str()));
    EXPECT_DOUBLE_EQ(p36.model->load().shape(0, 1), 0.5);
}

TEST(ProblemFile, ShippedProblemsLoad)
{
    for (const char *name : {"robot1_qs_qg", "robot1_qs1_qg", "robot1_qs2_qg", "robot1_nopath", "robot2_q1_q2",
                             "robot2_q2_q3", "robot2_q2_q3_sigma_free", "robot2_q2_q3_free"})
    {
        const Problem pb = test::loadPaperProblem(name);
        model::HexapodData d;
        model::computeFeasibility(*pb.model, pb.start, d);
        EXPECT_TRUE(d.feasible) << name;
        model::computeFeasibility(*pb.model, pb.goal, d);
        EXPECT_TRUE(d.feasible) << name;
    }
    const Problem s = test::loadPaperProblem("robot2_q2_q3_sigma_free");
    EXPECT_EQ(s.motionDimension(), 3u);
    EXPECT_NEAR(s.sphere.residual(s.start, s.model->orientation()), 0, 1e-9);
}

TEST(ProblemFile, UnitsMetresMakeRobot1StartInfeasible)
{
    // the same numbers in metres: E = 1e4 I now weighs moments in N*m, the start is no longer feasible
    std::string t = robot1;
    t = replaceLine(t, "robot.a1", "robot.a1 = -0.2 -0.11547 0");
    t = replaceLine(t, "robot.a2", "robot.a2 = 0.2 -0.11547 0");
    t = replaceLine(t, "robot.a3", "robot.a3 = 0.2 -0.11547 0");
    t = replaceLine(t, "robot.a4", "robot.a4 = 0 0.23094 0");
    t = replaceLine(t, "robot.a5", "robot.a5 = 0 0.23094 0");
    t = replaceLine(t, "robot.a6", "robot.a6 = -0.2 -0.11547 0");
    t = replaceLine(t, "robot.b1", "robot.b1 = 0 -0.11547 0");
    t = replaceLine(t, "robot.b2", "robot.b2 = 0 -0.11547 0");
    t = replaceLine(t, "robot.b3", "robot.b3 = 0.1 0.05774 0");
    t = replaceLine(t, "robot.b4", "robot.b4 = 0.1 0.05774 0");
    t = replaceLine(t, "robot.b5", "robot.b5 = -0.1 0.05774 0");
    t = replaceLine(t, "robot.b6", "robot.b6 = -0.1 0.05774 0");
    t = replaceLine(t, "limits.length", "limits.length = 0.1 0.55");
    t = replaceLine(t, "load.point", "load.point = 0.03 0.014 -0.021");
    t = replaceLine(t, "start", "start = 0 0 0.35 -2.3 1.6 0.593411945678");
    t = replaceLine(t, "goal", "goal = 0 0 0.35 1.7 1.7 0.593411945678");
    t += "units = m\n";
    const Problem pb = parse(t);
    EXPECT_EQ(pb.units, "m");
    model::HexapodData d;
    model::computeFeasibility(*pb.model, pb.start, d);
    EXPECT_FALSE(d.feasible);
}

TEST(ProblemFile, BadInputNamesFileKeyAndExpectedForm)
{
    expectError(replaceLine(robot1, "robot.a3", ""), "robot.a3", "missing key");
    expectError(replaceLine(robot1, "robot.a3", "robot.a3 = 200 -115.47"), "robot.a3", "expected 3 numbers");
    expectError(replaceLine(robot1, "robot.b2", "robot.b2 = 0 abc 0"), "robot.b2", "not a finite number");
    expectError(replaceLine(robot1, "load.shape", "load.shape = 1 1 1 1 1 -1"), "load.shape", "positive-definite");
    expectError(replaceLine(robot1, "load.shape", "load.shape = 1 2"), "load.shape", "expected 1, 6 or 36 numbers");
    expectError(replaceLine(robot1, "limits.tension", "limits.tension = 0.5 0.05"), "limits.tension", "lo < hi");
    expectError(std::string(robot1) + "limits.length.4 = 300 300\n", "limits.length.4", "lo < hi");
    expectError(std::string(robot1) + "orientation = xyz-ish\n", "orientation", "tilt-torsion | zyz");
    expectError(replaceLine(robot1, "motion", "motion = teleport"), "motion", "free | slice | sphere");
    expectError(std::string(robot1) + "robot.a7 = 1 2 3\n", "robot.a7", "unknown key");
    expectError(std::string(robot1) + "name = again\n", "name", "given twice");
    expectError(replaceLine(robot1, "slice.fixed", "slice.fixed = x y w"), "slice.fixed", "pose coordinate names");
    expectError(replaceLine(robot1, "start", "start = 0 0 350 -2.3 -1.6 0"), "start", "theta");
    expectError(replaceLine(robot1, "goal", ""), "goal", "missing key");
    expectError(std::string(robot1) + "this line is no key\n", "", "line 24");
    try
    {
        loadProblem("/nonexistent/problem.cfg");
        FAIL();
    }
    catch (const ProblemFileError &e)
    {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/problem.cfg"), std::string::npos);
    }
}
