// classify.Train and classify.Predict: what `visatec validate` reports at the
// parameter's line, and the nodes run one at a time.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "support/validate_graph.hpp"
#include "visatec/classify/model_file.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/keypoints.hpp"
#include "visatec/engine/testing/node_harness.hpp"
#include "visatec/classify/classify_nodes.hpp"

using namespace visatec;
using Catch::Matchers::Contains;

namespace {

class KeypointSource : public Node {
 public:
  static constexpr Output<Keypoints> kKeypoints{"keypoints", "keypoints"};
  static NodeSpec spec() { return NodeSpec("test.Keypoints", "keypoints").ports(kKeypoints); }
  void process(ProcessContext& c) override {
    kKeypoints.send(c, Keypoints{});
    c.end_of_stream();
  }
};

struct Folder {
  std::filesystem::path path = std::filesystem::temp_directory_path() /
                               ("visatec_classify_nodes_" + std::to_string(::getpid()));
  Folder() { std::filesystem::create_directories(path); }
  ~Folder() { std::filesystem::remove_all(path); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path / name) << text; }
};

// Object: ir1 and ir2 near (1, 1); background around it, farther out.
const char* kTrainingCsv =
    "ir1,ir2,class\n"
    "1.0,1.1,object\n0.9,1.0,object\n1.1,0.9,object\n1.0,0.95,object\n"
    "3.0,1.0,background\n-1.0,1.0,background\n1.0,3.0,background\n1.0,-1.0,background\n"
    "2.5,2.5,background\n-0.5,-0.5,background\n2.5,-0.5,background\n-0.5,2.5,background\n";

}  // namespace

TEST_CASE("classify.Train writes a model that classify.Predict reads back", "[classify][nodes]") {
  Folder folder;
  folder.write("train.csv", kTrainingCsv);
  Registry registry;
  register_classify_nodes(registry);
  testing::NodeHarness train(registry, "classify.Train",
                             {{"data", std::string("train.csv")},
                              {"model", std::string("models/object.json")},
                              {"network", std::string("slhp")},
                              {"iterations", std::int64_t(100)},
                              {"restarts", std::int64_t(3)}},
                             folder.path);
  CHECK(train.process());  // one tick, then the end of the stream
  CHECK(train.output<std::int64_t>("training_errors") == 0);
  CHECK(train.output<double>("training_accuracy") == 1.0);
  const std::string model = train.output<std::string>("model");
  CHECK(model == (folder.path / "models/object.json").string());
  REQUIRE(std::filesystem::exists(model));

  testing::NodeHarness predict(registry, "classify.Predict",
                               {{"model", std::string("models/object.json")}, {"select", std::string("object")}},
                               folder.path);
  Keypoints keypoints(3);
  keypoints[0].attributes = {{"ir2", 1.0}, {"ir1", 1.05}};
  keypoints[1].attributes = {{"ir1", 3.5}, {"ir2", 0.0}, {"class", 7.0}};
  keypoints[2].attributes = {{"ir1", 0.95}, {"ir2", 1.05}};
  predict.set_input("keypoints", keypoints);
  predict.set_input("features", std::vector<double>{-1.5, 3.0});
  predict.set_input("descriptors", cv::Mat((cv::Mat_<float>(2, 2) << 1.0f, 1.0f, 3.0f, 3.0f)));
  predict.process();
  const auto& labelled = predict.output<Keypoints>("keypoints");
  REQUIRE(labelled.size() == 3);
  // Classes in the order of the CSV: object 0, background 1.
  CHECK(labelled[0].attribute("class", -1) == 0.0);
  CHECK(labelled[1].attribute("class", -1) == 1.0);
  CHECK(labelled[2].attribute("class", -1) == 0.0);
  CHECK(labelled[0].attribute("class_confidence", -1) > 0.5);
  int classes = 0;
  for (const auto& [name, value] : labelled[1].attributes) classes += name == "class";
  CHECK(classes == 1);  // replaced, not added twice
  CHECK(predict.output<Keypoints>("selected").size() == 2);
  CHECK(predict.output<std::int64_t>("label") == 1);
  CHECK(predict.output<std::string>("class_name") == "background");
  CHECK(predict.output<std::vector<double>>("labels") == std::vector<double>{0.0, 1.0});
  CHECK(predict.output<std::vector<double>>("confidences").size() == 2);

  // A keypoint without the model's features is named.
  predict.set_input("keypoints", Keypoints(1));
  CHECK_THROWS_WITH(predict.process(), Contains("keypoint 0 has no attribute 'ir1'"));
}

