#pragma once
// Hypotheses as the JSON that pose.WriteJson writes, one file per tick:
// {"tick": N, "hypotheses": [{"object", "algorithm", "cMo": [x, y, z, rx, ry, rz],
//  "theta", "phi", "alpha", "scale", "u", "v", "confidence"}]} in metres,
// radians and pixels.
#include <cstdint>
#include <string>

#include "visatec/engine/formats/object_hypotheses.hpp"

namespace visatec::pose {

std::string hypotheses_json(std::int64_t tick, const ObjectHypotheses& hypotheses);
// The reverse, for tools and tests; throws std::runtime_error naming `source`.
ObjectHypotheses hypotheses_from_json(const std::string& text, const std::string& source, std::int64_t* tick = nullptr);

}  // namespace visatec::pose
