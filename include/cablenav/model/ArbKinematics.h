#pragma once

#include <arb.h>
#include <arb_mat.h>

#include "cablenav/model/HexapodModel.h"
#include "cablenav/model/Types.h"

namespace cablenav::model
{
    namespace magic
    {
        /// \brief Default working precision of the ball arithmetic, bits (a double has 53).
        constexpr long arbPrecision = 128;
    }  // namespace magic

    /// \brief Rigorous enclosures, in Arb ball arithmetic (every operation rounded outwards, sin/cos and sqrt
    /// included), of the kinematics exactly as computeKinematics builds them (navigation-manifold.md §1):
    /// R(phi, theta, sigma) in the model's orientation convention, the cable vectors d_i = p + R b_i - a_i, the
    /// lengths l_i = sqrt(d_i · d_i), the unit vectors u_i = d_i / l_i and the screw Jacobian
    /// J = [u_i ; a_i x u_i] (6 x 6, columns per cable, user units: the moment rows in length units).
    ///
    /// The input is six balls (x, y, z, phi, theta, sigma): a pose given in doubles is exact (radius 0), a wider
    /// ball encloses a set of poses, e.g. a piece of a segment, and every output ball then contains the value at
    /// every pose of that set. A ball that cannot be bounded (a length whose square contains 0) comes out
    /// non-finite, never wrong. The anchors are taken exactly from the model. Scratch is reused between calls;
    /// an object is not thread-safe (use one per thread).
    class ArbKinematics
    {
    public:
        /// \param precision  working precision in bits (magic::arbPrecision by default)
        explicit ArbKinematics(const HexapodModel &model, long precision = magic::arbPrecision);
        ~ArbKinematics();
        ArbKinematics(const ArbKinematics &) = delete;
        ArbKinematics &operator=(const ArbKinematics &) = delete;

        /// \brief Enclose everything for the balls pose[0..5] = x, y, z (length unit), phi, theta, sigma (rad).
        void compute(arb_srcptr pose);
        /// \brief Enclose everything at the pose q, taken exactly.
        void compute(const Pose &q);

        /// \brief base_R_platform (3 x 3).
        const arb_mat_struct *rotation() const
        {
            return R_;
        }
        /// \brief Cable vectors d_i, columns (3 x 6, length unit).
        const arb_mat_struct *cableVectors() const
        {
            return d_;
        }
        /// \brief Cable lengths l_i (6 balls, length unit).
        arb_srcptr lengths() const
        {
            return l_;
        }
        /// \brief Unit cable vectors u_i, columns (3 x 6).
        const arb_mat_struct *unitVectors() const
        {
            return u_;
        }
        /// \brief Screw Jacobian J (6 x 6): rows 0-2 u_i, rows 3-5 a_i x u_i (length unit).
        const arb_mat_struct *jacobian() const
        {
            return J_;
        }
        /// \brief Enclosure of det J (length unit cubed) at the last computed pose(s).
        void determinant(arb_t det) const;

        long precision() const
        {
            return prec_;
        }
        void setPrecision(long bits)
        {
            prec_ = bits;
        }
        const HexapodModel &model() const
        {
            return model_;
        }

    private:
        const HexapodModel &model_;
        long prec_;
        arb_mat_t a_, b_;      // anchors, columns (3 x 6), exact
        arb_mat_t R_, d_, u_, J_;
        arb_mat_t Z1_, Y_, Z2_, T_;  // elementary rotations and a product
        arb_ptr l_;
        arb_ptr q_;  // the pose of compute(const Pose &)
        arb_t s_, c_, t_;
    };
}  // namespace cablenav::model
