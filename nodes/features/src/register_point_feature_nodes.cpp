// Node adapters for the point features: features.Harris, features.LogPolarPatch,
// features.CartesianInvariants, features.StructureMultivector. Each checks its
// input image once (naming the node in the error) and calls the plain function.
#include <memory>
#include <stdexcept>
#include <string>

#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/keypoints.hpp"
#include "visatec/engine/node.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/features/cartesian_invariants.hpp"
#include "visatec/features/detail/registration.hpp"
#include "visatec/features/harris.hpp"
#include "visatec/features/log_polar_patch.hpp"
#include "visatec/features/point_feature_input.hpp"
#include "visatec/features/structure_multivector.hpp"

namespace visatec::detail {

namespace {
using namespace visatec::features;

class HarrisNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("features.Harris",
                    "Harris corners (seed 2.3/2.8): Gaussian derivatives, Gaussian or box window, threshold "
                    "relative to the strongest response, non-maximum suppression, optional sub-pixel fit")
        .input<cv::Mat>("image", "grey or BGR image, 8U/16U/32F/64F")
        .output<Keypoints>("keypoints", "corners, strongest first; response = det - k trace^2")
        .param("derivative_sigma", 1.0, "Gaussian derivative scale, pixels").range(0.3, 20)
        .param("integration_sigma", 2.0, "Gaussian window scale, pixels").range(0.3, 50)
        .param("k", 0.04, "Harris k").range(0.0, 0.25)
        .param("threshold", 0.01, "minimum response as a fraction of the image's largest").range(0.0, 1.0)
        .param("nms_radius", 3, "non-maximum suppression radius, pixels").range(1, 100)
        .param("mode", "nms", "nms: pixel maxima; subpix: quadratic sub-pixel fit").choices({"nms", "subpix"})
        .param("max_keypoints", 0, "keep the strongest N; 0: all").range(0, 1000000)
        .param("window", "gaussian", "integration window").choices({"gaussian", "box"})
        .param("window_size", 3, "box window side (odd), as cv::cornerHarris's blockSize").range(1, 99)
        .concurrent();
  }
  void open(const OpenContext& ctx) override {
    const auto& p = ctx.params();
    parameters_.derivative_sigma = p.get_float("derivative_sigma");
    parameters_.integration_sigma = p.get_float("integration_sigma");
    parameters_.k = p.get_float("k");
    parameters_.threshold = p.get_float("threshold");
    parameters_.nms_radius = static_cast<int>(p.get_int("nms_radius"));
    parameters_.subpixel = p.get_string("mode") == "subpix";
    parameters_.max_keypoints = static_cast<int>(p.get_int("max_keypoints"));
    parameters_.window = p.get_string("window") == "box" ? HarrisWindow::Box : HarrisWindow::Gaussian;
    parameters_.window_size = static_cast<int>(p.get_int("window_size"));
    if (parameters_.window == HarrisWindow::Box && parameters_.window_size % 2 == 0)
      throw ParamError(ctx.node_id() + ": window_size must be odd, got " + std::to_string(parameters_.window_size));
  }
  void process(ProcessContext& ctx) override {
    const cv::Mat grey = to_grey_double(ctx.input<cv::Mat>("image"), "features.Harris input 'image'");
    ctx.output("keypoints", harris_corners(grey, parameters_));
  }

 private:
  HarrisParameters parameters_;
};

class LogPolarPatchNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("features.LogPolarPatch",
                    "log-polar single patch (seed 2.3): a log-polar grid around each keypoint, cubic "
                    "interpolation, in the grey or edge image; FFT magnitude as the rotation/scale invariant "
                    "descriptor, complex spectrum kept for the pose step")
        .input<cv::Mat>("image", "grey or BGR image, 8U/16U/32F/64F")
        .input<Keypoints>("keypoints", "grid centres")
        .output<LogPolarPatches>("patches", "one patch (samples, spectrum, magnitude) per keypoint, with the grid")
        .param("radial_samples", 32, "rows: log-spaced radii").range(2, 1024)
        .param("angular_samples", 32, "columns: angles 2 pi j / n").range(4, 1024)
        .param("min_radius", 1.0, "innermost radius, pixels").range(0.1, 1000)
        .param("max_radius", 16.0, "outermost radius, pixels").range(0.2, 5000)
        .param("source", "grey", "sample the grey image or its gradient magnitude").choices({"grey", "edge"})
        .param("edge_sigma", 1.0, "Gaussian derivative scale of the edge image, pixels").range(0.3, 20)
        .concurrent();
  }
  void open(const OpenContext& ctx) override {
    const auto& p = ctx.params();
    LogPolarGrid grid;
    grid.radial_samples = static_cast<int>(p.get_int("radial_samples"));
    grid.angular_samples = static_cast<int>(p.get_int("angular_samples"));
    grid.min_radius = p.get_float("min_radius");
    grid.max_radius = p.get_float("max_radius");
    if (!(grid.max_radius > grid.min_radius))
      throw ParamError(ctx.node_id() + ": max_radius must exceed min_radius");
    source_ = p.get_string("source") == "edge" ? LogPolarSource::Edge : LogPolarSource::Grey;
    edge_sigma_ = p.get_float("edge_sigma");
    sampler_ = std::make_unique<LogPolarSampler>(grid);
  }
  void process(ProcessContext& ctx) override {
    const cv::Mat grey = to_grey_double(ctx.input<cv::Mat>("image"), "features.LogPolarPatch input 'image'");
    ctx.output("patches", sampler_->sample_all(grey, ctx.input<Keypoints>("keypoints"), source_, edge_sigma_));
  }

 private:
  std::unique_ptr<LogPolarSampler> sampler_;
  LogPolarSource source_ = LogPolarSource::Grey;
  double edge_sigma_ = 1.0;
};

class CartesianInvariantsNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("features.CartesianInvariants",
                    "Cartesian differential invariants IR1..IR9 up to order three (seed 2.4, table 2.4) at "
                    "each keypoint and scale, from sigma-normalised Gaussian derivatives")
        .input<cv::Mat>("image", "grey or BGR image, 8U/16U/32F/64F")
        .input<Keypoints>("keypoints", "where to evaluate")
        .output<Keypoints>("keypoints", "the input keypoints with attributes ir1..ir9 (ir1_s0.. for several sigmas)")
        .output<cv::Mat>("descriptors", "N x (9 * scales) CV_64F, row n = keypoint n")
        .param("sigmas", std::vector<double>{2.0}, "Gaussian scales, pixels").range(0.5, 100)
        .concurrent();
  }
  void open(const OpenContext& ctx) override {
    sigmas_ = ctx.params().get_float_list("sigmas");
    if (sigmas_.empty()) throw ParamError(ctx.node_id() + ": sigmas must list at least one scale");
  }
  void process(ProcessContext& ctx) override {
    const cv::Mat grey = to_grey_double(ctx.input<cv::Mat>("image"), "features.CartesianInvariants input 'image'");
    const auto& keypoints = ctx.input<Keypoints>("keypoints");
    cv::Mat descriptors = cartesian_invariant_descriptors(grey, keypoints, sigmas_);
    ctx.output("keypoints", with_cartesian_invariants(keypoints, descriptors, sigmas_));
    ctx.output("descriptors", std::move(descriptors));
  }

 private:
  std::vector<double> sigmas_;
};

class StructureMultivectorNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("features.StructureMultivector",
                    "structure multivector (seed 2.6, Felsberg): local orientation, major/minor amplitude and "
                    "phase under a difference-of-Poisson band-pass; corners where the minor energy exceeds "
                    "epsilon, sub-pixel by a Gauss fit")
        .input<cv::Mat>("image", "grey or BGR image, 8U/16U/32F/64F")
        .output<Keypoints>("keypoints", "corners, response = minor energy; attributes orientation, "
                                        "major_amplitude, major_phase, minor_amplitude, minor_phase")
        .output<cv::Mat>("orientation", "CV_64F radians in [0, pi)")
        .output<cv::Mat>("major_amplitude", "CV_64F")
        .output<cv::Mat>("major_phase", "CV_64F radians")
        .output<cv::Mat>("minor_amplitude", "CV_64F")
        .output<cv::Mat>("minor_phase", "CV_64F radians")
        .param("fine_scale", 1.0, "fine Poisson scale f, pixels").range(0.1, 50)
        .param("coarse_scale", 2.0, "coarse Poisson scale c > f, pixels").range(0.2, 100)
        .param("orientation_sigma", 1.0, "smoothing of the orientation field, pixels; 0: none").range(0, 20)
        .param("epsilon", 5e-4, "minimum minor energy (grey in [0, 1]) of a corner").minimum(0)
        .param("energy_sigma", 2.0, "smoothing of the minor energy before peak picking, pixels; 0: none")
        .range(0, 20)
        .param("nms_radius", 3, "non-maximum suppression radius, pixels").range(1, 100)
        .param("subpixel", true, "Gauss-fit sub-pixel positions")
        .param("max_keypoints", 0, "keep the strongest N; 0: all").range(0, 1000000)
        .concurrent();
  }
  void open(const OpenContext& ctx) override {
    const auto& p = ctx.params();
    parameters_.fine_scale = p.get_float("fine_scale");
    parameters_.coarse_scale = p.get_float("coarse_scale");
    if (!(parameters_.coarse_scale > parameters_.fine_scale))
      throw ParamError(ctx.node_id() + ": coarse_scale must exceed fine_scale");
    parameters_.orientation_sigma = p.get_float("orientation_sigma");
    parameters_.epsilon = p.get_float("epsilon");
    parameters_.energy_sigma = p.get_float("energy_sigma");
    parameters_.nms_radius = static_cast<int>(p.get_int("nms_radius"));
    parameters_.subpixel = p.get_bool("subpixel");
    parameters_.max_keypoints = static_cast<int>(p.get_int("max_keypoints"));
  }
  void process(ProcessContext& ctx) override {
    const cv::Mat grey = to_grey_double(ctx.input<cv::Mat>("image"), "features.StructureMultivector input 'image'");
    StructureMultivectorFields fields = structure_multivector(grey, parameters_);
    ctx.output("keypoints", structure_multivector_corners(fields, parameters_));
    ctx.output("orientation", std::move(fields.orientation));
    ctx.output("major_amplitude", std::move(fields.major_amplitude));
    ctx.output("major_phase", std::move(fields.major_phase));
    ctx.output("minor_amplitude", std::move(fields.minor_amplitude));
    ctx.output("minor_phase", std::move(fields.minor_phase));
  }

 private:
  StructureMultivectorParameters parameters_;
};
}  // namespace

void register_point_feature_nodes(Registry& registry) {
  registry.add_type<features::LogPolarPatches>(
      "log-polar patches: the grid, and per keypoint the samples, complex spectrum and magnitude descriptor");
  registry.add<HarrisNode>();
  registry.add<LogPolarPatchNode>();
  registry.add<CartesianInvariantsNode>();
  registry.add<StructureMultivectorNode>();
}

}  // namespace visatec::detail
