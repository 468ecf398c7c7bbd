// image.Read and image.Write.
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include "image_nodes_detail.hpp"
#include "visatec/engine/builtin_types.hpp"

namespace visatec::detail {

namespace {

class ReadNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("image.Read", "Reads images from a file, a directory or a glob (sorted by name), one per tick; "
                                  "the stream ends after the last one.")
        .output<cv::Mat>("image", "the image (8-bit BGR, or grey with grayscale: true)")
        .output<std::string>("path", "the file it came from")
        .required_param("path", ParamType::String,
                        "a file, a directory or a glob such as images/*.png; relative to the graph file")
        .param("grayscale", false, "read as one-channel grey")
        .param("loop", int(1), "how many times to go through the files")
        .minimum(1);
  }
  void open(const OpenContext& context) override {
    const std::string pattern = context.resolve_path(context.params().get_string("path")).string();
    files_ = expand_image_paths(pattern);
    if (files_.empty()) throw std::runtime_error("no images match '" + pattern + "'");
    grayscale_ = context.params().get_bool("grayscale");
    loops_ = context.params().get_int("loop");
  }
  void process(ProcessContext& context) override {
    const std::size_t total = files_.size() * std::size_t(loops_);
    const auto& file = files_[next_ % files_.size()];
    cv::Mat image = cv::imread(file.string(), grayscale_ ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    if (image.empty()) throw std::runtime_error("cannot read image '" + file.string() + "'");
    context.output("image", std::move(image));
    context.output("path", file.string());
    if (++next_ >= total) context.end_of_stream();
  }

 private:
  std::vector<std::filesystem::path> files_;
  bool grayscale_ = false;
  std::int64_t loops_ = 1;
  std::size_t next_ = 0;
};

class WriteNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("image.Write", "Writes each image to a file; the format follows the extension.")
        .input<cv::Mat>("image", "the image; float images are written as they are where the format allows")
        .required_param("path", ParamType::String,
                        "file pattern with {tick} or {tick:04}, e.g. out/edges_{tick:04}.png; folders are "
                        "created; relative to the graph file")
        .concurrent();
  }
  void open(const OpenContext& context) override {
    pattern_ = context.resolve_path(context.params().get_string("path")).string();
  }
  void process(ProcessContext& context) override {
    const std::filesystem::path file = format_tick_path(pattern_, context.tick());
    if (file.has_parent_path()) {
      std::error_code ec;
      std::filesystem::create_directories(file.parent_path(), ec);
      if (ec) throw std::runtime_error("cannot create folder '" + file.parent_path().string() + "': " + ec.message());
    }
    bool written = false;
    try {
      written = cv::imwrite(file.string(), context.input<cv::Mat>("image"));
    } catch (const cv::Exception& e) {
      throw std::runtime_error("cannot write '" + file.string() + "': " + e.msg);
    }
    if (!written) throw std::runtime_error("cannot write '" + file.string() + "'");
  }

 private:
  std::string pattern_;
};

}  // namespace

void register_image_io_nodes(Registry& registry) {
  registry.add<ReadNode>();
  registry.add<WriteNode>();
}

}  // namespace visatec::detail
