#pragma once

#include <array>

#include <Eigen/Core>

#include "cablenav/manifold/NavigationConstraint.h"

namespace cablenav::manifold
{
    /// \brief The paper's full system (navigation-manifold.md §4): x = (y, d_i (18), l_i (6), g_i (6), f0 (6),
    /// v_i ∈ R⁶ (36), s_i (6), t_i (6)), 84 equations, dim(y) + 84 variables, manifold dimension dim(y).
    ///
    /// Layout of x (m = motion().dimension()):
    ///
    ///     [0, m)        y                   motion coordinates (MotionMap), q = q(y)
    ///     [m, m+18)     d̂_i = d_i / L       cable vectors, cable i at m + 3i
    ///     [m+18, m+24)  l̂_i = l_i / L       cable lengths
    ///     [m+24, m+30)  g_i                 length barriers (Eq. 10), in (0, 1] above the clearance
    ///     [m+30, m+36)  f̂0 = f0 / F         centre tensions
    ///     [m+36, m+72)  v̂_i = v_i / F       extreme tension offsets, v_i at m + 36 + 6i; v̂_i,i = half-width / F
    ///     [m+72, m+78)  s_i                 lower-tension barriers (Eq. 11), in (0, 1] above the clearance
    ///     [m+78, m+84)  t_i                 upper-tension barriers (Eq. 12), in (0, 1] above the clearance
    ///
    /// Scaling (navigation-manifold.md §5; all equations dimensionless, user units only at the boundary):
    /// - L = model.characteristicLength() (length scale), F = max_i max(|f_lo,i|, |f_hi,i|) (tension scale),
    ///   D = diag(1, 1, 1, L, L, L) (wrench scale: moments divided by L).
    /// - Ĵ = D⁻¹ J = [u_i ; (a_i / L) × u_i], u_i = d̂_i / l̂_i. Ê(q) = F² D E(q) D, so B̂ = Ĵᵀ Ê Ĵ = F² B and
    ///   v̂ᵀ B̂ v̂ = vᵀ B v. ŵ̂0 = D⁻¹ ŵ0(q) / F. ĉ = c / L.
    /// - Barrier variables: K_g,i = 1 / (clearance.length · (l_hi,i − l_lo,i)), so g_i ≤ 1 ⇔ (l − l_lo)(l_hi − l) ≥
    ///   clearance.length · (l_hi − l_lo), i.e. about: the smaller length margin ≥ clearance.length;
    ///   K_s = K_t = 1 / clearance.tension (barrierScale()), so s_i, t_i ≤ 1 ⇔ tension margin ≥ clearance.tension.
    /// - Row weights. Barrier rows: ρ_g = 1 / sqrt(K_g (l_hi − l_lo) L) = sqrt(clearance.length / L),
    ///   ρ_s = ρ_t = 1 / sqrt(K_s F): the row's two entries, ρ/b and ρ K u b (u = L or F, the unit of the margin's
    ///   variable), then have the product 1 and both stay below sqrt(K u) (instead of K u) on b ∈ (0, 1].
    ///   Eqs. 5 and 6, from Ŝ0 = D⁻¹ Einv(c = 0) D⁻¹ / F² (the scaled inverse load shape, Minkowski bound of
    ///   Eq. 23 with a contact) with extreme eigenvalues λ_lo, λ_hi: ρ5 = sqrt(λ_hi) / 2 (about the scaled tension
    ///   half-width, so that ∂Eq5/∂v̂_i,i = 2 ρ5 / v̂_i,i is O(1)), ρ6 = sqrt(λ_lo · λ_hi) (puts the spread of
    ///   ρ6 B̂, which is intrinsic, symmetrically around 1).
    ///
    /// Equations (rows, in this order):
    ///
    ///     [0, 18)   d̂_i − (p + R b_i − a_i) / L                                    Eq. 1
    ///     [18, 24)  l̂_i² − d̂_i · d̂_i                                              Eq. 2
    ///     [24, 30)  ρ_g (K_g,i (l_i − l_lo,i)(l_hi,i − l_i) g_i − 1)                 Eq. 10
    ///     [30, 36)  Ĵ f̂0 − ŵ̂0(q)                                                   Eq. 4
    ///     [36, 42)  ρ5 (v̂_iᵀ B̂ v̂_i − 1)                                            Eq. 5
    ///     [42, 72)  ρ6 (B̂ v̂_i)_k, k ≠ i ascending, 5 rows per cable at 42 + 5i      Eq. 6
    ///     [72, 78)  ρ_s (K_s (f0_i − v_i,i − f_lo,i) s_i − 1)                        Eq. 11
    ///     [78, 84)  ρ_t (K_t (f_hi,i − f0_i − v_i,i) t_i − 1)                        Eq. 12
    ///
    /// Conditioning. The v_i columns of the Jacobian carry B̂ (Eq. 6), so cond(B) = cond(Jᵀ E J) — a property of
    /// the robot and load at the pose that no diagonal scaling changes — is a floor; with the scaling above the
    /// Jacobian reaches it (within 0.1 % on Robot 1). Robot 1 (tests/cpp/test_full_constraint.cpp, 100 random
    /// feasible states): free motion median 1.6e5, 90 % 4.1e5, max 2.2e6; (φ, θ) slice median 5.2e4, max 1.0e6.
    /// The raw system (mm, N·mm, plain reciprocal barriers): median 7e11 (free), 2.6e12 (slice).
    /// function() and jacobian() do not allocate.
    class FullNavigationConstraint : public NavigationConstraint
    {
    public:
        /// number of auxiliary variables and of equations
        static constexpr unsigned int numAuxiliary = 84;
        // offsets of the blocks of auxiliary variables (add motion().dimension()) and of the equation rows
        static constexpr unsigned int offD = 0, offL = 18, offG = 24, offF0 = 30, offV = 36, offS = 72, offT = 78;
        static constexpr unsigned int rowEq1 = 0, rowEq2 = 18, rowEq10 = 24, rowEq4 = 30, rowEq5 = 36,
                                      rowEq6 = 42, rowEq11 = 72, rowEq12 = 78;

