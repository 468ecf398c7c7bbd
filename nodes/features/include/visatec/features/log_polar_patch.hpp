#pragma once
// The log-polar single patch feature (seed 2.3, used by the pose step of 4.3):
// a log-polar grid around a keypoint, resampled with cubic (Catmull-Rom) interpolation from
// the grey or the edge image. Rows are log-radius, columns angle, so a rotation
// of the image about the keypoint shifts the patch circularly along the
// columns and a scaling shifts it along the rows. The magnitude of the patch's
// 2D Fourier transform is therefore invariant to rotation (exactly, for
// rotations by whole angular steps) and approximately to scale; the complex
// spectrum is kept too, so the pose step can recover rotation and scale by
// circular (phase) correlation between a query and a prototype patch.
//
// FFTW plans are created once per LogPolarSampler and reused for every patch
// through FFTW's new-array execute functions, which are thread safe; only
// planning is not, so plan creation and destruction take a process-wide lock.
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "visatec/engine/formats/keypoints.hpp"

namespace visatec::features {

struct LogPolarGrid {
  int radial_samples = 32;   // rows, log-spaced from min_radius to max_radius
  int angular_samples = 32;  // columns, angle 2 pi j / angular_samples from +x toward +y
  double min_radius = 1.0;   // pixels
  double max_radius = 16.0;  // pixels
  // Radius of row i.
  double radius(int row) const;
  // log(radius(i + 1) / radius(i)).
  double log_radius_step() const;
};

enum class LogPolarSource { Grey, Edge };

// What a features.LogPolarPatch node samples: the grid's fields (its defaults)
// and the source image. Flat, so that each field is one parameter.
struct LogPolarPatchOptions {
  int radial_samples = LogPolarGrid{}.radial_samples;
  int angular_samples = LogPolarGrid{}.angular_samples;
  double min_radius = LogPolarGrid{}.min_radius;
  double max_radius = LogPolarGrid{}.max_radius;
  LogPolarSource source = LogPolarSource::Grey;
  double derivative_sigma = 1.0;  // pixels, Gaussian derivatives of the edge image

  LogPolarGrid grid() const { return {radial_samples, angular_samples, min_radius, max_radius}; }

  template <class Schema>
  static void describe(Schema& s) {
    using O = LogPolarPatchOptions;
    s.field("radial_samples", &O::radial_samples, "rows: log-spaced radii").range(2, 1024);
    s.field("angular_samples", &O::angular_samples, "columns: angles 2 pi j / n").range(4, 1024);
    s.field("min_radius", &O::min_radius, "innermost radius, pixels").range(0.1, 1000);
    s.field("max_radius", &O::max_radius, "outermost radius, pixels").range(0.2, 5000);
    s.field("source", &O::source, "sample the grey image or its gradient magnitude",
            {{"grey", LogPolarSource::Grey}, {"edge", LogPolarSource::Edge}});
    s.field("derivative_sigma", &O::derivative_sigma,
            "Gaussian derivative scale of the edge image (source: edge), pixels")
        .range(0.3, 20);
    s.rule("max_radius", [](const O& o) -> std::string {
      return o.max_radius > o.min_radius ? "" : "must exceed min_radius";
    });
  }
};

struct LogPolarPatch {
  Keypoint keypoint;   // where the grid was centred
  cv::Mat samples;     // CV_64F, radial_samples x angular_samples
  cv::Mat spectrum;    // CV_64FC2 (re, im), the full 2D DFT of samples (unnormalised)
  cv::Mat magnitude;   // CV_64F, |spectrum|: the rotation- and scale-invariant descriptor
};

struct LogPolarPatches {
  LogPolarGrid grid;
  LogPolarSource source = LogPolarSource::Grey;
  std::vector<LogPolarPatch> patches;
};

// Rotation and scale of a query patch relative to a prototype: the query image
// is the prototype image rotated by `rotation` (radians, from +x toward +y) and
// scaled by `scale` about the keypoint.
struct LogPolarRotationScale {
  double rotation = 0.0;
  double scale = 1.0;
  double peak = 0.0;  // height of the correlation peak (1: identical up to the shift)
};

class LogPolarSampler {
 public:
  explicit LogPolarSampler(LogPolarGrid grid = {});
  ~LogPolarSampler();
  LogPolarSampler(const LogPolarSampler&) = delete;
  LogPolarSampler& operator=(const LogPolarSampler&) = delete;

  const LogPolarGrid& grid() const { return grid_; }

  // The image to sample: grey in [0, 1], or its Gaussian gradient magnitude at
  // edge_sigma. Throws std::invalid_argument for an empty or unsupported image.
  static cv::Mat source_image(const cv::Mat& image, LogPolarSource source, double edge_sigma);

  // One patch around `keypoint` in a CV_64F source image (from source_image).
  // Samples outside the image are mirrored (BORDER_REFLECT_101).
  LogPolarPatch sample(const cv::Mat& source, const Keypoint& keypoint) const;

  LogPolarPatches sample_all(const cv::Mat& image, const Keypoints& keypoints, LogPolarSource source,
                             double edge_sigma) const;

  // Circular correlation of the two spectra (half-whitened, see the source): the peak's column gives the
  // rotation, its row the log-scale (seed 4.3: "a modified circular
  // correlation ... yields a response where we can find the votes on scale and
  // rotation by locating the peak"). Both patches must come from this grid.
  LogPolarRotationScale rotation_scale(const LogPolarPatch& query, const LogPolarPatch& prototype) const;

 private:
  struct Plans;
  LogPolarGrid grid_;
  cv::Mat unit_x_, unit_y_;  // CV_64F grid offsets r cos(theta), r sin(theta)
  std::unique_ptr<Plans> plans_;
};

// Relative L2 distance |a - b| / |a| of two descriptors (magnitudes).
double descriptor_distance(const cv::Mat& a, const cv::Mat& b);

std::string to_string(LogPolarSource source);

}  // namespace visatec::features

VISATEC_VALUE_TYPE(visatec::features::LogPolarPatches, "log_polar_patches")
