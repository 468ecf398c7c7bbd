#include <filesystem>
#include <string>

#include "classify_nodes.hpp"
#include "visatec/classify/classifier.hpp"
#include "visatec/classify/dataset.hpp"
#include "visatec/classify/model_file.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/registry.hpp"

namespace visatec {
namespace {

// The classifier's options and the two files.
struct TrainOptions : classify::ClassifierOptions {
  std::filesystem::path data;
  std::filesystem::path model;

  template <class Schema>
  static void describe(Schema& s) {
    s.field("data", &TrainOptions::data,
            "CSV: features in the first columns, the class (a name or an integer) in the last; a header row names "
            "the features, which classify.Predict then reads from keypoint attributes")
        .required();
    s.field("model", &TrainOptions::model, "the model file to write (JSON); its folder is created")
        .required()
        .output_file();
    ClassifierOptions::describe_fields<TrainOptions>(s);
    s.check([](const TrainOptions& o, OptionsCheck& c) {
      try {
        const classify::Dataset d = classify::read_csv(o.data);
        if (d.classes() < 2)
          c.error("data", std::string("'") + o.data.string() + "' has one class only ('" + d.class_names.front() + "')");
        if (o.network == classify::ModelKind::Rbf && o.hidden > d.size())
          c.error("hidden", std::to_string(o.hidden) + " RBF centres for " + std::to_string(d.size()) + " samples in '" +
                                o.data.string() + "'");
      } catch (const classify::DataError& e) {
        c.error("data", e.what());
      }
    });
  }
};

class TrainNode : public Node {
 public:
  static constexpr Output<std::string> kModel{"model", "the path of the written model"};
  static constexpr Output<std::int64_t> kTrainingErrors{"training_errors", "misclassified training samples"};
  static constexpr Output<double> kTrainingAccuracy{"training_accuracy", "correct fraction of the training data"};

  static NodeSpec spec() {
    return NodeSpec("classify.Train",
                    "Trains a classifier (seed 3.1: hypersphere perceptrons SLHP and MLHP, perceptrons SLP and MLP, "
                    "or an RBF network) on a CSV of feature vectors and class labels, writes the model file, "
                    "outputs once and ends the stream.")
        .ports(kModel, kTrainingErrors, kTrainingAccuracy)
        .options<TrainOptions>();
  }
  void open(const OpenContext& c) override { options_ = c.options<TrainOptions>(); }
  void process(ProcessContext& c) override {
    const classify::Dataset data = classify::read_csv(options_.data);
    classify::ClassifierTraining report;
    const classify::Classifier classifier = classify::train_classifier(data, options_, &report);
    if (options_.model.has_parent_path()) std::filesystem::create_directories(options_.model.parent_path());
    classify::save_model(classifier, options_.model);
    kModel.send(c, options_.model.string());
    kTrainingErrors.send(c, std::int64_t(report.training_errors));
    kTrainingAccuracy.send(c, 1.0 - double(report.training_errors) / double(data.size()));
    c.end_of_stream();
  }

 private:
  TrainOptions options_;
};

}  // namespace

void add_train_node(Registry& registry) { registry.add<TrainNode>(); }

}  // namespace visatec
