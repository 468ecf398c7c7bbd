// image.Write: one file per tick, named by a pattern with {tick}.
#include <filesystem>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "image_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/node.hpp"
#include "visatec/image/image_paths.hpp"

namespace visatec::image {

namespace {

struct WriteOptions {
  std::filesystem::path path;

  template <class Schema>
  static void describe(Schema& s) {
    s.field("path", &WriteOptions::path,
            "file pattern with {tick} or {tick:04}, e.g. out/edges_{tick:04}.png; folders are created; relative "
            "to the graph file")
        .required();
    s.check([](const WriteOptions& o, OptionsCheck& c) {
      // The encoder follows the extension: an unknown one fails every tick.
      const std::string pattern = o.path.string();
      if (!cv::haveImageWriter(format_tick_path(pattern, 0)))
        c.error("path", "'" + pattern + "' has no extension OpenCV can write (.png, .jpg, .tif, ...)");
    });
  }
};

class WriteNode : public Node {
 public:
  static constexpr Input<cv::Mat> kImage{"image",
                                         "the image; float images are written as they are where the format allows"};

  static NodeSpec spec() {
    return NodeSpec("image.Write", "Writes each image to a file; the format follows the extension.")
        .ports(kImage)
        .options<WriteOptions>()
        .concurrent();
  }
  void open(const OpenContext& c) override { pattern_ = c.options<WriteOptions>().path.string(); }
  void process(ProcessContext& c) override {
    const std::filesystem::path file = format_tick_path(pattern_, c.tick());
    if (file.has_parent_path()) {
      std::error_code ec;
      std::filesystem::create_directories(file.parent_path(), ec);
      if (ec) throw std::runtime_error("cannot create folder '" + file.parent_path().string() + "': " + ec.message());
    }
    bool written = false;
    try {
      written = cv::imwrite(file.string(), kImage(c));
    } catch (const cv::Exception& e) {
      throw std::runtime_error("cannot write '" + file.string() + "': " + e.msg);
    }
    if (!written) throw std::runtime_error("cannot write '" + file.string() + "'");
  }

 private:
  std::string pattern_;
};

}  // namespace

void add_write_node(Registry& registry) { registry.add<WriteNode>(); }

}  // namespace visatec::image
