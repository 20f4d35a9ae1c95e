#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cablenav/model/Pose.h"
#include "cablenav/model/SphereTask.h"
#include "cablenav/model/Types.h"

namespace cablenav::manifold
{
    /// \brief The motion constraint written as a map y ↦ q(y) from the motion coordinates y (dimension 1..6) to
    /// poses: a slice keeps the free pose coordinates, the sphere task substitutes Eq. 17 (λ = (α1, α2), plus σ
    /// when torsion is free), a free motion keeps all six. Substituting the constraint (instead of adding its
    /// equations and variables as the paper does) gives the same manifold with fewer ambient coordinates.
    ///
    /// Scaling: position coordinates appear in y divided by positionScale (length unit per ambient unit), so
    /// that one ambient unit of position weighs about as much as one radian. Angles are not wrapped in y: the
    /// ambient space is a covering in which φ and φ + 2π are different points of the same pose; goals are
    /// given as their 2π-shifted copies (periodicCoordinates()).
    class MotionMap
    {
    public:
        /// motion coordinates y or their differences: at most 6, kept on the stack
        using Coordinates = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
        enum class Kind
        {
            Free,
            Slice,
            Sphere
        };

        /// \brief All six pose coordinates move.
        static MotionMap free(double positionScale);
        /// \brief The coordinates with fixed[j] are held at base[j].
        static MotionMap slice(const Pose &base, const std::array<bool, 6> &fixed, double positionScale);
        /// \brief Sphere task of Eq. 17 (model::SphereTask); torsionFree adds σ as a third coordinate.
        /// \p orientation: the parametrization the pose angles are read in (for residual()).
        static MotionMap sphere(const model::SphereTask &task,
                                model::Orientation orientation = model::Orientation::TiltTorsion);
        static MotionMap sphere(const Vec3 &center, double radius, bool torsionFree)
        {
            return sphere(model::SphereTask{center, radius, torsionFree});
        }

        Kind kind() const
        {
            return kind_;
        }
        unsigned int dimension() const
        {
            return dim_;
        }
        double positionScale() const
        {
            return positionScale_;
        }

        /// \brief q(y); angles are not wrapped.
        Pose pose(const Eigen::Ref<const Eigen::VectorXd> &y) const;
        /// \brief dq/dy, 6 × dimension().
        void jacobian(const Eigen::Ref<const Eigen::VectorXd> &y, Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> D) const;
        /// \brief y of a pose (which should satisfy the motion constraint: see residual()); angles as given.
        Eigen::VectorXd coordinates(const Pose &q) const;
        /// \brief y1 − y0 with the periodic coordinates wrapped to [-π, π): the motion the robot executes (at most
        /// 6 coordinates: no heap).
        Coordinates difference(const Eigen::Ref<const Eigen::VectorXd> &y0, const Eigen::Ref<const Eigen::VectorXd> &y1) const;
        /// \brief Residual of q with respect to the constraint (0 on it): the distance between q and q(y(q)).
        double residual(const Pose &q) const;

        /// \brief Indices of y that are angles with period 2π (φ, σ, or α1).
        const std::vector<int> &periodicCoordinates() const
        {
            return periodic_;
        }
        /// \brief Names of the coordinates of y, e.g. "phi", "x/L", "alpha1".
        const std::vector<std::string> &names() const
        {
            return names_;
        }
        /// \brief Default bounds of y: periodic angles within ±3π (one full turn either way from any start in
        /// [-π, π)), θ in [0, π] (α2 in [-π/2, π/2]), positions within ±positionBound/positionScale.
        void bounds(double positionBound, Eigen::VectorXd &lo, Eigen::VectorXd &hi) const;

    private:
        Kind kind_ = Kind::Free;
        unsigned int dim_ = 6;
        double positionScale_ = 1;
        Pose base_ = Pose::Zero();
        std::vector<int> free_;   // pose index of each y coordinate (Free, Slice)
        model::SphereTask sphere_;
        model::Orientation orientation_ = model::Orientation::TiltTorsion;
        std::vector<int> periodic_;
        std::vector<std::string> names_;
    };
}  // namespace cablenav::manifold
