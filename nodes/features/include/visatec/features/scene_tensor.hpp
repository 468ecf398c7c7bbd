#pragma once
// 2D scene tensor S22 (seed 2.1, Nordberg): per pixel p
//   S22(p) = sum_x g(x) S20(x) (x) S02(x),  S20 = xH xH^T, xH = (x0, x1, x2),
//   S02(x) = K(x) T(p + x) K(x)^T, K(x) = (-x^T ; l0 I)      (eq. 2.8-2.12)
// with x the offset from p (x1 to the right, x2 down) and T the orientation tensor.
// Every element is a sum of Gaussian-weighted monomials x1^i x2^j (i + j <= 4) of a,
// b or c (table 2.2), so S22 at all pixels follows from 37 moment images computed
// with 47 separable 1D correlations (fig. 2.4, eq. 2.13-2.15).
//
// Matrix forms: `scene_tensor_*` return the 9x9 reshaping of table 2.2, row
// 3i + j from S20(i, j), column 3k + l from S02(k, l) (0-based). The compact 6x6
// form uses the orthonormal basis of symmetric 3x3 matrices (off-diagonal
// entries times sqrt 2): it has the same singular values as the 9x9 form.
#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "visatec/engine/formats/keypoints.hpp"
#include "visatec/engine/value.hpp"
#include "visatec/features/orientation_tensor.hpp"

namespace visatec::features {

using SceneTensorMatrix = Eigen::Matrix<double, 9, 9>;
using CompactSceneTensor = Eigen::Matrix<double, 6, 6>;

struct SceneTensorWindow {
  double sigma = 2.0;  // pixels, g(x) of eq. 2.12 (seed 4.2.1)
  double x0 = 1.0;     // homogeneous scale of positions (seed 4.2.1)
  double l0 = 50.0;    // homogeneous scale of line normals (seed 4.2.1)
  // g is truncated at radius ceil(4 sigma): the fourth-order moments weight the
  // tails more than a plain blur, so 3 sigma would cut noticeably.
  int radius() const;
};

// The 37 moment images m_{ch,i,j}(p) = sum_x g(x) x1^i x2^j ch(p + x), ch in {a, b, c},
// zero outside the image (structure ends at the border; reflection would invent lines).
class SceneTensorMoments {
 public:
  static constexpr int kCount = 37;
  SceneTensorMoments();
  // `orientation_tensor` is CV_32FC3 (a, b, c). 47 1D correlations.
  SceneTensorMoments(const cv::Mat& orientation_tensor, const SceneTensorWindow& window);
  // No moments yet: fill them with compute or compute_rows (a reusable buffer).
  explicit SceneTensorMoments(const SceneTensorWindow& window);
  ~SceneTensorMoments();
  SceneTensorMoments(SceneTensorMoments&&) noexcept;
  SceneTensorMoments& operator=(SceneTensorMoments&&) noexcept;
  SceneTensorMoments(const SceneTensorMoments&) = delete;  // holds per-channel work buffers
  SceneTensorMoments& operator=(const SceneTensorMoments&) = delete;

  // The moments on a grid of `step` pixels inside `region` of the image: grid pixel
  // (i, j) is image pixel region.tl() + step (i, j), i < ceil(width / step),
  // j < ceil(height / step). `planes` are the tensor's three CV_32F planes (a, b, c) of
  // the whole image: the window reaches outside the region (zero beyond the image).
  // Exactly the values of the whole image's moments at those pixels: a grid of step 2
  // costs about a third of step 1. The buffers are reused between calls (no
  // allocation once a call of the same size has run).
  void compute(const std::array<cv::Mat, 3>& planes, cv::Rect region, int step = 1);
  // The moments of the image rows [rows.start, rows.end) at every pixel: compute() of
  // those full rows with step 1, so image row y is row y - rows.start here.
  void compute_rows(const std::array<cv::Mat, 3>& planes, cv::Range rows);

