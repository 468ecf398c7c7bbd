// The detection of second-level features (seed 2.1.4): S22 assembled on the analysis
// grid in row strips, the pruning bounds, the rank measure, the climbs to
// full-resolution peaks of c2 |S22|, and the features with their lines
// (scene_tensor_lines.cpp) merged strongest first.
#include <algorithm>
#include <atomic>
#include <functional>
#include <mutex>
#include <tuple>
#include <cstring>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "cpu_dispatch.hpp"
#include "scene_tensor_detail.hpp"
#include "visatec/engine/parallel_for.hpp"
#include "visatec/features/scene_tensor.hpp"

namespace visatec::features {
namespace {

using detail::kChunk;
using detail::kPixelLanes;
using detail::AnalysedPixel;
using detail::PixelBatch;
using detail::refine_lines_on_planes;


// value = max(value, candidate), for several threads.
void atomic_max(std::atomic<double>& value, double candidate) {
  double current = value.load();
  while (candidate > current && !value.compare_exchange_weak(current, candidate)) {
  }
}

// Sixteen floats as two AVX registers (GCC vector extension); the unaligned variant
// loads from any float address.
using Lanes = float __attribute__((vector_size(32)));
typedef float UnalignedLanes __attribute__((vector_size(32), aligned(4)));  // a typedef: clang ignores aligned(4) on a using (scene_tensor.cpp)

// S22 of a block of kChunk pixels of one row (from x0), entry by entry: the 60
// products of table 2.2, each entry's terms (consecutive in `terms`) summed in
// registers. The moment rows are read whole (SceneTensorMoments pads them to
// kRowPadding floats with zeros).
static_assert(kChunk == SceneTensorMoments::kRowPadding, "blocks are read whole from padded rows");
VISATEC_TARGET_CLONES void assemble_block(
    const std::vector<SceneTensorMoments::AssemblyTerm>& terms, const float* const* moment_rows, int x0,
    float block[36][kChunk]) {
  static_assert(kChunk == 16, "two lanes of eight floats");
  bool written[36] = {};
  Lanes low = {}, high = {};
  int entry = -1;
  auto store = [&] {
    *reinterpret_cast<UnalignedLanes*>(block[entry]) = low;
    *reinterpret_cast<UnalignedLanes*>(block[entry] + 8) = high;
    written[entry] = true;
  };
  for (const SceneTensorMoments::AssemblyTerm& t : terms) {
    const int e = t.row * 6 + t.column;
    if (e != entry) {
      if (entry >= 0) store();
      low = Lanes{};
      high = Lanes{};
      entry = e;
    }
    const float c = float(t.coefficient);
    const float* m = moment_rows[t.moment] + x0;
    low += c * *reinterpret_cast<const UnalignedLanes*>(m);
    high += c * *reinterpret_cast<const UnalignedLanes*>(m + 8);
  }
  if (entry >= 0) store();
  for (int e = 0; e < 36; ++e)
    if (!written[e]) std::fill(block[e], block[e] + kChunk, 0.0f);
}

// |S22| and an upper bound of the response c2 |S22| for one row. With
// p1 = |M|^2 = sum lambda and p2 = |M M^T|^2 = sum lambda^2 (lambda = sigma^2),
// lambda1 >= p2 / p1, so r = sqrt(p1^2 / p2 - 1) >= sigma2 / sigma1 >= sigma3 / sigma1.
// Over sigma3 / sigma1 in [0, rho], c2 of eq. 2.16 (sigma1 = 1, sigma2 = rho) is largest
// at an end: rho / (1 - rho + rho^2) for sigma3 = 0, 2 rho (1 - rho)^2 / (1 + 2 rho^3)
// for sigma3 = rho; the larger of the two increases with rho, so it bounds c2 at r.
// |S22| and the response bound of the `width` first pixels of an assembled block.
[[gnu::always_inline]] inline void block_norm_and_bound(const float block[36][kChunk], int width, float* norm,
                                                        float* bound) {
  float p1[kChunk] = {}, p2[kChunk] = {};
  for (int e = 0; e < 36; ++e)
    for (int x = 0; x < kChunk; ++x) p1[x] += block[e][x] * block[e][x];
  for (int i = 0; i < 6; ++i)
    for (int j = i; j < 6; ++j) {
      float product[kChunk] = {};
      for (int k = 0; k < 6; ++k)
        for (int x = 0; x < kChunk; ++x) product[x] += block[i * 6 + k][x] * block[j * 6 + k][x];
      const float weight = i == j ? 1.0f : 2.0f;
      for (int x = 0; x < kChunk; ++x) p2[x] += weight * product[x] * product[x];
    }
  for (int x = 0; x < width; ++x) {
    const float n = std::sqrt(p1[x]);
    // float rounding: a small margin on r keeps the bound safe.
    const float ratio = p2[x] > 0.0f ? p1[x] * p1[x] / p2[x] - 1.0f : 0.0f;
    const float r = std::min(1.0f, std::sqrt(std::max(ratio, 0.0f)) + 1e-3f);
    norm[x] = n;
    bound[x] = n * std::min(1.0f, 1e-4f + rank_measure_c2_bound(r));
  }
}

// |S22| and the response bound for one row. Blocks whose norm bound from 13 moments
// (SceneTensorMoments::norm_bound_terms) is below `skip_below` everywhere cannot
// reach the cut: their norm is left at zero and their bound is that norm bound.
VISATEC_TARGET_CLONES void norm_and_bound(
    const std::vector<SceneTensorMoments::AssemblyTerm>& terms,
    const std::vector<SceneTensorMoments::NormBoundTerm>& norm_bound_terms, const float* const* moment_rows,
    int cols, float skip_below, float* norm_row, float* bound_row) {
  alignas(64) float block[36][kChunk];
  for (int x0 = 0; x0 < cols; x0 += kChunk) {
    const int width = std::min(kChunk, cols - x0);
    if (skip_below > 0.0f) {
      float cheap[kChunk] = {};
      for (const SceneTensorMoments::NormBoundTerm& t : norm_bound_terms) {
        const float c = float(t.coefficient);
        const float* m = moment_rows[t.moment] + x0;
        for (int x = 0; x < kChunk; ++x) cheap[x] += c * m[x];
      }
      bool below = true;  // false for NaN as well
      for (int x = 0; x < width; ++x) below = below && cheap[x] * 1.001f < skip_below;
      if (below) {
        for (int x = 0; x < width; ++x) norm_row[x0 + x] = 0.0f, bound_row[x0 + x] = cheap[x] * 1.001f;
        continue;
      }
    }
    assemble_block(terms, moment_rows, x0, block);
    block_norm_and_bound(block, width, norm_row + x0, bound_row + x0);
  }
}

// |S22| of the block's pixel (the same float sum as norm_and_bound).
float block_norm(const float block[36][kChunk], int offset) {
  float p1 = 0.0f;
  for (int e = 0; e < 36; ++e) p1 += block[e][offset] * block[e][offset];
  return std::sqrt(p1);
}

// Grid pixels whose response is at least this share of every grid neighbour's start
// climbs. Measured against grid_step 1 on OpenCV's aero1, building, graf1 and left01
// (threshold 0.05): 0.9 finds 85-93 % of the features, 0.8 95-97 %, 0.75 97.1-98.3 %,
// 0.7 97.8-98.8 % (6 % slower than 0.75), 0.5 and below 98-99 % (the rest are peaks
// that no grid pixel climbs to).
constexpr float kClimbRatio = 0.75f;

// Whether no neighbour in the 3x3 neighbourhood of (x, y) exceeds ratio times its response.
bool near_peak(const cv::Mat& response, int x, int y, float ratio) {
  const float r = response.at<float>(y, x);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int xx = x + dx, yy = y + dy;
      if ((!dx && !dy) || xx < 0 || yy < 0 || xx >= response.cols || yy >= response.rows) continue;
      if (ratio * response.at<float>(yy, xx) > r) return false;
    }
  return true;
}

// Whether (x, y) of `response` is a peak: no neighbour in its 3x3 neighbourhood is
// larger, ties going to the first pixel in raster order.
bool is_peak(const cv::Mat& response, int x, int y) {
  const float r = response.at<float>(y, x);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      if (!dx && !dy) continue;
      const int xx = x + dx, yy = y + dy;
      if (xx < 0 || yy < 0 || xx >= response.cols || yy >= response.rows) continue;
      const float other = response.at<float>(yy, xx);
      if (other > r || (other == r && (dy < 0 || (dy == 0 && dx < 0)))) return false;
    }
  return true;
}

