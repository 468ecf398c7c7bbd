#include <filesystem>
#include <string>

#include <spdlog/spdlog.h>

#include "features_nodes.hpp"
#include "visatec/engine/formats/keypoints.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/image/image_paths.hpp"
#include "visatec/features/keypoint_json.hpp"

namespace visatec {
namespace {

struct KeypointsWriteJsonOptions {
  std::filesystem::path path;

  template <class Schema>
  static void describe(Schema& s) {
    using O = KeypointsWriteJsonOptions;
    s.field("path", &O::path,
            "file pattern with {tick} or {tick:06}, relative to the graph's folder; folders are created")
        .required();
    s.rule("path", [](const O& o) -> std::string {
      if (o.path.string().find("{tick") != std::string::npos) return {};
      return "'" + o.path.string() + "' has no {tick}: every tick would overwrite it";
    });
  }
};

class WriteJsonNode : public Node {
 public:
  static constexpr Input<Keypoints> kKeypoints{"keypoints", "keypoints to write"};

  static NodeSpec spec() {
    return NodeSpec("features.KeypointsWriteJson",
                    "Writes keypoints to one JSON file per tick: {\"tick\": N, \"keypoints\": [{\"x\", \"y\", "
                    "\"response\", ...attributes}]}")
        .ports(kKeypoints)
        .options<KeypointsWriteJsonOptions>();
  }
  void open(const OpenContext& c) override { pattern_ = c.options<KeypointsWriteJsonOptions>().path.string(); }
  void process(ProcessContext& c) override {
    const std::filesystem::path path = format_tick_path(pattern_, c.tick());
    features::write_keypoints_json(path, c.tick(), kKeypoints(c));
    spdlog::debug("features.KeypointsWriteJson: wrote {}", path.string());
  }

 private:
  std::string pattern_;
};

}  // namespace

void add_keypoints_write_json_node(Registry& registry) { registry.add<WriteJsonNode>(); }

}  // namespace visatec
