#pragma once
// The standard two-spirals benchmark (194 points, three turns), the seed's
// fig. 3.3 data.
#include "visatec/classify/dataset.hpp"

namespace visatec::classify {

// Point i at angle i pi / 16 and radius 6.5 (104 - i) / 104 is spiral_1; its
// reflection through the origin is spiral_2. Points alternate between the two.
Dataset two_spirals();

}  // namespace visatec::classify
