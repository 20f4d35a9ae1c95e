#pragma once

#include <map>
#include <memory>
#include <string>

#include "cablenav/collision/SceneGeometry.h"

namespace cablenav::problem
{
    /// \brief true for the geometry keys of [problem]: obstacle.NAME, platform.shape, platform.offset,
    /// cable.radius, collision.cables, collision.cable_platform, collision.anchor_exclusion.
    bool isGeometryKey(const std::string &key);

    /// \brief The geometry of a problem from its [problem] keys (null when no geometry key is given). Mesh paths
    /// are relative to the folder of \p file. Throws ProblemFileError("FILE: KEY: expected ...") on bad input.
    std::shared_ptr<const collision::SceneGeometry> parseGeometry(const std::map<std::string, std::string> &keys,
                                                                  const std::string &file);
}  // namespace cablenav::problem
