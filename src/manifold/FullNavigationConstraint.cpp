#include "cablenav/manifold/FullNavigationConstraint.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "cablenav/Errors.h"
#include "cablenav/model/WrenchEllipsoid.h"

// Notation (see the header): hats are scaled quantities. Ĵ = D⁻¹ J, Ê = F² D E D, B̂ = Ĵᵀ Ê Ĵ, ĉ = c / L.
// P_j = ∂Ĵ_j/∂u_j = [I ; [â_j]×] (6×3), so ∂Ĵ_j/∂d̂_j = P_j / l̂_j and ∂Ĵ_j/∂l̂_j = −Ĵ_j / l̂_j (J is a function
// of d and l, u = d / l, as in the paper's system). Derivative of a bilinear form of the load shape along ĉ:
//     ∂/∂ĉ (αᵀ Ê(ĉ) β) = κ (nα_m × rβ_f + nβ_m × rα_f),   n = Ê ·,   r = Ê3⁻¹ T̂ᵀ n,   T̂ᵀ n = [n_f − ĉ × n_m ; n_m]
// with κ = 1 (Ê⁻¹ = T̂ Ê3⁻¹ T̂ᵀ) or 2 (contact: Ê⁻¹ = 2 (T̂ Ê3⁻¹ T̂ᵀ + Êc⁻¹)), from d Ê = −Ê d(Ê⁻¹) Ê.

namespace cablenav::manifold
{
    struct FullNavigationConstraint::Eval
    {
        Pose q;
        Mat3 R;
        std::array<Mat3, 3> DR;
        std::array<Vec3, 6> dchat;  ///< dĉ/dq_k
        Vec3 chat;
        Mat36 dhat;  ///< d̂_i
        Vec6 lhat;   ///< l̂_i
        Mat6 Jhat;   ///< Ĵ
        Mat6 Ehat;   ///< Ê(ĉ)
        Mat6 N;      ///< Ê Ĵ
        Mat6 Bhat;   ///< Ĵᵀ Ê Ĵ
        Mat6 V;      ///< columns v̂_i
        Mat6 W;      ///< Ĵ V (columns w_i, scaled wrenches)
        Mat6 Z;      ///< Ê W
        Mat6 BV;     ///< B̂ V = Ĵᵀ Z (column i: B̂ v̂_i)
        Vec6 f0hat;
        Vec6 g, s, t;
        Vec6 w0hat;  ///< D⁻¹ ŵ0(q) / F
    };

    namespace
    {
        Mat6 scaleWrench(const Mat6 &M, double rowMoment, double colMoment)
        {
            Mat6 S = M;
            S.bottomRows<3>() *= rowMoment;
            S.rightCols<3>() *= colMoment;
            return S;
        }

        /// T̂ᵀ n = [n_f − ĉ × n_m ; n_m]
        Vec6 transposeT(const Vec3 &chat, const Vec6 &n)
        {
            Vec6 r;
            r.head<3>() = n.head<3>() - chat.cross(Vec3(n.tail<3>()));
            r.tail<3>() = n.tail<3>();
            return r;
        }
    }  // namespace

