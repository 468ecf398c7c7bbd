// image.Capture reads frames from files through OpenCV VideoCapture;
// `visatec validate` refuses a source it cannot name.
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "support/scratch_files.hpp"
#include "support/validate_graph.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/engine/testing/node_harness.hpp"
#include "visatec/image/image_nodes.hpp"

using namespace visatec;

TEST_CASE("image.Capture reads an image sequence and then ends the stream", "[nodes]") {
  Registry registry;
  register_image_nodes(registry);
  const std::filesystem::path folder = visatec::test::scratch_folder("capture");
  for (int i = 0; i < 3; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%02d.png", i);
    cv::imwrite((folder / name).string(), cv::Mat(24, 32, CV_8UC3, cv::Scalar::all(40 * (i + 1))));
  }
  testing::NodeHarness capture(registry, "image.Capture", {{"source", std::string("frame_%02d.png")}},
                               folder);
  for (int i = 0; i < 3; ++i) {
    REQUIRE_FALSE(capture.process());
    const auto& frame = capture.output<cv::Mat>("image");
    CHECK(frame.size() == cv::Size(32, 24));
    CHECK(frame.at<cv::Vec3b>(5, 5)[0] == 40 * (i + 1));
  }
  CHECK(capture.process());  // end of stream
}

TEST_CASE("image.Capture: visatec validate refuses a missing source, open a source no backend reads", "[nodes]") {
  Registry registry;
  register_image_nodes(registry);
  const std::filesystem::path folder = visatec::test::scratch_folder("capture");
  auto validate = [&](const std::string& source) {
    return visatec::test::validate_graph(registry,
                                         "nodes:\n"
                                         "  capture:\n"
                                         "    type: image.Capture\n"
                                         "    params: {source: \"" + source + "\"}\n",
                                         folder);
  };
  const std::string node = "graph.yaml:4:22: error: node 'capture' (image.Capture): parameter 'source': ";
  CHECK_THAT(validate("/nonexistent/video.avi"), Catch::Contains(node + "no such file /nonexistent/video.avi"));
  CHECK_THAT(validate("video.avi"), Catch::Contains(node + "no such file " + (folder / "video.avi").string()));
  CHECK_THAT(validate("/nonexistent/frame_%03d.png"), Catch::Contains(node + "the folder /nonexistent of the image pattern"));
  CHECK_THAT(validate("97"), Catch::Contains(node + "no such camera device (/dev/video97 does not exist)"));
  CHECK(validate("frame_%03d.png").empty());
  CHECK(validate("rtsp://127.0.0.1:8554/stream").empty());

  std::ofstream(folder / "notes.txt") << "not a video\n";
  CHECK(validate("notes.txt").empty());
  CHECK_THROWS_WITH(testing::NodeHarness(registry, "image.Capture", {{"source", std::string("notes.txt")}},
                                         folder),
                    Catch::Contains("cannot open video source 'notes.txt'"));
}
