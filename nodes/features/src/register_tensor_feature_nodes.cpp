// Node adapters for the tensor features: thin wrappers over visatec::features.
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/keypoints.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/features/detail/registration.hpp"
#include "visatec/features/keypoint_json.hpp"
#include "visatec/features/keypoint_overlay.hpp"
#include "visatec/features/orientation_tensor.hpp"
#include "visatec/features/scene_tensor.hpp"
#include "visatec/features/tensor_doublets.hpp"

#include "scene_tensor_detail.hpp"  // ObjectPool

namespace visatec::detail {
namespace {

using namespace visatec::features;

class OrientationTensorNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("features.OrientationTensor",
                    "Orientation tensor: outer product of Gaussian-derivative gradients, integrated with a Gaussian")
        .input<cv::Mat>("image", "grey or colour image (8-bit scaled to [0, 1])")
        .output<cv::Mat>("tensor", "CV_32FC3 (a, b, c), T = [a b; b c], a = Ix^2, b = Ix Iy, c = Iy^2")
        .param("sigma_derivative", 1.0, "pixels, scale of the derivative filters")
        .range(0.1, 50)
        .param("sigma_integration", 1.0, "pixels, integration Gaussian; 0: none")
        .range(0, 50)
        .concurrent();
  }
  void open(const OpenContext& context) override {
    params_.sigma_derivative = context.params().get_float("sigma_derivative");
    params_.sigma_integration = context.params().get_float("sigma_integration");
  }
  void process(ProcessContext& context) override {
    context.output("tensor", orientation_tensor(context.input<cv::Mat>("image"), params_));
  }

 private:
  OrientationTensorParams params_;
};

class SceneTensorNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("features.SceneTensor2D",
                    "2D scene tensor S22 (seed 2.1): second-level features (corners, crossings, T-junctions) as "
                    "peaks of c2 |S22|, positioned at the crossing of their two lines")
        .input<cv::Mat>("image", "grey or colour image")
        .output<SceneTensorFeatures>("features", "features with their two line segments")
        .output<Keypoints>("keypoints", "the same as keypoints with line attributes (see README)")
        .output<cv::Mat>("response", "CV_32F map of c2 |S22|")
        .output<cv::Mat>("rank", "CV_32FC3 map of (c1, c2, c3), zero where not analysed")
        .param("sigma_derivative", 1.0, "pixels, gradient scale of the orientation tensor")
        .range(0.1, 50)
        .param("sigma_integration", 0.0, "pixels, extra integration of the orientation tensor; 0: none")
        .range(0, 50)
        .param("sigma", 2.0, "pixels, window g(x) of S22 (eq. 2.12)")
        .range(0.3, 50)
        .param("x0", 1.0, "homogeneous scale of positions")
        .range(1e-3, 1e3)
        .param("l0", 50.0, "homogeneous scale of line normals")
        .range(1e-3, 1e4)
        .param("threshold", 0.05, "keep peaks with response >= threshold * the image's largest")
        .range(0, 0.999)
        .param("max_crossing_distance", 8.0, "pixels between peak and crossing; farther: rejected")
        .range(0, 1e3)
        .param("min_line_angle", 0.25, "radians between the two lines; below: parallel, rejected")
        .range(0, 1.5707963)
        .param("min_separation", 1.5, "pixels; weaker features with a closer crossing are merged")
        .range(0, 1e3)
        .param("max_features", 0, "strongest kept; 0: all")
        .range(0, 1e7)
        .param("refine_iterations", 3, "line refits to the orientation tensor; 0: S22 lines as they are")
        .range(0, 20)
        .param("grid_step", 2,
               "pixels between S22 evaluations of the detection pass; peaks are then climbed at full "
               "resolution (1: every pixel, about 1.4x slower)")
        .range(1, 4)
        .concurrent();
  }
  void open(const OpenContext& context) override {
    const Params& p = context.params();
    params_.orientation = {p.get_float("sigma_derivative"), p.get_float("sigma_integration")};
    params_.window.sigma = p.get_float("sigma");
    params_.window.x0 = p.get_float("x0");
    params_.window.l0 = p.get_float("l0");
    params_.threshold = p.get_float("threshold");
    params_.max_crossing_distance = p.get_float("max_crossing_distance");
    params_.min_line_angle = p.get_float("min_line_angle");
    params_.min_separation = p.get_float("min_separation");
    params_.max_features = int(p.get_int("max_features"));
    params_.refine_iterations = int(p.get_int("refine_iterations"));
    params_.grid_step = int(p.get_int("grid_step"));
    // Bad combinations fail here; the detector is the first of the pool (a pool of an
    // earlier open had other parameters).
    detectors_.clear();
    detectors_.give_back(std::make_unique<SceneTensorDetector>(params_));
  }
  void process(ProcessContext& context) override {
    // One detector per call running at once (the node is concurrent), each keeping
    // its work buffers between frames.
    std::unique_ptr<SceneTensorDetector> detector =
        detectors_.take([&] { return std::make_unique<SceneTensorDetector>(params_); });
    SceneTensorMaps maps;
    SceneTensorFeatures features = detector->detect(context.input<cv::Mat>("image"), &maps);
    detectors_.give_back(std::move(detector));
    context.output("keypoints", to_keypoints(features));
    context.output("features", std::move(features));
    context.output("response", maps.response);
    context.output("rank", maps.rank);
  }

 private:
  SceneTensorParams params_;
  features::detail::ObjectPool<SceneTensorDetector> detectors_;
};

class TensorDoubletsNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("features.TensorDoublets",
                    "Tensor doublets (seed 2.1.6): each feature joined with its nearest; invariants alpha1, alpha2, "
                    "beta1, beta2 and the pair's gamma (distance) and phi (direction)")
        .input<SceneTensorFeatures>("features", "from features.SceneTensor2D")
        .output<TensorDoublets>("doublets", "the doublets")
        .param("neighbours", 3, "each feature joins its k nearest")
        .range(1, 1000)
        .param("min_distance", 3.0, "pixels; closer features are not joined")
        .range(0, 1e5)
        .param("max_distance", 50.0, "pixels; farther features are not joined")
        .range(0, 1e5)
        .concurrent();
  }
  void open(const OpenContext& context) override {
    const Params& p = context.params();
    params_ = {int(p.get_int("neighbours")), p.get_float("min_distance"), p.get_float("max_distance")};
    if (!(params_.max_distance > params_.min_distance))
      throw ParamError(context.node_id() + ": max_distance must exceed min_distance");
  }
  void process(ProcessContext& context) override {
    context.output("doublets", tensor_doublets(context.input<SceneTensorFeatures>("features"), params_));
  }

 private:
  TensorDoubletParams params_;
};

class WriteJsonNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("keypoints.WriteJson",
                    "Writes keypoints to one JSON file per tick: {\"tick\": N, \"keypoints\": [{\"x\", \"y\", "
                    "\"response\", ...attributes}]}")
        .input<Keypoints>("keypoints", "keypoints to write")
        .required_param("path", ParamType::String,
                        "file pattern with {tick}, relative to the graph's folder; folders are created");
  }
  void open(const OpenContext& context) override {
    pattern_ = context.resolve_path(context.params().get_string("path")).string();
    if (pattern_.find("{tick}") == std::string::npos)
      throw ParamError(context.node_id() + ": path '" + pattern_ + "' has no {tick}: every tick would overwrite it");
  }
  void process(ProcessContext& context) override {
    const auto path = keypoints_json_path(pattern_, context.tick());
    write_keypoints_json(path, context.tick(), context.input<Keypoints>("keypoints"));
    spdlog::debug("keypoints.WriteJson: wrote {}", path.string());
  }

 private:
  std::string pattern_;
};

class OverlayNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("keypoints.Overlay", "Draws keypoints, their line segments and tensor doublets on the image")
        .input<cv::Mat>("image", "grey or colour image")
        .input<Keypoints>("keypoints", "keypoints; line<k>_direction attributes are drawn as rays")
        .optional_input<TensorDoublets>("doublets", "doublets, drawn as connecting segments")
        .output<cv::Mat>("image", "BGR 8-bit drawing")
        .param("radius", 3.0, "pixels, keypoint circles")
        .range(0, 1000)
        .param("line_length", 10.0, "pixels, segment rays")
        .range(0, 1000)
        .param("thickness", 1, "pixels")
        .range(1, 50)
        .param("covariance", false, "also draw each segment's covariance ellipse (standard deviations)")
        .concurrent();
  }
  void open(const OpenContext& context) override {
    const Params& p = context.params();
    style_ = {p.get_float("radius"), p.get_float("line_length"), int(p.get_int("thickness")), p.get_bool("covariance")};
  }
  void process(ProcessContext& context) override {
    const TensorDoublets* doublets = context.has("doublets") ? &context.input<TensorDoublets>("doublets") : nullptr;
    context.output("image", draw_keypoint_overlay(context.input<cv::Mat>("image"),
                                                  context.input<Keypoints>("keypoints"), doublets, style_));
  }

 private:
  OverlayStyle style_;
};

}  // namespace

void register_tensor_feature_nodes(Registry& registry) {
  registry.add_type<SceneTensorFeatures>(
      "scene-tensor features: crossing, peak, rank measure and two line segments each");
  registry.add_type<TensorDoublets>("tensor doublets: feature pairs with alpha1, alpha2, beta1, beta2, gamma, phi");
  registry.add<OrientationTensorNode>();
  registry.add<SceneTensorNode>();
  registry.add<TensorDoubletsNode>();
  registry.add<WriteJsonNode>();
  registry.add<OverlayNode>();
}

}  // namespace visatec::detail
