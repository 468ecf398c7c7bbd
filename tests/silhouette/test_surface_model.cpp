// The surface models: samples on the objects' surfaces, the periodic extension
// continuous over the poles, the precomputed low-pass levels, the primitives
// rendering as the scene's objects do, and the model's projection covering the
// POV-Ray silhouette of the same object.
#include <catch2/catch.hpp>

#include <fstream>
#include <map>

#include <opencv2/imgproc.hpp>

#include "silhouette_test_views.hpp"
#include "support/scratch_files.hpp"
#include "visatec/silhouette/model_silhouette.hpp"
#include "visatec/silhouette/silhouette_pose.hpp"
#include "visatec/silhouette/surface_model.hpp"

using namespace visatec;
using namespace visatec::silhouette;

TEST_CASE("every sample lies on its part's surface, seen from the part's centre") {
  for (const std::string& name : object_names())
  for (const Solid& geometry : object_geometry(name).parts) {
    const SurfaceGrid grid = sample_surface(geometry, 24, 13);
    const Eigen::Vector3d centre = 0.5 * (geometry.lower() + geometry.upper());
    for (int i = 0; i < grid.azimuths(); i += 5)
      for (int j = 0; j < grid.polars(); j += 3) {
        const Eigen::Vector3d p = grid.point(i, j), d = (p - centre).normalized();
        INFO(name << " " << geometry.name << " sample " << i << ", " << j);
        CHECK(geometry.inside(p - 1e-4 * d));
        CHECK_FALSE(geometry.inside(p + 1e-4 * d));
      }
  }
}

TEST_CASE("a box's samples: the top pole at the centre of its top face") {
  const SurfaceGrid grid = sample_surface(object_geometry("milk_carton").parts.at(0), 8, 5);
  CHECK(grid.point(0, 0).z() == Approx(0.251).margin(1e-5));   // top of the sealed fin
  CHECK(grid.point(3, 4).z() == Approx(0.0).margin(1e-5));     // bottom pole
  CHECK(grid.point(0, 2).x() == Approx(0.035).margin(1e-5));   // equator, +x face
}

TEST_CASE("the periodic extension is continuous over both poles and restricts back to the grid") {
  const SurfaceGrid grid = sample_surface(object_geometry("power_socket").parts.at(0), 16, 9);
  const auto extension = periodic_extension(grid);
  REQUIRE(extension[0].cols() == 16);
  // Column 9 is polar index 7 at the opposite azimuth: one step past the south pole.
  for (int i = 0; i < 16; ++i) CHECK(extension[2](i, 9) == grid.z((i + 8) % 16, 7));
  const SurfaceGrid back = restrict_extension(extension, 9);
  CHECK((back.x - grid.x).abs().maxCoeff() == 0.0);
}

TEST_CASE("the model keeps its low-pass levels; the full level is the samples, fewer phase vectors smooth it") {
  const SurfaceModel model = SurfaceModel::of_object("power_socket", {1, 5, kAllPhaseVectors}, 24, 13);
  REQUIRE(model.levels().size() == 3);
  REQUIRE(model.samples().size() == 2);  // body and cable
  const SurfaceGrid& body = model.samples()[0];
  CHECK(body.azimuths() == 24);
  CHECK(model.samples()[1].azimuths() == 36);  // the cable keeps its own grid
  CHECK((model.level(2)[0].x - body.x).abs().maxCoeff() < 1e-12);
  const double error1 = (model.level(0)[0].z - body.z).abs().maxCoeff();
  const double error5 = (model.level(1)[0].z - body.z).abs().maxCoeff();
  CHECK(error5 < error1);
  CHECK((model.at(5)[0].y - model.level(1)[0].y).abs().maxCoeff() == 0.0);
  CHECK((low_pass(body, 5).y - model.level(1)[0].y).abs().maxCoeff() < 1e-12);
}

