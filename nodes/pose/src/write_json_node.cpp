// pose.WriteJson: one JSON file of hypotheses per tick.
#include <fstream>

#include "pose_nodes.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/image/image_paths.hpp"
#include "visatec/pose/hypotheses_json.hpp"

namespace visatec {
namespace {

struct WriteJsonOptions {
  std::filesystem::path path;

  template <class Schema>
  static void describe(Schema& s) {
    s.field("path", &WriteJsonOptions::path,
            "file pattern with {tick} or {tick:06}, e.g. out/hypotheses_{tick:06}.json; folders are created")
        .required()
        .output_file({".json"});
    s.rule("path", [](const WriteJsonOptions& o) -> std::string {
      return o.path.string().find("{tick") == std::string::npos ? "has no {tick}: every tick would overwrite the file"
                                                                 : "";
    });
  }
};

class WriteJsonNode : public Node {
 public:
  static constexpr Input<ObjectHypotheses> kHypotheses{"hypotheses", "the hypotheses to write"};

  static NodeSpec spec() {
    return NodeSpec("pose.WriteJson",
                    "Writes each tick's hypotheses as one JSON file: {\"tick\", \"hypotheses\": [{\"object\", "
                    "\"algorithm\", \"cMo\", \"theta\", \"phi\", \"alpha\", \"scale\", \"u\", \"v\", "
                    "\"confidence\"}]} (metres, radians, pixels).")
        .ports(kHypotheses)
        .options<WriteJsonOptions>()
        .concurrent();  // one file per tick
  }
  void open(const OpenContext& c) override { pattern_ = c.options<WriteJsonOptions>().path.string(); }
  void process(ProcessContext& c) override {
    const std::filesystem::path file = format_tick_path(pattern_, c.tick());
    if (file.has_parent_path()) {
      std::error_code ec;
      std::filesystem::create_directories(file.parent_path(), ec);
      if (ec) throw std::runtime_error("cannot create folder '" + file.parent_path().string() + "': " + ec.message());
    }
    std::ofstream out(file, std::ios::trunc);
    out << pose::hypotheses_json(c.tick(), kHypotheses(c));
    if (!out.flush()) throw std::runtime_error("cannot write '" + file.string() + "'");
  }

 private:
  std::string pattern_;
};

}  // namespace

void add_hypotheses_write_json_node(Registry& registry) { registry.add<WriteJsonNode>(); }

}  // namespace visatec
