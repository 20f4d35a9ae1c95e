#pragma once

#include <array>
#include <istream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cablenav/collision/CollisionChecker.h"
#include "cablenav/manifold/MotionMap.h"
#include "cablenav/model/HexapodModel.h"
#include "cablenav/model/PoseCost.h"
#include "cablenav/model/SphereTask.h"
#include "cablenav/model/Types.h"

namespace cablenav::problem
{
    /// \brief Which subset of the pose space a motion is restricted to.
    /// Free: all six pose coordinates move; Slice: the coordinates in Problem::fixed are held at the start's
    /// values; Sphere: the sphere task of Eq. 17, λ = (α1, α2). The motion map's own kind: one enum for both.
    using MotionType = manifold::MotionMap::Kind;

    /// \brief Path cost metric (model::PoseCost).
    using CostType = model::CostType;
    using model::toString;

    std::string toString(MotionType m);

    /// \brief The sphere task of Eq. 17 (model::SphereTask).
    using SphereTask = model::SphereTask;

    /// \brief Everything a problem file says: the robot and its load (model), the query and the task.
    /// Lengths are in the file's units (mm by default, moments N·length unit), angles in rad.
    struct Problem
    {
        std::string file;   ///< path the problem was read from
        std::string configFile;  ///< the benchmark configuration that named this problem file (or "")
        std::string name;
        std::string units = "mm";   ///< "mm" or "m": the length unit of every length in the file
        std::shared_ptr<const model::HexapodModel> model;
        Pose start = Pose::Zero();
        Pose goal = Pose::Zero();
        MotionType motion = MotionType::Free;
        std::array<bool, 6> fixed{};   ///< slice: which pose coordinates are held at the start's values
        SphereTask sphere;
        CostType cost = CostType::SO3;
        std::string manifold;             ///< "full" | "reduced" | "" (the default of the manifold layer)
        double clearanceTension = -1;     ///< N; < 0: the manifold layer's default
        double clearanceLength = -1;      ///< length unit; < 0: the manifold layer's default
        /// keys of the other sections ([space], [planner], [benchmark], ...) as "section.key" -> value
        std::map<std::string, std::string> sections;
        /// the same keys in the order of the file (the [planner] section lists planners in order)
        std::vector<std::pair<std::string, std::string>> sectionList;
        /// every [problem] key as given in the file (after comment stripping)
        std::map<std::string, std::string> keys;
        /// obstacles, platform body, cable radius (GeometryKeys.h); null without geometry keys
        std::shared_ptr<const collision::SceneGeometry> geometry;
        /// FCL checker of that geometry (null without geometry): states and motions must also be collision-free
        std::shared_ptr<const collision::CollisionChecker> collision;

        /// \brief Number of pose coordinates the motion leaves free (6, 6 - fixed, 2 or 3 on the sphere).
        unsigned int motionDimension() const;
    };

    /// \brief Read a problem file; throws ProblemFileError (naming file, key, expected form) on bad input.
    Problem loadProblem(const std::string &path);

    /// \brief Parse problem text; \p name stands for the file name in error messages.
    Problem parseProblem(std::istream &in, const std::string &name);

    /// \brief Read a benchmark configuration: a problem file with [benchmark] and [planner] sections, or a file whose
    /// [benchmark] section names the problem file (benchmark.problem = path, relative to the configuration).
    Problem loadBenchmarkConfig(const std::string &path);

    /// \brief All "section.key" = value entries of an INI text in file order (comments stripped).
    std::vector<std::pair<std::string, std::string>> readIni(std::istream &in, const std::string &name);

    /// \brief The keys recognised in [problem] (for documentation and error messages).
    const std::vector<std::string> &problemKeys();

    /// \brief Parse whitespace-separated finite numbers; throws ProblemFileError(file, key, ...) unless
    /// their count is one of \p counts.
    std::vector<double> parseNumbers(const std::string &text, const std::string &file, const std::string &key,
                                     const std::vector<std::size_t> &counts);
}  // namespace cablenav::problem
