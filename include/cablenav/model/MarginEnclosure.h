#pragma once

#include <array>

#include <Eigen/LU>

#include "cablenav/model/Dual.h"
#include "cablenav/model/HexapodModel.h"
#include "cablenav/model/Types.h"

/// \file
/// Enclosures of the 24 closed-form margins of navigation-manifold.md §3 over a box of poses, generic in the
/// scalar type S (model::Interval, model::Dual<Interval> for the derivative along a segment, or an Arb ball in
/// the benchmark that chose between them). The same operations as model/Feasibility.cpp, each one an interval
/// extension: whatever the pose in the box, its true margins lie in the computed enclosures.

namespace cablenav::model
{
    /// \brief The constants of the enclosure: anchors, load and limits as exact doubles, and enclosures (type C)
    /// of the inverse shapes E⁻¹ of the load (in F3) and of the contact (in F1), computed from the 36 numbers
    /// of each E with the interval solve below.
    template <class C>
    struct MarginEnclosureModel
    {
        std::array<Vec3, 6> base, platform;
        Vec3 loadPoint = Vec3::Zero();
        Vec6 loadCenter = Vec6::Zero();     ///< ŵ0 in F3
        Vec6 contactCenter = Vec6::Zero();  ///< ŵc in F1 (zero without contact)
        bool contact = false;
        Orientation orientation = Orientation::TiltTorsion;
        CableLimits limits;
        std::array<C, 36> loadShapeInverse;     ///< E3⁻¹, row-major
        std::array<C, 36> contactShapeInverse;  ///< Ec⁻¹, row-major (zero without contact)
        /// E3 (Ec) has exact zeros off its diagonal (a shape given as 1 or 6 numbers): its inverse is the diagonal
        /// of enclosures of 1 / E_jj, and the quadratic forms y E⁻¹ yᵀ have only their six squares
        bool loadShapeDiagonal = false;
        bool contactShapeDiagonal = false;
    };

    /// \brief Enclosure of A⁻¹ for every A in the interval matrix (row-major): preconditioned by the double
    /// inverse C of the midpoint matrix, then Gauss–Jordan on C·A without pivoting (C·A ≈ I). Returns false if
    /// a pivot's enclosure contains 0 (then nothing is claimed); true proves every A in the box nonsingular.
    template <class S>
    bool encloseInverse(const std::array<S, 36> &A, std::array<S, 36> &X)
    {
        Mat6 M;
        for (int i = 0; i < 6; ++i)
            for (int j = 0; j < 6; ++j)
                M(i, j) = midpoint(A[6 * i + j]);
        if (!M.allFinite())
            return false;
        const Mat6 Cm = M.partialPivLu().inverse();
        if (!Cm.allFinite())
            return false;
        std::array<S, 36> B;
        for (int i = 0; i < 6; ++i)
            for (int j = 0; j < 6; ++j)
            {
                S s = A[j] * Cm(i, 0);
                for (int k = 1; k < 6; ++k)
                    s += A[6 * k + j] * Cm(i, k);
                B[6 * i + j] = s;
                X[6 * i + j] = S(Cm(i, j));
            }
        for (int k = 0; k < 6; ++k)
        {
            const S p = B[7 * k];
            if (containsZeroOrInvalid(p))
                return false;
            for (int j = k + 1; j < 6; ++j)
                B[6 * k + j] = B[6 * k + j] / p;
            for (int j = 0; j < 6; ++j)
                X[6 * k + j] = X[6 * k + j] / p;
            for (int i = 0; i < 6; ++i)
            {
                if (i == k)
                    continue;
                const S f = B[6 * i + k];
                for (int j = k + 1; j < 6; ++j)
                    B[6 * i + j] -= f * B[6 * k + j];
                for (int j = 0; j < 6; ++j)
                    X[6 * i + j] -= f * X[6 * k + j];
            }
        }
        return true;
    }

