#pragma once
// The reference estimator: the nearest training view by normalised
// cross-correlation of the object's region. The region is everything brighter
// than `threshold` (the object on a dark background, as in training, seed
// 4.2.3); it is cut out as a disc around its centroid whose radius reaches its
// farthest pixel, sampled to template_size x template_size, so the comparison
// does not depend on where the object is or how large it appears. The query
// disc is compared at `rotation_steps` in-plane angles; the best angle of the
// best view gives alpha (refined by a parabola over the neighbouring angles),
// and theta and phi are refined between the grid neighbours of the best view by
// a parabola through their correlations. Scale is the square root of the ratio
// of the region areas; the position of the reference point follows from the
// training view's, moved with the region (seed eq. 4.10: pq = t + s R pp).
#include <cstddef>
#include <string>
#include <vector>

#include "visatec/knowledge/trainable_estimator.hpp"

namespace visatec::knowledge {

struct NearestViewOptions {
  int template_size = 48;    // pixels across the disc
  double threshold = 25;     // grey level separating the object from the dark background
  int rotation_steps = 36;   // in-plane angles tried over 360 deg; 1: none (alpha = 0)
  bool interpolate = true;   // refine theta and phi between grid neighbours
};

// The object's region in a grey image: centroid, farthest-pixel radius, area.
struct ObjectRegion {
  bool found = false;
  cv::Point2d centroid;
  double radius = 0.0;  // pixels
  double area = 0.0;    // pixels
};
ObjectRegion find_object_region(const cv::Mat& grey, double threshold);

// The disc of `region` turned by alpha (radians, image x toward y), sampled to
// size x size, zero mean and unit norm inside the inscribed circle, 0 outside.
cv::Mat disc_template(const cv::Mat& grey, const ObjectRegion& region, double alpha, int size);

class NearestViewEstimator : public TrainableEstimator {
 public:
  static constexpr const char* kName = "ncc_nearest_view";
  static constexpr std::uint32_t kVersion = 1;

  explicit NearestViewEstimator(std::string object, NearestViewOptions options = {});

  std::string name() const override { return kName; }
  std::uint32_t database_version() const override { return kVersion; }
  void train(const std::vector<LabelledView>& views) override;
  std::size_t trained_views() const override { return views_.size(); }
  void save(const std::filesystem::path& file) const override;
  void load(const std::filesystem::path& file) override;
  ObjectHypotheses estimate(const cv::Mat& image, const CameraModel& camera, std::size_t count = 5) const override;

  const NearestViewOptions& options() const { return options_; }
  void set_options(const NearestViewOptions& options);

 private:
  struct View {
    std::size_t id = 0;
    ViewLabel label;
    Pose cMo;
    double focal = 1.0;      // fx of the training camera
    ObjectRegion region;
    cv::Point2d reference;   // the reference point's pixel
    cv::Mat disc;            // template_size x template_size, CV_32F
  };
  std::string object_;
  NearestViewOptions options_;
  std::vector<View> views_;
};

}  // namespace visatec::knowledge