// A grid pixel whose response may pass the final threshold, with its 37 moments
// (grid step 1 only).
struct Candidate {
  cv::Point pixel;
  std::array<float, SceneTensorMoments::kCount> moments;
};

// A peak of the full-resolution response (or a pixel analysed on the way to one).
struct Peak {
  cv::Point pixel;
  float response, norm;
  cv::Vec3f rank;
  std::array<float, SceneTensorMoments::kCount> moments;
  cv::Point destination{-1, -1};  // where a climb through this pixel ends, once known
};

// The full-resolution pixels the climbs analysed, found by pixel through an index
// image kept between calls (entries reset after use, not per call).
class EvaluatedPixels {
 public:
  // Forgets the previous call's pixels (also after an exception).
  void start(cv::Size size) {
    if (size != size_) {
      size_ = size;
      index_.assign(std::size_t(size.area()), -1);
    } else {
      for (const Peak& p : pixels_) index_[std::size_t(p.pixel.y * size_.width + p.pixel.x)] = -1;
    }
    pixels_.clear();
  }
  const Peak* find(cv::Point p) const {
    const int at = index_[std::size_t(p.y * size_.width + p.x)];
    return at < 0 ? nullptr : &pixels_[std::size_t(at)];
  }
  void add(const Peak& peak) {
    index_[std::size_t(peak.pixel.y * size_.width + peak.pixel.x)] = int(pixels_.size());
    pixels_.push_back(peak);
  }
  const std::vector<Peak>& pixels() const { return pixels_; }
  Peak& at(cv::Point p) { return pixels_[std::size_t(index_[std::size_t(p.y * size_.width + p.x)])]; }
  std::vector<cv::Point>& path() { return path_; }  // a reused buffer for climb()

