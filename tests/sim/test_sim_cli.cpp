// `visatec sim render`: one view to a PNG; exit 0 ok, 1 render failure, 2 usage
// or configuration error.
#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>

#include "sim_test_support.hpp"
#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/sim/process.hpp"
#include "visatec/sim/temporary_directory.hpp"

using namespace visatec;
using visatec::sim::testing::scene_path;

namespace {

int visatec_cli(const std::vector<std::string>& args, const std::filesystem::path& folder) {
  std::vector<std::string> argv = {(std::filesystem::path(VISATEC_BINARY_DIR) / "bin" / "visatec").string()};
  argv.insert(argv.end(), args.begin(), args.end());
  return sim::run_process(argv, folder, {}, folder / "cli.log", std::chrono::seconds(120)).exit_status;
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
  REQUIRE(visatec_cli({"sim", "render", "--help"}, folder.path()) == 0);
  CHECK_THAT(sim::file_tail(folder.path() / "cli.log", 100000), Catch::Contains("CAMERA in the WORLD (wMc)"));
}
