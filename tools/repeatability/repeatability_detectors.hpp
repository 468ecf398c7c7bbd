#pragma once
// The detectors the repeatability tool compares, in the seed's order: Harris
// (pixel and sub-pixel), structure multivector, scene tensor.
#include <vector>

#include "visatec/features/repeatability.hpp"

namespace visatec::tools {

// Each keeps at most `max_keypoints` strongest points, so the detectors are
// compared at similar point counts (Schmid et al.).
std::vector<features::RepeatabilityDetector> repeatability_detectors(int max_keypoints);

}  // namespace visatec::tools
