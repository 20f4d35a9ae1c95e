#pragma once

#include <string>

#include "cablenav/model/HexapodModel.h"
#include "cablenav/model/Types.h"

namespace cablenav::model
{
    namespace magic
    {
        /// \brief Precisions (bits) tried in turn for a det J enclosure that excludes 0; above the last one the
        /// sign is left undecided.
        constexpr long detJPrecisions[] = {64, 128, 256, 1024};
    }  // namespace magic

    /// \brief The instant non-existence certificate of guarantees.md ("Infeasible by sign of det J"): on the
    /// wrench-feasible set the screw Jacobian J is invertible (the closed form needs J⁻¹: a pose with a singular J
    /// is infeasible by definition, navigation-manifold.md §3), and det J is continuous in the pose, so along any
    /// continuous feasible path det J never vanishes and keeps its sign. Start and goal whose det J have opposite
    /// signs therefore cannot be joined by any feasible path — whatever the planner, the clearance, the bounds or
    /// the resolution. The signs are proven with Arb ball enclosures of det J (ArbKinematics) that exclude 0.
    class DetJCertificate
    {
    public:
        /// \brief A rigorous enclosure [lower, upper] of det J at one pose (length unit cubed).
        struct Enclosure
        {
            double lower = 0;   ///< a lower bound of det J (rounded down to a double)
            double upper = 0;   ///< an upper bound of det J (rounded up to a double)
            double mid = 0;     ///< the ball's midpoint, rounded to a double
            int sign = 0;       ///< +1 (lower > 0), -1 (upper < 0), 0 (the enclosure contains 0: undecided)
            long precision = 0; ///< bits of the enclosure that decided (or the last one tried)
            /// \brief "[lower, upper]" at 17 significant digits.
            std::string toString() const;
        };

        /// \brief Enclose det J at start and goal (poses taken exactly as doubles).
        DetJCertificate(const HexapodModel &model, const Pose &start, const Pose &goal);

        /// \brief Enclosure of det J at q: the first precision of magic::detJPrecisions that excludes 0, or the
        /// last one (sign 0).
        static Enclosure enclose(const HexapodModel &model, const Pose &q);

        /// \brief true when both signs are proven and differ: no feasible path joins start and goal.
        bool provesInfeasible() const
        {
            return start_.sign != 0 && goal_.sign != 0 && start_.sign != goal_.sign;
        }
        const Enclosure &start() const
        {
            return start_;
        }
        const Enclosure &goal() const
        {
            return goal_;
        }
        /// \brief The reason, with both enclosures: the Infeasible message when provesInfeasible(), else why the
        /// certificate does not apply (same sign, or a sign not proven).
        std::string message() const;

    private:
        Enclosure start_, goal_;
    };
}  // namespace cablenav::model
