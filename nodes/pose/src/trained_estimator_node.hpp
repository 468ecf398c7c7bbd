#pragma once
// The node over one trained estimator of a knowledge base (pose.LogPolar,
// pose.TwoD): inputs image and camera, output the ranked hypotheses. A missing
// or malformed knowledge base, one without this estimator's database, and a
// database that is truncated, corrupt or of another version are refused at
// validate time at the `knowledge` parameter.
#include <filesystem>
#include <memory>
#include <string>

#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/object_hypotheses.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/knowledge/database_file.hpp"
#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/knowledge/training.hpp"
#include "visatec/pose/pose_estimators.hpp"

namespace visatec::pose {

// Estimators that can rank their hypotheses by location (location_ranking.hpp).
template <class Estimator>
concept RanksByLocation = requires(Estimator& e) { e.set_rank_by_location(true); };

template <class Estimator>
struct TrainedEstimatorOptions {
  std::filesystem::path knowledge;
  int hypotheses = 5;
  bool rank_by_location = false;

  template <class Schema>
  static void describe(Schema& s) {
    using O = TrainedEstimatorOptions;
    s.field("knowledge", &O::knowledge, "the knowledge base's folder (knowledge.Train)").required().existing_path();
    s.field("hypotheses", &O::hypotheses, "hypotheses per image (seed 4.5.1: five)").range(1, 100);
    if constexpr (RanksByLocation<Estimator>)
      s.field("rank_by_location", &O::rank_by_location,
              "each object location's best hypothesis first, then the alternatives (several objects in one image, "
              "seed fig. 4.10); false: by confidence");
    s.check([](const O& o, OptionsCheck& c) {
      std::error_code missing;
      if (!std::filesystem::exists(o.knowledge, missing)) return;  // said by existing_path()
      try {
        const knowledge::KnowledgeBase base = knowledge::read_knowledge_base(o.knowledge);
        const knowledge::TrainedEstimator* trained = base.find_estimator(Estimator::kName);
        if (!trained) {
          c.error("knowledge", "the knowledge base '" + o.knowledge.string() + "' has no '" +
                                   std::string(Estimator::kName) + "' database (train it with estimators: [" +
                                   Estimator::kName + "])");
          return;
        }
        // The container alone: magic, kind, version, size and checksum.
        knowledge::read_database(o.knowledge / trained->database, Estimator::kName, Estimator::kVersion);
      } catch (const std::exception& e) {
        c.error("knowledge", e.what());
      }
    });
  }
};

// Traits: Estimator, and static constexpr const char* type and description.
template <class Traits>
class TrainedEstimatorNode : public Node {
 public:
  using Options = TrainedEstimatorOptions<typename Traits::Estimator>;
  static constexpr Input<cv::Mat> kImage{"image", "the view, 8-bit grey or BGR"};
  static constexpr Input<CameraModel> kCamera{"camera", "its intrinsics"};
  static constexpr Output<ObjectHypotheses> kHypotheses{"hypotheses", "ranked object hypotheses, best first"};

  static NodeSpec spec() {
    return NodeSpec(Traits::type, Traits::description)
        .ports(kImage, kCamera, kHypotheses)
        .template options<Options>()
        .concurrent();  // estimate() is const
  }
  void open(const OpenContext& c) override {
    const auto& o = c.template options<Options>();
    estimator_ = knowledge::load_estimator(o.knowledge, Traits::Estimator::kName, pose_estimators());
    if constexpr (RanksByLocation<typename Traits::Estimator>)
      dynamic_cast<typename Traits::Estimator&>(*estimator_).set_rank_by_location(o.rank_by_location);
    count_ = std::size_t(o.hypotheses);
  }
  void process(ProcessContext& c) override { kHypotheses.send(c, estimator_->estimate(kImage(c), kCamera(c), count_)); }

 private:
  std::unique_ptr<knowledge::TrainableEstimator> estimator_;
  std::size_t count_ = 5;
};

}  // namespace visatec::pose
