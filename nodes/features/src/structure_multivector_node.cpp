#include "features_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/keypoints.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/features/point_feature_input.hpp"
#include "visatec/features/structure_multivector.hpp"

namespace visatec {
namespace {

class StructureMultivectorNode : public Node {
 public:
  static constexpr Input<cv::Mat> kImage{"image", "grey or BGR image, 8U/16U/32F/64F"};
  static constexpr Output<Keypoints> kKeypoints{"keypoints",
                                                "corners, response = minor energy; attributes orientation, "
                                                "major_amplitude, major_phase, minor_amplitude, minor_phase"};
  static constexpr Output<cv::Mat> kOrientation{"orientation", "CV_64F radians in [0, pi)"};
  static constexpr Output<cv::Mat> kMajorAmplitude{"major_amplitude", "CV_64F"};
  static constexpr Output<cv::Mat> kMajorPhase{"major_phase", "CV_64F radians"};
  static constexpr Output<cv::Mat> kMinorAmplitude{"minor_amplitude", "CV_64F"};
  static constexpr Output<cv::Mat> kMinorPhase{"minor_phase", "CV_64F radians"};

  static NodeSpec spec() {
    return NodeSpec("features.StructureMultivector",
                    "structure multivector (seed 2.6, Felsberg): local orientation, major/minor amplitude and "
                    "phase under a difference-of-Poisson band-pass; corners where the minor energy exceeds "
                    "threshold (the seed's epsilon), sub-pixel by a Gauss fit")
        .ports(kImage, kKeypoints, kOrientation, kMajorAmplitude, kMajorPhase, kMinorAmplitude, kMinorPhase)
        .options<features::StructureMultivectorOptions>()
        .concurrent();
  }
  void open(const OpenContext& c) override { options_ = c.options<features::StructureMultivectorOptions>(); }
  void process(ProcessContext& c) override {
    const cv::Mat grey = features::to_grey_double(kImage(c), "features.StructureMultivector input 'image'");
    features::StructureMultivectorFields fields = features::structure_multivector(grey, options_);
    kKeypoints.send(c, features::structure_multivector_corners(fields, options_));
    kOrientation.send(c, std::move(fields.orientation));
    kMajorAmplitude.send(c, std::move(fields.major_amplitude));
    kMajorPhase.send(c, std::move(fields.major_phase));
    kMinorAmplitude.send(c, std::move(fields.minor_amplitude));
    kMinorPhase.send(c, std::move(fields.minor_phase));
  }

 private:
  features::StructureMultivectorOptions options_;
};

}  // namespace

void add_structure_multivector_node(Registry& registry) { registry.add<StructureMultivectorNode>(); }

}  // namespace visatec
