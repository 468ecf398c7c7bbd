// `visatec sim render`: one view to a PNG; exit 0 ok, 1 render failure, 2 usage
// or configuration error.
#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>

#include "sim_test_support.hpp"
#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/process.hpp"
#include "visatec/sim/temporary_directory.hpp"

using namespace visatec;
using visatec::sim::testing::scene_path;

namespace {

// The exit code; the program's output goes to `output` when given.
int visatec_cli(const std::vector<std::string>& args, const std::filesystem::path& folder,
                std::string* output = nullptr) {
  std::vector<std::string> argv = {(std::filesystem::path(VISATEC_BINARY_DIR) / "bin" / "visatec").string()};
  argv.insert(argv.end(), args.begin(), args.end());
  auto result = run_process({.argv = argv,
                             .working_directory = folder,
                             .timeout = std::chrono::seconds(120),
                             .merge_stderr = true,
                             .check_exit_status = false});
  if (output) *output = std::move(result.output);
  return result.exit_code;
}

}  // namespace

TEST_CASE("visatec sim render writes one view and reports errors by exit status", "[sim][cli]") {
  sim::TemporaryDirectory folder;
  const auto out = (folder.path() / "view.png").string();
  const std::string scene = scene_path("workplace.pov").string();
  const std::string pose = "0,-0.3,0.4,-2.5,0,0";
  REQUIRE(visatec_cli({"sim", "render", "--scene", scene, "--pose", pose, "--width", "64", "--height", "48", "--fov",
                       "55", "--antialias", "1", "-o", out},
                      folder.path()) == 0);
  const cv::Mat image = cv::imread(out);
  CHECK(image.cols == 64);
  CHECK(image.rows == 48);
  CHECK(visatec_cli({"sim", "render", "--scene", scene, "--pose", "0,0,1", "-o", out}, folder.path()) == 2);
  CHECK(visatec_cli({"sim", "render", "--scene", "absent.pov", "--pose", pose, "-o", out}, folder.path()) == 2);
  CHECK(visatec_cli({"sim", "render", "--scene", scene, "--pose", pose, "--camera", "absent.yaml", "-o", out},
                    folder.path()) == 2);
  CHECK(visatec_cli({"sim", "render", "--scene", scene, "--pose", pose, "--width", "32", "--height", "24", "--povray",
                     "false", "-o", out},
                    folder.path()) == 1);
  std::string help;
  REQUIRE(visatec_cli({"sim", "render", "--help"}, folder.path(), &help) == 0);
  CHECK_THAT(help, Catch::Contains("CAMERA in the WORLD (wMc)"));
}