  const SceneTensorWindow& window() const { return window_; }
  // The grid: its size, the image pixel of grid pixel (0, 0) and the step.
  cv::Size size() const { return size_; }
  cv::Point origin() const { return origin_; }
  int step() const { return step_; }
  // Moment image `index` on the grid. Its rows may be read (not written) up to a
  // multiple of kRowPadding floats: the padding holds zeros.
  const cv::Mat& image(int index) const { return images_[std::size_t(index)]; }
  static constexpr int kRowPadding = 16;
  // Index of the moment of channel (0 a, 1 b, 2 c) with powers i (x1) and j (x2), -1 if unused.
  static int index(int channel, int i, int j);
  // The 1D passes of the last compute(): 47 for rows and grids, 49 for a tile (its
  // own routine: 12 vertical passes, then one row pass per moment).
  int correlation_count() const { return correlations_; }

  // S22 at grid pixel (x, y) from the moments (table 2.2).
  CompactSceneTensor compact_at(int x, int y) const;
  SceneTensorMatrix at(int x, int y) const;
  // The same from the 37 values of the moments at one pixel (for dense loops).
  CompactSceneTensor compact_from(const float* moments) const;

  // compact(row, column) += coefficient * moment: the 60 products of table 2.2.
  struct AssemblyTerm {
    int row, column, moment;
    double coefficient;
  };
  const std::vector<AssemblyTerm>& terms() const { return terms_; }

  // An upper bound of |S22| (Frobenius) from 13 moments, |S22| <= sum_x g |S20| |S02|
  // <= sum_x g (x0^2 + |x|^2) (x^T T x + l0^2 tr T) (S02 is positive semi-definite):
  // about 1.6 |S22| on an edge, 13 products instead of 60 and the norm.
  struct NormBoundTerm {
    int moment;
    double coefficient;
  };
  const std::vector<NormBoundTerm>& norm_bound_terms() const { return norm_bound_terms_; }
  double norm_bound_at(int x, int y) const;

 private:
  struct ChannelPlan;  // kernels and buffers of one channel's 1D correlations
  void plan();
  // compute() of a region a few pixels wide, step 1 (storage already sized).
  void compute_tile(const std::array<cv::Mat, 3>& planes, cv::Rect region);

