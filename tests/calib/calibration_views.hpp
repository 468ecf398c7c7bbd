#pragma once
// One batch render of the calibration plate from 12 camera poses, shared by
// the calibration and hand-eye tests (rendered once per test process).
#include <vector>

#include <opencv2/core.hpp>

#include "sim/sim_test_support.hpp"
#include "visatec/calib/chessboard.hpp"
#include "visatec/sim/render.hpp"

namespace visatec::sim::testing {

struct CalibrationViews {
  CameraModel camera;       // the true intrinsics
  calib::Chessboard board;  // as the scene draws it
  Pose tMc;                 // the true hand-eye
  std::vector<Pose> wMt;    // robot poses
  std::vector<Pose> wMc;    // = wMt * tMc
  std::vector<cv::Mat> images;
};

inline const CalibrationViews& calibration_views() {
  static const CalibrationViews views = [] {
    CalibrationViews v;
    v.camera.width = 320;
    v.camera.height = 240;
    v.camera.camera_matrix = cv::Matx33d(330.0, 0, 163.4, 0, 325.0, 116.2, 0, 0, 1);
    v.board = {9, 6, 0.02};
    v.tMc = Pose::from_array({0.031, -0.022, 0.085, 0.05, -0.08, 0.35});
    const Pose cMt = v.tMc.inverse();
    std::mt19937 random(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    // Corners of the white margin must stay inside the image.
    const double half_x = (v.board.cols / 2.0 + 1.0) * v.board.square;
    const double half_y = (v.board.rows / 2.0 + 1.0) * v.board.square;
    while (v.wMc.size() < 12) {
      const double tilt = (20.0 + 25.0 * std::abs(unit(random))) * M_PI / 180.0;
      const double azimuth = 2 * M_PI * (v.wMc.size() / 12.0) + 0.2 * unit(random);
      const double distance = 0.33 + 0.05 * unit(random);
      const Eigen::Vector3d eye = distance * Eigen::Vector3d(std::sin(tilt) * std::cos(azimuth),
                                                             std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
      const Eigen::Vector3d aim(0.01 * unit(random), 0.01 * unit(random), 0);
      // Roll within +-30 deg of "image x along world x", so the detector's
      // corner order (and the board frame) stays the same in every view.
      Pose wMc = look_at(eye, aim, 0.0);
      const Eigen::Vector3d image_x = wMc.rotation_matrix().col(0);
      const double align = std::atan2(-image_x.y(), image_x.x());
      wMc = wMc * Pose::from_array({0, 0, 0, 0, 0, -align + 0.5 * unit(random)});
      bool inside = true;
      for (double sx : {-1.0, 1.0})
        for (double sy : {-1.0, 1.0}) {
          const auto p = v.camera.project(wMc.inverse().transform(Eigen::Vector3d(sx * half_x, sy * half_y, 0)));
          inside = inside && p.x > 6 && p.x < v.camera.width - 7 && p.y > 6 && p.y < v.camera.height - 7;
        }
      if (!inside) continue;
      v.wMc.push_back(wMc);
      v.wMt.push_back(wMc * cMt);
    }
    RenderOptions options;
    options.declarations = {{"BoardCols", v.board.cols}, {"BoardRows", v.board.rows}, {"BoardSquare", v.board.square}};
    options.antialias_depth = 4;
    options.antialias_threshold = 0.02;  // supersample the square edges only
    v.images = render_batch(scene_path("calibration_plate.pov"), v.camera, v.wMc, options);
    return v;
  }();
  return views;
}

}  // namespace visatec::sim::testing
