#pragma once

#include <optional>
#include <string>
#include <vector>

#include "cablenav/collision/Shape.h"

namespace cablenav::collision
{
    /// \brief The geometry of a problem: obstacles (base frame), the platform body (platform frame), the cable
    /// radius and which interferences count. Lengths in the problem file's unit.
    struct SceneGeometry
    {
        /// \brief A named obstacle, fixed in the base frame.
        struct Obstacle
        {
            std::string name;
            Shape shape;
        };

        std::vector<Obstacle> obstacles;
        std::optional<Shape> platform;   ///< the platform body (none: the platform is only its anchors)
        double cableRadius = 0;          ///< 0: cables are segments
        bool cableCable = true;          ///< check cable–cable interference
        bool cablePlatform = true;       ///< check cables against the platform body (away from their own anchor)
        /// length of cable, from an anchor it shares with another cable (or from its own platform anchor when
        /// checked against the platform), that is not checked; < 0: CollisionChecker's default
        double anchorExclusion = -1;

        /// \brief No obstacle, no platform body and no cable check: nothing to check.
        bool empty() const
        {
            return obstacles.empty() && !platform && !cableCable;
        }
    };
}  // namespace cablenav::collision
