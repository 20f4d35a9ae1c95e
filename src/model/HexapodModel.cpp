#include "cablenav/model/HexapodModel.h"

#include <cmath>
#include <sstream>

#include <Eigen/LU>

#include "cablenav/Errors.h"

namespace cablenav::model
{
    std::string limitIntervalError(double lo, double hi, bool nonNegative)
    {
        if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
            return "expected lo < hi";
        if (nonNegative && lo < 0)
            return "expected lo >= 0";
        return "";
    }

    namespace
    {
        void checkInterval(const Vec6 &lo, const Vec6 &hi, bool nonNegative, const char *what)
        {
            for (int i = 0; i < 6; ++i)
            {
                const std::string why = limitIntervalError(lo[i], hi[i], nonNegative);
                if (!why.empty())
                {
                    std::ostringstream s;
                    s << what << " of cable " << i + 1 << ": " << why << ", got " << lo[i] << " " << hi[i];
                    throw InputError(s.str());
                }
            }
        }
    }  // namespace

    HexapodModel::HexapodModel(const std::array<Vec3, 6> &base, const std::array<Vec3, 6> &platform,
                               const CableLimits &limits, Orientation orientation, const WrenchEllipsoid &load,
                               const Vec3 &loadPoint, const std::optional<WrenchEllipsoid> &contact)
      : base_(base)
      , platform_(platform)
      , limits_(limits)
      , orientation_(orientation)
      , load_(load)
      , loadPoint_(loadPoint)
      , contact_(contact)
    {
        checkInterval(limits.lengthLo, limits.lengthHi, true, "length limits");
        checkInterval(limits.tensionLo, limits.tensionHi, true, "tension limits");
        if (!isSymmetricPositiveDefinite(load.shape))
            throw InputError("load shape: expected a symmetric positive-definite 6x6 matrix");
        if (!load.center.allFinite() || !loadPoint.allFinite())
            throw InputError("load: expected finite numbers");
        loadShapeInv_ = load.shape.inverse();
        loadShapeInv_ = 0.5 * (loadShapeInv_ + loadShapeInv_.transpose()).eval();
        loadShapeInvDiagonal_ = (loadShapeInv_ - Mat6(loadShapeInv_.diagonal().asDiagonal())).cwiseAbs().maxCoeff() == 0;
        contactShapeInv_.setZero();
        if (contact)
        {
            if (!isSymmetricPositiveDefinite(contact->shape))
                throw InputError("contact shape: expected a symmetric positive-definite 6x6 matrix");
            contactShapeInv_ = contact->shape.inverse();
            contactShapeInv_ = 0.5 * (contactShapeInv_ + contactShapeInv_.transpose()).eval();
        }
        characteristicLength_ = 0.0;
        for (int i = 0; i < 6; ++i)
        {
            if (!base[i].allFinite() || !platform[i].allFinite())
                throw InputError("anchors: expected finite numbers");
            characteristicLength_ = std::max({characteristicLength_, base[i].norm(), platform[i].norm()});
        }
        if (characteristicLength_ <= 0)
            throw InputError("anchors: all anchors are at the origin");
    }
}  // namespace cablenav::model
