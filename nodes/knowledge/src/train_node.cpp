// knowledge.Train: trains one object on the half-sphere (seed 6.1.2).
#include <array>
#include <cmath>
#include <sstream>

#include <spdlog/spdlog.h>

#include "knowledge_nodes.hpp"
#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/engine/progress_bar.hpp"
#include "visatec/knowledge/trainable_estimator.hpp"
#include "visatec/knowledge/training.hpp"
#include "visatec/pose/optimal_view.hpp"
#include "visatec/pose/pose_estimators.hpp"

namespace visatec {
namespace {

constexpr double kDegree = M_PI / 180.0;

struct TrainOptions {
  std::string object = "power_socket";
  std::filesystem::path scene;
  std::filesystem::path knowledge;
  std::string background = "black_velvet";
  std::array<double, 6> object_pose{0, 0, 0, 0, 0, 0};
  double theta_from_deg = 0, theta_to_deg = 40, theta_step_deg = 10;
  double phi_from_deg = 0, phi_to_deg = 180, phi_step_deg = 10;
  double distance = 0.4;
  double roll_deg = 0;
  int width = 320;
  int height = 240;
  double fov_deg = 40;
  bool light_a = true;
  bool light_b = true;
  int antialias = 0;
  std::string povray = "povray";
  std::string estimators;
  bool contact_sheet = true;
  bool optimal_view = false;

  std::vector<std::string> estimator_names() const {
    std::vector<std::string> names;
    std::stringstream in(estimators);
    std::string item;
    while (std::getline(in, item, ',')) {
      item.erase(0, item.find_first_not_of(" \t"));
      item.erase(item.find_last_not_of(" \t") + 1);
      if (!item.empty()) names.push_back(item);
    }
    return names;
  }

  knowledge::TrainingSettings settings() const {
    knowledge::TrainingSettings s;
    s.knowledge = knowledge;
    s.object = object;
    s.scene = scene;
    s.background = background;
    s.wMo = Pose::from_array(object_pose);
    s.grid.theta_from = theta_from_deg * kDegree;
    s.grid.theta_to = theta_to_deg * kDegree;
    s.grid.theta_step = theta_step_deg * kDegree;
    s.grid.phi_from = phi_from_deg * kDegree;
    s.grid.phi_to = phi_to_deg * kDegree;
    s.grid.phi_step = phi_step_deg * kDegree;
    s.grid.distance = distance;
    s.grid.roll = roll_deg * kDegree;
    s.camera = CameraModel::from_fov(width, height, fov_deg * kDegree);
    s.render.light_a.on = light_a;
    s.render.light_b.on = light_b;
    s.render.antialias_depth = antialias;
    s.render.povray = povray;
    s.catalog = pose::pose_estimators();
    s.estimators = estimator_names();
    s.contact_sheet = contact_sheet;
    return s;
  }

