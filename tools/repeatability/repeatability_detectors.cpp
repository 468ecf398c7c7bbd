#include "repeatability_detectors.hpp"

#include "visatec/features/harris.hpp"
#include "visatec/features/scene_tensor.hpp"
#include "visatec/features/structure_multivector.hpp"

namespace visatec::tools {

std::vector<features::RepeatabilityDetector> repeatability_detectors(int max_keypoints) {
  using namespace features;
  HarrisOptions harris;  // derivative sigma 1, integration sigma 2, k 0.04
  harris.threshold = 0.001;
  harris.max_keypoints = max_keypoints;
  HarrisOptions harris_subpix = harris;
  harris_subpix.subpixel = true;
  StructureMultivectorOptions smv;  // Poisson scales 1 and 2 (seed 2.5.3)
  smv.threshold = 1e-5;
  smv.max_keypoints = max_keypoints;
  SceneTensorOptions scene_tensor;  // seed 4.2.1 defaults; position = crossing of the two lines (sub-pixel)
  scene_tensor.threshold = 0.01;
  scene_tensor.max_keypoints = max_keypoints;
  return {
      {"harris, nms", [harris](const cv::Mat& grey) { return harris_corners(grey, harris); }},
      {"harris, subpix", [harris_subpix](const cv::Mat& grey) { return harris_corners(grey, harris_subpix); }},
      {"structure multivector", [smv](const cv::Mat& grey) { return structure_multivector_corners(grey, smv); }},
      {"scene tensor",
       [scene_tensor](const cv::Mat& grey) {
         Keypoints keypoints;
         for (const auto& feature : detect_scene_tensor_features(grey, scene_tensor))
           keypoints.push_back(Keypoint{feature.position, feature.response, {}});
         return keypoints;
       }},
  };
}

}  // namespace visatec::tools
