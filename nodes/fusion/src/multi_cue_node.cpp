// fusion.MultiCue: multi-cue integration between algorithms and over views.
#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>

#include "fusion_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/fusion/corrupt_hypotheses.hpp"
#include "visatec/fusion/cue_names.hpp"
#include "visatec/fusion/multi_cue.hpp"
#include "visatec/fusion/pose_history.hpp"

namespace visatec {
namespace {

constexpr double kDegree = M_PI / 180.0;
const std::vector<std::string> kCueInputs = {"estimates_1", "estimates_2", "estimates_3", "estimates_4", "in_plane"};

struct MultiCueNodeOptions {
  double position_bandwidth = 8.0;
  double depth_bandwidth = 0.03;
  double rotation_bandwidth_deg = 5.0;
  double minimum_confidence = 0.0;
  int hypotheses = 5;
  int history_views = 5;
  double forget_factor = 0.7;
  std::string ignore;
  std::string corrupt;
  std::int64_t corrupt_from = 0;
  double corrupt_rotation_deg = 20.0;

  fusion::MultiCueOptions multi_cue() const {
    fusion::MultiCueOptions m;
    m.position_bandwidth = position_bandwidth;
    m.depth_bandwidth = depth_bandwidth;
    m.rotation_bandwidth = rotation_bandwidth_deg * kDegree;
    m.minimum_confidence = minimum_confidence;
    m.hypotheses = std::size_t(hypotheses);
    return m;
  }
  fusion::PoseHistoryOptions history() const { return {forget_factor, std::size_t(history_views)}; }

  template <class Schema>
  static void describe(Schema& s) {
    s.field("position_bandwidth", &MultiCueNodeOptions::position_bandwidth,
            "mean-shift bandwidth of the image position, pixels")
        .range(0.01, 1000);
    s.field("depth_bandwidth", &MultiCueNodeOptions::depth_bandwidth, "mean-shift bandwidth of the depth, metres")
        .range(1e-5, 10);
    s.field("rotation_bandwidth_deg", &MultiCueNodeOptions::rotation_bandwidth_deg,
            "mean-shift bandwidth of the rotation, degrees")
        .range(0.01, 28);
    s.field("minimum_confidence", &MultiCueNodeOptions::minimum_confidence,
            "estimator hypotheses below this confidence are left out")
        .range(0, 1);
    s.field("hypotheses", &MultiCueNodeOptions::hypotheses, "fused hypotheses per tick, best first").range(1, 100);
    s.field("history_views", &MultiCueNodeOptions::history_views,
            "views integrated, the current one included (seed 4.5.3); 1: no history")
        .range(1, 1000);
    s.field("forget_factor", &MultiCueNodeOptions::forget_factor,
            "weight of an estimate one step older, raised to the power of its age (seed 4.5.3: 0.7)")
        .range(1e-6, 1);
    s.field("ignore", &MultiCueNodeOptions::ignore,
            "comma-separated inputs left out of the integration, e.g. \"estimates_2, in_plane\" (the seed's "
            "configurations, 6.4.4); \"\": none");
    s.field("corrupt", &MultiCueNodeOptions::corrupt,
            "EXPERIMENT AID (seed figs. 6.19-6.21 bottom): the input made to fail on purpose, its hypotheses turned "
            "by corrupt_rotation_deg from tick corrupt_from on; \"\": none");
    s.field("corrupt_from", &MultiCueNodeOptions::corrupt_from, "the first tick (from 0) the corrupt input is wrong")
        .minimum(0);
    s.field("corrupt_rotation_deg", &MultiCueNodeOptions::corrupt_rotation_deg,
            "how far the corrupt input's rotations are turned, degrees (about the object's x + z axis)")
        .range(0, 180);
    s.check([](const MultiCueNodeOptions& o, OptionsCheck& c) {
      try {
        fusion::parse_cue_names(o.ignore, kCueInputs);
      } catch (const std::invalid_argument& e) {
        c.error("ignore", e.what());
      }
      try {
        if (fusion::parse_cue_names(o.corrupt, kCueInputs).size() > 1) c.error("corrupt", "names one input at most");
      } catch (const std::invalid_argument& e) {
        c.error("corrupt", e.what());
      }
    });
  }
};

class MultiCueNode : public Node {
 public:
  static constexpr Input<CameraModel> kCamera{"camera", "the camera of the estimates, with its pose wMc for history"};
  static constexpr OptionalInput<ObjectHypotheses> kEstimates1{"estimates_1", "a 3D estimator's hypotheses"};
  static constexpr OptionalInput<ObjectHypotheses> kEstimates2{"estimates_2", "a 3D estimator's hypotheses"};
  static constexpr OptionalInput<ObjectHypotheses> kEstimates3{"estimates_3", "a 3D estimator's hypotheses"};
  static constexpr OptionalInput<ObjectHypotheses> kEstimates4{"estimates_4", "a 3D estimator's hypotheses"};
  static constexpr OptionalInput<ObjectHypotheses> kInPlane{
      "in_plane", "the 2D algorithm's hypotheses, extended to 6-DOF with the best 3D one (seed 4.5.2, state 4)"};
  static constexpr Output<ObjectHypotheses> kHypotheses{"hypotheses", "the fused hypotheses, best first"};