 private:
  cv::Size size_;
  std::vector<int> index_;
  std::vector<Peak> pixels_;
  std::vector<cv::Point> path_;
};

// From `start`, moves to the largest response of the 3x3 full-resolution
// neighbourhood (ties to the first in raster order) until the pixel itself is the
// largest: a peak of the full-resolution response, as is_peak defines it.
Peak climb(SceneTensorMoments& tile, const std::array<cv::Mat, 3>& planes,
           const std::vector<SceneTensorMoments::AssemblyTerm>& terms, cv::Point start, EvaluatedPixels& evaluated,
           PixelBatch& batch) {
  const int rows = planes[0].rows, cols = planes[0].cols;
  const cv::Rect image(0, 0, cols, rows);
  alignas(64) float block[36][kChunk];
  const float* moment_rows[SceneTensorMoments::kCount];
  cv::Point at = start;
  // The climb is deterministic: once it reaches a pixel an earlier climb passed, it
  // ends where that one did. The pixels passed learn where they lead.
  std::vector<cv::Point>& path = evaluated.path();
  path.clear();
  // Each move raises the response: the climb ends; the bound only guards against a bug.
  for (int move = 0; move < rows * cols; ++move) {
    if (const Peak* known = evaluated.find(at); known && known->destination.x >= 0) {
      at = known->destination;
      break;
    }
    path.push_back(at);
    const cv::Rect neighbourhood = cv::Rect(at.x - 1, at.y - 1, 3, 3) & image;
    bool missing = false;
    for (int y = neighbourhood.y; y < neighbourhood.y + neighbourhood.height && !missing; ++y)
      for (int x = neighbourhood.x; x < neighbourhood.x + neighbourhood.width && !missing; ++x)
        missing = !evaluated.find({x, y});
    if (missing) {
      tile.compute(planes, neighbourhood, 1);
      Peak pending[kPixelLanes];
      auto flush = [&] {
        AnalysedPixel analysed[kPixelLanes];
        for (int k = 0, count = batch.run(analysed); k < count; ++k) {
          pending[k].response = analysed[k].response;
          pending[k].norm = analysed[k].norm;
          pending[k].rank = analysed[k].rank;
          evaluated.add(pending[k]);
        }
      };
      for (int j = 0; j < neighbourhood.height; ++j) {
        for (int n = 0; n < SceneTensorMoments::kCount; ++n) moment_rows[n] = tile.image(n).ptr<float>(j);
        assemble_block(terms, moment_rows, 0, block);
        for (int i = 0; i < neighbourhood.width; ++i) {
          const cv::Point pixel(neighbourhood.x + i, neighbourhood.y + j);
          if (evaluated.find(pixel)) continue;
          Peak& peak = pending[batch.count];
          peak.pixel = pixel;
          for (int n = 0; n < SceneTensorMoments::kCount; ++n) peak.moments[std::size_t(n)] = moment_rows[n][i];
          batch.add(block, i, block_norm(block, i));
          if (batch.full()) flush();
        }
      }
      if (batch.count > 0) flush();
    }
    cv::Point best = at;
    float best_response = evaluated.find(at)->response;
    for (int y = neighbourhood.y; y < neighbourhood.y + neighbourhood.height; ++y)
      for (int x = neighbourhood.x; x < neighbourhood.x + neighbourhood.width; ++x) {
        const float r = evaluated.find({x, y})->response;
        // Raster order: an earlier pixel wins a tie.
        const bool earlier = y < best.y || (y == best.y && x < best.x);
        if (r > best_response || (r == best_response && earlier)) best = {x, y}, best_response = r;
      }
    if (best == at) break;
    at = best;
  }
  for (const cv::Point p : path) evaluated.at(p).destination = at;
  return *evaluated.find(at);
}

}  // namespace

