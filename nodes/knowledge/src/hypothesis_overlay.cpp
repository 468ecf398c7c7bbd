#include "visatec/knowledge/hypothesis_overlay.hpp"

#include <cmath>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace visatec::knowledge {

cv::Mat draw_hypotheses(const cv::Mat& image, const ObjectHypotheses& hypotheses, const KnowledgeBase& base,
                        const std::filesystem::path& folder, const HypothesisOverlayOptions& options) {
  cv::Mat out;
  if (image.channels() == 1)
    cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  else
    out = image.clone();
  if (out.depth() != CV_8U) out.convertTo(out, CV_8U);
  // Best first: white as in fig. 4.10, then yellow, cyan, magenta, green.
  static const cv::Scalar colours[] = {{255, 255, 255}, {0, 255, 255}, {255, 255, 0}, {255, 0, 255}, {0, 255, 0}};
  const std::size_t count = std::min(hypotheses.ranked.size(), std::size_t(options.hypotheses));
  for (std::size_t rank = count; rank-- > 0;) {  // the best drawn last, on top
    const ObjectHypothesis& h = hypotheses.ranked[rank];
    const knowledge::KnowledgeView* view = base.nearest_view(h.theta, h.phi);
    if (!view) break;
    const cv::Mat training = cv::imread(knowledge::view_image_file(folder, view->id).string(), cv::IMREAD_GRAYSCALE);
    if (training.empty()) continue;
    cv::Mat dx, dy, norm;
    cv::Sobel(training, dx, CV_32F, 1, 0);
    cv::Sobel(training, dy, CV_32F, 0, 1);
    cv::magnitude(dx, dy, norm);
    const cv::Mat edges = norm > options.edge_threshold * 4;  // the 3x3 Sobel's gain is 4
    // Training pixel p -> (u, v) + s R(alpha) (p - reference).
    const cv::Point2d reference = base.camera.project(view->cMo.translation);
    const double c = h.scale * std::cos(h.alpha), s = h.scale * std::sin(h.alpha);
    const cv::Matx23d map(c, -s, h.u - c * reference.x + s * reference.y,  //
                          s, c, h.v - s * reference.x - c * reference.y);
    cv::Mat moved;
    cv::warpAffine(edges, moved, map, out.size(), cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(0));
    const cv::Scalar colour = colours[rank % 5];
    out.setTo(colour, moved);
    char label[48];
    std::snprintf(label, sizeof label, "%zu: %.2f", rank + 1, h.confidence);
    cv::drawMarker(out, cv::Point(int(std::lround(h.u)), int(std::lround(h.v))), colour, cv::MARKER_CROSS, 8, 1);
    cv::putText(out, label, cv::Point(int(std::lround(h.u)) + 5, int(std::lround(h.v)) - 5), cv::FONT_HERSHEY_PLAIN,
                0.8, colour, 1, cv::LINE_AA);
  }
  return out;
}

}  // namespace visatec::knowledge