    FullNavigationConstraint::FullNavigationConstraint(std::shared_ptr<const model::HexapodModel> model,
                                                       MotionMap motion, Clearance clearance)
      : NavigationConstraint(std::move(model), motion, clearance, motion.dimension() + numAuxiliary, numAuxiliary)
      , Dy_q_(6, motion.dimension())
    {
        const auto &lim = model_->limits();
        L_ = model_->characteristicLength();
        F_ = std::max(lim.tensionHi.cwiseAbs().maxCoeff(), lim.tensionLo.cwiseAbs().maxCoeff());
        for (int i = 0; i < 6; ++i)
        {
            Kg_[i] = K_[i] / (lim.lengthHi[i] - lim.lengthLo[i]);
            aHat_[i] = model_->base()[i] / L_;
        }
        gHat_ = model_->loadPoint() / L_;
        // D⁻¹ M D⁻¹ / F² for inverse shapes, F² D M D for shapes
        E3Hat_ = scaleWrench(model_->load().shape, L_, L_) * (F_ * F_);
        E3invHat_ = scaleWrench(model_->loadShapeInverse(), 1 / L_, 1 / L_) / (F_ * F_);
        w3Hat_ = model_->load().center / F_;
        w3Hat_.tail<3>() /= L_;
        wcHat_.setZero();
        EcInvHat_.setZero();
        kappa_ = 1;
        if (model_->contact())
        {
            kappa_ = 2;
            EcInvHat_ = scaleWrench(model_->contactShapeInverse(), 1 / L_, 1 / L_) / (F_ * F_);
            wcHat_ = model_->contact()->center / F_;
            wcHat_.tail<3>() /= L_;
        }
        // reference spread of the scaled wrench set (at c = 0)
        const Mat6 S0 = kappa_ * (E3invHat_ + EcInvHat_);
        Eigen::SelfAdjointEigenSolver<Mat6> es(0.5 * (S0 + S0.transpose()), Eigen::EigenvaluesOnly);
        const double lamLo = es.eigenvalues()[0], lamHi = es.eigenvalues()[5];
        rho5_ = 0.5 * std::sqrt(lamHi);
        rho6_ = std::sqrt(lamLo * lamHi);
        // barrier rows ρ (K m b − 1): the entries ∂/∂b = ρ K m = ρ / b and ∂/∂(scaled margin variable) = ρ K u b
        // (u the unit of the variable: F, or L for lengths) have the product ρ² K u; ρ = 1 / sqrt(K u) makes them
        // 1 / (b sqrt(K u)) and b sqrt(K u), both at most sqrt(K u) for b in [1 / (K · range), 1]
        for (int i = 0; i < 6; ++i)
        {
            rhoG_[i] = 1.0 / std::sqrt(Kg_[i] * L_ * (lim.lengthHi[i] - lim.lengthLo[i]));  // = sqrt(clearance.length / L)
            rhoS_[i] = 1.0 / std::sqrt(K_[12 + i] * F_);
            rhoT_[i] = 1.0 / std::sqrt(K_[18 + i] * F_);
        }
    }

    void FullNavigationConstraint::scaledShape(const Vec3 &chat, Mat6 &Ehat) const
    {
        // Eqs. 21 and 23 in scaled form (wrench frames and Minkowski bound of the model layer)
        if (!model_->contact())
            Ehat = model::shapeToBase(E3Hat_, chat);
        else
        {
            const Mat6 S = model::minkowskiBoundInverse(model::shapeInverseToBase(E3invHat_, chat), EcInvHat_);
            Eigen::LLT<Mat6> llt(S);
            Ehat = llt.solve(Mat6::Identity());
        }
        Ehat = 0.5 * (Ehat + Ehat.transpose());
    }

    bool FullNavigationConstraint::evaluate(const Eigen::Ref<const Eigen::VectorXd> &x, Eval &e) const
    {
        const unsigned int m = motion_.dimension();
        if (!x.allFinite())
            return false;
        e.q = motion_.pose(x.head(m));
        model::rotationWithDerivatives(model_->orientation(), e.q[3], e.q[4], e.q[5], e.R, &e.DR);
        const Vec3 phat = e.q.head<3>() / L_;
        e.chat = phat + e.R * gHat_;
        for (int k = 0; k < 3; ++k)
        {
            e.dchat[k] = Vec3::Unit(k) / L_;
            e.dchat[3 + k] = e.DR[k] * gHat_;
        }
        for (int i = 0; i < 6; ++i)
        {
            e.dhat.col(i) = x.segment<3>(m + offD + 3 * i);
            e.lhat[i] = x[m + offL + i];
            if (!(e.lhat[i] > 0))
                return false;
            const Vec3 u = e.dhat.col(i) / e.lhat[i];
            e.Jhat.block<3, 1>(0, i) = u;
            e.Jhat.block<3, 1>(3, i) = aHat_[i].cross(u);
            e.V.col(i) = x.segment<6>(m + offV + 6 * i);
        }
        e.g = x.segment<6>(m + offG);
        e.f0hat = x.segment<6>(m + offF0);
        e.s = x.segment<6>(m + offS);
        e.t = x.segment<6>(m + offT);

        scaledShape(e.chat, e.Ehat);
        e.N.noalias() = e.Ehat * e.Jhat;
        e.Bhat.noalias() = e.Jhat.transpose() * e.N;
        e.W.noalias() = e.Jhat * e.V;
        e.Z.noalias() = e.N * e.V;
        e.BV.noalias() = e.Jhat.transpose() * e.Z;

        // Eq. 20 scaled, plus the contact centre (Eq. 22)
        e.w0hat = model::wrenchToBase(w3Hat_, e.chat) + wcHat_;
        return true;
    }

