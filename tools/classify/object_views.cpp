#include "object_views.hpp"

#include <cmath>
#include <future>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "decision_map.hpp"
#include "visatec/sim/render.hpp"

namespace visatec::classify::experiments {

namespace {

struct ObjectScene {
  const char* name;
  int object;  // workplace.pov's Object
};
constexpr ObjectScene kObjects[] = {{"power_socket", 1}, {"motor_housing", 2}, {"milk_carton", 3}};
constexpr int kViews = 360;

std::filesystem::path view_file(const Settings& s, const char* object, int degree) {
  char name[32];
  std::snprintf(name, sizeof name, "view_%03d.png", degree);
  return s.output / "views" / object / name;
}

// Straight down from 0.6 m above the object, turned by `degree` about the
// vertical axis through it: the camera turns instead of a turntable, so that
// one batch renders all views (the lights stay fixed to the object).
Pose top_view(int degree) {
  const double a = degree * M_PI / 180.0;
  const Eigen::Matrix3d down = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::Isometry3d wMc = Eigen::Isometry3d::Identity();
  wMc.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix() * down;
  wMc.translation() = Eigen::Vector3d(0, 0, 0.6);
  return Pose::from_isometry(wMc);
}

std::vector<cv::Mat> render_object(const Settings& s, const ObjectScene& object, Progress& progress) {
  std::vector<cv::Mat> views(kViews);
  std::vector<int> missing;
  for (int d = 0; d < kViews; ++d) {
    const auto file = view_file(s, object.name, d);
    if (std::filesystem::exists(file)) views[std::size_t(d)] = cv::imread(file.string(), cv::IMREAD_COLOR);
    if (views[std::size_t(d)].empty()) missing.push_back(d);
  }
  if (missing.empty()) {
    progress(std::string("objects: ") + object.name + ": 360 views from the cache");
    return views;
  }
  sim::RenderOptions options;
  options.povray = s.povray;
  options.declarations = {{"Background", 1}, {"Object", object.object}};
  options.antialias_depth = 2;
  options.threads = 1;  // three objects render at once
  const CameraModel camera = CameraModel::from_fov(s.render_size, s.render_size, 32.0 * M_PI / 180.0);
  // Batches of 40 views: progress, and less lost to an interruption.
  for (std::size_t first = 0; first < missing.size(); first += 40) {
    const std::size_t last = std::min(missing.size(), first + 40);
    std::vector<Pose> poses;
    for (std::size_t i = first; i < last; ++i) poses.push_back(top_view(missing[i]));
    const auto images = sim::render_batch(s.scenes / "workplace.pov", camera, poses, options);
    for (std::size_t i = first; i < last; ++i) {
      views[std::size_t(missing[i])] = images[i - first];
      write_png(view_file(s, object.name, missing[i]), images[i - first]);
    }
    progress(std::string("objects: ") + object.name + ": rendered " + std::to_string(last) + " of " +
             std::to_string(missing.size()) + " views");
  }
  return views;
}

}  // namespace

cv::Mat crop_object(const cv::Mat& view, int size) {
  cv::Mat grey;
  cv::cvtColor(view, grey, cv::COLOR_BGR2GRAY);
  cv::Mat mask;
  const double otsu = cv::threshold(grey, mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  // Black velvet is dark but not black: an object stands well above it.
  if (otsu < 20) cv::threshold(grey, mask, 20, 255, cv::THRESH_BINARY);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::Rect box(0, 0, view.cols, view.rows);
  double largest = -1;
  for (const auto& c : contours)
    if (const double area = cv::contourArea(c); area > largest) {
      largest = area;
      box = cv::boundingRect(c);
    }
  // A square around the box, so that the object keeps its aspect ratio.
  const int side = std::max(box.width, box.height);
  const cv::Rect square(box.x + box.width / 2 - side / 2, box.y + box.height / 2 - side / 2, side, side);
  cv::Mat padded;
  const int pad = side;
  cv::copyMakeBorder(grey, padded, pad, pad, pad, pad, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat cut = padded(square + cv::Point(pad, pad));
  cv::Mat small;
  cv::resize(cut, small, cv::Size(size, size), 0, 0, cv::INTER_AREA);
  small.convertTo(small, CV_64F, 1.0 / 255.0);
  return small;
}

std::vector<ObjectViews> object_views(const Settings& s, Progress& progress) {
  std::vector<std::future<std::vector<cv::Mat>>> renders;
  for (const ObjectScene& object : kObjects)
    renders.push_back(std::async(std::launch::async, [&s, &progress, object] { return render_object(s, object, progress); }));
  std::vector<ObjectViews> all;
  for (std::size_t o = 0; o < renders.size(); ++o) {
    ObjectViews v;
    v.name = kObjects[o].name;
    v.renders = renders[o].get();
    v.crops.resize(kViews, 35 * 35);
    for (int d = 0; d < kViews; ++d) {
      const cv::Mat crop = crop_object(v.renders[std::size_t(d)]);
      for (int r = 0; r < 35; ++r)
        for (int c = 0; c < 35; ++c) v.crops(d, r * 35 + c) = crop.at<double>(r, c);
    }
    all.push_back(std::move(v));
  }
  return all;
}

}  // namespace visatec::classify::experiments
