#pragma once

#include <array>
#include <optional>
#include <string>

#include "cablenav/model/Pose.h"
#include "cablenav/model/Types.h"
#include "cablenav/model/WrenchEllipsoid.h"

namespace cablenav::model
{
    /// \brief Per-cable limits, open intervals: lengthLo < l < lengthHi, tensionLo < f < tensionHi.
    struct CableLimits
    {
        Vec6 lengthLo = Vec6::Constant(0.0);
        Vec6 lengthHi = Vec6::Constant(1e9);
        Vec6 tensionLo = Vec6::Constant(0.0);
        Vec6 tensionHi = Vec6::Constant(1e9);
    };

    /// \brief The one check of a limit interval (lo, hi): "" when valid, otherwise what was expected ("expected
    /// lo < hi", "expected lo >= 0" when \p nonNegative). The model and the problem reader both use it.
    std::string limitIntervalError(double lo, double hi, bool nonNegative);

    /// \brief Immutable description of a cable hexapod and its task load (Pinocchio-style "model"; the
    /// per-pose scratch is HexapodData). Units are the user's: lengths in mm (or m), forces in N, moments in
    /// N·mm (or N·m). Build with the constructor, which validates everything and throws InputError.
    class HexapodModel
    {
    public:
        /// \param base       a_i, base anchors in the base frame F1
        /// \param platform   b_i, platform anchors in the platform frame F2
        /// \param load       wrench ellipsoid in the frame F3 parallel to F1 at the platform point loadPoint
        /// \param loadPoint  g, in F2
        /// \param contact    optional contact wrench ellipsoid, in F1 (Eqs. 22-23)
        HexapodModel(const std::array<Vec3, 6> &base, const std::array<Vec3, 6> &platform, const CableLimits &limits,
                     Orientation orientation, const WrenchEllipsoid &load, const Vec3 &loadPoint,
                     const std::optional<WrenchEllipsoid> &contact = std::nullopt);

        const std::array<Vec3, 6> &base() const
        {
            return base_;
        }
        const std::array<Vec3, 6> &platform() const
        {
            return platform_;
        }
        const CableLimits &limits() const
        {
            return limits_;
        }
        Orientation orientation() const
        {
            return orientation_;
        }
        const WrenchEllipsoid &load() const
        {
            return load_;
        }
        const Vec3 &loadPoint() const
        {
            return loadPoint_;
        }
        const std::optional<WrenchEllipsoid> &contact() const
        {
            return contact_;
        }

        /// \brief E_load⁻¹ in F3 (precomputed).
        const Mat6 &loadShapeInverse() const
        {
            return loadShapeInv_;
        }
        /// \brief Whether E_load⁻¹ is diagonal (every entry off its diagonal exactly zero): then E_load⁻¹ y is its
        /// diagonal times y, the same numbers as the full product for finite y.
        bool loadShapeInverseDiagonal() const
        {
            return loadShapeInvDiagonal_;
        }
        /// \brief E_contact⁻¹ in F1, zero without contact.
        const Mat6 &contactShapeInverse() const
        {
            return contactShapeInv_;
        }
        /// \brief Scale of the moment arms (largest anchor distance from the origins), used to make J's
        /// force and moment rows commensurable for the singularity test.
        double characteristicLength() const
        {
            return characteristicLength_;
        }

    private:
        std::array<Vec3, 6> base_;
        std::array<Vec3, 6> platform_;
        CableLimits limits_;
        Orientation orientation_;
        WrenchEllipsoid load_;
        Vec3 loadPoint_;
        std::optional<WrenchEllipsoid> contact_;
        Mat6 loadShapeInv_;
        bool loadShapeInvDiagonal_ = false;
        Mat6 contactShapeInv_;
        double characteristicLength_;
    };
}  // namespace cablenav::model
