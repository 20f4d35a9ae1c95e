#include "cablenav/manifold/NavigationConstraint.h"

#include <cmath>
#include <sstream>

#include "cablenav/Errors.h"

namespace cablenav::manifold
{
    Clearance Clearance::defaults(const model::HexapodModel &model)
    {
        const auto &lim = model.limits();
        Clearance c;
        c.tension = magic::defaultTensionClearanceFraction * (lim.tensionHi - lim.tensionLo).minCoeff();
        c.length = magic::defaultLengthClearanceFraction * (lim.lengthHi - lim.lengthLo).minCoeff();
        return c;
    }

    NavigationConstraint::NavigationConstraint(std::shared_ptr<const model::HexapodModel> model, MotionMap motion,
                                               Clearance clearance, unsigned int ambientDim, unsigned int coDim)
      : ompl::base::Constraint(ambientDim, coDim, magic::projectionTolerance)
      , model_(std::move(model))
      , motion_(std::move(motion))
      , clearance_(clearance)
    {
        if (!(clearance.tension > 0) || !(clearance.length > 0))
            throw InputError("clearance: expected clearance.tension > 0 and clearance.length > 0");
        const auto &lim = model_->limits();
        for (int i = 0; i < 6; ++i)
        {
            if (clearance.length >= 0.5 * (lim.lengthHi[i] - lim.lengthLo[i]))
                throw InputError("clearance.length: expected less than half the length range of every cable");
            if (clearance.tension >= 0.5 * (lim.tensionHi[i] - lim.tensionLo[i]))
                throw InputError("clearance.tension: expected less than half the tension range of every cable");
        }
        K_.head<12>().setConstant(1.0 / clearance.length);
        K_.tail<12>().setConstant(1.0 / clearance.tension);
        setMaxIterations(magic::projectionMaxIterations);
    }

    Pose NavigationConstraint::pose(const Eigen::Ref<const Eigen::VectorXd> &x) const
    {
        return motion_.pose(x.head(motion_.dimension()));
    }

    Eigen::VectorXd NavigationConstraint::liftPose(const Pose &q) const
    {
        Eigen::VectorXd x(getAmbientDimension());
        lift(motion_.coordinates(q), x);
        return x;
    }

    std::string NavigationConstraint::liftFailure(const Pose &q) const
    {
        model::HexapodData d;
        model::computeFeasibility(*model_, q, d);
        std::ostringstream s;
        if (d.singular)
        {
            s << "the screw Jacobian is singular there (det J = " << d.detJ << ")";
            return s.str();
        }
        std::string sep;
        for (int k = 0; k < 24; ++k)
            if (d.margins[k] <= 0)
            {
                s << sep << model::marginName(k) << " = " << d.margins[k] << (k < 12 ? "" : " N");
                sep = ", ";
            }
        if (!sep.empty())
            return "not wrench-feasible: " + s.str();
        for (int k = 0; k < 24; ++k)
            if (K_[k] * d.margins[k] < 1.0)
            {
                s << sep << model::marginName(k) << " = " << d.margins[k] << " < clearance."
                  << (k < 12 ? "length = " : "tension = ") << 1.0 / K_[k];
                sep = ", ";
            }
        if (!sep.empty())
            return "feasible but closer to the border than the clearance: " + s.str();
        return "";
    }

    bool NavigationConstraint::project(Eigen::Ref<Eigen::VectorXd> x) const
    {
        const unsigned int m = motion_.dimension();
        if (!x.head(m).allFinite())
            return false;
        model::HexapodData d;
        model::computeFeasibility(*model_, motion_.pose(x.head(m)), d);
        if (!d.feasible)
            return false;
        const Eigen::VectorXd y = x.head(m);
        lift(y, x);
        return true;
    }

    void NavigationConstraint::ambientBounds(double positionBound, Eigen::VectorXd &lo, Eigen::VectorXd &hi) const
    {
        const unsigned int n = getAmbientDimension(), m = motion_.dimension();
        Eigen::VectorXd ylo, yhi;
        motion_.bounds(positionBound, ylo, yhi);
        lo = Eigen::VectorXd::Constant(n, -1e3);
        hi = Eigen::VectorXd::Constant(n, 1e3);
        lo.head(m) = ylo;
        hi.head(m) = yhi;
        barrierBounds(lo, hi);
    }

