// silhouette.Pose: the silhouette-based pose (seed 4.4.3) refining a start pose
// on each image.
#include <array>
#include <cmath>
#include <deque>
#include <stdexcept>

#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/object_hypotheses.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/silhouette/object_geometry.hpp"
#include "visatec/silhouette/silhouette_pose.hpp"

namespace visatec {
namespace {

struct SilhouettePoseNodeOptions {
  std::string object = "power_socket";
  std::vector<double> levels{5, 10, 20, 144};
  std::array<double, 2> grid{288, 73};
  int iterations = 10;
  double search_radius = 40;
  double threshold = 0;
  std::string outline = "brightness";
  bool align_centroid = false;
  std::array<double, 6> initial_pose{0, 0, 0, 0, 0, 0};
  int hypotheses = 5;
  int history_views = 1;
  double history_spacing_deg = 5;
  double history_min_fit = 0.9;

  template <class Schema>
  static void describe(Schema& s) {
    s.field("object", &SilhouettePoseNodeOptions::object, "the sim object whose surface model is fitted")
        .choices({"power_socket", "motor_housing", "milk_carton"});
    s.field("levels", &SilhouettePoseNodeOptions::levels,
            "low-pass levels, coarse to fine, in phase vectors (seed 4.4.2); max(azimuths, 2 (polar rows - 1)) / 2 "
            "or more is the full sampled model (144 for 288 x 73)");
    s.field("grid", &SilhouettePoseNodeOptions::grid,
            "the surface model's samples [azimuths, polar rows pole to pole] (seed 4.4.2: 288 x 73) of the body "
            "and of parts without a grid of their own (the socket's cable and the motor's shaft keep 36 x 19); "
            "finer follows the object's edges closer, at about the factor squared in time at open() and a few "
            "times it in each fit");
    s.field("iterations", &SilhouettePoseNodeOptions::iterations, "silhouette extractions per level at most")
        .range(1, 1000);
    s.field("search_radius", &SilhouettePoseNodeOptions::search_radius,
            "pixels: image outline points further from the start's silhouette are ignored")
        .range(1, 10000);
    s.field("threshold", &SilhouettePoseNodeOptions::threshold,
            "grey level separating object and background, on the brightest channel; 0: the histogram's triangle threshold")
        .range(0, 255);
    s.field("outline", &SilhouettePoseNodeOptions::outline,
            "the channel thresholded for the outline: brightness (lit object, dark background) or chroma "
            "(coloured object, grey background)")
        .choices({"brightness", "chroma"});
    s.field("align_centroid", &SilhouettePoseNodeOptions::align_centroid,
            "first move each start across the line of sight onto the centroid of the image region around it "
            "(starts centimetres off; clutter beside the object misleads it)");
    s.field("initial_pose", &SilhouettePoseNodeOptions::initial_pose,
            "the object in the world (wMo) [x, y, z, rx, ry, rz], the start when no `initial` hypotheses come "
            "in; needs the camera's wMc");
    s.field("hypotheses", &SilhouettePoseNodeOptions::hypotheses, "incoming hypotheses refined, best first")
        .range(1, 100);
    s.field("history_views", &SilhouettePoseNodeOptions::history_views,
            "views whose outlines are fitted together, the current one included (the object resting, the "
            "cameras' wMc known); 1: this view alone")
        .range(1, 20);
    s.field("history_spacing_deg", &SilhouettePoseNodeOptions::history_spacing_deg,
            "a view is kept beside the older ones when its direction from the object differs from every kept "
            "one's by at least this; closer, it replaces the nearest, which leaves this view's fit too")
        .range(0, 180);
    s.field("history_min_fit", &SilhouettePoseNodeOptions::history_min_fit,
            "a view is kept for later fits only when its own fit (silhouette overlap) reaches this, and a "
            "hypothesis other than the best is fitted over the views only when its fit on this view does")
        .range(0, 1);
    s.check([](const SilhouettePoseNodeOptions& o, OptionsCheck& c) {
      if (o.levels.empty()) c.error("levels", "needs at least one level");
      for (std::size_t i = 0; i < o.levels.size(); ++i) {
        const double level = o.levels[i];
        if (!(level >= 1 && level <= 1000 && level == std::floor(level))) {
          c.error("levels", "level " + std::to_string(i + 1) + " must be a whole number of phase vectors in [1, 1000]");
          return;
        }
        if (i > 0 && level <= o.levels[i - 1]) {
          c.error("levels", "levels must rise, coarse to fine (level " + std::to_string(i + 1) + ")");
          return;
        }
      }
      const auto whole_in = [](double v, double low, double high) { return v >= low && v <= high && v == std::floor(v); };
      if (!whole_in(o.grid[0], 8, 2048) || int(o.grid[0]) % 2 != 0 || !whole_in(o.grid[1], 5, 1025))
        c.error("grid", "must be whole numbers: an even count of azimuths in [8, 2048], polar rows in [5, 1025]");
      for (double v : o.initial_pose)
        if (!std::isfinite(v)) c.error("initial_pose", "must be finite");
    });
  }
};

class SilhouettePoseNode : public Node {
 public:
  static constexpr Input<cv::Mat> kImage{"image", "the view, 8-bit grey or BGR, the object brighter than the background"};
  static constexpr Input<CameraModel> kCamera{"camera",
                                              "its intrinsics and, for initial_pose or history_views > 1, its wMc"};
  static constexpr OptionalInput<ObjectHypotheses> kInitial{
      "initial", "start poses (cMo) from another estimator; without them, initial_pose"};
  static constexpr Output<ObjectHypotheses> kHypotheses{
      "hypotheses", "the refined poses, confidence = silhouette overlap (intersection over union), best first"};