  template <class Schema>
  static void describe(Schema& s) {
    s.field("object", &TrainOptions::object, "the sim object to train").choices({"power_socket", "motor_housing", "milk_carton"});
    s.field("scene", &TrainOptions::scene, "the workplace scene (sim/scenes/workplace.pov)").required().existing_path();
    s.field("knowledge", &TrainOptions::knowledge,
            "the knowledge base's folder; an existing base of the same object and camera is extended")
        .required();
    s.field("background", &TrainOptions::background, "what the object stands on (seed 4.2.3: black velvet)")
        .choices({"black_velvet", "conveyor_belt", "calibration_plate", "cardboard_tape"});
    s.field("object_pose", &TrainOptions::object_pose,
            "wMo, where the object stands [x, y, 0, 0, 0, yaw]; its origin is the reference point");
    s.field("theta_from_deg", &TrainOptions::theta_from_deg, "the first pose angle theta (from the vertical), degrees")
        .range(0, 90);
    s.field("theta_to_deg", &TrainOptions::theta_to_deg, "the last theta, degrees (included when a step reaches it)")
        .range(0, 90);
    s.field("theta_step_deg", &TrainOptions::theta_step_deg, "theta step, degrees").minimum(0);
    s.field("phi_from_deg", &TrainOptions::phi_from_deg, "the first azimuth phi, degrees").range(-360, 360);
    s.field("phi_to_deg", &TrainOptions::phi_to_deg, "the last phi, degrees (included when a step reaches it)")
        .range(-360, 360);
    s.field("phi_step_deg", &TrainOptions::phi_step_deg, "phi step, degrees").minimum(0);
    s.field("distance", &TrainOptions::distance, "camera distance from the reference point, metres").minimum(0);
    s.field("roll_deg", &TrainOptions::roll_deg, "camera roll about its optical axis, degrees").range(-180, 180);
    s.field("width", &TrainOptions::width, "image width, pixels").range(16, 4096);
    s.field("height", &TrainOptions::height, "image height, pixels").range(16, 4096);
    s.field("fov_deg", &TrainOptions::fov_deg, "horizontal field of view, degrees").range(1, 170);
    s.field("light_a", &TrainOptions::light_a, "light A on (seed fig. 6.5)");
    s.field("light_b", &TrainOptions::light_b, "light B on");
    s.field("antialias", &TrainOptions::antialias, "POV-Ray antialias depth, 0: one ray a pixel").range(0, 9);
    s.field("povray", &TrainOptions::povray, "the povray program (a name is looked up in PATH)");
    s.field("estimators", &TrainOptions::estimators,
            "the estimators to train, comma-separated; empty: every trainable estimator");
    s.field("contact_sheet", &TrainOptions::contact_sheet, "write contact_sheet.png of the views into the base");
    s.field("optimal_view", &TrainOptions::optimal_view,
            "then choose the optimal view (seed 6.1.2: every 3D estimator on a test view in the middle of each cell of "
            "the training grid, the lowest angular error) and record it in the base; again only when this run added "
            "views");
    // The grid and the estimators as train_object() checks them, each at its parameter's line.
    s.check([](const TrainOptions& o, OptionsCheck& c) {
      std::string which;
      const std::string why = knowledge::check_training_settings(o.settings(), &which);
      if (why.empty() || which == "scene") return;  // the scene is checked from the contract
      static const std::map<std::string, std::string> parameters = {
          {"theta_from", "theta_from_deg"}, {"theta_to", "theta_to_deg"}, {"theta_step", "theta_step_deg"},
          {"phi_from", "phi_from_deg"},     {"phi_to", "phi_to_deg"},     {"phi_step", "phi_step_deg"},
          {"roll", "roll_deg"}};
      const auto renamed = parameters.find(which);
      c.error(renamed == parameters.end() ? which : renamed->second, why);
    });
  }
};

class TrainNode : public Node {
 public:
  static constexpr Output<std::string> kKnowledge{"knowledge", "the knowledge base's folder"};
  static constexpr Output<std::int64_t> kViews{"views", "views in the knowledge base"};
  static constexpr Output<std::int64_t> kRendered{"rendered", "views rendered and trained by this run"};

  static NodeSpec spec() {
    return NodeSpec("knowledge.Train",
                    "Trains a sim object (seed 6.1.2): renders it from a grid of views on the half-sphere around its "
                    "reference point and trains every trainable estimator; writes or extends the knowledge base "
                    "(BOP layout, nodes/knowledge/README.md), outputs once and ends the stream.")
        .ports(kKnowledge, kViews, kRendered)
        .options<TrainOptions>();
  }
  void open(const OpenContext& c) override { options_ = c.options<TrainOptions>(); }
  void process(ProcessContext& c) override {
    knowledge::TrainingSettings settings = options_.settings();
    ProgressBar bar("training " + options_.object);
    settings.progress = [&bar](std::size_t done, std::size_t total) { bar.update(done, total); };
    const knowledge::TrainingReport report = knowledge::train_object(settings);
    if (options_.optimal_view &&
        (report.rendered > 0 || !knowledge::read_knowledge_base(options_.knowledge).optimal_view)) {
      ProgressBar views("optimal view of " + options_.object);
      pose::OptimalViewSearch search;
      search.povray = options_.povray;
      search.progress = [&views](std::size_t done, std::size_t total) { views.update(done, total); };
      const pose::OptimalViews chosen = pose::find_optimal_view(options_.knowledge, pose::pose_estimators(), search);
      const knowledge::ViewLabel& label = chosen.overall.label;
      spdlog::info("optimal view of {}: theta {:.1f} deg, phi {:.1f} deg (between the training views, candidate {}) "
                   "by {}, angular error {:.2f} deg",
                   options_.object, label.theta / kDegree, label.phi / kDegree, chosen.overall.view,
                   chosen.overall.estimator, chosen.overall.error / kDegree);
    }
    kKnowledge.send(c, options_.knowledge.string());
    kViews.send(c, std::int64_t(report.views));
    kRendered.send(c, std::int64_t(report.rendered));
    c.end_of_stream();
  }

 private:
  TrainOptions options_;
};

}  // namespace

void add_knowledge_train_node(Registry& registry) { registry.add<TrainNode>(); }

}  // namespace visatec