TEST_CASE("each object's surface model covers its rendered silhouette (80x60)") {
  for (const std::string& name : object_names()) {
    const test::SilhouetteView view = test::silhouette_view(80, 60, 35, 30, 0.6);
    const cv::Mat image = test::render_silhouette_view(name, view, 0);
    const cv::Mat rendered = image_outline(image, view.camera).mask;
    const SurfaceModel model = SurfaceModel::of_object(name, {kAllPhaseVectors});
    const cv::Mat projected = extract_silhouette(model.level(0), view.camera, view.cMo).mask;
    const double both = cv::countNonZero(rendered & projected), either = cv::countNonZero(rendered | projected);
    INFO(name << ": rendered " << cv::countNonZero(rendered) << " px, model " << cv::countNonZero(projected) << " px");
    // Measured at 80x60, where the outline pixels are a large share: power
    // socket 0.89, motor housing 0.93, milk carton 0.82.
    CHECK(both / either > 0.8);
  }
}

TEST_CASE("a subsampled grid keeps every step-th sample and both poles") {
  const SurfaceGrid grid = sample_surface(object_geometry("motor_housing").parts.at(0), 24, 13);
  const auto [azimuth_step, polar_step] = subsampling_steps(grid, 8);
  CHECK(azimuth_step == 3);
  CHECK(polar_step == 3);
  const SurfaceGrid coarse = subsampled(grid, azimuth_step, polar_step);
  REQUIRE(coarse.azimuths() == 8);
  REQUIRE(coarse.polars() == 5);
  CHECK(coarse.point(2, 4) == grid.point(6, 12));
  CHECK(subsampling_steps(grid, 1000) == std::pair{1, 1});
}

TEST_CASE("the primitives render as the .inc objects do: the geometry is the scene's (160x120)") {
  // A scene with the .inc's object or the primitives as SDL, lit by a strong
  // ambient light so that every surface is far above the black background.
  const std::filesystem::path dir = test::scratch_folder("silhouette/geometry");
  std::filesystem::create_directories(dir / "objects");
  const std::filesystem::path objects = std::filesystem::path(VISATEC_SOURCE_DIR) / "sim/scenes/objects";
  const std::map<std::string, std::string> declared = {
      {"power_socket", "PowerSocket"}, {"motor_housing", "MotorHousing"}, {"milk_carton", "MilkCarton"}};
  const test::SilhouetteView view = test::silhouette_view(160, 120, 35, 30, 0.6);
  for (const std::string& name : object_names()) {
    std::filesystem::copy_file(objects / (name + ".inc"), dir / "objects" / (name + ".inc"),
                               std::filesystem::copy_options::overwrite_existing);
    const auto mask_of = [&](bool generated) {
      const std::filesystem::path scene = dir / (name + (generated ? "_generated.pov" : "_declared.pov"));
      std::ofstream(scene) << "#include \"objects/" << name << ".inc\"\n"
                           << "global_settings { ambient_light rgb 40 }\nbackground { color rgb 0 }\n"
                           << "object { "
                           << (generated ? povray_sdl(object_geometry(name)) + " pigment { color rgb 1 }"
                                         : declared.at(name))
                           << " transform { VisatecWorld } }\n";
      sim::RenderOptions options;
      options.antialias_depth = 0;
      options.threads = 1;
      cv::Mat image = sim::render(scene, view.camera, view.wMc, options), grey, mask;
      cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
      cv::threshold(grey, mask, 10, 255, cv::THRESH_BINARY);
      return mask;
    };
    const cv::Mat scene_mask = mask_of(false), model_mask = mask_of(true);
    const double both = cv::countNonZero(scene_mask & model_mask), either = cv::countNonZero(scene_mask | model_mask);
    INFO(name << ": " << either - both << " of " << either << " pixels differ");
    CHECK(cv::countNonZero(scene_mask) > 300);
    // Measured: 0, 6 and 0 pixels differ (the motor's bolt holes, left out on
    // purpose with the other cuts and the prints under half a millimetre).
    CHECK(both / either > 0.99);
  }
}
