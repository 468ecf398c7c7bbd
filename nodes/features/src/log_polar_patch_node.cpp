#include <memory>

#include "features_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/keypoints.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/features/log_polar_patch.hpp"
#include "visatec/features/point_feature_input.hpp"

namespace visatec {
namespace {

class LogPolarPatchNode : public Node {
 public:
  static constexpr Input<cv::Mat> kImage{"image", "grey or BGR image, 8U/16U/32F/64F"};
  static constexpr Input<Keypoints> kKeypoints{"keypoints", "grid centres"};
  static constexpr Output<features::LogPolarPatches> kPatches{
      "patches", "one patch (samples, spectrum, magnitude) per keypoint, with the grid"};

  static NodeSpec spec() {
    return NodeSpec("features.LogPolarPatch",
                    "log-polar single patch (seed 2.3): a log-polar grid around each keypoint, cubic "
                    "interpolation, in the grey or edge image; FFT magnitude as the rotation/scale invariant "
                    "descriptor, complex spectrum kept for the pose step")
        .ports(kImage, kKeypoints, kPatches)
        .options<features::LogPolarPatchOptions>()
        .concurrent();
  }
  void open(const OpenContext& c) override {
    options_ = c.options<features::LogPolarPatchOptions>();
    // Plans the FFTs once for every patch of the run.
    sampler_ = std::make_unique<features::LogPolarSampler>(options_.grid());
  }
  void process(ProcessContext& c) override {
    const cv::Mat grey = features::to_grey_double(kImage(c), "features.LogPolarPatch input 'image'");
    kPatches.send(c, sampler_->sample_all(grey, kKeypoints(c), options_.source, options_.derivative_sigma));
  }

 private:
  features::LogPolarPatchOptions options_;
  std::unique_ptr<features::LogPolarSampler> sampler_;
};

}  // namespace

void add_log_polar_patch_node(Registry& registry) { registry.add<LogPolarPatchNode>(); }

}  // namespace visatec
