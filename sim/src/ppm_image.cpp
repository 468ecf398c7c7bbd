#include "visatec/sim/ppm_image.hpp"

#include <cctype>
#include <fstream>
#include <iterator>
#include <string>

#include "visatec/sim/sim_error.hpp"

namespace visatec::sim {
namespace {

class HeaderReader {
 public:
  HeaderReader(const std::string& data, const std::filesystem::path& path) : data_(data), path_(path) {}

  // The next decimal field, skipping white space and # comments (Netpbm).
  long field(const char* what) {
    for (;;) {
      while (at_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[at_]))) ++at_;
      if (at_ < data_.size() && data_[at_] == '#') {
        while (at_ < data_.size() && data_[at_] != '\n') ++at_;
        continue;
      }
      break;
    }
    long value = 0;
    const std::size_t start = at_;
    while (at_ < data_.size() && std::isdigit(static_cast<unsigned char>(data_[at_])) && at_ - start < 9)
      value = value * 10 + (data_[at_++] - '0');
    if (at_ == start) fail(std::string("no ") + what + " in the header");
    return value;
  }

  // One white-space byte ends the header; the raster follows.
  std::size_t raster_start() {
    if (at_ >= data_.size() || !std::isspace(static_cast<unsigned char>(data_[at_]))) fail("a malformed header");
    return at_ + 1;
  }

  [[noreturn]] void fail(const std::string& why) const {
    throw SimError("cannot read the PPM image " + path_.string() + ": " + why);
  }

 private:
  const std::string& data_;
  const std::filesystem::path& path_;
  std::size_t at_ = 2;
};

}  // namespace

cv::Mat read_ppm(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SimError("cannot read the PPM image " + path.string() + ": no such file");
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  HeaderReader header(data, path);
  if (data.size() < 2 || data[0] != 'P' || data[1] != '6') header.fail("not a binary PPM (P6) file");
  const long width = header.field("width");
  const long height = header.field("height");
  const long maxval = header.field("maximum value");
  if (width <= 0 || height <= 0 || width > 65535 || height > 65535) header.fail("a size of 0 or above 65535");
  if (maxval <= 0 || maxval > 65535) header.fail("a maximum value outside 1..65535");
  const std::size_t start = header.raster_start();
  const bool wide = maxval > 255;
  const std::size_t bytes = std::size_t(width) * std::size_t(height) * 3 * (wide ? 2 : 1);
  if (data.size() - start < bytes)
    header.fail("truncated: " + std::to_string(data.size() - start) + " of " + std::to_string(bytes) +
                " raster bytes");
  cv::Mat image(int(height), int(width), wide ? CV_16UC3 : CV_8UC3);
  const auto* raster = reinterpret_cast<const unsigned char*>(data.data() + start);
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const std::size_t i = (std::size_t(y) * image.cols + x) * 3;
      if (wide) {
        auto& px = image.at<cv::Vec3w>(y, x);
        for (int c = 0; c < 3; ++c) px[2 - c] = std::uint16_t(raster[2 * (i + c)] << 8 | raster[2 * (i + c) + 1]);
      } else {
        auto& px = image.at<cv::Vec3b>(y, x);
        for (int c = 0; c < 3; ++c) px[2 - c] = raster[i + c];  // RGB on disk, BGR in OpenCV
      }
    }
  }
  return image;
}

}  // namespace visatec::sim