struct SceneTensorDetector::Workspace {
  OrientationTensorPlanes tensor;
  // On the analysis grid.
  cv::Mat norm, bound, rank, response;
  cv::Mat analysed;  // CV_8U
  // Moment buffers for the strips (one per strip running at once) and for the tiles of the peak climbs.
  detail::ObjectPool<SceneTensorMoments> strip_moments;
  SceneTensorMoments tile;
  EvaluatedPixels evaluated;
};

SceneTensorDetector::SceneTensorDetector(const SceneTensorOptions& options)
    : options_(options), workspace_(std::make_unique<Workspace>()) {
  if (!(options.threshold >= 0.0 && options.threshold < 1.0))
    throw std::invalid_argument("detect_scene_tensor_features: threshold must be in [0, 1)");
  if (options.grid_step < 1 || options.grid_step > 4)
    throw std::invalid_argument("detect_scene_tensor_features: grid_step must be 1 to 4");
  workspace_->tile = SceneTensorMoments(options.window());
}
SceneTensorDetector::~SceneTensorDetector() = default;
SceneTensorDetector::SceneTensorDetector(SceneTensorDetector&&) noexcept = default;
SceneTensorDetector& SceneTensorDetector::operator=(SceneTensorDetector&&) noexcept = default;

SceneTensorFeatures SceneTensorDetector::detect(const cv::Mat& image, SceneTensorMaps* maps) {
  orientation_tensor_planes(image, options_.orientation(), workspace_->tensor);
  return detect_on_planes(workspace_->tensor.abc, maps);
}

SceneTensorFeatures SceneTensorDetector::detect_from_tensor(const cv::Mat& orientation_tensor, SceneTensorMaps* maps) {
  if (orientation_tensor.empty() || orientation_tensor.type() != CV_32FC3)
    throw std::invalid_argument(
        "detect_scene_tensor_features: the orientation tensor must be a non-empty CV_32FC3 image");
  cv::split(orientation_tensor, workspace_->tensor.abc.data());
  return detect_on_planes(workspace_->tensor.abc, maps);
}

