#include "cablenav/model/WrenchEllipsoid.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace cablenav::model
{
    Mat3 skew(const Vec3 &c)
    {
        Mat3 X;
        X << 0, -c.z(), c.y(), c.z(), 0, -c.x(), -c.y(), c.x(), 0;
        return X;
    }

    Vec6 wrenchToBase(const Vec6 &w_F3, const Vec3 &c)
    {
        Vec6 w;
        w.head<3>() = w_F3.head<3>();
        w.tail<3>() = w_F3.tail<3>() + c.cross(w_F3.head<3>());  // Eq. 20
        return w;
    }

    Mat6 shapeToBase(const Mat6 &E_F3, const Vec3 &c)
    {
        Mat6 e31 = Mat6::Identity();
        e31.block<3, 3>(3, 0) = -skew(c);  // Eq. 21
        return e31.transpose() * E_F3 * e31;
    }

    Mat6 shapeInverseToBase(const Mat6 &Einv_F3, const Vec3 &c)
    {
        Mat6 T = Mat6::Identity();
        T.block<3, 3>(3, 0) = skew(c);  // inverse of Eq. 21
        return T * Einv_F3 * T.transpose();
    }

    Mat6 minkowskiBoundInverse(const Mat6 &EaInv, const Mat6 &EbInv)
    {
        const Mat6 S = 2.0 * (EaInv + EbInv);  // inverse of Eq. 23
        return 0.5 * (S + S.transpose());
    }

    WrenchEllipsoid minkowskiBound(const WrenchEllipsoid &a, const WrenchEllipsoid &b)
    {
        WrenchEllipsoid m;
        m.center = a.center + b.center;                                    // Eq. 22
        m.shape = 0.5 * a.shape * (a.shape + b.shape).lu().solve(b.shape);  // Eq. 23
        m.shape = 0.5 * (m.shape + m.shape.transpose()).eval();
        return m;
    }

    bool isSymmetricPositiveDefinite(const Mat6 &E)
    {
        if (!E.allFinite())
            return false;
        const double scale = E.cwiseAbs().maxCoeff();
        if (scale <= 0 || (E - E.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
            return false;
        Eigen::LLT<Mat6> llt(E);
        if (llt.info() != Eigen::Success)
            return false;
        // reject numerically semi-definite shapes too
        return llt.matrixL().toDenseMatrix().diagonal().minCoeff() > 1e-12 * std::sqrt(scale);
    }
}  // namespace cablenav::model
