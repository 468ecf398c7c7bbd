// fusion.MultiCue: multi-cue integration between algorithms and over views.
#include <cmath>
#include <optional>

#include "fusion_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/fusion/multi_cue.hpp"
#include "visatec/fusion/pose_history.hpp"

namespace visatec {
namespace {

constexpr double kDegree = M_PI / 180.0;

struct MultiCueNodeOptions {
  double position_bandwidth = 8.0;
  double depth_bandwidth = 0.03;
  double rotation_bandwidth_deg = 5.0;
  double minimum_confidence = 0.0;
  int hypotheses = 5;
  int history_views = 5;
  double forget_factor = 0.7;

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
  }
  void process(ProcessContext& c) override {
    const CameraModel& camera = kCamera(c);
    std::vector<ObjectHypotheses> estimates;
    for (const auto* port : {&kEstimates1, &kEstimates2, &kEstimates3, &kEstimates4})
      if (const ObjectHypotheses* h = port->get(c)) estimates.push_back(*h);
    if (const ObjectHypotheses* in_plane = kInPlane.get(c); in_plane && !in_plane->empty()) {
      const ObjectHypothesis* best = nullptr;
      for (const auto& e : estimates)
        if (!e.empty() && (!best || e.ranked.front().confidence > best->confidence)) best = &e.ranked.front();
      if (best) {
        ObjectHypotheses extended;
        for (const auto& h : in_plane->ranked) extended.ranked.push_back(fusion::extend_in_plane(h, *best, camera));
        estimates.push_back(std::move(extended));
      }
    }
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
  fusion::MultiCueOptions options_;
  std::optional<fusion::PoseHistory> history_;
};

}  // namespace

void add_fusion_multi_cue_node(Registry& registry) { registry.add<MultiCueNode>(); }

}  // namespace visatec
