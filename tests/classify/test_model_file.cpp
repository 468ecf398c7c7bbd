// Model files: a round trip predicts the same, every damaged file is a clear
// error; CSV reading.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "visatec/classify/model_file.hpp"

using namespace visatec::classify;

namespace {

Dataset small_data() {
  return parse_csv(
      "a,b,kind\n"
      "0.0,0.1,red\n0.2,0.0,red\n0.1,0.3,red\n"
      "2.0,2.1,blue\n2.2,1.9,blue\n1.8,2.0,blue\n"
      "0.0,2.0,green\n0.2,2.2,green\n-0.1,1.9,green\n");
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("classify: a saved model loads and predicts exactly the same", "[classify][model]") {
  const Dataset data = small_data();
  const auto dir = std::filesystem::temp_directory_path() / ("visatec_classify_model_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const ModelKind model : {ModelKind::Slhp, ModelKind::Mlhp, ModelKind::Slp, ModelKind::Mlp, ModelKind::Rbf}) {
    CAPTURE(to_string(model));
    ClassifierOptions o;
    o.network = model;
    o.hidden = 3;
    o.iterations = 30;
    const Classifier c = train_classifier(data, o);
    const auto file = dir / (std::string(to_string(model)) + ".json");
    save_model(c, file);
    const Classifier loaded = load_model(file);
    CHECK(loaded.model == model);
    CHECK(loaded.class_names == data.class_names);
    CHECK(loaded.feature_names == std::vector<std::string>{"a", "b"});
    CHECK(loaded.outputs(data.features) == c.outputs(data.features));
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("classify: a corrupt model file is a clear error", "[classify][model]") {
  ClassifierOptions o;
  o.network = ModelKind::Mlhp;
  o.hidden = 2;
  o.iterations = 5;
  const std::string good = model_to_json(train_classifier(small_data(), o));
  REQUIRE_NOTHROW(model_from_json(good, "m.json"));
  auto error_of = [](const std::string& text) {
    try {
      model_from_json(text, "m.json");
    } catch (const ModelError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  using Catch::Matchers::Contains;
  CHECK_THAT(error_of(good.substr(0, good.size() / 2)), Contains("model file 'm.json'") && Contains("is not JSON"));
  CHECK_THAT(error_of(""), Contains("is not JSON"));
  // A number beyond double is nlohmann's out_of_range, not a parse_error (json_readers fuzz target).
  CHECK_THAT(error_of("{\"format\": 1e999}"), Contains("model file 'm.json'") && Contains("is not JSON"));
  CHECK_THAT(error_of("[1, 2]"), Contains("is not an object"));
  CHECK_THAT(error_of(replaced(good, "\"visatec-classifier\"", "\"other\"")),
             Contains("format: is 'other', expected 'visatec-classifier'"));
  CHECK_THAT(error_of(replaced(good, "\"version\": 1", "\"version\": 7")),
             Contains("version: is 7; this build reads version 1"));
  CHECK_THAT(error_of(replaced(good, "\"model\": \"mlhp\"", "\"model\": \"svm\"")), Contains("model: 'svm' is not"));
  CHECK_THAT(error_of(replaced(good, "\"slope\"", "\"slop\"")), Contains("slope: is missing"));
  CHECK_THAT(error_of(replaced(good, "\"neurons\": \"hypersphere\"", "\"neurons\": \"cube\"")),
             Contains("layers[0].neurons: 'cube' is not hypersphere or perceptron"));
  // A weight row one number short.
  const auto at = good.find("\"weights\": [");
  REQUIRE(at != std::string::npos);
  const auto row = good.find('[', at + 12);
  const auto comma = good.find(',', row);
  CHECK_THAT(error_of(good.substr(0, row + 1) + good.substr(comma + 1)),
             Contains("layers[0].weights[0]: has 3 numbers, expected 4"));
  CHECK_THAT(error_of(replaced(good, "\"mean\": [", "\"mean\": [\"x\", ")), Contains("standardization.mean"));
  CHECK_THAT(error_of(replaced(good, "\"classes\": [", "\"classes\": [7, ")), Contains("classes[0]: is not a string"));

  CHECK_THROWS_WITH(load_model("/nonexistent/model.json"), Contains("cannot read model file '/nonexistent/model.json'"));
}

TEST_CASE("classify: CSV data: header, names, integer labels and errors with their line", "[classify][data]") {
  const Dataset d = small_data();
  CHECK(d.size() == 9);
  CHECK(d.dimensions() == 2);
  CHECK(d.class_names == std::vector<std::string>{"red", "blue", "green"});
  CHECK(d.labels(4) == 1);
  const Dataset n = parse_csv("# a comment\n1,2,3\n4,5,1\n6,7,3\n");
  CHECK(n.feature_names == std::vector<std::string>{"x1", "x2"});
  CHECK(n.class_names == std::vector<std::string>{"1", "3"});
  CHECK(n.labels(0) == 1);
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(parse_csv("a,b,c\n1,2,x\n1,2\n", "d.csv"), Contains("d.csv:3: 2 fields, expected 3"));
  CHECK_THROWS_WITH(parse_csv("a,b,c\n1,2,x\n1,zz,y\n", "d.csv"), Contains("d.csv:3: field 2 'zz' is not a finite number"));
  CHECK_THROWS_WITH(parse_csv("a,b,c\n", "d.csv"), Contains("d.csv: no samples"));
  CHECK_THROWS_WITH(read_csv("/nonexistent.csv"), Contains("cannot read '/nonexistent.csv'"));

  const Dataset iris = read_csv(VISATEC_SOURCE_DIR "/nodes/classify/data/iris.csv");
  CHECK(iris.size() == 150);
  CHECK(iris.dimensions() == 4);
  CHECK(iris.class_names == std::vector<std::string>{"setosa", "versicolor", "virginica"});
}

TEST_CASE("classify: scaling: centred features keep their metric", "[classify][data]") {
  const Eigen::MatrixXd x = (Eigen::MatrixXd(3, 2) << 1, 10, 2, 20, 3, 60).finished();
  const Standardization centre = Standardization::fit(x, ScalingKind::Centre);
  CHECK(centre.scale == Eigen::RowVector2d(1, 1));
  CHECK(centre.apply(x).colwise().sum().norm() < 1e-12);
  const Standardization z = Standardization::fit(x, ScalingKind::Standardize);
  const Eigen::MatrixXd y = z.apply(x);
  CHECK(y.col(1).squaredNorm() / 3 == Approx(1.0));
  CHECK(Standardization::fit(x, ScalingKind::None).apply(x) == x);
}