    void FullNavigationConstraint::function(const Eigen::Ref<const Eigen::VectorXd> &x,
                                            Eigen::Ref<Eigen::VectorXd> out) const
    {
        Eval e;
        if (!evaluate(x, e))
        {
            // far from M, finite: a projection that lands here fails instead of producing NaN
            out.setConstant(1e10);
            return;
        }
        const auto &lim = model_->limits();
        const auto &a = model_->base();
        const auto &b = model_->platform();
        const Vec3 p = e.q.head<3>();
        for (int i = 0; i < 6; ++i)
        {
            out.segment<3>(rowEq1 + 3 * i) = e.dhat.col(i) - model::cableVector(p, e.R, a[i], b[i]) / L_;  // Eq. 1
            out[rowEq2 + i] = e.lhat[i] * e.lhat[i] - e.dhat.col(i).squaredNorm();        // Eq. 2
            const double l = L_ * e.lhat[i];
            out[rowEq10 + i] = rhoG_[i] * (Kg_[i] * (l - lim.lengthLo[i]) * (lim.lengthHi[i] - l) * e.g[i] - 1.0);  // Eq. 10
        }
        out.segment<6>(rowEq4).noalias() = e.Jhat * e.f0hat;  // Eq. 4
        out.segment<6>(rowEq4) -= e.w0hat;
        for (int i = 0; i < 6; ++i)
        {
            out[rowEq5 + i] = rho5_ * (e.W.col(i).dot(e.Z.col(i)) - 1.0);  // Eq. 5
            int r = rowEq6 + 5 * i;
            for (int k = 0; k < 6; ++k)
                if (k != i)
                    out[r++] = rho6_ * e.BV(k, i);  // Eq. 6
            const double f0 = F_ * e.f0hat[i], v = F_ * e.V(i, i);
            out[rowEq11 + i] = rhoS_[i] * (K_[12 + i] * (f0 - v - lim.tensionLo[i]) * e.s[i] - 1.0);  // Eq. 11
            out[rowEq12 + i] = rhoT_[i] * (K_[18 + i] * (lim.tensionHi[i] - f0 - v) * e.t[i] - 1.0);  // Eq. 12
        }
    }

