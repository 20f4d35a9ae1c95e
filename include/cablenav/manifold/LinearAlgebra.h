#pragma once

#include <Eigen/Core>
#include <Eigen/SVD>

namespace cablenav::manifold
{
    /// \brief Singular values of a dynamic matrix, largest first.
    ///
    /// Not with JacobiSVD<MatrixXd>'s default preconditioner: Debian's libompl.so (OMPL 1.5.2, built against
    /// Eigen 3.3) has its own instances of JacobiSVD<MatrixXd, ColPivHouseholderQRPreconditioner>, whose layout
    /// differs from Eigen 3.4's; an instance of ours would replace libompl's at link time and break
    /// ompl::base::Constraint::project. The FullPivHouseholderQR preconditioner is a different type.
    inline Eigen::VectorXd singularValues(const Eigen::MatrixXd &A)
    {
        return Eigen::JacobiSVD<Eigen::MatrixXd, Eigen::FullPivHouseholderQRPreconditioner>(A).singularValues();
    }
}  // namespace cablenav::manifold
