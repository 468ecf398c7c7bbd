#include "visatec/knowledge/nearest_view_estimator.hpp"
#include "visatec/knowledge/view_coordinates.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "visatec/knowledge/database_file.hpp"
#include "visatec/knowledge/grey_image.hpp"
#include "visatec/knowledge/knowledge_error.hpp"

namespace visatec::knowledge {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The vertex of the parabola through (x0, y0), (x1, y1), (x2, y2), x1 the
// peak, kept within half the gap to either neighbour (the peak was nearest).
double parabola_peak(double x0, double y0, double x1, double y1, double x2, double y2) {
  const double a = (x1 - x0) * (y1 - y2), b = (x1 - x2) * (y1 - y0);
  const double denominator = a - b;
  if (std::abs(denominator) < 1e-15) return x1;
  const double vertex = x1 - 0.5 * ((x1 - x0) * a - (x1 - x2) * b) / denominator;
  return std::clamp(vertex, x1 - 0.5 * (x1 - x0), x1 + 0.5 * (x2 - x1));
}

}  // namespace

ObjectRegion find_object_region(const cv::Mat& grey, double threshold) {
  ObjectRegion region;
  cv::Mat mask = grey > threshold;
  std::vector<cv::Point> points;
  cv::findNonZero(mask, points);
  if (points.size() < 10) return region;
  double sx = 0, sy = 0;
  for (const auto& p : points) sx += p.x, sy += p.y;
  region.centroid = {sx / double(points.size()), sy / double(points.size())};
  double farthest = 0;
  for (const auto& p : points) farthest = std::max(farthest, std::hypot(p.x - region.centroid.x, p.y - region.centroid.y));
  region.radius = farthest + 1.0;  // the pixel's extent
  region.area = double(points.size());
  region.found = true;
  return region;
}

cv::Mat disc_template(const cv::Mat& grey, const ObjectRegion& region, double alpha, int size) {
  const double half = size / 2.0, centre = (size - 1) / 2.0;
  const double k = region.radius / half;
  const double c = std::cos(alpha) * k, s = std::sin(alpha) * k;
  // Template pixel p -> image pixel centroid + k R(alpha) (p - centre).
  const cv::Matx23d map(c, -s, region.centroid.x - c * centre + s * centre,  //
                        s, c, region.centroid.y - s * centre - c * centre);
  cv::Mat sampled;
  cv::warpAffine(grey, sampled, map, cv::Size(size, size), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat disc;
  sampled.convertTo(disc, CV_32F);
  double sum = 0;
  int n = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      if (std::hypot(x - centre, y - centre) <= half) sum += disc.at<float>(y, x), ++n;
  const double mean = n ? sum / n : 0.0;
  double squares = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      float& value = disc.at<float>(y, x);
      value = std::hypot(x - centre, y - centre) <= half ? float(value - mean) : 0.f;
      squares += double(value) * value;
    }
  if (squares > 1e-12) disc *= 1.0 / std::sqrt(squares);
  return disc;
}

NearestViewEstimator::NearestViewEstimator(std::string object, NearestViewOptions options)
    : object_(std::move(object)) {
  set_options(options);
}

void NearestViewEstimator::set_options(const NearestViewOptions& options) {
  if (options.template_size < 8 || options.template_size > 512)
    throw KnowledgeError("ncc_nearest_view: template_size must be within 8..512");
  if (options.rotation_steps < 1 || options.rotation_steps > 3600)
    throw KnowledgeError("ncc_nearest_view: rotation_steps must be within 1..3600");
  if (!views_.empty() && options.template_size != options_.template_size)
    throw KnowledgeError("ncc_nearest_view: the database holds templates of another size");
  options_ = options;
}

void NearestViewEstimator::train(const std::vector<LabelledView>& views) {
  for (const LabelledView& v : views) {
    const cv::Mat grey = grey_image(v.image, kName);
    View view;
    view.id = v.id;
    view.label = v.label;
    view.cMo = v.cMo;
    view.focal = v.camera.fx();
    view.region = find_object_region(grey, options_.threshold);
    if (!view.region.found)
      throw KnowledgeError("ncc_nearest_view: training view " + std::to_string(v.id) +
                           " shows no object brighter than the threshold " + std::to_string(options_.threshold));
    view.reference = v.camera.project(v.cMo.translation);
    view.disc = disc_template(grey, view.region, 0.0, options_.template_size);
    views_.push_back(std::move(view));
  }
}