    void FullNavigationConstraint::jacobian(const Eigen::Ref<const Eigen::VectorXd> &x,
                                            Eigen::Ref<Eigen::MatrixXd> out) const
    {
        const unsigned int m = motion_.dimension();
        out.setZero();
        Eval e;
        if (!evaluate(x, e))
            return;
        const auto &lim = model_->limits();
        const auto &b = model_->platform();
        const unsigned int cD = m + offD, cL = m + offL, cG = m + offG, cF = m + offF0, cV = m + offV,
                           cS = m + offS, cT = m + offT;

        // P_jᵀ n = n_f + n_m × â_j
        auto Pt = [&](int j, const Vec6 &n) -> Vec3 { return n.head<3>() + Vec3(n.tail<3>()).cross(aHat_[j]); };

        // ---- derivatives with respect to the pose q (chained with dq/dy below)
        Dq_F_.setZero();
        for (int i = 0; i < 6; ++i)
        {
            Dq_F_.block<3, 3>(rowEq1 + 3 * i, 0) = -Mat3::Identity() / L_;
            for (int k = 0; k < 3; ++k)
                Dq_F_.block<3, 1>(rowEq1 + 3 * i, 3 + k) = -(e.DR[k] * b[i]) / L_;
        }
        const Vec3 w3f = w3Hat_.head<3>();
        for (int k = 0; k < 6; ++k)
            Dq_F_.block<3, 1>(rowEq4 + 3, k) = -e.dchat[k].cross(w3f);
        // load shape through ĉ: r = Ê3⁻¹ T̂ᵀ n for n = Ê Ĵ_k (columns of N) and n = Ê w_i (columns of Z)
        Mat36 rN, rZ;
        for (int j = 0; j < 6; ++j)
        {
            rN.col(j) = (E3invHat_ * transposeT(e.chat, e.N.col(j))).head<3>();
            rZ.col(j) = (E3invHat_ * transposeT(e.chat, e.Z.col(j))).head<3>();
        }
        for (int i = 0; i < 6; ++i)
        {
            const Vec3 Zm = e.Z.col(i).tail<3>();
            const Vec3 g5 = (2.0 * kappa_ * rho5_) * Zm.cross(Vec3(rZ.col(i)));  // ∂ Eq. 5 / ∂ĉ
            int r = rowEq6 + 5 * i;
            for (int k = 0; k < 6; ++k)
            {
                Dq_F_(rowEq5 + i, k) = g5.dot(e.dchat[k]);
                if (k == i)
                    continue;
                const Vec3 Nm = e.N.col(k).tail<3>();
                const Vec3 g6 = (kappa_ * rho6_) * (Nm.cross(Vec3(rZ.col(i))) + Zm.cross(Vec3(rN.col(k))));
                for (int kk = 0; kk < 6; ++kk)
                    Dq_F_(r, kk) = g6.dot(e.dchat[kk]);
                ++r;
            }
        }
        motion_.jacobian(x.head(m), Dy_q_);
        for (unsigned int c = 0; c < m; ++c)
            for (unsigned int row = 0; row < numAuxiliary; ++row)
            {
                double sum = 0;
                for (int k = 0; k < 6; ++k)
                    sum += Dq_F_(row, k) * Dy_q_(k, c);
                out(row, c) = sum;
            }

        // ---- auxiliary variables
        for (int i = 0; i < 6; ++i)
        {
            // Eq. 1, 2
            out.block<3, 3>(rowEq1 + 3 * i, cD + 3 * i).setIdentity();
            out(rowEq2 + i, cL + i) = 2.0 * e.lhat[i];
            out.block<1, 3>(rowEq2 + i, cD + 3 * i) = -2.0 * e.dhat.col(i).transpose();
            // Eq. 10
            const double l = L_ * e.lhat[i];
            out(rowEq10 + i, cG + i) = rhoG_[i] * Kg_[i] * (l - lim.lengthLo[i]) * (lim.lengthHi[i] - l);
            out(rowEq10 + i, cL + i) = rhoG_[i] * Kg_[i] * e.g[i] * L_ * (lim.lengthHi[i] + lim.lengthLo[i] - 2.0 * l);
            // Eq. 4 through Ĵ_i
            const double fl = e.f0hat[i] / e.lhat[i];
            out.block<3, 3>(rowEq4, cD + 3 * i) = fl * Mat3::Identity();
            out.block<3, 3>(rowEq4 + 3, cD + 3 * i) = fl * model::skew(aHat_[i]);
            out.block<6, 1>(rowEq4, cL + i) = -fl * e.Jhat.col(i);
        }
        out.block<6, 6>(rowEq4, cF) = e.Jhat;

        for (int i = 0; i < 6; ++i)
        {
            const Vec6 Zi = e.Z.col(i);
            // Eq. 5: ρ5 (w_iᵀ Ê w_i − 1), w_i = Ĵ v̂_i
            for (int j = 0; j < 6; ++j)
            {
                const double c = 2.0 * rho5_ * e.V(j, i) / e.lhat[j];
                out.block<1, 3>(rowEq5 + i, cD + 3 * j) = c * Pt(j, Zi).transpose();
                out(rowEq5 + i, cL + j) = -c * e.BV(j, i);
            }
            out.block<1, 6>(rowEq5 + i, cV + 6 * i) = (2.0 * rho5_) * e.BV.col(i).transpose();
            // Eq. 6: ρ6 Ĵ_kᵀ Ê Ĵ v̂_i, k ≠ i
            int r = rowEq6 + 5 * i;
            for (int k = 0; k < 6; ++k)
            {
                if (k == i)
                    continue;
                const Vec6 Nk = e.N.col(k);
                for (int j = 0; j < 6; ++j)
                {
                    const double c = rho6_ / e.lhat[j];
                    Vec3 dd = e.V(j, i) * Pt(j, Nk);
                    double dl = e.V(j, i) * e.Bhat(k, j);
                    if (j == k)
                    {
                        dd += Pt(k, Zi);
                        dl += e.BV(k, i);
                    }
                    out.block<1, 3>(r, cD + 3 * j) = c * dd.transpose();
                    out(r, cL + j) = -c * dl;
                }
                out.block<1, 6>(r, cV + 6 * i) = rho6_ * e.Bhat.row(k);
                ++r;
            }
            // Eq. 11, 12
            const double f0 = F_ * e.f0hat[i], v = F_ * e.V(i, i);
            const double Ks = rhoS_[i] * K_[12 + i], Kt = rhoT_[i] * K_[18 + i];
            out(rowEq11 + i, cS + i) = Ks * (f0 - v - lim.tensionLo[i]);
            out(rowEq11 + i, cF + i) = Ks * F_ * e.s[i];
            out(rowEq11 + i, cV + 6 * i + i) = -Ks * F_ * e.s[i];
            out(rowEq12 + i, cT + i) = Kt * (lim.tensionHi[i] - f0 - v);
            out(rowEq12 + i, cF + i) = -Kt * F_ * e.t[i];
            out(rowEq12 + i, cV + 6 * i + i) = -Kt * F_ * e.t[i];
        }
    }

