// read_ppm: the simulator's reader of POV-Ray's PPM output, against OpenCV's
// own PPM codec as the oracle, and one clear error for each kind of bad file.
#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "support/scratch_files.hpp"
#include "visatec/sim/ppm_image.hpp"
#include "visatec/sim/sim_error.hpp"

using namespace visatec;
namespace fs = std::filesystem;

namespace {

void write_bytes(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary) << bytes;
}

cv::Mat pattern(int type) {
  cv::Mat image(7, 5, type);
  cv::randu(image, 0, type == CV_16UC3 ? 65535 : 255);
  return image;
}

}  // namespace

TEST_CASE("read_ppm reads 8- and 16-bit PPM files as OpenCV does", "[sim]") {
  const fs::path dir = test::scratch_folder("ppm_image");
  for (int type : {CV_8UC3, CV_16UC3}) {
    INFO(type);
    const cv::Mat image = pattern(type);
    const fs::path file = dir / "image.ppm";
    REQUIRE(cv::imwrite(file.string(), image));
    const cv::Mat read = sim::read_ppm(file);
    REQUIRE(read.type() == type);
    CHECK(cv::norm(read, cv::imread(file.string(), cv::IMREAD_UNCHANGED), cv::NORM_INF) == 0);
    CHECK(cv::norm(read, image, cv::NORM_INF) == 0);
  }
}

TEST_CASE("read_ppm skips header comments as POV-Ray writes them; RGB on disk is BGR in memory", "[sim]") {
  const fs::path file = test::scratch_folder("ppm_comments") / "view.ppm";
  write_bytes(file, std::string("P6\n# Software: POV-Ray\n# Render Date: today\n2 1\n255\n") + "\x01\x02\x03\xfa\xfb\xfc");
  const cv::Mat image = sim::read_ppm(file);
  REQUIRE(image.size() == cv::Size(2, 1));
  CHECK(image.at<cv::Vec3b>(0, 0) == cv::Vec3b(3, 2, 1));
  CHECK(image.at<cv::Vec3b>(0, 1) == cv::Vec3b(0xfc, 0xfb, 0xfa));
}

TEST_CASE("read_ppm: a missing, foreign, malformed or truncated file is one error naming it", "[sim]") {
  const fs::path dir = test::scratch_folder("ppm_errors");
  const auto error_of = [&](const std::string& name, const std::string* bytes) -> std::string {
    const fs::path file = dir / name;
    if (bytes) write_bytes(file, *bytes);
    try {
      sim::read_ppm(file);
    } catch (const sim::SimError& e) {
      return e.what();
    }
    return "no error";
  };
  const std::string prefix = "cannot read the PPM image " + (dir / "").string();
  CHECK(error_of("missing.ppm", nullptr) == prefix + "missing.ppm: no such file");
  const std::string png = "\x89PNG\r\n";
  CHECK(error_of("png.ppm", &png) == prefix + "png.ppm: not a binary PPM (P6) file");
  const std::string no_height = "P6\n4\n";
  CHECK(error_of("header.ppm", &no_height) == prefix + "header.ppm: no height in the header");
  const std::string empty_size = "P6 0 4 255\n";
  CHECK(error_of("size.ppm", &empty_size) == prefix + "size.ppm: a size of 0 or above 65535");
  const std::string truncated = "P6 2 2 255\n" + std::string(5, 'x');
  CHECK(error_of("truncated.ppm", &truncated) == prefix + "truncated.ppm: truncated: 5 of 12 raster bytes");
}