  SceneTensorWindow window_;
  std::vector<AssemblyTerm> terms_;
  std::vector<NormBoundTerm> norm_bound_terms_;
  cv::Size size_;
  cv::Point origin_;
  int step_ = 1;
  // The 37 images row-interleaved in one buffer (row y of image n at buffer row
  // 37 y + n), so that one pixel row of all moments is contiguous in memory.
  cv::Mat storage_;
  std::array<cv::Mat, kCount> images_;
  std::vector<std::unique_ptr<ChannelPlan>> plans_;
  std::vector<float> tile_vertical_, tile_horizontal_, tile_patch_;  // compute_tile's weights and patch
  int correlations_ = 0;
  int grid_correlations_ = 0, tile_correlations_ = 0;  // of each path, from the plans
};

// Direct evaluation of eq. 2.12 at one pixel: slow, the oracle for the separable form.
SceneTensorMatrix scene_tensor_direct(const cv::Mat& orientation_tensor, cv::Point pixel,
                                      const SceneTensorWindow& window);
CompactSceneTensor compact_scene_tensor(const SceneTensorMatrix& tensor);
SceneTensorMatrix full_scene_tensor(const CompactSceneTensor& compact);

// Rank measure of eq. 2.16 from the three largest singular values s1 >= s2 >= s3 >= 0.
// c1 + c2 + c3 = 1; the denominator 3d - 3qt + t^3 equals s1^3 + s2^3 + s3^3.
// All zero (no structure): (0, 0, 0).
struct RankMeasure {
  double c1 = 0.0, c2 = 0.0, c3 = 0.0;
};
RankMeasure rank_measure(double s1, double s2, double s3);
// The largest c2 of any s1 >= s2 >= s3 >= 0 with s2 <= rho s1 (rho in [0, 1]): the
// detection analyses only pixels whose |S22| times this bound may pass the threshold.
inline float rank_measure_c2_bound(float rho) {
  const float r = rho < 0.0f ? 0.0f : (rho > 1.0f ? 1.0f : rho);
  const float rank_two = r / (1.0f - r + r * r);                                        // s3 = 0
  const float equal = 2.0f * r * (1.0f - r) * (1.0f - r) / (1.0f + 2.0f * r * r * r);  // s3 = s2
  return rank_two > equal ? rank_two : equal;
}

// One line segment of a second-level feature (seed 2.1.5), absolute image coordinates.
struct SceneTensorLine {
  cv::Vec2d normal;                // unit normal n; points x on the line satisfy n . x = distance
  double distance = 0.0;           // pixels
  cv::Vec2d direction;             // unit vector along the line, from the crossing toward the segment
  cv::Point2d centre;              // centre of gravity m of the segment (eq. 2.7)
  cv::Matx22d covariance;          // covariance C of the segment (eq. 2.7), pixels^2
  double weight = 0.0;             // k of eq. 2.7 (gradient energy of the segment in the window)
  double direction_angle() const;  // atan2 of `direction`, radians (image axes: x right, y down)
};

// A second-level feature: two line segments and their crossing (seed 2.1.4).
struct SceneTensorFeature {
  cv::Point2d position;   // crossing of the two lines: the sub-pixel feature position
  cv::Point peak;         // pixel of the response peak (c2 times tensor norm)
  double response = 0.0;  // c2 * |S22|
  RankMeasure rank;
  double norm = 0.0;  // Frobenius norm of S22 at the peak
  std::array<SceneTensorLine, 2> lines;
  double opening_angle() const;  // angle between the two segment directions, [0, pi]
};

using SceneTensorFeatures = std::vector<SceneTensorFeature>;

struct SceneTensorOptions {
  // Seed 4.2.1 names one sigma = 1 for the orientation tensor; read here as the
  // derivative scale, with no separate integration, because the S22 window g(x)
  // integrates already (and an extra blur mixes the orientations of the two lines
  // near a corner: at 30 degrees it loses the feature).
  double derivative_sigma = 1.0;
  double integration_sigma = 0.0;
  // The window of S22, SceneTensorWindow's fields: sigma 2, x0 = 1, l0 = 50 (seed 4.2.1).
  double sigma = SceneTensorWindow{}.sigma;
  double x0 = SceneTensorWindow{}.x0;
  double l0 = SceneTensorWindow{}.l0;
  double threshold = 0.05;             // keep peaks with response >= threshold * max response
  double max_crossing_distance = 8.0;  // pixels from the peak; farther: lines do not meet here
  double min_line_angle = 0.25;        // radians between the lines; below: parallel, rejected
  double min_separation = 1.5;         // pixels; weaker features with a closer crossing are merged
  int max_keypoints = 0;               // strongest first; 0: all
  // Refit each line to the orientation tensor along its segment, leaving out the
  // blurred neighbourhood of the crossing (an addition to the seed's method: the
  // window around a corner mixes orientations there and biases the S22 lines by
  // several degrees). 0 iterations: the lines of S22 as they are.
  int refine_iterations = 3;
  // Pixels between the S22 evaluations of the detection pass, 1 to 4. With 1 every
  // pixel is analysed. With 2 the moments, bound and rank measure are evaluated on
  // every other row and column (a third of the correlations, a quarter of the rest:
  // S22 is smooth at the window's scale, sigma 2), and every grid pixel within 0.75
  // of its largest grid neighbour then climbs at full resolution to a 3x3 peak of the
  // full-resolution response: the features are full-resolution peaks, 97-98 % of
  // those of step 1 on photographs (the rest are weak peaks no grid pixel climbs to),
  // at about 0.6 of its time. Steps 3 and 4 lose 10-20 % and are not recommended.
  int grid_step = 2;

  OrientationTensorOptions orientation() const { return {derivative_sigma, integration_sigma}; }
  SceneTensorWindow window() const { return {sigma, x0, l0}; }