    /// \brief The same with the derivative: the values by the solve above, the derivative as
    /// d(A⁻¹)/dt = −A⁻¹ (dA/dt) A⁻¹ with interval matrix products — much tighter than differentiating through
    /// the elimination, whose dependency effects compound over the six pivots.
    template <class S>
    bool encloseInverse(const std::array<Dual<S>, 36> &A, std::array<Dual<S>, 36> &X)
    {
        std::array<S, 36> Av, Xv;
        for (int k = 0; k < 36; ++k)
            Av[k] = A[k].v;
        if (!encloseInverse(Av, Xv))
            return false;
        std::array<S, 36> AdX;  // (dA/dt) X
        for (int i = 0; i < 6; ++i)
            for (int j = 0; j < 6; ++j)
            {
                S s = A[6 * i].d * Xv[j];
                for (int k = 1; k < 6; ++k)
                    s += A[6 * i + k].d * Xv[6 * k + j];
                AdX[6 * i + j] = s;
            }
        for (int i = 0; i < 6; ++i)
            for (int j = 0; j < 6; ++j)
            {
                S s = Xv[6 * i] * AdX[j];
                for (int k = 1; k < 6; ++k)
                    s += Xv[6 * i + k] * AdX[6 * k + j];
                X[6 * i + j] = Dual<S>(Xv[6 * i + j], -s);
            }
        return true;
    }

    /// \brief The constants for a model; false if an E⁻¹ could not be enclosed (E numerically singular).
    template <class C>
    bool makeMarginEnclosureModel(const HexapodModel &model, MarginEnclosureModel<C> &m)
    {
        m.base = model.base();
        m.platform = model.platform();
        m.loadPoint = model.loadPoint();
        m.loadCenter = model.load().center;
        m.orientation = model.orientation();
        m.limits = model.limits();
        m.contact = model.contact().has_value();
        // E⁻¹ of a symmetric shape: a diagonal one exactly (1 / E_jj, each an operation with outward rounding, the
        // rest exact zeros), any other by the interval solve
        auto inverse = [](const Mat6 &shape, std::array<C, 36> &inv, bool &diagonal) {
            diagonal = (shape.array() == Mat6(shape.diagonal().asDiagonal()).array()).all();
            if (!diagonal)
            {
                std::array<C, 36> E;
                for (int k = 0; k < 36; ++k)
                    E[k] = C(shape(k / 6, k % 6));
                return encloseInverse(E, inv);
            }
            for (int k = 0; k < 36; ++k)
                inv[k] = C(0.0);
            for (int j = 0; j < 6; ++j)
            {
                const C e(shape(j, j));
                if (containsZeroOrInvalid(e))
                    return false;
                inv[7 * j] = C(1.0) / e;
            }
            return true;
        };
        if (!inverse(model.load().shape, m.loadShapeInverse, m.loadShapeDiagonal))
            return false;
        for (auto &x : m.contactShapeInverse)
            x = C(0.0);
        m.contactShapeDiagonal = true;
        if (m.contact)
        {
            m.contactCenter = model.contact()->center;
            if (!inverse(model.contact()->shape, m.contactShapeInverse, m.contactShapeDiagonal))
                return false;
        }
        return true;
    }

    namespace detail
    {
        /// y E yᵀ for symmetric E, from its upper triangle, squares on the diagonal (tighter than y_j y_j); a
        /// diagonal E (exact zeros off the diagonal) has only the squares: the products with its zeros are skipped
        /// (they were the bulk of an enclosure's operations for the shapes given as 1 or 6 numbers)
        template <class S, class C>
        S quadraticForm(const std::array<S, 6> &y, const std::array<C, 36> &E, bool diagonal)
        {
            S s = sqr(y[0]) * E[0];
            for (int j = 1; j < 6; ++j)
                s += sqr(y[j]) * E[7 * j];
            if (diagonal)
                return s;
            for (int j = 0; j < 6; ++j)
                for (int k = j + 1; k < 6; ++k)
                    s += 2.0 * ((y[j] * y[k]) * E[6 * j + k]);
            return s;
        }
    }  // namespace detail