    void FullNavigationConstraint::lift(const Eigen::Ref<const Eigen::VectorXd> &y, Eigen::Ref<Eigen::VectorXd> x) const
    {
        const unsigned int m = motion_.dimension();
        const Pose q = motion_.pose(y);
        model::HexapodData data;
        model::computeFeasibility(*model_, q, data);
        if (!data.feasible)
            throw InputError("cannot lift the pose onto the navigation manifold: " + liftFailure(q));
        const auto &lim = model_->limits();

        x.setZero();
        x.head(m) = y;
        // the kinematics of computeFeasibility, scaled: lengths by L, J's moment rows by L
        Mat6 Jhat = data.J;
        Jhat.bottomRows<3>() /= L_;
        for (int i = 0; i < 6; ++i)
        {
            x.segment<3>(m + offD + 3 * i) = data.d.col(i) / L_;
            x[m + offL + i] = data.l[i] / L_;
        }
        const Vec3 chat = data.c / L_;
        const Vec6 w0hat = model::wrenchToBase(w3Hat_, chat) + wcHat_;
        const Vec6 f0hat = Jhat.partialPivLu().solve(w0hat);
        Mat6 Ehat;
        scaledShape(chat, Ehat);
        Mat6 Bhat = Jhat.transpose() * Ehat * Jhat;
        Bhat = 0.5 * (Bhat + Bhat.transpose()).eval();
        const Mat6 Binv = Bhat.llt().solve(Mat6::Identity());
        x.segment<6>(m + offF0) = f0hat;

        // barriers: reciprocals of the scaled margins, computed from the lifted values (so F = 0 to rounding)
        std::string bad;
        for (int i = 0; i < 6; ++i)
        {
            const double vii = std::sqrt(Binv(i, i));
            x.segment<6>(m + offV + 6 * i) = Binv.col(i) / vii;
            const double l = L_ * x[m + offL + i];
            const double prod = (l - lim.lengthLo[i]) * (lim.lengthHi[i] - l);
            const double f0 = F_ * f0hat[i], v = F_ * vii;
            const double mlo = f0 - v - lim.tensionLo[i], mhi = lim.tensionHi[i] - f0 - v;
            if (!(l > lim.lengthLo[i] && l < lim.lengthHi[i] && mlo > 0 && mhi > 0 && std::isfinite(v)))
                bad += (bad.empty() ? "" : ", ") + std::string("cable ") + std::to_string(i + 1);
            x[m + offG + i] = 1.0 / (Kg_[i] * prod);
            x[m + offS + i] = 1.0 / (K_[12 + i] * mlo);
            x[m + offT + i] = 1.0 / (K_[18 + i] * mhi);
        }
        if (!bad.empty())
            throw InputError("cannot lift the pose onto the navigation manifold: a margin of " + bad +
                             " is not positive in the full formulation's evaluation (numerically on the border of "
                             "the wrench-feasible set: minimum margin " + std::to_string(data.minMargin) + ", " +
                             model::marginName(data.argMinMargin) + ")");
    }