  static NodeSpec spec() {
    return NodeSpec("silhouette.Pose",
                    "Silhouette-based pose (seed 4.4, Pose2D3D): fits the object's low-pass surface model to the "
                    "image outline from a start pose, coarse to fine.")
        .ports(kImage, kCamera, kInitial, kHypotheses)
        .options<SilhouettePoseNodeOptions>();  // not concurrent: the kept views are state, in tick order
  }

  void open(const OpenContext& c) override {
    const auto& o = c.options<SilhouettePoseNodeOptions>();
    options_ = o;
    std::vector<int> levels;
    for (double level : o.levels) levels.push_back(int(level));
    model_ = std::make_unique<silhouette::SurfaceModel>(
        silhouette::SurfaceModel::of_object(o.object, levels, int(o.grid[0]), int(o.grid[1])));
    estimate_.levels = levels;
    estimate_.iterations = o.iterations;
    estimate_.search_radius = o.search_radius;
    estimate_.threshold = o.threshold;
    estimate_.align_centroid = o.align_centroid;
    estimate_.channel = o.outline == "chroma" ? silhouette::OutlineChannel::chroma : silhouette::OutlineChannel::brightness;
    joint_ = estimate_;
    joint_.levels = {levels.back()};
    joint_.align_centroid = false;
    history_.clear();
  }

  void process(ProcessContext& c) override {
    const cv::Mat& image = kImage(c);
    const CameraModel& camera = kCamera(c);
    if (image.cols != camera.width || image.rows != camera.height)
      throw std::runtime_error("silhouette.Pose: the image is " + std::to_string(image.cols) + "x" +
                               std::to_string(image.rows) + " but the camera " + std::to_string(camera.width) + "x" +
                               std::to_string(camera.height));
    std::vector<Pose> starts;
    if (const ObjectHypotheses* initial = kInitial.get(c)) {
      for (const auto& h : initial->ranked)
        if (starts.size() < std::size_t(options_.hypotheses)) starts.push_back(h.cMo);
    } else {
      if (!camera.wMc)
        throw std::runtime_error("silhouette.Pose: initial_pose is in the world, but the camera has no wMc");
      starts.push_back(camera.wMc->inverse() * Pose::from_array(options_.initial_pose));
    }
    silhouette::ImageOutline outline = silhouette::image_outline(image, camera, estimate_.threshold, estimate_.channel);
    ObjectHypotheses out;
    for (const auto& fit : silhouette::estimate_poses(outline, camera, *model_, starts, estimate_))
      out.ranked.push_back(hypothesis(fit.cMo, fit.fit, camera));
    out.rank();
    if (options_.history_views > 1 && !out.ranked.empty()) {
      if (!camera.wMc)
        throw std::runtime_error("silhouette.Pose: history_views > 1 fits views in the world, but the camera has no wMc");
      fit_over_views(out, std::move(outline), camera);
    }
    kHypotheses.send(c, std::move(out));
  }

