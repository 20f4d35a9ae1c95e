#pragma once

#include "cablenav/model/Types.h"

namespace cablenav::model
{
    /// \brief The ellipsoid K = { w : (w - center)ᵀ shape (w - center) <= 1 } of wrenches (force N, moment
    /// N·length unit), shape symmetric positive definite.
    struct WrenchEllipsoid
    {
        Vec6 center = Vec6::Zero();
        Mat6 shape = Mat6::Identity();
    };

    /// \brief [c]× such that skew(c) v = c × v.
    Mat3 skew(const Vec3 &c);

    /// \brief Moves a wrench given in a frame F3 parallel to F1 located at c (vector in F1) to F1 (Eq. 20):
    /// w(F1) = [I 0; [c]× I] w(F3).
    Vec6 wrenchToBase(const Vec6 &w_F3, const Vec3 &c);

    /// \brief Moves an ellipsoid shape likewise (Eq. 21): E(F1) = e31ᵀ E(F3) e31, e31 = [I 0; -[c]× I].
    Mat6 shapeToBase(const Mat6 &E_F3, const Vec3 &c);

    /// \brief The inverse shape moved likewise (the inverse of Eq. 21): E(F1)⁻¹ = T E(F3)⁻¹ Tᵀ, T = [I 0; [c]× I].
    Mat6 shapeInverseToBase(const Mat6 &Einv_F3, const Vec3 &c);

    /// \brief Inverse shape of the Minkowski bound (the inverse of Eq. 23): 2 (Ea⁻¹ + Eb⁻¹), symmetrized.
    Mat6 minkowskiBoundInverse(const Mat6 &EaInv, const Mat6 &EbInv);

    /// \brief Ellipsoid bounding the Minkowski sum of two ellipsoids in one frame (Eqs. 22-23):
    /// center a.center + b.center, shape ½ Ea (Ea + Eb)⁻¹ Eb. Its inverse is 2 (Ea⁻¹ + Eb⁻¹).
    WrenchEllipsoid minkowskiBound(const WrenchEllipsoid &a, const WrenchEllipsoid &b);

    /// \brief true if the symmetric matrix is positive definite (and symmetric within a relative 1e-9).
    bool isSymmetricPositiveDefinite(const Mat6 &E);
}  // namespace cablenav::model
