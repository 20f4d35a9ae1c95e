#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "cablenav/model/Types.h"

namespace cablenav::collision
{
    /// \brief A triangle mesh read with assimp: vertices (in the file's length unit times the scale) and
    /// triangles as vertex indices. Node transforms of the file are applied to the vertices.
    struct TriangleMesh
    {
        std::string path;                           ///< the file it was read from
        std::vector<Vec3> vertices;                 ///< length unit of the problem file
        std::vector<Eigen::Vector3i> triangles;     ///< indices into vertices

        /// \brief Read any format assimp reads, scaling every vertex by \p scale; throws InputError naming the
        /// file when it cannot be read or holds no triangle.
        static TriangleMesh load(const std::string &path, double scale = 1.0);
    };
}  // namespace cablenav::collision
