#include "cablenav/model/ArbKinematics.h"

namespace cablenav::model
{
    namespace
    {
        /// Rz(angle) into M, exactly as Pose.cpp's rotZ
        void rotZ(arb_mat_t M, const arb_t angle, arb_t s, arb_t c, long prec)
        {
            arb_sin_cos(s, c, angle, prec);
            arb_mat_zero(M);
            arb_set(arb_mat_entry(M, 0, 0), c);
            arb_neg(arb_mat_entry(M, 0, 1), s);
            arb_set(arb_mat_entry(M, 1, 0), s);
            arb_set(arb_mat_entry(M, 1, 1), c);
            arb_one(arb_mat_entry(M, 2, 2));
        }
        /// Ry(angle) into M, exactly as Pose.cpp's rotY
        void rotY(arb_mat_t M, const arb_t angle, arb_t s, arb_t c, long prec)
        {
            arb_sin_cos(s, c, angle, prec);
            arb_mat_zero(M);
            arb_set(arb_mat_entry(M, 0, 0), c);
            arb_set(arb_mat_entry(M, 0, 2), s);
            arb_one(arb_mat_entry(M, 1, 1));
            arb_neg(arb_mat_entry(M, 2, 0), s);
            arb_set(arb_mat_entry(M, 2, 2), c);
        }
    }  // namespace

    ArbKinematics::ArbKinematics(const HexapodModel &model, long precision) : model_(model), prec_(precision)
    {
        arb_mat_init(a_, 3, 6);
        arb_mat_init(b_, 3, 6);
        arb_mat_init(R_, 3, 3);
        arb_mat_init(d_, 3, 6);
        arb_mat_init(u_, 3, 6);
        arb_mat_init(J_, 6, 6);
        arb_mat_init(Z1_, 3, 3);
        arb_mat_init(Y_, 3, 3);
        arb_mat_init(Z2_, 3, 3);
        arb_mat_init(T_, 3, 3);
        l_ = _arb_vec_init(6);
        q_ = _arb_vec_init(6);
        arb_init(s_);
        arb_init(c_);
        arb_init(t_);
        for (int i = 0; i < 6; ++i)
            for (int r = 0; r < 3; ++r)
            {
                arb_set_d(arb_mat_entry(a_, r, i), model.base()[i][r]);  // doubles are exact in Arb
                arb_set_d(arb_mat_entry(b_, r, i), model.platform()[i][r]);
            }
    }

    ArbKinematics::~ArbKinematics()
    {
        arb_mat_clear(a_);
        arb_mat_clear(b_);
        arb_mat_clear(R_);
        arb_mat_clear(d_);
        arb_mat_clear(u_);
        arb_mat_clear(J_);
        arb_mat_clear(Z1_);
        arb_mat_clear(Y_);
        arb_mat_clear(Z2_);
        arb_mat_clear(T_);
        _arb_vec_clear(l_, 6);
        _arb_vec_clear(q_, 6);
        arb_clear(s_);
        arb_clear(c_);
        arb_clear(t_);
    }

    void ArbKinematics::compute(const Pose &q)
    {
        for (int j = 0; j < 6; ++j)
            arb_set_d(q_ + j, q[j]);
        compute(q_);
    }

    void ArbKinematics::compute(arb_srcptr pose)
    {
        const long prec = prec_;
        // R = Rz(phi) Ry(theta) Rz(third), third = sigma - phi (tilt-torsion) or sigma (ZYZ), as Pose.cpp
        arb_t third;
        arb_init(third);
        if (model_.orientation() == Orientation::TiltTorsion)
            arb_sub(third, pose + 5, pose + 3, prec);
        else
            arb_set(third, pose + 5);
        rotZ(Z1_, pose + 3, s_, c_, prec);
        rotY(Y_, pose + 4, s_, c_, prec);
        rotZ(Z2_, third, s_, c_, prec);
        arb_clear(third);
        arb_mat_mul(T_, Y_, Z2_, prec);
        arb_mat_mul(R_, Z1_, T_, prec);

        // d_i = p + R b_i - a_i (Eq. 1)
        arb_mat_mul(d_, R_, b_, prec);
        for (int i = 0; i < 6; ++i)
            for (int r = 0; r < 3; ++r)
            {
                arb_ptr e = arb_mat_entry(d_, r, i);
                arb_add(e, e, pose + r, prec);
                arb_sub(e, e, arb_mat_entry(a_, r, i), prec);
            }

        for (int i = 0; i < 6; ++i)
        {
            // l_i = sqrt(d_i · d_i) (Eq. 2); arb_sqrt of a ball reaching below 0 is indeterminate (non-finite)
            arb_zero(t_);
            for (int r = 0; r < 3; ++r)
                arb_addmul(t_, arb_mat_entry(d_, r, i), arb_mat_entry(d_, r, i), prec);
            arb_sqrt(l_ + i, t_, prec);
            for (int r = 0; r < 3; ++r)
            {
                arb_div(arb_mat_entry(u_, r, i), arb_mat_entry(d_, r, i), l_ + i, prec);
                arb_set(arb_mat_entry(J_, r, i), arb_mat_entry(u_, r, i));
            }
            // a_i x u_i
            const arb_srcptr ax = arb_mat_entry(a_, 0, i), ay = arb_mat_entry(a_, 1, i), az = arb_mat_entry(a_, 2, i);
            const arb_srcptr ux = arb_mat_entry(u_, 0, i), uy = arb_mat_entry(u_, 1, i), uz = arb_mat_entry(u_, 2, i);
            arb_mul(arb_mat_entry(J_, 3, i), ay, uz, prec);
            arb_submul(arb_mat_entry(J_, 3, i), az, uy, prec);
            arb_mul(arb_mat_entry(J_, 4, i), az, ux, prec);
            arb_submul(arb_mat_entry(J_, 4, i), ax, uz, prec);
            arb_mul(arb_mat_entry(J_, 5, i), ax, uy, prec);
            arb_submul(arb_mat_entry(J_, 5, i), ay, ux, prec);
        }
    }

    void ArbKinematics::determinant(arb_t det) const
    {
        arb_mat_det(det, J_, prec_);
    }
}  // namespace cablenav::model
