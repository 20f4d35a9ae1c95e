#include "cablenav/model/Feasibility.h"

#include <cmath>
#include <limits>

#include "cablenav/model/SmallLu.h"
#include "cablenav/model/WrenchEllipsoid.h"

namespace cablenav::model
{
    void computeKinematics(const HexapodModel &model, const Pose &q, HexapodData &data, Derivatives rotation)
    {
        if (rotation == Derivatives::Rotation)
            rotationWithDerivatives(model.orientation(), q[3], q[4], q[5], data.R, &data.D_R);
        else
        {
            rotationWithDerivatives(model.orientation(), q[3], q[4], q[5], data.R, nullptr);
            for (Mat3 &D : data.D_R)
                D.setConstant(std::numeric_limits<double>::quiet_NaN());  // not computed: no silent reuse
        }
        const Vec3 p = q.head<3>();
        const auto &a = model.base();
        const auto &b = model.platform();
        for (int i = 0; i < 6; ++i)
        {
            data.d.col(i) = cableVector(p, data.R, a[i], b[i]);
            data.l[i] = data.d.col(i).norm();          // Eq. 2
            data.u.col(i) = data.d.col(i) / data.l[i];
            data.J.block<3, 1>(0, i) = data.u.col(i);
            data.J.block<3, 1>(3, i) = a[i].cross(Vec3(data.u.col(i)));
        }
    }

    void computeFeasibility(const HexapodModel &model, const Pose &q, HexapodData &data, Derivatives rotation)
    {
        computeKinematics(model, q, data, rotation);
        const CableLimits &lim = model.limits();

        // wrench set in F1
        data.c = q.head<3>() + data.R * model.loadPoint();
        data.w0 = wrenchToBase(model.load().center, data.c);  // Eq. 20
        if (model.contact())
            data.w0 += model.contact()->center;  // Eq. 22
        data.margins.segment<6>(0) = data.l - lim.lengthLo;
        data.margins.segment<6>(6) = lim.lengthHi - data.l;

        // one LU, of J with its moment rows divided by the characteristic length L (Js = S J): its condition
        // estimate is meaningful across units, and J⁻¹ = Js⁻¹ S, det J = det Js · L³
        const double L = model.characteristicLength();
        Mat6 Js = data.J;
        Js.bottomRows<3>() /= L;
        Lu6 lu;
        lu.compute(Js);
        // the reciprocal condition number in the 1-norm, 1 / (|Js|_1 |Js⁻¹|_1), from the inverse every feasible
        // pose needs anyway: exact, and cheaper than LU's rcond() estimate (a lower bound of |Js⁻¹|_1 by repeated
        // solves, 6 % of a search's samples)
        const Mat6 JsInv = lu.inverse();
        const double normJs = Js.cwiseAbs().colwise().sum().maxCoeff();
        const double normInv = JsInv.cwiseAbs().colwise().sum().maxCoeff();
        data.rcondJ = normJs > 0 && normInv > 0 && std::isfinite(normInv) ? 1.0 / (normJs * normInv) : 0.0;
        data.detJ = lu.determinant() * L * L * L;
        data.singular = !(data.rcondJ >= magic::singularRcond) || !data.l.allFinite() || data.l.minCoeff() <= 0;
        const bool derivatives = rotation == Derivatives::Rotation;
        if (data.singular || !derivatives)
        {
            data.Binv.setConstant(std::numeric_limits<double>::quiet_NaN());
            data.Ey.setConstant(std::numeric_limits<double>::quiet_NaN());
        }
        if (data.singular)
        {
            const double inf = std::numeric_limits<double>::infinity();
            data.Jinv.setZero();
            data.f0.setZero();
            data.v.setConstant(inf);
            data.fmin.setConstant(-inf);
            data.fmax.setConstant(inf);
            data.margins.segment<12>(12).setConstant(-inf);
            if (!data.l.allFinite())
                data.margins.head<12>().setConstant(-inf);
        }
        else
        {
            data.Jinv = JsInv;
            data.Jinv.rightCols<3>() /= L;
            data.f0 = data.Jinv * data.w0;
            // v_i² = r E⁻¹ rᵀ (r: row i of J⁻¹) with E⁻¹ = T E3⁻¹ Tᵀ, T = [I 0; [c]× I] (Eq. 21): = y E3⁻¹ yᵀ with
            // y = r T = (r_f + r_m × c, r_m), and with a contact 2 (y E3⁻¹ yᵀ + r Ec⁻¹ rᵀ) (Eq. 23): the same as
            // the margin enclosures, without forming E⁻¹ in F1 and J⁻¹ E⁻¹
            const Mat6 &E3 = model.loadShapeInverse();
            const bool diagonal = model.loadShapeInverseDiagonal();  // the paper's E = e I₆: 6 products, not 36
            Mat6 Y, EY;  // columns y_i and E3⁻¹ y_i, for B⁻¹ = Yᵀ E3⁻¹ Y (the derivatives)
            for (int i = 0; i < 6; ++i)
            {
                const Vec6 r = data.Jinv.row(i).transpose();
                Vec6 y = r;
                y.head<3>() += Vec3(r.tail<3>()).cross(data.c);
                const Vec6 ey = diagonal ? Vec6(E3.diagonal().cwiseProduct(y)) : Vec6(E3 * y);
                double s2 = y.dot(ey);
                if (model.contact())
                    s2 = 2.0 * (s2 + r.dot(model.contactShapeInverse() * r));
                data.v[i] = std::sqrt(std::max(0.0, s2));
                if (derivatives)
                {
                    Y.col(i) = y;
                    EY.col(i) = ey;
                }
            }
            if (derivatives)
            {
                // B⁻¹_ij = y_i E3⁻¹ y_j (with a contact 2 (y_i E3⁻¹ y_j + r_i Ec⁻¹ r_j), Eq. 23): J⁻¹ E⁻¹ J⁻ᵀ without
                // forming E⁻¹ in F1
                data.Binv.noalias() = Y.transpose() * EY;
                if (model.contact())
                {
                    data.Binv.noalias() += data.Jinv * model.contactShapeInverse() * data.Jinv.transpose();
                    data.Binv *= 2.0;
                }
                data.Ey = EY.topRows<3>();
            }
            data.fmin = data.f0 - data.v;
            data.fmax = data.f0 + data.v;
            data.margins.segment<6>(12) = data.fmin - lim.tensionLo;
            data.margins.segment<6>(18) = lim.tensionHi - data.fmax;
        }
        data.minMargin = data.margins.minCoeff(&data.argMinMargin);
        data.feasible = !data.singular && data.minMargin > 0;
    }

