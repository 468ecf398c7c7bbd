#include <memory>

#include "features_nodes.hpp"
#include "scene_tensor_detail.hpp"  // ObjectPool
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/keypoints.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/features/scene_tensor.hpp"

namespace visatec {
namespace {

class SceneTensor2DNode : public Node {
 public:
  static constexpr Input<cv::Mat> kImage{"image", "grey or colour image"};
  static constexpr Output<features::SceneTensorFeatures> kFeatures{"features",
                                                                   "features with their two line segments"};
  static constexpr Output<Keypoints> kKeypoints{"keypoints",
                                                "the same as keypoints with line attributes (see README)"};
  static constexpr Output<cv::Mat> kResponse{"response", "CV_32F map of c2 |S22|"};
  static constexpr Output<cv::Mat> kRank{"rank", "CV_32FC3 map of (c1, c2, c3), zero where not analysed"};

  static NodeSpec spec() {
    return NodeSpec("features.SceneTensor2D",
                    "2D scene tensor S22 (seed 2.1): second-level features (corners, crossings, T-junctions) as "
                    "peaks of c2 |S22|, positioned at the crossing of their two lines")
        .ports(kImage, kFeatures, kKeypoints, kResponse, kRank)
        .options<features::SceneTensorOptions>()
        .concurrent();
  }
  void open(const OpenContext& c) override {
    options_ = c.options<features::SceneTensorOptions>();
    // The pool starts with one detector: a pool of an earlier open had other options.
    detectors_.clear();
    detectors_.give_back(std::make_unique<features::SceneTensorDetector>(options_));
  }
  void process(ProcessContext& c) override {
    // One detector per call running at once (the node is concurrent), each keeping
    // its work buffers between frames.
    std::unique_ptr<features::SceneTensorDetector> detector =
        detectors_.take([&] { return std::make_unique<features::SceneTensorDetector>(options_); });
    features::SceneTensorMaps maps;
    features::SceneTensorFeatures found = detector->detect(kImage(c), &maps);
    detectors_.give_back(std::move(detector));
    kKeypoints.send(c, features::to_keypoints(found));
    kFeatures.send(c, std::move(found));
    kResponse.send(c, maps.response);
    kRank.send(c, maps.rank);
  }

 private:
  features::SceneTensorOptions options_;
  features::detail::ObjectPool<features::SceneTensorDetector> detectors_;
};

}  // namespace

void add_scene_tensor_2d_node(Registry& registry) { registry.add<SceneTensor2DNode>(); }

}  // namespace visatec
