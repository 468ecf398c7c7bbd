// image.Read: a file, a directory or a glob, one image per tick.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "image_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/node.hpp"
#include "visatec/image/image_paths.hpp"

namespace visatec::image {

namespace {

struct ReadOptions {
  std::filesystem::path path;
  bool grayscale = false;
  std::int64_t loop = 1;

  template <class Schema>
  static void describe(Schema& s) {
    s.field("path", &ReadOptions::path,
            "a file, a directory or a glob such as images/*.png; relative to the graph file")
        .required();
    s.field("grayscale", &ReadOptions::grayscale, "read as one-channel grey");
    s.field("loop", &ReadOptions::loop, "how many times to go through the files").minimum(1);
    s.check([](const ReadOptions& o, OptionsCheck& c) {
      const std::vector<std::filesystem::path> files = expand_image_paths(o.path.string());
      if (files.empty()) {
        c.error("path", "no images match '" + o.path.string() + "'");
        return;
      }
      // A file no decoder takes would stop the run at its tick: name it now.
      std::size_t unreadable = 0;
      std::string first;
      for (const auto& file : files)
        if (!cv::haveImageReader(file.string()) && unreadable++ == 0) first = file.string();
      if (unreadable == 1) c.error("path", "'" + first + "' is not an image OpenCV can read");
      else if (unreadable > 1)
        c.error("path", std::to_string(unreadable) + " of the " + std::to_string(files.size()) +
                            " files are not images OpenCV can read, the first '" + first + "'");
    });
  }
};

class ReadNode : public Node {
 public:
  static constexpr Output<cv::Mat> kImage{"image", "the image (8-bit BGR, or grey with grayscale: true)"};
  static constexpr Output<std::string> kPath{"path", "the file it came from"};

  static NodeSpec spec() {
    return NodeSpec("image.Read", "Reads images from a file, a directory or a glob (sorted by name), one per tick; "
                                  "the stream ends after the last one.")
        .ports(kImage, kPath)
        .options<ReadOptions>();
  }
  void open(const OpenContext& c) override {
    const auto& o = c.options<ReadOptions>();
    files_ = expand_image_paths(o.path.string());
    // The check found files: they went away since.
    if (files_.empty()) throw std::runtime_error("no images match '" + o.path.string() + "'");
    flags_ = o.grayscale ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR;
    total_ = files_.size() * std::size_t(o.loop);
  }
  void process(ProcessContext& c) override {
    const auto& file = files_[next_ % files_.size()];
    cv::Mat image = cv::imread(file.string(), flags_);
    if (image.empty()) throw std::runtime_error("cannot read image '" + file.string() + "'");
    kImage.send(c, std::move(image));
    kPath.send(c, file.string());
    if (++next_ >= total_) c.end_of_stream();
  }

 private:
  std::vector<std::filesystem::path> files_;
  int flags_ = cv::IMREAD_COLOR;
  std::size_t total_ = 0;
  std::size_t next_ = 0;
};

}  // namespace

void add_read_node(Registry& registry) { registry.add<ReadNode>(); }

}  // namespace visatec::image
