// knowledge.Estimate: one trained estimator of a knowledge base on each image.
#include "knowledge_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/object_hypotheses.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/knowledge/training.hpp"
#include "visatec/pose/pose_estimators.hpp"

namespace visatec {
namespace {

struct EstimateOptions {
  std::filesystem::path knowledge;
  std::string estimator = "ncc_nearest_view";
  int hypotheses = 5;

  template <class Schema>
  static void describe(Schema& s) {
    s.field("knowledge", &EstimateOptions::knowledge, "the knowledge base's folder (knowledge.Train)")
        .required()
        .existing_path();
    s.field("estimator", &EstimateOptions::estimator, "the trained estimator to run");
    s.field("hypotheses", &EstimateOptions::hypotheses, "hypotheses per image (seed 4.5.1: five)").range(1, 100);
    s.check([](const EstimateOptions& o, OptionsCheck& c) {
      std::error_code missing;
      if (!std::filesystem::exists(o.knowledge, missing)) return;  // said by existing_path()
      try {
        const knowledge::KnowledgeBase base = knowledge::read_knowledge_base(o.knowledge);
        if (!base.find_estimator(o.estimator))
          c.error("estimator", "the knowledge base '" + o.knowledge.string() + "' has no '" + o.estimator + "' database");
      } catch (const std::exception& e) {
        c.error("knowledge", e.what());
      }
    });
  }
};

class EstimateNode : public Node {
 public:
  static constexpr Input<cv::Mat> kImage{"image", "the view, 8-bit grey or BGR"};
  static constexpr Input<CameraModel> kCamera{"camera", "its intrinsics"};
  static constexpr Output<ObjectHypotheses> kHypotheses{"hypotheses", "ranked object hypotheses, best first"};

  static NodeSpec spec() {
    return NodeSpec("knowledge.Estimate",
                    "Runs a trained estimator of a knowledge base on each image: ranked 6-DOF object hypotheses.")
        .ports(kImage, kCamera, kHypotheses)
        .options<EstimateOptions>()
        .concurrent();  // estimate() is const
  }
  void open(const OpenContext& c) override {
    const auto& o = c.options<EstimateOptions>();
    estimator_ = knowledge::load_estimator(o.knowledge, o.estimator, pose::pose_estimators());
    count_ = std::size_t(o.hypotheses);
  }
  void process(ProcessContext& c) override { kHypotheses.send(c, estimator_->estimate(kImage(c), kCamera(c), count_)); }

 private:
  std::unique_ptr<knowledge::TrainableEstimator> estimator_;
  std::size_t count_ = 5;
};

}  // namespace

void add_knowledge_estimate_node(Registry& registry) { registry.add<EstimateNode>(); }

}  // namespace visatec
