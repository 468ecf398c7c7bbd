// image.Capture: frames from a real camera (OpenCV VideoCapture) or a file.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <string>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "image_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/node.hpp"
#include "visatec/engine/registry.hpp"

namespace visatec::image {

namespace {

// What a `source` string names.
enum class SourceKind { Device, Url, Pattern, File };

SourceKind source_kind(const std::string& source) {
  if (!source.empty() && std::all_of(source.begin(), source.end(), [](unsigned char c) { return std::isdigit(c); }))
    return SourceKind::Device;
  if (source.find("://") != std::string::npos) return SourceKind::Url;
  if (source.find('%') != std::string::npos) return SourceKind::Pattern;
  return SourceKind::File;
}

struct CaptureOptions {
  std::string source;  // not a path field: a device index or a URL is no file
  int width = 0;
  int height = 0;
  std::int64_t max_frames = 0;
  bool grayscale = false;

  template <class Schema>
  static void describe(Schema& s) {
    s.field("source", &CaptureOptions::source,
            "device index, video file, image pattern (img_%03d.png) or URL; files relative to the graph file")
        .required();
    s.field("width", &CaptureOptions::width, "requested frame width; 0: the device's default").range(0, 20000);
    s.field("height", &CaptureOptions::height, "requested frame height; 0: the device's default").range(0, 20000);
    s.field("max_frames", &CaptureOptions::max_frames, "stop after this many frames; 0: when the source ends")
        .range(0, 1e12);
    s.field("grayscale", &CaptureOptions::grayscale, "output a single-channel grey image");
    s.check([](const CaptureOptions& o, OptionsCheck& c) {
      std::error_code error;
      switch (source_kind(o.source)) {
        case SourceKind::Device: {
#ifdef __linux__
          // V4L2 numbers its devices as OpenCV's indices.
          const std::filesystem::path device = "/dev/video" + o.source;
          if (!std::filesystem::exists(device, error))
            c.error("source", "no such camera device (" + device.string() + " does not exist)");
#endif
          break;
        }
        case SourceKind::Url: break;
        case SourceKind::Pattern: {
          const auto folder = (c.graph_dir() / o.source).parent_path();
          if (!std::filesystem::is_directory(folder, error))
            c.error("source", "the folder " + folder.string() + " of the image pattern does not exist");
          break;
        }
        case SourceKind::File: {
          const auto file = c.graph_dir() / o.source;
          if (!std::filesystem::exists(file, error)) c.error("source", "no such file " + file.string());
          break;
        }
      }
    });
  }
};

class CaptureNode : public Node {
 public:
  static constexpr Output<cv::Mat> kImage{"image", "the frame, 8-bit BGR (or grey)"};

  static NodeSpec spec() {
    return NodeSpec("image.Capture",
                    "Frames from a camera or a file through OpenCV VideoCapture: `source` is a device index (\"0\"), "
                    "a video file, an image sequence pattern (img_%03d.png) or a stream URL. Ends the run when the "
                    "source has no more frames.")
        .ports(kImage)
        .options<CaptureOptions>();
  }

  void open(const OpenContext& context) override {
    const auto& o = context.options<CaptureOptions>();
    const SourceKind kind = source_kind(o.source);
    bool opened = false;
    try {
      if (kind == SourceKind::Device)
        opened = capture_.open(std::stoi(o.source));
      else
        opened = capture_.open(kind == SourceKind::Url ? o.source : context.resolve_path(o.source).string());
    } catch (const cv::Exception& e) {  // some backends throw instead of failing
      throw std::runtime_error(context.node_id() + ": cannot open video source '" + o.source + "': " + e.what());
    }
    if (!opened || !capture_.isOpened())
      throw std::runtime_error(context.node_id() + ": cannot open video source '" + o.source + "'" +
                               (kind == SourceKind::Device ? " (the camera device does not open)"
                                                           : " (no backend reads it)"));
    if (o.width > 0) capture_.set(cv::CAP_PROP_FRAME_WIDTH, double(o.width));
    if (o.height > 0) capture_.set(cv::CAP_PROP_FRAME_HEIGHT, double(o.height));
    max_frames_ = o.max_frames;
    grayscale_ = o.grayscale;
  }

  void process(ProcessContext& context) override {
    cv::Mat frame;
    if ((max_frames_ > 0 && frames_ >= max_frames_) || !capture_.read(frame) || frame.empty()) {
      context.end_of_stream();
      return;
    }
    ++frames_;
    if (grayscale_ && frame.channels() == 3) cv::cvtColor(frame, frame, cv::COLOR_BGR2GRAY);
    kImage.send(context, std::move(frame));
  }

  void close() override { capture_.release(); }

 private:
  cv::VideoCapture capture_;
  std::int64_t max_frames_ = 0;
  std::int64_t frames_ = 0;
  bool grayscale_ = false;
};

}  // namespace

void add_capture_node(Registry& registry) { registry.add<CaptureNode>(); }

}  // namespace visatec::image
