#pragma once
// Tensor doublets (seed 2.1.6, 4.2.1): pairs of scene-tensor features with four
// parameters invariant to translation, rotation and scale, plus the distance and
// direction of the pair for the pose votes of seed 4.2.2.
//
// Readings chosen (fig. 2.10 is lost in the seed text):
//  - alpha_i: the angle between the two segment directions of feature i (rays from
//    its crossing toward each segment's centre of gravity), [0, pi];
//  - beta_i: the signed angle from the direction toward the other feature to the
//    bisector of feature i's two rays, (-pi, pi] (image axes: x right, y down);
//  - gamma: the distance between the two crossings (pixels), not scale invariant;
//  - phi: the angle of first -> second against the image x axis, (-pi, pi].
#include <string>
#include <vector>

#include <opencv2/core/types.hpp>

#include "visatec/engine/value.hpp"
#include "visatec/features/scene_tensor.hpp"

namespace visatec::features {

struct TensorDoublet {
  int first = 0, second = 0;  // indices into the features
  cv::Point2d first_position, second_position;
  double alpha1 = 0.0, alpha2 = 0.0;
  double beta1 = 0.0, beta2 = 0.0;
  double gamma = 0.0;
  double phi = 0.0;
};

using TensorDoublets = std::vector<TensorDoublet>;

struct TensorDoubletOptions {
  int neighbours = 3;          // each feature joins its k nearest (seed 4.2.1)
  double min_distance = 3.0;   // pixels; closer: the same feature seen twice (seed 4.2.1)
  double max_distance = 50.0;  // pixels; about half the object size (seed 4.2.1)

  template <class Schema>
  static void describe(Schema& s) {
    using O = TensorDoubletOptions;
    s.field("neighbours", &O::neighbours, "each feature joins its k nearest").range(1, 1000);
    s.field("min_distance", &O::min_distance, "pixels; closer features are not joined").range(0, 1e5);
    s.field("max_distance", &O::max_distance, "pixels; farther features are not joined").range(0, 1e5);
    s.rule("max_distance", [](const O& o) -> std::string {
      return o.max_distance > o.min_distance ? "" : "must exceed min_distance";
    });
  }
};

// The bisector direction of a feature's two segments (unit); for nearly opposite
// segments (a straight line) the first segment's normal side is taken.
cv::Vec2d feature_bisector(const SceneTensorFeature& feature);

// The doublet of two features (first -> second).
TensorDoublet make_doublet(const SceneTensorFeatures& features, int first, int second);

// Every feature with its `neighbours` nearest within [min_distance, max_distance];
// a pair chosen from both sides appears once, ordered from the lower index.
// Throws std::invalid_argument for inconsistent parameters.
TensorDoublets tensor_doublets(const SceneTensorFeatures& features, const TensorDoubletOptions& options = {});

}  // namespace visatec::features

VISATEC_VALUE_TYPE(visatec::features::TensorDoublets, "tensor_doublets")
