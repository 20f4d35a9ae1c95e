#include "cablenav/problem/PathVerifier.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "cablenav/Errors.h"
#include "cablenav/model/Pose.h"
#include "cablenav/problem/TextCheck.h"

namespace cablenav::problem
{
    std::string PathVerification::describeViolation() const
    {
        if (check.valid && collisionFree)
            return "";
        if (!collisionFree && (check.valid || collisionSegment < firstViolationSegment ||
                               (collisionSegment == firstViolationSegment && collision.at <= check.firstViolationAt)))
            return "segment " + std::to_string(collisionSegment) + ": collision: " + collision.describe();
        auto g = [](double v) {
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.6g", v);
            return std::string(buf);
        };
        std::string pose;
        for (int j = 0; j < 6; ++j)
            pose += (j ? ", " : "") + g(check.firstViolationPose[j]);
        return "segment " + std::to_string(firstViolationSegment) + " (t = " + g(check.firstViolationAt) +
               ") at pose (" + pose + "): " +
               (check.firstViolationIndex < 0 ? std::string("singular screw Jacobian")
                                              : std::string(model::marginName(check.firstViolationIndex)) + " <= 0");
    }

    PathVerification verifyPath(const TaskSpace &task, const std::vector<Pose> &poses, bool scanAll)
    {
        PathVerification v;
        v.poses = poses.size();
        const manifold::PoseMotionChecker checker = task.verificationChecker();
        v.resolution = checker.resolution();
        if (poses.empty())
            return v;
        for (const Pose &q : poses)
            v.motionResidual = std::max(v.motionResidual, task.motion().residual(q));
        // the work is bounded: a segment needing more than maxSamplesPerSegment steps (poses 1e10 apart, ...) is bad
        // input, not a path to scan for hours
        constexpr double maxSamplesPerSegment = 1e7;
        for (std::size_t k = 0; k < poses.size(); ++k)
        {
            const double len =
                k == 0 ? 0 : checker.poseStepLength(manifold::PoseMotionChecker::poseDifference(poses[k - 1], poses[k]));
            if (!poses[k].allFinite() || !(len <= maxSamplesPerSegment * checker.resolution()))
                throw InputError("path: pose " + std::to_string(k) + ": expected finite poses, consecutive ones at most " +
                                 std::to_string(maxSamplesPerSegment * checker.resolution()) +
                                 " ambient units apart (the verifier's steps are at most the resolution), got " +
                                 std::to_string(len));
        }
        if (poses.size() == 1)
            v.check = checker.checkPoses(poses[0], poses[0], scanAll);
        for (std::size_t k = 1; k < poses.size(); ++k)
        {
            const bool wasValid = v.check.valid;
            const double minBefore = v.check.minMargin;
            const manifold::SegmentCheck seg = checker.checkPoses(poses[k - 1], poses[k], scanAll);
            v.check.append(seg);
            if (wasValid && !v.check.valid)
                v.firstViolationSegment = k - 1;
            if (k == 1 || seg.minMargin < minBefore)
                v.minMarginSegment = k - 1;
            if (!v.check.valid && !scanAll)
                break;
        }
        v.feasible = v.check.valid;
        if (const auto &collision = task.collision())
        {
            // every straight pose segment by conservative advancement (also past a margin violation: the
            // verifier names the first problem of each kind)
            v.collisionChecked = true;
            v.minObstacleDistance = std::numeric_limits<double>::infinity();
            for (std::size_t k = 0; k < std::max<std::size_t>(1, poses.size() - 1); ++k)
            {
                const auto c = collision->checkPoses(poses[k], poses[std::min(k + 1, poses.size() - 1)]);
                v.minObstacleDistance = std::min(v.minObstacleDistance, c.minDistance);
                v.collision = c;
                if (!c.valid)
                {
                    v.collisionFree = false;
                    v.collisionSegment = k;
                    break;
                }
            }
            v.feasible = v.feasible && v.collisionFree;
        }
        v.length = task.cost().pathLength(poses);
        return v;
    }