 private:
  ObjectHypothesis hypothesis(const Pose& cMo, double fit, const CameraModel& camera) const {
    ObjectHypothesis h;
    h.object = options_.object;
    h.algorithm = "silhouette_pose";
    h.cMo = cMo;
    const Eigen::Vector3d camera_in_object = cMo.inverse().translation;
    h.theta = std::acos(std::clamp(camera_in_object.normalized().z(), -1.0, 1.0));
    h.phi = std::atan2(camera_in_object.y(), camera_in_object.x());
    const cv::Point2d centre = camera.project(cMo.translation);
    h.u = centre.x;
    h.v = centre.y;
    h.confidence = fit;
    return h;
  }

  // The hypotheses fitted again over the kept views and this one (the
  // finest level only: the single view's fit has brought it near): the best
  // and the others whose single-view fit reaches history_min_fit (a start
  // that found no outline there is not worth a fit over views), one fit for
  // single-view fits within 2 deg and 5 mm of a better one. The fits over
  // views replace the single-view ones (which are sent as they are while no
  // other view is kept): on this view alone a single-view fit
  // overlaps the outline better by construction, yet it is free in the
  // direction this view constrains weakly, which the other views fix. Then
  // this view joins the kept ones if its own fit is good, in place of a kept
  // one that looks from nearly the same direction: the kept views stay spread
  // around the object (the survey's ring), which is what constrains the fit,
  // however old.
  void fit_over_views(ObjectHypotheses& out, silhouette::ImageOutline outline, const CameraModel& camera) {
    const Pose& wMc = *camera.wMc;
    const double own_fit = out.ranked.front().confidence;
    // The kept view this one replaces, if any (only a view that will be kept
    // replaces one): it leaves this fit too.
    const Eigen::Vector3d object = (wMc * out.ranked.front().cMo).translation;
    const auto direction = [&](const CameraModel& c) { return (c.wMc->translation - object).normalized(); };
    auto replaced = history_.end();
    double nearest_angle = options_.history_spacing_deg * kPi / 180.0;
    for (auto kept = history_.begin(); own_fit >= options_.history_min_fit && kept != history_.end(); ++kept) {
      const double angle = std::acos(std::clamp(direction(kept->camera).dot(direction(camera)), -1.0, 1.0));
      if (angle < nearest_angle) {
        nearest_angle = angle;
        replaced = kept;
      }
    }
    std::vector<silhouette::OutlineView> views;
    for (auto kept = history_.begin(); kept != history_.end(); ++kept)
      if (kept != replaced) views.push_back(*kept);
    if (!views.empty()) {
      views.push_back({outline, camera});
      std::vector<silhouette::SilhouettePoseResult> single;
      for (const auto& h : out.ranked) single.push_back({h.cMo, h.confidence});
      out.ranked.clear();
      for (const auto& fit : silhouette::refit_over_views(views, *model_, single, options_.history_min_fit, joint_))
        out.ranked.push_back(hypothesis(wMc.inverse() * fit.wMo, fit.fit, camera));
      out.rank();
    }
    if (own_fit < options_.history_min_fit) return;
    if (replaced != history_.end()) history_.erase(replaced);
    history_.push_back({std::move(outline), camera});
    while (history_.size() > std::size_t(options_.history_views - 1)) history_.pop_front();
  }

  static constexpr double kPi = 3.14159265358979323846;
  SilhouettePoseNodeOptions options_;
  silhouette::SilhouettePoseOptions joint_;
  std::deque<silhouette::OutlineView> history_;
  silhouette::SilhouettePoseOptions estimate_;
  std::unique_ptr<silhouette::SurfaceModel> model_;
};

}  // namespace

void add_silhouette_pose_node(Registry& registry) { registry.add<SilhouettePoseNode>(); }

}  // namespace visatec
