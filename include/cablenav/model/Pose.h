#pragma once

#include <array>
#include <string>

#include "cablenav/model/Types.h"

namespace cablenav::model
{
    /// \brief Orientation parametrization of the three angles (phi, theta, sigma) of a pose.
    enum class Orientation
    {
        /// R = Rz(phi) Ry(theta) Rz(sigma - phi): phi azimuth, theta tilt, sigma torsion (default)
        TiltTorsion,
        /// R = Rz(phi) Ry(theta) Rz(sigma): ZYZ Euler angles
        ZYZ
    };

    /// \brief Parse "tilt-torsion" or "zyz"; throws InputError otherwise.
    Orientation orientationFromString(const std::string &name);
    std::string toString(Orientation o);

    /// \brief base_R_platform for the three angles (rad).
    Mat3 rotation(Orientation o, double phi, double theta, double sigma);

    /// \brief Rotation and its partial derivatives with respect to phi, theta, sigma (none if D_angles_R is
    /// null; R is the same to the last bit either way).
    void rotationWithDerivatives(Orientation o, double phi, double theta, double sigma, Mat3 &R,
                                 std::array<Mat3, 3> *D_angles_R);

    /// \brief Wrap an angle to [-pi, pi).
    double wrapAngle(double a);

    /// \brief Geodesic angle between two rotations, |log(Raᵀ Rb)| in rad, in [0, pi].
    double rotationDistance(const Mat3 &Ra, const Mat3 &Rb);

    /// \brief Names of the six pose coordinates, in order: x y z phi theta sigma.
    const std::array<std::string, 6> &poseCoordinateNames();
    /// \brief Index of a pose coordinate name, or -1.
    int poseCoordinateIndex(const std::string &name);
    /// \brief true for the periodic angle coordinates phi (3) and sigma (5).
    inline bool isPeriodicCoordinate(int j)
    {
        return j == 3 || j == 5;
    }
}  // namespace cablenav::model
