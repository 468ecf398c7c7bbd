// visatec-repeatability: the seed's repeatability test (2.8.1) in one command.
// Transforms each image by known homographies (scale 0.5-2, rotation 0-90 deg,
// view angle 0-60 deg about the vertical axis), detects corners on both images
// with every detector, counts the points that repeat within epsilon = 0.5 and
// 1.5 px, and writes a CSV, gnuplot data and one PNG per image like the seed's
// figs. 2.37/2.38. The graf1 -> graf3 pair (a real viewpoint change, with its
// ground-truth homography H1to3p) is measured too.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <spdlog/spdlog.h>

#include "repeatability_detectors.hpp"
#include "repeatability_report.hpp"
#include "visatec/plot/plot.hpp"
#include "visatec/features/point_feature_input.hpp"
#include "visatec/features/repeatability.hpp"

namespace fs = std::filesystem;
using namespace visatec;

namespace {
cv::Mat read_grey(const fs::path& file) {
  if (!fs::exists(file))
    throw std::runtime_error("visatec-repeatability: missing image " + file.string() +
                             " (install the opencv-doc package, see tools/install-deps.sh, or pass --data DIR)");
  const cv::Mat image = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  if (image.empty()) throw std::runtime_error("visatec-repeatability: cannot decode image " + file.string());
  return features::to_grey_double(image, file.string());
}

cv::Matx33d read_homography(const fs::path& file, const std::string& name) {
  if (!fs::exists(file)) throw std::runtime_error("visatec-repeatability: missing homography file " + file.string());
  cv::FileStorage storage(file.string(), cv::FileStorage::READ);
  cv::Mat h;
  if (storage.isOpened()) storage[name] >> h;
  if (h.rows != 3 || h.cols != 3)
    throw std::runtime_error("visatec-repeatability: " + file.string() + " holds no 3x3 matrix '" + name + "'");
  h.convertTo(h, CV_64F);
  return cv::Matx33d(h);
}

std::vector<double> range(double first, double last, double step) {
  std::vector<double> values;
  for (int i = 0;; ++i) {
    const double v = first + i * step;
    if (v > last + 1e-9) break;
    values.push_back(v);
  }
  return values;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "visatec-repeatability: repeatability of the Harris, structure multivector and scene tensor corner detectors "
      "under known scale, rotation and view changes (seed 2.8.1, figs. 2.37/2.38). Writes repeatability.csv, "
      "gnuplot data and scripts, and <image>_repeatability.png (when gnuplot is installed) to OUTDIR."};
  std::string output = "repeatability";
  std::string data = "/usr/share/doc/opencv-doc/examples/data";
  std::vector<std::string> images{"aero1.jpg", "building.jpg"};
  int max_keypoints = 300;
  bool quick = false;
  bool no_pair = false;
  app.add_option("-o,--output", output, "output folder (created)")->capture_default_str();
  app.add_option("--data", data, "folder of the images (OpenCV's sample data, package opencv-doc)")
      ->capture_default_str();
  app.add_option("--image", images, "images (in --data, or paths) to sweep")->capture_default_str();
  app.add_option("--max-keypoints", max_keypoints, "strongest points kept per detector and image")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--quick", quick, "coarse sweeps (3 steps each), for a fast check");
  app.add_flag("--no-pair", no_pair, "skip the graf1 -> graf3 pair");
  CLI11_PARSE(app, argc, argv);

  try {
    const fs::path out_dir(output);
    fs::create_directories(out_dir);
    const auto detectors = tools::repeatability_detectors(max_keypoints);
    std::vector<std::string> names;
    for (const auto& d : detectors) names.push_back(d.name);
    const std::vector<double> epsilons{0.5, 1.5};
    const std::vector<double> scales = quick ? std::vector<double>{0.5, 1.0, 2.0}
                                             : std::vector<double>{0.5, 0.625, 0.75, 0.875, 1.0, 1.25, 1.5, 1.75, 2.0};
    const std::vector<double> rotations = quick ? std::vector<double>{0, 45, 90} : range(0, 90, 10);
    const std::vector<double> views = quick ? std::vector<double>{0, 30, 60} : range(0, 60, 10);

    std::vector<features::RepeatabilityRow> rows;
    for (const auto& image : images) {
      const fs::path file = fs::path(image).is_absolute() || fs::exists(image) ? fs::path(image) : fs::path(data) / image;
      const cv::Mat grey = read_grey(file);
      const std::string label = file.stem().string();
      spdlog::info("{}: {}x{}, sweeping scale, rotation and view", label, grey.cols, grey.rows);
      for (const auto& [transformation, parameters] :
           {std::pair{std::string("scale"), scales}, std::pair{std::string("rotation"), rotations},
            std::pair{std::string("view"), views}}) {
        auto sweep = features::repeatability_sweep(label, grey, transformation, parameters, detectors, epsilons);
        rows.insert(rows.end(), sweep.begin(), sweep.end());
      }
    }
    if (!no_pair) {
      const fs::path base(data);
      spdlog::info("graf1 -> graf3 with H1to3p");
      auto pair = features::repeatability_pair("graf1-graf3", read_grey(base / "graf1.png"), read_grey(base / "graf3.png"),
                                               read_homography(base / "H1to3p.xml", "H13"), detectors, epsilons);
      rows.insert(rows.end(), pair.begin(), pair.end());
    }

    tools::write_repeatability_csv(out_dir / "repeatability.csv", rows);
    const auto scripts = tools::write_repeatability_plots(out_dir, rows, names, epsilons);
    const std::string summary = tools::repeatability_summary(rows);
    std::cout << summary;
    std::ofstream(out_dir / "summary.txt") << summary;
    spdlog::info("wrote {}", (out_dir / "repeatability.csv").string());
    if (!plot::gnuplot_available()) {
      spdlog::warn("gnuplot is not installed: no PNG plots. The CSV and the gnuplot scripts (*.gp) are in {}; install "
                   "gnuplot (Debian: gnuplot-nox) and run `gnuplot <image>.gp` there.",
                   out_dir.string());
      return 0;
    }
    for (const auto& script : scripts) {
      plot::run_gnuplot(script.filename(), out_dir);  // the scripts name their data relative to out_dir
      spdlog::info("wrote {}", (out_dir / (script.stem().string() + "_repeatability.png")).string());
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