TEST_CASE("classify nodes: visatec validate refuses bad models and data at their line", "[classify][nodes]") {
  Folder folder;
  folder.write("train.csv", kTrainingCsv);
  folder.write("one_class.csv", "a,b,c\n1,2,x\n3,4,x\n");
  folder.write("broken.json", "{\"format\": \"visatec-classifier\", \"version\": 1, \"model\": \"mlhp\"");
  classify::ClassifierOptions o;
  o.network = classify::ModelKind::Mlhp;
  o.hidden = 2;
  o.iterations = 5;
  classify::save_model(classify::train_classifier(classify::read_csv(folder.path / "train.csv"), o),
                       folder.path / "good.json");
  Registry registry;
  register_classify_nodes(registry);
  registry.add<KeypointSource>();
  // Predict's parameters start on line 6, after six spaces.
  auto predict = [&](const std::string& params) {
    return test::validate_graph(registry,
                                "nodes:\n"
                                "  source: {type: test.Keypoints}\n"
                                "  predict:\n"
                                "    type: classify.Predict\n"
                                "    params:\n" +
                                    params + "    inputs: {keypoints: source.keypoints}\n",
                                folder.path);
  };
  CHECK(predict("      model: good.json\n      select: background\n").empty());
  const std::string at = "error: node 'predict' (classify.Predict): parameter ";
  CHECK_THAT(predict("      model: missing.json\n"),
             Contains("graph.yaml:6:14: " + at + "'model': ") && Contains("cannot read model file") &&
                 Contains("missing.json"));
  CHECK_THAT(predict("      model: broken.json\n"),
             Contains("graph.yaml:6:14: " + at + "'model': ") && Contains("is not JSON"));
  CHECK_THAT(predict("      model: good.json\n      select: cat\n"),
             Contains("graph.yaml:7:15: " + at + "'select': 'cat' is no class of the model ('object', 'background')"));

  // Train's parameters start on line 4.
  auto train = [&](const std::string& params) {
    return test::validate_graph(registry,
                                "nodes:\n"
                                "  train:\n"
                                "    type: classify.Train\n"
                                "    params:\n" +
                                    params,
                                folder.path);
  };
  const std::string model = "      model: out/model.json\n";
  CHECK(train("      data: train.csv\n" + model).empty());
  const std::string train_at = "error: node 'train' (classify.Train): parameter ";
  CHECK_THAT(train("      data: nothing.csv\n" + model),
             Contains("graph.yaml:5:13: " + train_at + "'data': cannot read") && Contains("nothing.csv"));
  CHECK_THAT(train("      data: one_class.csv\n" + model),
             Contains("graph.yaml:5:13: " + train_at + "'data': ") && Contains("has one class only ('x')"));
  CHECK_THAT(train("      data: train.csv\n" + model + "      network: rbf\n      hidden: 40\n"),
             Contains("graph.yaml:8:15: " + train_at + "'hidden': 40 RBF centres for 12 samples"));
  CHECK_THAT(train("      data: train.csv\n" + model + "      loss: cross_entropy\n"),
             Contains("graph.yaml:7:13: " + train_at + "'loss': cross_entropy needs optimizer: rprop"));
  CHECK_THAT(train("      data: train.csv\n      model: .\n"),
             Contains("graph.yaml:6:14: " + train_at + "'model': ") && Contains("is a folder"));
  CHECK_THAT(train("      data: train.csv\n" + model + "      network: svm\n"),
             Contains("graph.yaml:7:16: ") && Contains("network"));
}