  static NodeSpec spec() {
    return NodeSpec("fusion.MultiCue",
                    "Multi-cue integration (seed 4.5): a confidence-weighted mean-shift over the hypotheses of all "
                    "estimators and of the last views, moved to the current camera (eq. 4.15) with a forget factor.")
        .ports(kCamera, kEstimates1, kEstimates2, kEstimates3, kEstimates4, kInPlane, kHypotheses)
        .options<MultiCueNodeOptions>();
  }
  void open(const OpenContext& c) override {
    const auto& o = c.options<MultiCueNodeOptions>();
    options_ = o.multi_cue();
    history_.emplace(o.history());
    const auto ignored = fusion::parse_cue_names(o.ignore, kCueInputs);
    ignored_ = std::set<std::string>(ignored.begin(), ignored.end());
    const auto corrupt = fusion::parse_cue_names(o.corrupt, kCueInputs);
    corrupt_ = corrupt.empty() ? "" : corrupt.front();
    corrupt_from_ = o.corrupt_from;
    corrupt_angle_ = o.corrupt_rotation_deg * kDegree;
  }
  void process(ProcessContext& c) override {
    const CameraModel& camera = kCamera(c);
    std::vector<ObjectHypotheses> estimates;
    for (const auto* port : {&kEstimates1, &kEstimates2, &kEstimates3, &kEstimates4})
      if (const ObjectHypotheses* h = port->get(c); h && !ignored_.count(port->name))
        estimates.push_back(corrupted(port->name, *h, camera, c.tick()));
    std::optional<ObjectHypotheses> in_plane;
    if (const ObjectHypotheses* given = kInPlane.get(c); given && !ignored_.count(kInPlane.name))
      in_plane = corrupted(kInPlane.name, *given, camera, c.tick());
    estimates = fusion::with_in_plane(std::move(estimates), in_plane ? &*in_plane : nullptr, camera);
    std::vector<fusion::Cue> cues;
    double reference = 0.0;  // the current view's cues
    if (camera.wMc) {
      history_->add(c.tick(), camera, std::move(estimates));
      cues = history_->cues();
      reference = history_->current_weight();
    } else {
      for (auto& e : estimates) cues.push_back({std::move(e), 1.0});
    }
    kHypotheses.send(c, fusion::integrate_cues(cues, camera, options_, reference));
  }

 private:
  ObjectHypotheses corrupted(const char* input, const ObjectHypotheses& h, const CameraModel& camera,
                             std::int64_t tick) const {
    if (corrupt_ != input || tick < corrupt_from_) return h;
    return fusion::corrupt_hypotheses(h, corrupt_angle_, camera);
  }

  std::set<std::string> ignored_;
  std::string corrupt_;
  std::int64_t corrupt_from_ = 0;
  double corrupt_angle_ = 0.0;
  fusion::MultiCueOptions options_;
  std::optional<fusion::PoseHistory> history_;
};

}  // namespace

void add_fusion_multi_cue_node(Registry& registry) { registry.add<MultiCueNode>(); }

}  // namespace visatec
