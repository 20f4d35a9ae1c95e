#include "cablenav/model/Evaluate.h"

#include "cablenav/model/Feasibility.h"

namespace cablenav::model
{
    Evaluation evaluatePoses(const HexapodModel &model,
                             const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>> &poses)
    {
        const Eigen::Index n = poses.rows();
        Evaluation e;
        e.lengths.resize(n, 6);
        e.f0.resize(n, 6);
        e.fmin.resize(n, 6);
        e.fmax.resize(n, 6);
        e.margins.resize(n, 24);
        e.minMargin.resize(n);
        e.feasible.resize(n);
        e.detJ.resize(n);
        HexapodData data;
        for (Eigen::Index k = 0; k < n; ++k)
        {
            const Pose q = poses.row(k).transpose();
            computeFeasibility(model, q, data);
            e.lengths.row(k) = data.l.transpose();
            e.f0.row(k) = data.f0.transpose();
            e.fmin.row(k) = data.fmin.transpose();
            e.fmax.row(k) = data.fmax.transpose();
            e.margins.row(k) = data.margins.transpose();
            e.minMargin[k] = data.minMargin;
            e.feasible[k] = data.feasible;
            e.detJ[k] = data.detJ;
        }
        return e;
    }
}  // namespace cablenav::model
