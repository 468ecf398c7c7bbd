#pragma once
// NodeHarness: runs one node outside any graph, for unit tests of node adapters.
//
//   visatec::Registry registry; visatec::register_image_nodes(registry);
//   visatec::testing::NodeHarness blur(registry, "image.GaussianBlur", {{"sigma", 2.0}});
//   blur.set_input("image", image);
//   blur.process();
//   const cv::Mat& out = blur.output<cv::Mat>("image");
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "visatec/engine/node.hpp"
#include "visatec/engine/registry.hpp"

namespace visatec::testing {

class NodeHarness {
 public:
  // Fills defaults, checks every parameter against the contract and runs the
  // node type's own option checks, as the graph loader does (throws
  // ParamError with every reason), then opens the node.
  NodeHarness(const Registry& registry, const std::string& type,
              std::map<std::string, ParamValue> params = {},
              std::filesystem::path graph_dir = std::filesystem::current_path());
  ~NodeHarness();

  void set_input(const std::string& name, Value value);
  template <class T>
  void set_input(const std::string& name, T value) {
    set_input(name, Value::make<T>(std::move(value)));
  }
  // Runs process() for one tick; inputs stay set, outputs are replaced.
  // Returns true when the node asked to stop (end of stream).
  bool process();
  std::int64_t tick() const { return tick_; }

  const Value& output_value(const std::string& name) const;
  template <class T>
  const T& output(const std::string& name) const {
    return output_value(name).get<T>();
  }
  Node& node() { return *node_; }
  const NodeSpec& spec() const { return *spec_; }
  void close();

 private:
  const NodeSpec* spec_;
  std::unique_ptr<Node> node_;
  std::vector<Value> inputs_;
  std::vector<Value> outputs_;
  std::int64_t tick_ = 0;
  bool closed_ = false;
};

}  // namespace visatec::testing