void NearestViewEstimator::save(const std::filesystem::path& file) const {
  DatabaseWriter w;
  w.text(object_);
  w.u32(std::uint32_t(options_.template_size));
  w.f64(options_.threshold);
  w.u32(std::uint32_t(options_.rotation_steps));
  w.u32(options_.interpolate ? 1 : 0);
  w.u64(views_.size());
  for (const View& v : views_) {
    w.u64(v.id);
    for (double x : {v.label.theta, v.label.phi, v.label.roll, v.label.distance}) w.f64(x);
    for (double x : v.cMo.to_array()) w.f64(x);
    w.f64(v.focal);
    for (double x : {v.region.centroid.x, v.region.centroid.y, v.region.radius, v.region.area, v.reference.x,
                     v.reference.y})
      w.f64(x);
    w.matrix(v.disc);
  }
  write_database(file, kName, kVersion, w);
}

void NearestViewEstimator::load(const std::filesystem::path& file) {
  DatabaseReader r = read_database(file, kName, kVersion);
  const std::string object = r.text();
  if (object != object_) r.fail("was trained on '" + object + "', not '" + object_ + "'");
  NearestViewOptions options;
  options.template_size = int(r.u32());
  options.threshold = r.f64();
  options.rotation_steps = int(r.u32());
  options.interpolate = r.u32() != 0;
  if (options.template_size < 8 || options.template_size > 512 || options.rotation_steps < 1 ||
      options.rotation_steps > 3600)
    r.fail("holds impossible options (template size " + std::to_string(options.template_size) + ", " +
           std::to_string(options.rotation_steps) + " rotation steps)");
  const std::uint64_t count = r.u64();
  std::vector<View> views;
  for (std::uint64_t i = 0; i < count; ++i) {
    View v;
    v.id = r.u64();
    v.label.theta = r.f64();
    v.label.phi = r.f64();
    v.label.roll = r.f64();
    v.label.distance = r.f64();
    std::array<double, 6> pose;
    for (double& x : pose) x = r.f64();
    v.cMo = Pose::from_array(pose);
    v.focal = r.f64();
    v.region.centroid.x = r.f64();
    v.region.centroid.y = r.f64();
    v.region.radius = r.f64();
    v.region.area = r.f64();
    v.region.found = true;
    v.reference.x = r.f64();
    v.reference.y = r.f64();
    v.disc = r.matrix();
    if (v.disc.rows != options.template_size || v.disc.cols != options.template_size || v.disc.type() != CV_32F)
      r.fail("view " + std::to_string(v.id) + " has a template of another size or type");
    views.push_back(std::move(v));
  }
  if (!r.at_end()) r.fail("has data after its last view (corrupt)");
  views_.clear();
  options_ = options;
  views_ = std::move(views);
}