    namespace
    {
        /// derivatives of l, f0 and v along one direction of the pose, given the derivatives of the cable vectors
        /// (Dd) and of the load point (Dc) along it
        void directional(const HexapodModel &model, const HexapodData &data, const Mat36 &Dd, const Vec3 &Dc, Vec6 &Dl,
                         Vec6 &Df0, Vec6 &Dv)
        {
            const auto &a = model.base();
            const Vec3 f3 = model.load().center.head<3>();
            const double einvFactor = model.contact() ? 2.0 : 1.0;
            Mat6 DJ;
            for (int i = 0; i < 6; ++i)
            {
                const Vec3 ui = data.u.col(i);
                const Vec3 ddi = Dd.col(i);
                Dl[i] = ui.dot(ddi);
                const Vec3 Du = (ddi - ui * ui.dot(ddi)) / data.l[i];
                DJ.block<3, 1>(0, i) = Du;
                DJ.block<3, 1>(3, i) = a[i].cross(Du);
            }
            Vec6 Dw0 = Vec6::Zero();
            Dw0.tail<3>() = Dc.cross(f3);
            // D(J⁻¹) = −P J⁻¹ with P = J⁻¹ DJ, so Df0 = J⁻¹ (Dw0 − DJ f0)
            Df0.noalias() = data.Jinv * (Dw0 - DJ * data.f0);
            const Mat6 P = data.Jinv * DJ;
            for (int i = 0; i < 6; ++i)
            {
                // D(v_i²) = 2 D(r_i) E⁻¹ r_iᵀ + r_i D(E⁻¹) r_iᵀ (r_i row i of J⁻¹, E⁻¹ in F1). The first term is
                // −2 P_i J⁻¹ E⁻¹ r_iᵀ = −2 P_i · B⁻¹_i. E⁻¹ = T E3⁻¹ Tᵀ (twice that plus Ec⁻¹ with a contact) moves with
                // T = [I 0; [c]× I] alone: D(E⁻¹) = f (DT E3⁻¹ Tᵀ + its transpose), DT = [0 0; [Dc]× 0], so the
                // second term is 2 f r_i,m · (Dc × (E3⁻¹ y_i)_f) with y_i = Tᵀ r_iᵀ (data.Ey)
                const double DV = -2.0 * P.row(i).dot(data.Binv.row(i)) +
                                  2.0 * einvFactor * data.Jinv.row(i).tail<3>().dot(Dc.cross(Vec3(data.Ey.col(i))));
                Dv[i] = data.v[i] > 0 ? DV / (2.0 * data.v[i]) : 0.0;
            }
        }

