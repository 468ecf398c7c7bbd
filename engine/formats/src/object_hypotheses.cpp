#include "visatec/engine/formats/object_hypotheses.hpp"

#include <algorithm>

namespace visatec {

void ObjectHypotheses::rank() {
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const ObjectHypothesis& a, const ObjectHypothesis& b) { return a.confidence > b.confidence; });
}

}  // namespace visatec
