#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "classify_nodes.hpp"
#include "visatec/classify/model_file.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/keypoints.hpp"
#include "visatec/engine/registry.hpp"

namespace visatec {
namespace {

struct PredictOptions {
  std::filesystem::path model;
  std::string select;  // empty: the model's first class
  double threshold = 0.5;

  template <class Schema>
  static void describe(Schema& s) {
    s.field("model", &PredictOptions::model, "a model file written by classify.Train").required();
    s.field("select", &PredictOptions::select,
            "the class whose keypoints go to `selected` (\"object\", say); empty: the model's first class");
    s.field("threshold", &PredictOptions::threshold,
            "the least confidence of a selected keypoint (confidence 1 - 2 max |output - code|)")
        .range(0, 1);
    s.check([](const PredictOptions& o, OptionsCheck& c) {
      try {
        const classify::Classifier classifier = classify::load_model(o.model);
        const auto& names = classifier.class_names;
        if (!o.select.empty() && std::find(names.begin(), names.end(), o.select) == names.end()) {
          std::string known;
          for (const auto& n : names) known += (known.empty() ? "'" : ", '") + n + "'";
          c.error("select", "'" + o.select + "' is no class of the model (" + known + ")");
        }
      } catch (const classify::ModelError& e) {
        c.error("model", e.what());
      }
    });
  }
};

class PredictNode : public Node {
 public:
  static constexpr OptionalInput<Keypoints> kKeypoints{
      "keypoints", "keypoints with the model's features as attributes (ir1..ir9 from features.CartesianInvariants, "
                   "say)"};
  static constexpr OptionalInput<std::vector<double>> kFeatures{"features", "one feature vector"};
  static constexpr OptionalInput<cv::Mat> kDescriptors{"descriptors", "one feature vector a row, one channel"};
  static constexpr Output<Keypoints> kLabelled{
      "keypoints", "the input keypoints with attributes `class` (the class index) and `class_confidence`"};
  static constexpr Output<Keypoints> kSelected{"selected", "the keypoints of class `select` with confidence >= threshold"};
  static constexpr Output<std::int64_t> kLabel{"label", "the class index of `features`"};
  static constexpr Output<std::string> kClassName{"class_name", "the class name of `features`"};
  static constexpr Output<double> kConfidence{"confidence", "the confidence of `features`' label, 0..1"};
  static constexpr Output<std::vector<double>> kLabels{"labels", "the class index of each descriptor row"};
  static constexpr Output<std::vector<double>> kConfidences{"confidences", "the confidence of each descriptor row"};

  static NodeSpec spec() {
    return NodeSpec("classify.Predict",
                    "Labels feature vectors with a trained classifier (classify.Train): keypoints by their "
                    "attributes, e.g. object or background (seed 3), a single vector, or descriptor rows. Each input "
                    "that is present at a tick gives its outputs.")
        .ports(kKeypoints, kFeatures, kDescriptors, kLabelled, kSelected, kLabel, kClassName, kConfidence, kLabels,
               kConfidences)
        .options<PredictOptions>()
        .concurrent();
  }
  void open(const OpenContext& c) override {
    const auto& o = c.options<PredictOptions>();
    classifier_ = classify::load_model(o.model);
    threshold_ = o.threshold;
    select_ = 0;
    if (!o.select.empty())
      select_ = int(std::find(classifier_.class_names.begin(), classifier_.class_names.end(), o.select) -
                    classifier_.class_names.begin());
  }
  void process(ProcessContext& c) override {
    if (const Keypoints* keypoints = kKeypoints.get(c)) label_keypoints(c, *keypoints);
    if (const std::vector<double>* features = kFeatures.get(c)) {
      if (Eigen::Index(features->size()) != classifier_.inputs())
        throw std::runtime_error("classify.Predict: 'features' has " + std::to_string(features->size()) +
                                 " values, the model takes " + std::to_string(classifier_.inputs()));
      const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(features->data(), Eigen::Index(features->size()));
      const classify::OutputCode::Decision d = classifier_.predict(x);
      kLabel.send(c, std::int64_t(d.label));
      kClassName.send(c, classifier_.class_names[std::size_t(d.label)]);
      kConfidence.send(c, d.confidence);
    }
    if (const cv::Mat* descriptors = kDescriptors.get(c)) label_rows(c, *descriptors);
  }

 private:
  void label_keypoints(ProcessContext& c, const Keypoints& keypoints) {
    const auto& names = classifier_.feature_names;
    Eigen::MatrixXd x(Eigen::Index(keypoints.size()), classifier_.inputs());
    for (std::size_t i = 0; i < keypoints.size(); ++i)
      for (std::size_t j = 0; j < names.size(); ++j) {
        const auto& attributes = keypoints[i].attributes;
        const auto it = std::find_if(attributes.begin(), attributes.end(),
                                     [&](const auto& a) { return a.first == names[j]; });
        if (it == attributes.end())
          throw std::runtime_error("classify.Predict: keypoint " + std::to_string(i) + " has no attribute '" +
                                   names[j] + "' (the model's feature " + std::to_string(j + 1) + ")");
        x(Eigen::Index(i), Eigen::Index(j)) = it->second;
      }
    const auto decisions = keypoints.empty() ? std::vector<classify::OutputCode::Decision>() : classifier_.predict(x);
    Keypoints labelled = keypoints;
    Keypoints selected;
    for (std::size_t i = 0; i < labelled.size(); ++i) {
      auto& attributes = labelled[i].attributes;
      std::erase_if(attributes, [](const auto& a) { return a.first == "class" || a.first == "class_confidence"; });
      attributes.emplace_back("class", double(decisions[i].label));
      attributes.emplace_back("class_confidence", decisions[i].confidence);
      if (decisions[i].label == select_ && decisions[i].confidence >= threshold_) selected.push_back(labelled[i]);
    }
    kLabelled.send(c, std::move(labelled));
    kSelected.send(c, std::move(selected));
  }

  void label_rows(ProcessContext& c, const cv::Mat& descriptors) {
    if (descriptors.channels() != 1 || (!descriptors.empty() && descriptors.cols != classifier_.inputs()))
      throw std::runtime_error("classify.Predict: 'descriptors' is " + std::to_string(descriptors.rows) + " x " +
                               std::to_string(descriptors.cols) + " with " + std::to_string(descriptors.channels()) +
                               " channels, the model takes " + std::to_string(classifier_.inputs()) +
                               " columns of one channel");
    cv::Mat rows;
    descriptors.convertTo(rows, CV_64F);
    std::vector<double> labels, confidences;
    if (!rows.empty()) {
      Eigen::MatrixXd x(rows.rows, rows.cols);
      for (int i = 0; i < rows.rows; ++i)
        for (int j = 0; j < rows.cols; ++j) x(i, j) = rows.at<double>(i, j);
      for (const auto& d : classifier_.predict(x)) {
        labels.push_back(double(d.label));
        confidences.push_back(d.confidence);
      }
    }
    kLabels.send(c, std::move(labels));
    kConfidences.send(c, std::move(confidences));
  }

  classify::Classifier classifier_;
  double threshold_ = 0.5;
  int select_ = 0;
};

}  // namespace

void add_predict_node(Registry& registry) { registry.add<PredictNode>(); }

}  // namespace visatec
