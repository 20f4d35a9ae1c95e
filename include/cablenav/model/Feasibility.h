#pragma once

#include <array>

#include "cablenav/model/HexapodModel.h"
#include "cablenav/model/Types.h"

namespace cablenav::model
{
    namespace magic
    {
        /// J (with its moment rows divided by the model's characteristic length) whose reciprocal condition
        /// number (1-norm) is below this is treated as singular: the pose is infeasible.
        constexpr double singularRcond = 1e-12;
    }  // namespace magic

    /// \brief Scratch data of one pose (Pinocchio-style "data"): everything the closed-form evaluation
    /// computes, in the base frame F1. Reusable across poses; nothing here allocates.
    struct HexapodData
    {
        Mat3 R;                    ///< base_R_platform
        std::array<Mat3, 3> D_R;   ///< dR/dphi, dR/dtheta, dR/dsigma
        Mat36 d;                   ///< cable vectors d_i = p + R b_i - a_i (Eq. 1), columns
        Vec6 l;                    ///< cable lengths (Eq. 2)
        Mat36 u;                   ///< unit cable vectors
        Mat6 J;                    ///< screw Jacobian [u_i ; a_i x u_i], J f = w
        double detJ = 0;           ///< det J (user units)
        double rcondJ = 0;         ///< reciprocal 1-norm condition number of J with moment rows scaled
        bool singular = true;      ///< rcondJ < magic::singularRcond
        Vec3 c;                    ///< load point in F1, p + R g
        Vec6 w0;                   ///< wrench ellipsoid centre in F1 (Eq. 20; plus contact, Eq. 22)
        /// B⁻¹ = J⁻¹ E⁻¹ J⁻ᵀ, the inverse shape of the tension ellipsoid (E⁻¹ in F1: Eq. 21; Minkowski bound, Eq. 23);
        /// its diagonal is v². NaN with Derivatives::None
        Mat6 Binv;
        /// column i: the force rows of E3⁻¹ y_i (y_i = T_cᵀ r_i, r_i row i of J⁻¹, E3 the load shape in F3), what the
        /// derivative of v_i along a move of the load point needs. NaN with Derivatives::None
        Mat36 Ey;
        Mat6 Jinv;                 ///< J⁻¹
        Vec6 f0;                   ///< J⁻¹ w0
        Vec6 v;                    ///< v_ii = sqrt((J⁻¹ E⁻¹ J⁻ᵀ)_ii)
        Vec6 fmin;                 ///< f0 - v
        Vec6 fmax;                 ///< f0 + v
        Margins margins;           ///< l-l_lo (6), l_hi-l (6), fmin-f_lo (6), f_hi-fmax (6)
        double minMargin = 0;      ///< smallest margin (mixed units: length and force)
        int argMinMargin = 0;      ///< its index in margins
        bool feasible = false;     ///< all margins > 0 and J not singular

        Eigen::Matrix<double, 6, 6> Dq_l;         ///< d l / d q (row i: cable i)
        Eigen::Matrix<double, 6, 6> Dq_f0;        ///< d f0 / d q
        Eigen::Matrix<double, 6, 6> Dq_v;         ///< d v / d q
        Eigen::Matrix<double, 24, 6> Dq_margins;  ///< d margins / d q
    };

    /// \brief Eq. 1: the cable vector d = p + R b − a from base anchor a to platform anchor b (F1).
    inline Vec3 cableVector(const Vec3 &p, const Mat3 &R, const Vec3 &a, const Vec3 &b)
    {
        return p + R * b - a;
    }

    /// \brief Whether computeKinematics / computeFeasibility also compute what computeFeasibilityDerivatives and
    /// computeMarginRate need afterwards: the rotation's derivatives D_R, B⁻¹ and Ey. Without them these are NaN;
    /// every other field is the same to the last bit.
    enum class Derivatives
    {
        Rotation,
        None
    };

    /// \brief Cable vectors, lengths, unit vectors, rotation (and its derivatives) and the screw Jacobian.
    void computeKinematics(const HexapodModel &model, const Pose &q, HexapodData &data,
                           Derivatives rotation = Derivatives::Rotation);

    /// \brief The closed-form wrench-feasibility evaluation of navigation-manifold.md §3 at q (calls
    /// computeKinematics). A singular J gives f0 = 0, v = +inf, tension margins -inf: never NaN.
    void computeFeasibility(const HexapodModel &model, const Pose &q, HexapodData &data,
                            Derivatives rotation = Derivatives::Rotation);

    /// \brief After computeFeasibility at the same q: analytic derivatives Dq_l, Dq_f0, Dq_v, Dq_margins.
    /// Not meaningful when data.singular.
    void computeFeasibilityDerivatives(const HexapodModel &model, HexapodData &data);

    /// \brief After computeFeasibility: the rate of change of the margins along the pose direction dq
    /// (= Dq_margins · dq, at a sixth of the cost). Not meaningful when data.singular.
    void computeMarginRate(const HexapodModel &model, const HexapodData &data, const Pose &dq, Margins &rate);

    /// \brief Name of margin k (0..23), e.g. "fmin3 - f_lo" (1-based cable numbers).
    const char *marginName(int k);
}  // namespace cablenav::model