ObjectHypotheses NearestViewEstimator::estimate(const cv::Mat& image, const CameraModel& camera,
                                                std::size_t count) const {
  ObjectHypotheses out;
  if (views_.empty()) return out;
  const cv::Mat grey = grey_image(image, kName);
  const ObjectRegion region = find_object_region(grey, options_.threshold);
  if (!region.found) return out;

  const int steps = options_.rotation_steps;
  std::vector<cv::Mat> turned(static_cast<std::size_t>(steps));
  for (int k = 0; k < steps; ++k)
    turned[std::size_t(k)] = disc_template(grey, region, 2 * kPi * k / steps, options_.template_size);

  // scores[view][angle]: the correlation of the query turned back by each angle.
  std::vector<std::vector<double>> scores(views_.size(), std::vector<double>(std::size_t(steps)));
  std::vector<double> best(views_.size());
  std::vector<int> best_angle(views_.size());
  for (std::size_t i = 0; i < views_.size(); ++i) {
    for (int k = 0; k < steps; ++k) scores[i][std::size_t(k)] = views_[i].disc.dot(turned[std::size_t(k)]);
    const auto top = std::max_element(scores[i].begin(), scores[i].end());
    best[i] = *top;
    best_angle[i] = int(top - scores[i].begin());
  }
  std::vector<std::size_t> order(views_.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&best](std::size_t a, std::size_t b) { return best[a] > best[b]; });

  // The grid neighbours of view i along theta (same phi) or phi (same theta):
  // the nearest below and above, -1 when there is none.
  auto neighbours = [this](std::size_t i, bool along_theta) {
    const View& v = views_[i];
    long below = -1, above = -1;
    for (std::size_t j = 0; j < views_.size(); ++j) {
      const View& w = views_[j];
      if (j == i || std::abs(w.label.roll - v.label.roll) > 1e-9 || std::abs(w.label.distance - v.label.distance) > 1e-9)
        continue;
      const double same = along_theta ? w.label.phi - v.label.phi : w.label.theta - v.label.theta;
      if (std::abs(same) > 1e-9) continue;
      const double x = along_theta ? w.label.theta : w.label.phi, x0 = along_theta ? v.label.theta : v.label.phi;
      auto value = [&](long k) { return along_theta ? views_[std::size_t(k)].label.theta : views_[std::size_t(k)].label.phi; };
      if (x < x0 && (below < 0 || x > value(below))) below = long(j);
      if (x > x0 && (above < 0 || x < value(above))) above = long(j);
    }
    return std::pair<long, long>(below, above);
  };

  const std::size_t wanted = std::min(count, views_.size());
  for (std::size_t rank = 0; rank < wanted; ++rank) {
    const std::size_t i = order[rank];
    const View& v = views_[i];
    const int k = best_angle[i];
    double alpha = 2 * kPi * k / steps;
    if (steps >= 3) {
      const double step = 2 * kPi / steps;
      const double s0 = scores[i][std::size_t((k + steps - 1) % steps)], s2 = scores[i][std::size_t((k + 1) % steps)];
      alpha = parabola_peak(alpha - step, s0, alpha, best[i], alpha + step, s2);
    }
    alpha = std::remainder(alpha, 2 * kPi);

    ViewLabel label = v.label;
    if (options_.interpolate) {
      for (bool along_theta : {true, false}) {
        const auto [below, above] = neighbours(i, along_theta);
        if (below < 0 || above < 0) continue;
        const View& b = views_[std::size_t(below)];
        const View& a = views_[std::size_t(above)];
        if (along_theta)
          label.theta = parabola_peak(b.label.theta, best[std::size_t(below)], v.label.theta, best[i], a.label.theta,
                                      best[std::size_t(above)]);
        else
          label.phi = parabola_peak(b.label.phi, best[std::size_t(below)], v.label.phi, best[i], a.label.phi,
                                    best[std::size_t(above)]);
      }
    }

    ObjectHypothesis h;
    h.object = object_;
    h.algorithm = kName;
    h.theta = label.theta;
    h.phi = label.phi;
    h.alpha = alpha;
    h.scale = std::sqrt(region.area / v.region.area);
    const double c = std::cos(alpha), s = std::sin(alpha);
    const cv::Point2d offset = v.reference - v.region.centroid;
    h.u = region.centroid.x + h.scale * (c * offset.x - s * offset.y);
    h.v = region.centroid.y + h.scale * (s * offset.x + c * offset.y);
    h.confidence = std::clamp(best[i], 0.0, 1.0);

    // cMo: the (interpolated) training view turned by alpha about the optical
    // axis (alpha is against the training view, which may be rolled), onto the
    // ray through (u, v), at the training depth scaled by the focal lengths and
    // the scale.
    ViewCoordinates view;
    view.theta = label.theta;
    view.phi = label.phi;
    view.alpha = alpha - label.roll;
    view.u = h.u;
    view.v = h.v;
    view.depth = v.cMo.translation.z() * (camera.fx() / v.focal) / h.scale;
    h.cMo = cMo_from_view(view, camera);
    out.ranked.push_back(std::move(h));
  }
  return out;
}

}  // namespace visatec::knowledge
