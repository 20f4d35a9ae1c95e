#pragma once

#include <limits>
#include <memory>
#include <string>

#include <ompl/base/Constraint.h>

#include "cablenav/manifold/MotionMap.h"
#include "cablenav/model/Feasibility.h"
#include "cablenav/model/HexapodModel.h"

namespace cablenav::manifold
{
    namespace magic
    {
        /// default tension clearance as a fraction of the smallest tension range (f_hi - f_lo)
        constexpr double defaultTensionClearanceFraction = 0.002;
        /// default length clearance as a fraction of the smallest length range (l_hi - l_lo)
        constexpr double defaultLengthClearanceFraction = 0.002;
        /// default position scale as a fraction of the model's characteristic length (length unit per ambient unit)
        constexpr double defaultPositionScaleFraction = 0.5;
        /// projection tolerance of the (dimensionless, scaled) equations
        constexpr double projectionTolerance = 1e-8;
        /// Newton iterations of a projection
        constexpr unsigned int projectionMaxIterations = 50;
    }  // namespace magic

    /// \brief Clearances kept by the barrier variables (navigation-manifold.md §5). Each barrier variable is
    /// scaled as K·m·b = 1 with K = 1 / clearance, so that b lies in (0, 1] exactly when the margin m is at
    /// least the clearance: the ambient bound b <= 1 is the clearance. Far from the border of 𝒞, b is small and
    /// changes slowly; it grows to 1 at the clearance, which is where charts must shrink.
    struct Clearance
    {
        double tension = 0;  ///< N
        double length = 0;   ///< length unit of the model

        /// \brief The defaults: fractions magic::default*ClearanceFraction of the smallest ranges.
        static Clearance defaults(const model::HexapodModel &model);
    };

    /// \brief Base of the navigation constraints: the wrench-feasible C-space as F(x) = 0, with x starting with
    /// the motion coordinates y (MotionMap) followed by the formulation's auxiliary variables. Equations are
    /// dimensionless (scaled internally); the user's units stay at the boundary (poses, margins).
    class NavigationConstraint : public ompl::base::Constraint
    {
    public:
        NavigationConstraint(std::shared_ptr<const model::HexapodModel> model, MotionMap motion, Clearance clearance,
                             unsigned int ambientDim, unsigned int coDim);

        /// \brief "reduced" or "full".
        virtual std::string formulation() const = 0;

        const model::HexapodModel &model() const
        {
            return *model_;
        }
        const std::shared_ptr<const model::HexapodModel> &modelPtr() const
        {
            return model_;
        }
        const MotionMap &motion() const
        {
            return motion_;
        }
        const Clearance &clearance() const
        {
            return clearance_;
        }

        /// \brief Pose of a state: q(y) with y the first motion().dimension() coordinates (angles not wrapped).
        Pose pose(const Eigen::Ref<const Eigen::VectorXd> &x) const;

        /// \brief Lift a wrench-feasible pose (satisfying the motion constraint) onto M⁺, with the motion
        /// coordinates y given (so that the caller picks the 2π copy). Throws InputError naming the violated
        /// margins (or the clearance) when q is not feasible.
        virtual void lift(const Eigen::Ref<const Eigen::VectorXd> &y, Eigen::Ref<Eigen::VectorXd> x) const = 0;

        /// \brief Lift a pose: y = motion().coordinates(q).
        Eigen::VectorXd liftPose(const Pose &q) const;

        /// \brief Projection onto M⁺ in closed form: keep the motion coordinates y and lift them (every auxiliary
        /// variable is a function of the pose on M⁺). Exact, and a hundred times cheaper than OMPL's generic Newton
        /// projection (measured in benchmarks/bench_constraint). Fails (returns false) when the pose of y is not
        /// wrench-feasible: there is no point of M⁺ with that pose.
        bool project(Eigen::Ref<Eigen::VectorXd> x) const override;
        using ompl::base::Constraint::project;

        /// \brief Signs of the positive branch M⁺ (barrier variables and v_ii positive).
        virtual bool inPositiveBranch(const Eigen::Ref<const Eigen::VectorXd> &x) const = 0;

        /// \brief Ambient bounds of x: motion coordinates (MotionMap::bounds) and barrier variables (0, 1].
        void ambientBounds(double positionBound, Eigen::VectorXd &lo, Eigen::VectorXd &hi) const;

        /// \brief A state is valid iff it is on M (isSatisfied), in M⁺, within the ambient bounds (θ ∈ [0, π],
        /// barriers ≤ 1: the clearances), and its pose is wrench-feasible by the closed form (the oracle).
        bool isValidState(const Eigen::Ref<const Eigen::VectorXd> &x, double positionBound) const;

        /// \brief Reason a pose cannot be lifted, or "" when it can: names the violated margins.
        std::string liftFailure(const Pose &q) const;

        /// \brief Barrier scale K_k = 1 / clearance of margin k (N⁻¹ or per length unit).
        const Margins &barrierScale() const
        {
            return K_;
        }

    protected:
        /// \brief Fill the bounds of the auxiliary variables (the motion coordinates are already set).
        virtual void barrierBounds(Eigen::VectorXd &lo, Eigen::VectorXd &hi) const = 0;

        std::shared_ptr<const model::HexapodModel> model_;
        MotionMap motion_;
        Clearance clearance_;
        Margins K_;  ///< barrier scale per margin, 1 / clearance
    };

    /// \brief The reduced formulation: x = (y, b_1..b_24), one barrier variable per margin of §3, equations
    /// K_k · m_k(q(y)) · b_k − 1 = 0 with the closed-form margins (f0, v_ii substituted). 24 equations,
    /// dim(y) + 24 variables, manifold dimension dim(y).
    class ReducedNavigationConstraint : public NavigationConstraint
    {
    public:
        ReducedNavigationConstraint(std::shared_ptr<const model::HexapodModel> model, MotionMap motion,
                                    Clearance clearance);

        std::string formulation() const override
        {
            return "reduced";
        }
        void function(const Eigen::Ref<const Eigen::VectorXd> &x, Eigen::Ref<Eigen::VectorXd> out) const override;
        void jacobian(const Eigen::Ref<const Eigen::VectorXd> &x, Eigen::Ref<Eigen::MatrixXd> out) const override;
        void lift(const Eigen::Ref<const Eigen::VectorXd> &y, Eigen::Ref<Eigen::VectorXd> x) const override;
        bool inPositiveBranch(const Eigen::Ref<const Eigen::VectorXd> &x) const override;

    protected:
        void barrierBounds(Eigen::VectorXd &lo, Eigen::VectorXd &hi) const override;

    private:
        /// data_ at pose q, with its derivatives if asked: computed again only for another pose (ψ's Newton and the
        /// tangent basis evaluate F and J at the same point one after the other)
        const model::HexapodData &feasibilityAt(const Pose &q, bool derivatives) const;

        // scratch (a constraint is used by one planner thread at a time, as in OMPL)
        mutable model::HexapodData data_;
        mutable Pose dataPose_ = Pose::Constant(std::numeric_limits<double>::quiet_NaN());
        mutable bool dataDerivatives_ = false;
        mutable Eigen::Matrix<double, 6, Eigen::Dynamic> Dy_q_;
        mutable Margins rate_;
    };

    /// \brief Build the formulation by name ("reduced" or "full"; "" gives the default, reduced).
    std::shared_ptr<NavigationConstraint> makeNavigationConstraint(const std::string &formulation,
                                                                  std::shared_ptr<const model::HexapodModel> model,
                                                                  MotionMap motion, Clearance clearance);
}  // namespace cablenav::manifold
