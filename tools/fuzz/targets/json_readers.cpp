// Fuzz target: the JSON and CSV readers. The first byte picks the reader:
//   0: keypoints JSON (features.WriteJson's files, read_keypoints_json);
//   1: hypotheses JSON (pose.WriteJson's files, hypotheses_from_json);
//   2: a classifier model file (classify.Train's, model_from_json), then a
//      prediction with the model read;
//   3: a classifier data set CSV (parse_csv).
// Every failure must be the reader's error naming its file or source.
#include <string>

#include <Eigen/Core>

#include "fuzz_support.hpp"
#include "visatec/classify/dataset.hpp"
#include "visatec/classify/model_file.hpp"
#include "visatec/features/keypoint_json.hpp"
#include "visatec/pose/hypotheses_json.hpp"

namespace {

using namespace visatec;
const std::string kSource = "fuzz-input";

void keypoints(const std::string& input) {
  const auto file = fuzz::scratch_folder() / "keypoints.json";
  fuzz::write_file(file, input);
  std::int64_t tick = 0;
  try {
    features::read_keypoints_json(file, &tick);
  } catch (const std::runtime_error& e) {
    fuzz::require_names(e, file.string());
  }
}

void hypotheses(const std::string& input) {
  std::int64_t tick = 0;
  try {
    pose::hypotheses_from_json(input, kSource, &tick);
  } catch (const std::runtime_error& e) {
    fuzz::require_names(e, kSource);
  }
}

void model(const std::string& input) {
  classify::Classifier classifier;
  try {
    classifier = classify::model_from_json(input, kSource);
  } catch (const classify::ModelError& e) {
    fuzz::require_names(e, kSource);
    return;
  }
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(classifier.inputs());
  classifier.predict(x);
}

void data_set(const std::string& input) {
  try {
    classify::parse_csv(input, kSource);
  } catch (const classify::DataError& e) {
    fuzz::require_names(e, kSource);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string input(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0] % 4) {
    case 0: keypoints(input); break;
    case 1: hypotheses(input); break;
    case 2: model(input); break;
    default: data_set(input); break;
  }
  return 0;
}
