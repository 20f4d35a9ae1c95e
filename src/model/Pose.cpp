#include "cablenav/model/Pose.h"

#include <cmath>

#include <Eigen/Geometry>

#include "cablenav/Errors.h"

namespace cablenav::model
{
    namespace
    {
        /// cos and sin of an angle, computed once for an elementary rotation and its derivative
        struct CosSin
        {
            double c, s;
            explicit CosSin(double a) : c(std::cos(a)), s(std::sin(a))
            {
            }
        };
        Mat3 rotZ(const CosSin &a)
        {
            Mat3 R;
            R << a.c, -a.s, 0, a.s, a.c, 0, 0, 0, 1;
            return R;
        }
        Mat3 rotY(const CosSin &a)
        {
            Mat3 R;
            R << a.c, 0, a.s, 0, 1, 0, -a.s, 0, a.c;
            return R;
        }
        // derivatives of the elementary rotations with respect to their angle
        Mat3 drotZ(const CosSin &a)
        {
            Mat3 R;
            R << -a.s, -a.c, 0, a.c, -a.s, 0, 0, 0, 0;
            return R;
        }
        Mat3 drotY(const CosSin &a)
        {
            Mat3 R;
            R << -a.s, 0, a.c, 0, 0, 0, -a.c, 0, -a.s;
            return R;
        }
    }  // namespace

    Orientation orientationFromString(const std::string &name)
    {
        if (name == "tilt-torsion")
            return Orientation::TiltTorsion;
        if (name == "zyz")
            return Orientation::ZYZ;
        throw InputError("unknown orientation \"" + name + "\": expected tilt-torsion or zyz");
    }

    std::string toString(Orientation o)
    {
        return o == Orientation::TiltTorsion ? "tilt-torsion" : "zyz";
    }

    Mat3 rotation(Orientation o, double phi, double theta, double sigma)
    {
        const double third = o == Orientation::TiltTorsion ? sigma - phi : sigma;
        return rotZ(CosSin(phi)) * rotY(CosSin(theta)) * rotZ(CosSin(third));
    }

    void rotationWithDerivatives(Orientation o, double phi, double theta, double sigma, Mat3 &R,
                                 std::array<Mat3, 3> *D)
    {
        const double third = o == Orientation::TiltTorsion ? sigma - phi : sigma;
        const CosSin a1(phi), a2(theta), a3(third);
        const Mat3 Z1 = rotZ(a1), Y = rotY(a2), Z2 = rotZ(a3);
        const Mat3 YZ2 = Y * Z2;
        R = Z1 * YZ2;
        if (D == nullptr)
            return;
        const Mat3 dZ1 = drotZ(a1), dY = drotY(a2), dZ2 = drotZ(a3);
        (*D)[0] = dZ1 * YZ2;
        if (o == Orientation::TiltTorsion)
            (*D)[0] -= Z1 * Y * dZ2;  // d(sigma - phi)/dphi = -1
        (*D)[1] = Z1 * dY * Z2;
        (*D)[2] = Z1 * Y * dZ2;
    }

    double wrapAngle(double a)
    {
        if (a >= -M_PI && a < M_PI)
            return a;
        double w = std::fmod(a + M_PI, 2.0 * M_PI);
        if (w < 0)
            w += 2.0 * M_PI;
        return w - M_PI;
    }

    double rotationDistance(const Mat3 &Ra, const Mat3 &Rb)
    {
        const Mat3 Rab = Ra.transpose() * Rb;
        // atan2 form: accurate for small and large angles alike
        const Vec3 axis(Rab(2, 1) - Rab(1, 2), Rab(0, 2) - Rab(2, 0), Rab(1, 0) - Rab(0, 1));
        return std::atan2(0.5 * axis.norm(), 0.5 * (Rab.trace() - 1.0));
    }

    const std::array<std::string, 6> &poseCoordinateNames()
    {
        static const std::array<std::string, 6> names{"x", "y", "z", "phi", "theta", "sigma"};
        return names;
    }

    int poseCoordinateIndex(const std::string &name)
    {
        const auto &n = poseCoordinateNames();
        for (int j = 0; j < 6; ++j)
            if (n[j] == name)
                return j;
        return -1;
    }
}  // namespace cablenav::model