    bool FullNavigationConstraint::inPositiveBranch(const Eigen::Ref<const Eigen::VectorXd> &x) const
    {
        const unsigned int m = motion_.dimension();
        for (int i = 0; i < 6; ++i)
            if (!(x[m + offL + i] > 0 && x[m + offG + i] > 0 && x[m + offS + i] > 0 && x[m + offT + i] > 0 &&
                  x[m + offV + 6 * i + i] > 0))
                return false;
        return true;
    }

    void FullNavigationConstraint::barrierBounds(Eigen::VectorXd &lo, Eigen::VectorXd &hi) const
    {
        const unsigned int m = motion_.dimension();
        const auto &lim = model_->limits();
        const double dmax = lim.lengthHi.maxCoeff() / L_;
        lo.segment<18>(m + offD).setConstant(-dmax);
        hi.segment<18>(m + offD).setConstant(dmax);
        lo.segment<6>(m + offL) = lim.lengthLo / L_;
        hi.segment<6>(m + offL) = lim.lengthHi / L_;
        const double fmax = 4.0 * std::max(lim.tensionHi.cwiseAbs().maxCoeff(), lim.tensionLo.cwiseAbs().maxCoeff()) / F_;
        lo.segment<6>(m + offF0).setConstant(-fmax);
        hi.segment<6>(m + offF0).setConstant(fmax);
        lo.segment<36>(m + offV).setConstant(-fmax);
        hi.segment<36>(m + offV).setConstant(fmax);
        for (unsigned int off : {offG, offS, offT})
        {
            lo.segment<6>(m + off).setZero();
            hi.segment<6>(m + off).setOnes();
        }
    }

    Eigen::VectorXd FullNavigationConstraint::variableUnits() const
    {
        const unsigned int m = motion_.dimension();
        Eigen::VectorXd s(m + numAuxiliary);
        for (unsigned int k = 0; k < m; ++k)
        {
            const std::string &n = motion_.names()[k];
            s[k] = (n.size() > 2 && n.compare(n.size() - 2, 2, "/L") == 0) ? motion_.positionScale() : 1.0;
        }
        s.segment<24>(m + offD).setConstant(L_);
        s.segment<6>(m + offG) = Kg_;
        s.segment<42>(m + offF0).setConstant(F_);
        s.segment<6>(m + offS) = K_.segment<6>(12);
        s.segment<6>(m + offT) = K_.segment<6>(18);
        return s;
    }

    Eigen::VectorXd FullNavigationConstraint::equationWeights() const
    {
        Eigen::VectorXd w(numAuxiliary);
        w.segment<18>(rowEq1).setConstant(1 / L_);
        w.segment<6>(rowEq2).setConstant(1 / (L_ * L_));
        w.segment<6>(rowEq10) = rhoG_;
        w.segment<3>(rowEq4).setConstant(1 / F_);
        w.segment<3>(rowEq4 + 3).setConstant(1 / (F_ * L_));
        w.segment<6>(rowEq5).setConstant(rho5_);
        w.segment<30>(rowEq6).setConstant(rho6_ * F_);
        w.segment<6>(rowEq11) = rhoS_;
        w.segment<6>(rowEq12) = rhoT_;
        return w;
    }

    Vec6 FullNavigationConstraint::tensions(const Eigen::Ref<const Eigen::VectorXd> &x) const
    {
        return F_ * x.segment<6>(motion_.dimension() + offF0);
    }

    Vec6 FullNavigationConstraint::halfWidths(const Eigen::Ref<const Eigen::VectorXd> &x) const
    {
        Vec6 v;
        for (int i = 0; i < 6; ++i)
            v[i] = F_ * x[motion_.dimension() + offV + 7 * i];
        return v;
    }
}  // namespace cablenav::manifold