  template <class Schema>
  static void describe(Schema& s) {
    using O = SceneTensorOptions;
    s.field("derivative_sigma", &O::derivative_sigma, "pixels, gradient scale of the orientation tensor")
        .range(0.1, 50);
    s.field("integration_sigma", &O::integration_sigma,
            "pixels, extra integration of the orientation tensor; 0: none")
        .range(0, 50);
    s.field("sigma", &O::sigma, "pixels, window g(x) of S22 (eq. 2.12)").range(0.3, 50);
    s.field("x0", &O::x0, "homogeneous scale of positions").range(1e-3, 1e3);
    s.field("l0", &O::l0, "homogeneous scale of line normals").range(1e-3, 1e4);
    s.field("threshold", &O::threshold, "keep peaks with response >= threshold * the image's largest")
        .range(0, 0.999);
    s.field("max_crossing_distance", &O::max_crossing_distance,
            "pixels between peak and crossing; farther: rejected")
        .range(0, 1e3);
    s.field("min_line_angle", &O::min_line_angle, "radians between the two lines; below: parallel, rejected")
        .range(0, 1.5707963);
    s.field("min_separation", &O::min_separation, "pixels; weaker features with a closer crossing are merged")
        .range(0, 1e3);
    s.field("max_keypoints", &O::max_keypoints, "keep the strongest N; 0: all").range(0, 1e7);
    s.field("refine_iterations", &O::refine_iterations,
            "line refits to the orientation tensor; 0: S22 lines as they are")
        .range(0, 20);
    s.field("grid_step", &O::grid_step,
            "pixels between S22 evaluations of the detection pass; peaks are then climbed at full "
            "resolution (1: every pixel, about 1.4x slower)")
        .range(1, 4);
  }
};

// Dense maps of the detection, optional output, the size of the image. With a grid
// step above 1 each grid value fills its step x step block, and the pixels the peak
// climbs analysed hold their own values.
struct SceneTensorMaps {
  cv::Mat rank;      // CV_32FC3 (c1, c2, c3); zero where S22 was not analysed
  cv::Mat response;  // CV_32F, c2 * |S22|
  cv::Mat norm;      // CV_32F, |S22| (Frobenius)
};

// The detection with its work buffers kept between calls: a stream of images of one
// size then runs without allocating (the node keeps one). One call at a time.
class SceneTensorDetector {
 public:
  explicit SceneTensorDetector(const SceneTensorOptions& options = {});  // throws for bad parameters
  ~SceneTensorDetector();
  SceneTensorDetector(SceneTensorDetector&&) noexcept;
  SceneTensorDetector& operator=(SceneTensorDetector&&) noexcept;

  const SceneTensorOptions& options() const { return options_; }
  SceneTensorFeatures detect(const cv::Mat& image, SceneTensorMaps* maps = nullptr);
  SceneTensorFeatures detect_from_tensor(const cv::Mat& orientation_tensor, SceneTensorMaps* maps = nullptr);

 private:
  struct Workspace;
  SceneTensorFeatures detect_on_planes(const std::array<cv::Mat, 3>& planes, SceneTensorMaps* maps);
  SceneTensorOptions options_;
  std::unique_ptr<Workspace> workspace_;
};

// Full pipeline: orientation tensor, S22 by the separable correlator, rank measure,
// peaks of c2 * |S22|, line extraction and crossing. Features sorted by response.
SceneTensorFeatures detect_scene_tensor_features(const cv::Mat& image, const SceneTensorOptions& options = {},
                                                 SceneTensorMaps* maps = nullptr);
SceneTensorFeatures detect_scene_tensor_features_from_tensor(const cv::Mat& orientation_tensor,
                                                             const SceneTensorOptions& options = {},
                                                             SceneTensorMaps* maps = nullptr);

// Plain keypoints for the features: position = crossing, response = c2 |S22|, and
// the attributes peak_x, peak_y, c1, c2, c3, tensor_norm, opening_angle and per line
// k in {0, 1}: line<k>_normal_x, line<k>_normal_y, line<k>_distance (n . x = distance),
// line<k>_direction (radians, from the crossing toward the segment), line<k>_centre_x,
// line<k>_centre_y, line<k>_covariance_xx, _xy, _yy, line<k>_weight.
Keypoints to_keypoints(const SceneTensorFeatures& features);

// The two lines (and their crossing) of one S22 (seed 2.1.5). `offset` is the
// absolute position of the window centre. False when S22 does not hold two
// non-parallel lines.
bool extract_lines(const CompactSceneTensor& tensor, const SceneTensorWindow& window, cv::Point2d offset,
                   std::array<SceneTensorLine, 2>& lines, cv::Point2d& crossing);

// Refits the two lines to the orientation tensor (see refine_iterations) and updates
// the crossing, centres, covariances and directions from `tensor` (S22 at `offset`).
// False when a line loses its support.
bool refine_lines(const cv::Mat& orientation_tensor, const CompactSceneTensor& tensor, const SceneTensorWindow& window,
                  cv::Point2d offset, int iterations, std::array<SceneTensorLine, 2>& lines, cv::Point2d& crossing);

}  // namespace visatec::features

VISATEC_VALUE_TYPE(visatec::features::SceneTensorFeatures, "scene_tensor_features")