    bool NavigationConstraint::isValidState(const Eigen::Ref<const Eigen::VectorXd> &x, double positionBound) const
    {
        if (!x.allFinite())
            return false;
        Eigen::VectorXd lo, hi;
        ambientBounds(positionBound, lo, hi);
        for (unsigned int j = 0; j < getAmbientDimension(); ++j)
            if (x[j] < lo[j] || x[j] > hi[j])
                return false;
        if (!inPositiveBranch(x) || !isSatisfied(x))
            return false;
        model::HexapodData d;
        model::computeFeasibility(*model_, pose(x), d);
        return d.feasible;
    }

    // ---------------------------------------------------------------------------------------------------------

    ReducedNavigationConstraint::ReducedNavigationConstraint(std::shared_ptr<const model::HexapodModel> model,
                                                             MotionMap motion, Clearance clearance)
      : NavigationConstraint(std::move(model), motion, clearance, motion.dimension() + 24, 24)
      , Dy_q_(6, motion.dimension())
    {
    }

    void ReducedNavigationConstraint::barrierBounds(Eigen::VectorXd &lo, Eigen::VectorXd &hi) const
    {
        const unsigned int m = motion_.dimension();
        lo.segment(m, 24).setZero();
        hi.segment(m, 24).setOnes();
    }

    const model::HexapodData &ReducedNavigationConstraint::feasibilityAt(const Pose &q, bool derivatives) const
    {
        if (!(q.array() == dataPose_.array()).all())  // NaN never equals: the first call computes
        {
            model::computeFeasibility(*model_, q, data_);
            dataPose_ = q;
            dataDerivatives_ = false;
        }
        if (derivatives && !dataDerivatives_ && !data_.singular)
        {
            model::computeFeasibilityDerivatives(*model_, data_);
            dataDerivatives_ = true;
        }
        return data_;
    }

    void ReducedNavigationConstraint::function(const Eigen::Ref<const Eigen::VectorXd> &x,
                                               Eigen::Ref<Eigen::VectorXd> out) const
    {
        const unsigned int m = motion_.dimension();
        feasibilityAt(pose(x), false);
        if (data_.singular)
        {
            // far from M, finite: a projection that lands here fails instead of producing NaN
            out.setConstant(1e10);
            return;
        }
        for (int k = 0; k < 24; ++k)
            out[k] = K_[k] * data_.margins[k] * x[m + k] - 1.0;  // Eqs. 10-12, scaled barriers
    }

    void ReducedNavigationConstraint::jacobian(const Eigen::Ref<const Eigen::VectorXd> &x,
                                               Eigen::Ref<Eigen::MatrixXd> out) const
    {
        const unsigned int m = motion_.dimension();
        const auto y = x.head(m);
        out.setZero();
        // fewer than 6 motion coordinates: the margins' directional derivatives along the columns of ∂q/∂y (one
        // directional evaluation each); 6: the full ∂μ/∂q (6 of them) times ∂q/∂y
        const bool directional = m < 6;
        if (feasibilityAt(motion_.pose(y), !directional).singular)
            return;
        motion_.jacobian(y, Dy_q_);
        if (directional)
            for (unsigned int j = 0; j < m; ++j)
            {
                model::computeMarginRate(*model_, data_, Dy_q_.col(j), rate_);
                for (int k = 0; k < 24; ++k)
                    out(k, j) = K_[k] * x[m + k] * rate_[k];
            }
        else
            for (int k = 0; k < 24; ++k)
                out.block(k, 0, 1, m).noalias() = (K_[k] * x[m + k]) * data_.Dq_margins.row(k) * Dy_q_;
        for (int k = 0; k < 24; ++k)
            out(k, m + k) = K_[k] * data_.margins[k];
    }

    void ReducedNavigationConstraint::lift(const Eigen::Ref<const Eigen::VectorXd> &y, Eigen::Ref<Eigen::VectorXd> x) const
    {
        const unsigned int m = motion_.dimension();
        const Pose q = motion_.pose(y);
        feasibilityAt(q, false);
        if (!data_.feasible)
            throw InputError("cannot lift the pose onto the navigation manifold: " + liftFailure(q));
        x.head(m) = y;
        for (int k = 0; k < 24; ++k)
            x[m + k] = 1.0 / (K_[k] * data_.margins[k]);
    }

    bool ReducedNavigationConstraint::inPositiveBranch(const Eigen::Ref<const Eigen::VectorXd> &x) const
    {
        return (x.segment(motion_.dimension(), 24).array() > 0).all();
    }
}  // namespace cablenav::manifold