SceneTensorFeatures SceneTensorDetector::detect_on_planes(const std::array<cv::Mat, 3>& planes,
                                                          SceneTensorMaps* maps) {
  const SceneTensorOptions& params = options_;
  const SceneTensorWindow window = params.window();
  Workspace& work = *workspace_;
  const SceneTensorMoments& assembly = work.tile;  // the table 2.2 and norm bound terms
  const std::vector<SceneTensorMoments::AssemblyTerm>& terms = assembly.terms();
  const std::vector<SceneTensorMoments::NormBoundTerm>& norm_bound_terms = assembly.norm_bound_terms();
  const int rows = planes[0].rows, cols = planes[0].cols;
  const int step = params.grid_step;
  // The analysis grid: image pixel step (i, j).
  const int grid_rows = (rows + step - 1) / step, grid_cols = (cols + step - 1) / step;

  // The image is processed in strips of grid rows, each from its 37 moment images to
  // its analysed pixels while the moments are in cache (the 37 full-size images would
  // be 45 MB at 640x480, written and read twice).
  const int strip_rows = step == 1 ? 32 : 16;
  const int strips = (grid_rows + strip_rows - 1) / strip_rows;
  work.norm.create(grid_rows, grid_cols, CV_32F);
  work.bound.create(grid_rows, grid_cols, CV_32F);
  work.rank.create(grid_rows, grid_cols, CV_32FC3);
  work.response.create(grid_rows, grid_cols, CV_32F);
  work.response.setTo(cv::Scalar::all(0));
  work.analysed.create(grid_rows, grid_cols, CV_8U);
  work.analysed.setTo(cv::Scalar::all(0));
  cv::Mat& norm = work.norm;
  cv::Mat& bound = work.bound;
  cv::Mat& rank = work.rank;
  cv::Mat& response = work.response;
  // Running maxima over the strips done so far. Pixels whose bound is below
  // threshold * (the largest response found so far) cannot pass threshold * (the
  // image's largest response), which is at least as large: analysing the others gives
  // the result of analysing every pixel. Per strip a first cut at threshold * (the
  // largest bound so far) finds strong responses quickly, a second cut analyses the rest.
  std::atomic<double> max_bound{0.0}, max_response{0.0};
  // (On a coarser grid a full-resolution peak just above the threshold may have every
  // grid neighbour just below it, and is missed. Analysing the grid down to a lower
  // threshold finds those too, but measured 40 % slower on the benchmark image, for
  // peaks within a few per cent of the threshold, which are fragile anyway.)
  // Grid pixels whose response may pass the final threshold, with their 37 moments.
  std::vector<std::vector<Candidate>> strip_candidates(static_cast<std::size_t>(strips));
  parallel_for(cv::Range(0, strips), [&](const cv::Range& range) {
    std::unique_ptr<SceneTensorMoments> moments =
        work.strip_moments.take([&] { return std::make_unique<SceneTensorMoments>(window); });
    alignas(64) float block[36][kChunk];
    const float* moment_rows[SceneTensorMoments::kCount];
    PixelBatch batch;  // its lanes' bases carry over from pixel to pixel
    for (int strip = range.start; strip < range.end; ++strip) {
      const int y_begin = strip * strip_rows, y_end = std::min(grid_rows, y_begin + strip_rows);
      moments->compute(planes, cv::Rect(0, step * y_begin, cols, step * (y_end - 1 - y_begin) + 1), step);
      auto rows_of = [&](int y) {
        for (int n = 0; n < SceneTensorMoments::kCount; ++n)
          moment_rows[n] = moments->image(n).ptr<float>(y - y_begin);
      };
      // Pass 1: |S22| and an upper bound of the response (see norm_and_bound).
      float strip_max_bound = 0.0f;
      for (int y = y_begin; y < y_end; ++y) {
        rows_of(y);
        float* u = bound.ptr<float>(y);
        // Blocks that cannot reach the cut already known are not assembled.
        const float skip_below = float(params.threshold * max_response.load());
        norm_and_bound(terms, norm_bound_terms, moment_rows, grid_cols, skip_below, norm.ptr<float>(y), u);
        for (int x = 0; x < grid_cols; ++x) strip_max_bound = std::max(strip_max_bound, u[x]);
      }
      atomic_max(max_bound, double(strip_max_bound));
      auto analyse = [&](bool by_bound) {
        for (int y = y_begin; y < y_end; ++y) {
          const double minimum_bound = params.threshold * (by_bound ? max_bound.load() : max_response.load());
          const float* n = norm.ptr<float>(y);
          const float* u = bound.ptr<float>(y);
          uchar* done = work.analysed.ptr<uchar>(y);
          bool any = false;
          for (int x = 0; x < grid_cols && !any; ++x) any = !done[x] && u[x] >= minimum_bound && u[x] > 0.0f;
          if (!any) continue;
          rows_of(y);
          int assembled = -1;  // first pixel of the block in `block`
          double row_max = 0.0;
          int pending[kPixelLanes];
          auto flush = [&] {
            AnalysedPixel analysed[kPixelLanes];
            for (int k = 0, count = batch.run(analysed); k < count; ++k) {
              const int x = pending[k];
              const AnalysedPixel& pixel = analysed[k];
              rank.at<cv::Vec3f>(y, x) = pixel.rank;
              response.at<float>(y, x) = pixel.response;
              row_max = std::max(row_max, double(pixel.response));
              if (pixel.response >= params.threshold * std::max(row_max, max_response.load()) &&
                  pixel.response > 0.0f) {
                Candidate candidate{{x, y}, {}};
                if (step == 1)  // on a coarser grid the climbs compute their own moments
                  for (int i = 0; i < SceneTensorMoments::kCount; ++i)
                    candidate.moments[std::size_t(i)] = moment_rows[i][x];
                strip_candidates[std::size_t(strip)].push_back(candidate);
              }
            }
          };
          for (int x = 0; x < grid_cols; ++x) {
            if (done[x] || u[x] < minimum_bound || !(u[x] > 0.0f)) continue;
            done[x] = 1;
            const int x0 = x - x % kChunk;
            if (assembled != x0) {
              assemble_block(terms, moment_rows, x0, block);
              assembled = x0;
            }
            pending[batch.count] = x;
            batch.add(block, x - x0, n[x]);
            if (batch.full()) flush();
          }
          if (batch.count > 0) flush();
          atomic_max(max_response, row_max);
        }
      };
      analyse(true);
      analyse(false);
    }
    work.strip_moments.give_back(std::move(moments));
  });
  if (!std::isfinite(max_bound.load()) || !cv::checkRange(norm))
    throw std::invalid_argument("detect_scene_tensor_features: non-finite values (NaN or inf) in the image");

  // The peaks: on a grid of step 1 the grid's peaks themselves; on a coarser grid each
  // grid peak climbs at full resolution to a peak of the full-resolution response.
  std::vector<Peak> peaks;
  const double grid_cut = std::max(params.threshold * max_response.load(), 1e-300);
  EvaluatedPixels& evaluated = work.evaluated;  // full-resolution pixels analysed by the climbs
  evaluated.start(cv::Size(cols, rows));
  PixelBatch climb_batch;  // warm starts carry over from climb to climb (mostly neighbours)
  std::vector<cv::Point> starts;  // grid pixels that climb
  for (const std::vector<Candidate>& strip : strip_candidates)
    for (const Candidate& candidate : strip) {
      const int x = candidate.pixel.x, y = candidate.pixel.y;
      const float r = response.at<float>(y, x);
      if (r < grid_cut) continue;
      if (step == 1) {
        if (!is_peak(response, x, y)) continue;
        peaks.push_back({candidate.pixel, r, norm.at<float>(y, x), rank.at<cv::Vec3f>(y, x), candidate.moments});
        continue;
      }
      // A peak of the full-resolution response may lie between grid pixels that are
      // all exceeded by a grid neighbour (on a ridge of c2 |S22| with several maxima):
      // every grid pixel close to the largest of its neighbourhood starts a climb.
      if (near_peak(response, x, y, kClimbRatio)) starts.push_back(candidate.pixel);
    }
  // Weakest first: a climb from a stronger start often lies on a weaker one's path and
  // then costs nothing.
  std::stable_sort(starts.begin(), starts.end(),
                   [&](cv::Point a, cv::Point b) { return response.at<float>(a) < response.at<float>(b); });
  for (const cv::Point g : starts)
    peaks.push_back(climb(work.tile, planes, terms, step * g, evaluated, climb_batch));
  if (step > 1) {
    // Climbs that met end on the same pixel: keep one.
    std::sort(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) {
      return std::tie(a.pixel.y, a.pixel.x) < std::tie(b.pixel.y, b.pixel.x);
    });
    peaks.erase(std::unique(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) { return a.pixel == b.pixel; }),
                peaks.end());
  }
  double max_peak = max_response.load();
  for (const Peak& peak : peaks) max_peak = std::max(max_peak, double(peak.response));
  const double minimum_response = std::max(params.threshold * max_peak, 1e-300);

  // Which pixels beyond those that matter were analysed depends on the order the
  // strips ran in (threads): the maps keep only the pixels whose bound reaches the
  // grid's cut, the same set whatever the order, and the pixels the climbs analysed.
  if (maps) {
    cv::Mat grid_rank = rank.clone(), grid_response = response.clone();
    const float cut = float(params.threshold * max_response.load());
    for (int y = 0; y < grid_rows; ++y) {
      const float* u = bound.ptr<float>(y);
      const uchar* done = work.analysed.ptr<uchar>(y);
      float* r = grid_response.ptr<float>(y);
      cv::Vec3f* c = grid_rank.ptr<cv::Vec3f>(y);
      for (int x = 0; x < grid_cols; ++x)
        if (!(done[x] && u[x] >= cut && u[x] > 0.0f)) r[x] = 0.0f, c[x] = cv::Vec3f(0.0f, 0.0f, 0.0f);
    }
    if (step == 1) {
      *maps = {grid_rank, grid_response, norm.clone()};
    } else {
      // Each grid value over its step x step block, then the climbs' pixels.
      const cv::Rect image_rect(0, 0, cols, rows);
      auto full = [&](const cv::Mat& grid) {
        cv::Mat out;
        cv::resize(grid, out, cv::Size(grid_cols * step, grid_rows * step), 0, 0, cv::INTER_NEAREST);
        return out(image_rect).clone();
      };
      *maps = {full(grid_rank), full(grid_response), full(norm)};
      for (const Peak& pixel : evaluated.pixels()) {
        maps->rank.at<cv::Vec3f>(pixel.pixel) = pixel.rank;
        maps->response.at<float>(pixel.pixel) = pixel.response;
        maps->norm.at<float>(pixel.pixel) = pixel.norm;
      }
    }
  }

  // Strongest first (ties in raster order), each kept unless a stronger feature's
  // crossing lies within min_separation: the same as building every feature and
  // then merging, but max_keypoints ends the work early.
  std::stable_sort(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) { return a.response > b.response; });
  SceneTensorFeatures features;
  auto separated = [&](cv::Point2d position, double separation) {
    for (const SceneTensorFeature& kept : features) {
      const cv::Point2d d = kept.position - position;
      if (d.x * d.x + d.y * d.y < separation * separation) return false;
    }
    return true;
  };
  for (const Peak& peak : peaks) {
    if (peak.response < minimum_response) break;
    if (params.max_keypoints > 0 && int(features.size()) >= params.max_keypoints) break;
    const int x = peak.pixel.x, y = peak.pixel.y;
    SceneTensorFeature feature;
    feature.peak = peak.pixel;
    feature.response = peak.response;
    feature.norm = peak.norm;
    feature.rank = {peak.rank[0], peak.rank[1], peak.rank[2]};
    const CompactSceneTensor s22 = assembly.compact_from(peak.moments.data());
    if (!extract_lines(s22, window, cv::Point2d(x, y), feature.lines, feature.position)) continue;
    if (params.refine_iterations > 0 &&
        !refine_lines_on_planes(planes, s22, window, cv::Point2d(x, y), params.refine_iterations,
                                feature.lines, feature.position))
      continue;
    const cv::Point2d shift = feature.position - cv::Point2d(x, y);
    if (std::hypot(shift.x, shift.y) > params.max_crossing_distance) continue;
    const double cosine = std::abs(feature.lines[0].normal.dot(feature.lines[1].normal));
    if (std::acos(std::min(1.0, cosine)) < params.min_line_angle) continue;
    if (separated(feature.position, params.min_separation)) features.push_back(feature);
  }
  return features;
}

SceneTensorFeatures detect_scene_tensor_features(const cv::Mat& image, const SceneTensorOptions& options,
                                                 SceneTensorMaps* maps) {
  SceneTensorDetector detector(options);
  return detector.detect(image, maps);
}

SceneTensorFeatures detect_scene_tensor_features_from_tensor(const cv::Mat& tensor, const SceneTensorOptions& options,
                                                             SceneTensorMaps* maps) {
  SceneTensorDetector detector(options);
  return detector.detect_from_tensor(tensor, maps);
}

}  // namespace visatec::features
