#pragma once

#include <optional>
#include <string>
#include <vector>

#include "cablenav/collision/CollisionChecker.h"
#include "cablenav/manifold/PoseMotionChecker.h"
#include "cablenav/problem/ProblemFile.h"
#include "cablenav/problem/TaskSpace.h"

namespace cablenav::problem
{
    /// \brief Result of verifying a path of poses: every straight pose segment between consecutive poses (φ, σ
    /// the shorter way round) checked with the closed-form margins (manifold::PoseMotionChecker) — a sample test
    /// at the checker's resolution ("verified at resolution ρ", guarantees.md), not a proof.
    struct PathVerification
    {
        bool feasible = false;          ///< every sample of every segment wrench-feasible
        manifold::SegmentCheck check;   ///< min margin (where), first violation (where), samples, violations
        std::size_t poses = 0;
        std::size_t firstViolationSegment = 0;  ///< segment index of the first violation (if any)
        std::size_t minMarginSegment = 0;       ///< segment index of the smallest margin
        double resolution = 0;          ///< the checker's resolution (ambient units)
        double length = 0;              ///< path length in the problem's cost metric
        double motionResidual = 0;      ///< largest distance of a pose from the motion constraint
        /// geometry (when the problem has some): every segment checked by conservative advancement; feasible then
        /// also requires collisionFree
        bool collisionChecked = false;
        bool collisionFree = true;
        collision::MotionCollision collision;   ///< the first collision (or, if none, the last segment's check)
        std::size_t collisionSegment = 0;       ///< segment index of the first collision
        double minObstacleDistance = 0;         ///< smallest distance between two bodies found (length unit)

        /// \brief One-line description of the first violation ("" if none).
        std::string describeViolation() const;
    };

    /// \brief Verify a path with the task space's own motion map, resolution and cost (the planner's); the
    /// threshold is 0 (wrench feasibility). \p scanAll counts every infeasible sample instead of stopping at
    /// the first.
    PathVerification verifyPath(const TaskSpace &task, const std::vector<Pose> &poses, bool scanAll = true);

    /// \brief Verify a path of a problem: its task space with the file's [space] parameters; \p resolution
    /// overrides space.motion_resolution.
    PathVerification verifyPath(const Problem &problem, const std::vector<Pose> &poses,
                                std::optional<double> resolution = std::nullopt, bool scanAll = true);

    /// \brief Cost of a pose path in the problem's metric (so3: rad, euclidean: pose units, great-circle: length).
    double pathLength(const Problem &problem, const std::vector<Pose> &poses);

    /// \brief Read a poses / path CSV: the header x,y,z,phi,theta,sigma (in any order, extra columns ignored), then
    /// one pose per line; blank lines and lines starting with # are skipped. Throws InputError naming the file,
    /// the line and what was expected.
    std::vector<Pose> readPathCsv(const std::string &file);
    /// \brief Write poses with the header x,y,z,phi,theta,sigma (full precision), angles wrapped.
    void writePathCsv(const std::string &file, const std::vector<Pose> &poses);

    /// \brief Cost of each step of a pose path in the problem's metric (its task space's cost), K - 1 values; their
    /// sum is pathLength().
    std::vector<double> stepCosts(const Problem &problem, const std::vector<Pose> &poses);
}  // namespace cablenav::problem