    /// \brief Enclosures of the 24 margins (Feasibility.h order) for every pose in the box q. Returns false
    /// when the interval solve with J fails (a pivot enclosure contains 0: J may be singular in the box, or
    /// the box is too wide); then only the 12 length margins are set, the tension margins are left untouched.
    template <class S, class C>
    bool encloseMargins(const MarginEnclosureModel<C> &m, const std::array<S, 6> &q, std::array<S, 24> &mu)
    {
        using std::cos;
        using std::sin;
        const S &phi = q[3], &theta = q[4];
        const S third = m.orientation == Orientation::TiltTorsion ? q[5] - q[3] : q[5];
        const S c1 = cos(phi), s1 = sin(phi), c2 = cos(theta), s2 = sin(theta), c3 = cos(third), s3 = sin(third);
        // R = Rz(φ) Ry(θ) Rz(third), row-major
        const S c1c2 = c1 * c2, s1c2 = s1 * c2;
        std::array<S, 9> R = {c1c2 * c3 - s1 * s3, -(c1c2 * s3) - s1 * c3, c1 * s2,
                              s1c2 * c3 + c1 * s3, c1 * c3 - s1c2 * s3,    s1 * s2,
                              -(s2 * c3),          s2 * s3,                c2};
        std::array<S, 36> J;
        std::array<S, 6> l;
        for (int i = 0; i < 6; ++i)
        {
            const Vec3 &a = m.base[i], &b = m.platform[i];
            std::array<S, 3> d;
            for (int r = 0; r < 3; ++r)
                d[r] = q[r] + R[3 * r] * b[0] + R[3 * r + 1] * b[1] + R[3 * r + 2] * b[2] - a[r];  // Eq. 1
            l[i] = sqrtNonNegative(sqr(d[0]) + sqr(d[1]) + sqr(d[2]));                             // Eq. 2
            const S u0 = d[0] / l[i], u1 = d[1] / l[i], u2 = d[2] / l[i];
            J[i] = u0;
            J[6 + i] = u1;
            J[12 + i] = u2;
            J[18 + i] = u2 * a[1] - u1 * a[2];  // a × u
            J[24 + i] = u0 * a[2] - u2 * a[0];
            J[30 + i] = u1 * a[0] - u0 * a[1];
            mu[i] = l[i] - m.limits.lengthLo[i];
            mu[6 + i] = m.limits.lengthHi[i] - l[i];
        }
        std::array<S, 36> X;
        if (!encloseInverse(J, X))
            return false;
        // load point c = p + R g, wrench centre in F1 (Eqs. 20, 22)
        const Vec3 &g = m.loadPoint;
        std::array<S, 3> c;
        for (int r = 0; r < 3; ++r)
            c[r] = q[r] + R[3 * r] * g[0] + R[3 * r + 1] * g[1] + R[3 * r + 2] * g[2];
        const Vec6 &w3 = m.loadCenter;
        std::array<S, 6> w;
        for (int r = 0; r < 3; ++r)
            w[r] = S(w3[r]) + m.contactCenter[r];
        // m3 + c × f3 (+ contact moment), each addition an interval operation
        w[3] = ((c[1] * w3[2] - c[2] * w3[1]) + w3[3]) + m.contactCenter[3];
        w[4] = ((c[2] * w3[0] - c[0] * w3[2]) + w3[4]) + m.contactCenter[4];
        w[5] = ((c[0] * w3[1] - c[1] * w3[0]) + w3[5]) + m.contactCenter[5];
        const double factor = m.contact ? 2.0 : 1.0;  // Eq. 23: E⁻¹ = 2 (Ew⁻¹ + Ec⁻¹)
        for (int i = 0; i < 6; ++i)
        {
            const S *r = &X[6 * i];
            S f0 = r[0] * w[0];
            for (int j = 1; j < 6; ++j)
                f0 += r[j] * w[j];
            // (J⁻¹ E⁻¹ J⁻ᵀ)_ii = y E3⁻¹ yᵀ with y = r T, T = [I 0; [c]× I]: y_f = r_f + r_m × c, y_m = r_m
            std::array<S, 6> y = {r[0] + (r[4] * c[2] - r[5] * c[1]), r[1] + (r[5] * c[0] - r[3] * c[2]),
                                  r[2] + (r[3] * c[1] - r[4] * c[0]), r[3], r[4], r[5]};
            S s = detail::quadraticForm(y, m.loadShapeInverse, m.loadShapeDiagonal);
            if (m.contact)
            {
                const std::array<S, 6> rr = {r[0], r[1], r[2], r[3], r[4], r[5]};
                s += detail::quadraticForm(rr, m.contactShapeInverse, m.contactShapeDiagonal);
            }
            const S v = sqrtNonNegative(s * factor);
            mu[12 + i] = (f0 - v) - m.limits.tensionLo[i];
            mu[18 + i] = (m.limits.tensionHi[i] - f0) - v;
        }
        return true;
    }
}  // namespace cablenav::model