        void marginsFrom(const Vec6 &Dl, const Vec6 &Df0, const Vec6 &Dv, Margins &Dm)
        {
            Dm.segment<6>(0) = Dl;
            Dm.segment<6>(6) = -Dl;
            Dm.segment<6>(12) = Df0 - Dv;
            Dm.segment<6>(18) = -Df0 - Dv;
        }
    }  // namespace

    void computeFeasibilityDerivatives(const HexapodModel &model, HexapodData &data)
    {
        const auto &b = model.platform();
        const Vec3 &g = model.loadPoint();
        Mat36 Dd;
        Vec3 Dc;
        Vec6 Dl, Df0, Dv;
        for (int k = 0; k < 6; ++k)
        {
            if (k < 3)
            {
                Dd.setZero();
                Dd.row(k).setOnes();
                Dc = Vec3::Unit(k);
            }
            else
            {
                const Mat3 &DR = data.D_R[k - 3];
                for (int i = 0; i < 6; ++i)
                    Dd.col(i) = DR * b[i];
                Dc = DR * g;
            }
            directional(model, data, Dd, Dc, Dl, Df0, Dv);
            data.Dq_l.col(k) = Dl;
            data.Dq_f0.col(k) = Df0;
            data.Dq_v.col(k) = Dv;
        }
        data.Dq_margins.middleRows<6>(0) = data.Dq_l;
        data.Dq_margins.middleRows<6>(6) = -data.Dq_l;
        data.Dq_margins.middleRows<6>(12) = data.Dq_f0 - data.Dq_v;
        data.Dq_margins.middleRows<6>(18) = -data.Dq_f0 - data.Dq_v;
    }

    void computeMarginRate(const HexapodModel &model, const HexapodData &data, const Pose &dq, Margins &rate)
    {
        const auto &b = model.platform();
        const Mat3 DR = dq[3] * data.D_R[0] + dq[4] * data.D_R[1] + dq[5] * data.D_R[2];
        const Vec3 dp = dq.head<3>();
        Mat36 Dd;
        for (int i = 0; i < 6; ++i)
            Dd.col(i) = dp + DR * b[i];
        const Vec3 Dc = dp + DR * model.loadPoint();
        Vec6 Dl, Df0, Dv;
        directional(model, data, Dd, Dc, Dl, Df0, Dv);
        marginsFrom(Dl, Df0, Dv, rate);
    }

    const char *marginName(int k)
    {
        static const char *names[24] = {
            "l1 - l_lo",    "l2 - l_lo",    "l3 - l_lo",    "l4 - l_lo",    "l5 - l_lo",    "l6 - l_lo",
            "l_hi - l1",    "l_hi - l2",    "l_hi - l3",    "l_hi - l4",    "l_hi - l5",    "l_hi - l6",
            "fmin1 - f_lo", "fmin2 - f_lo", "fmin3 - f_lo", "fmin4 - f_lo", "fmin5 - f_lo", "fmin6 - f_lo",
            "f_hi - fmax1", "f_hi - fmax2", "f_hi - fmax3", "f_hi - fmax4", "f_hi - fmax5", "f_hi - fmax6"};
        return (k >= 0 && k < 24) ? names[k] : "?";
    }
}  // namespace cablenav::model
