// pipelines/calibrate_camera.yaml through `visatec run` on OpenCV's sample boards.
#include <catch2/catch.hpp>

#include "visatec/engine/formats/camera_model.hpp"
#include "support/process_helpers.hpp"
#include "visatec/sim/temporary_directory.hpp"

using namespace visatec;

namespace {

int visatec_cli(const std::vector<std::string>& args, const std::filesystem::path& folder) {
  std::vector<std::string> argv = {(std::filesystem::path(VISATEC_BINARY_DIR) / "bin" / "visatec").string()};
  argv.insert(argv.end(), args.begin(), args.end());
  const auto result = visatec::run_process({.argv = argv, .working_directory = folder,
                                            .timeout = std::chrono::seconds(120), .merge_stderr = true,
                                            .check_exit_status = false});
  INFO(result.output);
  return result.exit_code;
}

}  // namespace

TEST_CASE("pipelines/calibrate_camera.yaml calibrates OpenCV's sample boards through `visatec run`", "[calib][cli]") {
  sim::TemporaryDirectory folder;
  const auto output = folder.path() / "camera.yaml";
  const auto graph = std::filesystem::path(VISATEC_SOURCE_DIR) / "pipelines" / "calibrate_camera.yaml";
  REQUIRE(visatec_cli({"run", graph.string(), "--set", "output=" + output.string()}, folder.path()) == 0);
  const auto camera = CameraModel::read(output);
  CHECK(camera.width == 640);
  CHECK(camera.fx() == Approx(533.4).epsilon(0.02));
  CHECK(camera.fy() == Approx(533.4).epsilon(0.02));
}