        FullNavigationConstraint(std::shared_ptr<const model::HexapodModel> model, MotionMap motion,
                                 Clearance clearance);
        std::string formulation() const override
        {
            return "full";
        }
        void function(const Eigen::Ref<const Eigen::VectorXd> &x, Eigen::Ref<Eigen::VectorXd> out) const override;
        void jacobian(const Eigen::Ref<const Eigen::VectorXd> &x, Eigen::Ref<Eigen::MatrixXd> out) const override;
        void lift(const Eigen::Ref<const Eigen::VectorXd> &y, Eigen::Ref<Eigen::VectorXd> x) const override;
        bool inPositiveBranch(const Eigen::Ref<const Eigen::VectorXd> &x) const override;

        /// \brief L, the length unit of d̂ and l̂ (model units per ambient unit).
        double lengthScale() const
        {
            return L_;
        }
        /// \brief F, the tension unit of f̂0 and v̂ (N per ambient unit).
        double tensionScale() const
        {
            return F_;
        }
        /// \brief ρ5 and ρ6, the row weights of Eqs. 5 and 6 (see the class comment).
        double eq5Weight() const
        {
            return rho5_;
        }
        double eq6Weight() const
        {
            return rho6_;
        }

        /// \brief For diagnostics: the raw (paper's, user units, plain reciprocal barriers) value of one ambient
        /// unit of each coordinate, so that x_raw = variableUnits() ⊙ x. Motion coordinates: positionScale for
        /// the position coordinates of a free motion or a slice, 1 otherwise (the sphere's y are already raw).
        Eigen::VectorXd variableUnits() const;
        /// \brief For diagnostics: the weight of each raw equation row, F(x) = equationWeights() ⊙ F_raw(x_raw);
        /// so J_raw = diag(1 / equationWeights()) · J · diag(1 / variableUnits()).
        Eigen::VectorXd equationWeights() const;

        /// \brief f0 (N) of a state, unscaled.
        Vec6 tensions(const Eigen::Ref<const Eigen::VectorXd> &x) const;
        /// \brief v_i,i (N) of a state, unscaled: the tension half-widths.
        Vec6 halfWidths(const Eigen::Ref<const Eigen::VectorXd> &x) const;

    protected:
        void barrierBounds(Eigen::VectorXd &lo, Eigen::VectorXd &hi) const override;

    private:
        struct Eval;  ///< everything function() and jacobian() share (fixed-size, on the stack)
        /// \brief Fill e from x; false when x is degenerate (a cable length l̂_i ≤ 0 or non-finite values).
        bool evaluate(const Eigen::Ref<const Eigen::VectorXd> &x, Eval &e) const;
        /// Ê(ĉ) = F² D E(c) D (scaled load shape in F1, Eq. 21 / Eq. 23), ĉ = c / L
        void scaledShape(const Vec3 &chat, Mat6 &Ehat) const;

        double L_ = 1;     ///< length scale
        double F_ = 1;     ///< tension scale
        double rho5_ = 1;  ///< row weight of Eq. 5
        double rho6_ = 1;  ///< row weight of Eq. 6
        Vec6 rhoG_, rhoS_, rhoT_;  ///< row weights of Eqs. 10, 11, 12
        Vec6 Kg_;          ///< length-barrier scale per cable, 1 / (clearance.length (l_hi - l_lo))
        std::array<Vec3, 6> aHat_;  ///< a_i / L
        double kappa_ = 1;          ///< 1 without contact, 2 with (Einv = 2 (E_w⁻¹ + E_c⁻¹))
        Mat6 E3Hat_;                ///< F² D E3 D (load shape in F3, scaled)
        Mat6 E3invHat_;             ///< D⁻¹ E3⁻¹ D⁻¹ / F²
        Mat6 EcInvHat_;             ///< D⁻¹ E_c⁻¹ D⁻¹ / F² (zero without contact)
        Vec6 w3Hat_;                ///< D⁻¹ ŵ0(F3) / F
        Vec6 wcHat_;                ///< D⁻¹ ŵc / F (zero without contact)
        Vec3 gHat_;                 ///< load point g / L (F2)

        // scratch (a constraint is used by one planner thread at a time, as in OMPL)
        mutable Eigen::Matrix<double, 6, Eigen::Dynamic> Dy_q_;
        mutable Eigen::Matrix<double, 84, 6> Dq_F_;  ///< dF/dq
    };
}  // namespace cablenav::manifold
