#pragma once

#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "cablenav/collision/TriangleMesh.h"
#include "cablenav/model/Types.h"

namespace cablenav::collision
{
    /// \brief A rigid body's geometry and its placement in its frame (the base frame for obstacles, the
    /// platform frame for the platform). Sizes are in the problem file's length unit.
    struct Shape
    {
        enum class Kind
        {
            Box,       ///< size = full side lengths (sx, sy, sz), centred at the placement's origin
            Sphere,    ///< size[0] = radius
            Cylinder,  ///< size[0] = radius, size[1] = full height, axis along the placement's z
            Mesh       ///< mesh, vertices in the placement's frame
        };

        Kind kind = Kind::Box;
        Vec3 size = Vec3::Zero();
        std::shared_ptr<const TriangleMesh> mesh;            ///< Kind::Mesh only
        Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();

        /// \brief Largest distance of a point of the body from the origin of the frame it is placed in (for the
        /// platform: ρ of the motion bound, length unit). An upper bound for cylinders, exact otherwise.
        double maxDistanceFromOrigin() const;

        /// \brief "box 10 20 30", "sphere 5", "cylinder 5 10", "mesh PATH" (for messages).
        std::string describe() const;

        /// \brief Rotation R = Rx(rx) Ry(ry) Rz(rz) ("XYZ rotation in rad", applied to the body's own axes).
        static Mat3 xyzRotation(double rx, double ry, double rz);
    };
}  // namespace cablenav::collision
