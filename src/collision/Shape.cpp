#include "cablenav/collision/Shape.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cablenav::collision
{
    double Shape::maxDistanceFromOrigin() const
    {
        double r = 0;
        switch (kind)
        {
            case Kind::Box:
                for (int c = 0; c < 8; ++c)
                {
                    const Vec3 corner(((c & 1) ? 0.5 : -0.5) * size[0], ((c & 2) ? 0.5 : -0.5) * size[1],
                                      ((c & 4) ? 0.5 : -0.5) * size[2]);
                    r = std::max(r, (placement * corner).norm());
                }
                return r;
            case Kind::Sphere:
                return placement.translation().norm() + size[0];
            case Kind::Cylinder:
                return placement.translation().norm() + std::hypot(size[0], 0.5 * size[1]);
            case Kind::Mesh:
                // a point of a triangle is a convex combination of its vertices
                for (const Vec3 &v : mesh->vertices)
                    r = std::max(r, (placement * v).norm());
                return r;
        }
        return r;
    }

    std::string Shape::describe() const
    {
        std::ostringstream s;
        switch (kind)
        {
            case Kind::Box:
                s << "box " << size[0] << " " << size[1] << " " << size[2];
                break;
            case Kind::Sphere:
                s << "sphere " << size[0];
                break;
            case Kind::Cylinder:
                s << "cylinder " << size[0] << " " << size[1];
                break;
            case Kind::Mesh:
                s << "mesh " << (mesh ? mesh->path : std::string("?"));
                break;
        }
        return s.str();
    }

    Mat3 Shape::xyzRotation(double rx, double ry, double rz)
    {
        return (Eigen::AngleAxisd(rx, Vec3::UnitX()) * Eigen::AngleAxisd(ry, Vec3::UnitY()) *
                Eigen::AngleAxisd(rz, Vec3::UnitZ()))
            .toRotationMatrix();
    }
}  // namespace cablenav::collision