    PathVerification verifyPath(const Problem &problem, const std::vector<Pose> &poses,
                                std::optional<double> resolution, bool scanAll)
    {
        ParamMap given;
        if (resolution)
        {
            std::ostringstream s;
            s << std::setprecision(17) << *resolution;
            given["space.motion_resolution"] = s.str();
        }
        return verifyPath(TaskSpace(problem, ParameterValues(problem, "", given)), poses, scanAll);
    }

    double pathLength(const Problem &problem, const std::vector<Pose> &poses)
    {
        return TaskSpace(problem).cost().pathLength(poses);
    }

    std::vector<Pose> readPathCsv(const std::string &file)
    {
        const std::string header = "x,y,z,phi,theta,sigma";
        std::ifstream in(file);
        if (!in)
            throw InputError(file + ": cannot open the file (expected a poses CSV with the header " + header + ")");
        std::string line;
        int lineNo = 0;
        std::vector<int> column(6, -1);
        std::size_t ncols = 0;
        std::vector<Pose> poses;
        while (std::getline(in, line))
        {
            ++lineNo;
            if (lineNo == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0)
                line.erase(0, 3);  // a UTF-8 byte order mark
            if (!line.empty() && line.back() == '\r')
                line.pop_back();
            const auto first = line.find_first_not_of(" \t");
            if (first == std::string::npos || line[first] == '#')
                continue;  // blank lines and comments
            if (!isValidUtf8(line))
                throw InputError(file + ": line " + std::to_string(lineNo) +
                                 ": not UTF-8 text (expected a CSV with header x,y,z,phi,theta,sigma)");
            std::vector<std::string> cells;
            std::stringstream ss(line);
            std::string cell;
            while (std::getline(ss, cell, ','))
            {
                const auto b = cell.find_first_not_of(" \t"), e = cell.find_last_not_of(" \t");
                cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
            }
            if (!line.empty() && line.back() == ',')
                cells.emplace_back();
            if (column[0] < 0)
            {
                ncols = cells.size();
                for (std::size_t c = 0; c < cells.size(); ++c)
                {
                    const int j = model::poseCoordinateIndex(cells[c]);
                    if (j >= 0)
                        column[j] = static_cast<int>(c);
                }
                for (int j = 0; j < 6; ++j)
                    if (column[j] < 0)
                        throw InputError(file + ": line " + std::to_string(lineNo) + ": expected the header " +
                                         header + " (any order, extra columns ignored), got \"" + line + "\"");
                continue;
            }
            if (cells.size() != ncols)
                throw InputError(file + ": line " + std::to_string(lineNo) + ": expected " + std::to_string(ncols) +
                                 " comma-separated values, got " + std::to_string(cells.size()));
            Pose q;
            for (int j = 0; j < 6; ++j)
            {
                const std::string &c = cells[column[j]];
                char *end = nullptr;
                q[j] = std::strtod(c.c_str(), &end);
                if (c.empty() || end != c.c_str() + c.size() || !std::isfinite(q[j]))
                    throw InputError(file + ": line " + std::to_string(lineNo) + ": column " +
                                     model::poseCoordinateNames()[j] + ": expected a finite number, got \"" + c + "\"");
            }
            poses.push_back(q);
        }
        if (column[0] < 0)
            throw InputError(file + ": empty file (expected the header " + header + ")");
        if (poses.empty())
            throw InputError(file + ": expected at least one pose after the header, got none");
        return poses;
    }

    void writePathCsv(const std::string &file, const std::vector<Pose> &poses)
    {
        std::ofstream out(file);
        if (!out)
            throw InputError(file + ": cannot write the path file");
        out << "x,y,z,phi,theta,sigma\n" << std::setprecision(17);
        for (const Pose &q : poses)
            out << q[0] << ',' << q[1] << ',' << q[2] << ',' << model::wrapAngle(q[3]) << ',' << q[4] << ','
                << model::wrapAngle(q[5]) << '\n';
    }

    std::vector<double> stepCosts(const Problem &problem, const std::vector<Pose> &poses)
    {
        const model::PoseCost cost = TaskSpace(problem).cost();
        std::vector<double> costs(poses.empty() ? 0 : poses.size() - 1);
        for (std::size_t k = 1; k < poses.size(); ++k)
            costs[k - 1] = cost(poses[k - 1], poses[k]);
        return costs;
    }
}  // namespace cablenav::problem
