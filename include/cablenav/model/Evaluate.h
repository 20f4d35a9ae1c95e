#pragma once

#include <Eigen/Core>

#include "cablenav/model/HexapodModel.h"

namespace cablenav::model
{
    /// \brief Results of the closed-form evaluation for N poses, row per pose.
    struct Evaluation
    {
        Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> lengths;
        Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> f0;
        Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> fmin;
        Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> fmax;
        Eigen::Matrix<double, Eigen::Dynamic, 24, Eigen::RowMajor> margins;
        Eigen::VectorXd minMargin;
        Eigen::Matrix<bool, Eigen::Dynamic, 1> feasible;
        Eigen::VectorXd detJ;
    };

    /// \brief Evaluate every row (x, y, z, phi, theta, sigma) of \p poses (one thread, no allocation per pose).
    Evaluation evaluatePoses(const HexapodModel &model,
                             const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>> &poses);
}  // namespace cablenav::model
