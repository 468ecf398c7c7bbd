#pragma once
// Hypotheses drawn on the image as in the seed's fig. 4.10: the edges (norm
// of the gradient) of the training view closest to each hypothesis' theta and
// phi, turned by alpha, scaled and moved onto its image position (seed eq.
// 4.10: pq = t + s R pp), with its rank and confidence.
#include <cstddef>
#include <filesystem>

#include <opencv2/core.hpp>

#include "visatec/engine/formats/object_hypotheses.hpp"
#include "visatec/knowledge/knowledge_base.hpp"

namespace visatec::knowledge {

struct HypothesisOverlayOptions {
  int hypotheses = 3;           // how many to draw, best first
  double edge_threshold = 40;   // gradient norm (grey levels per pixel) that counts as an edge

};

// A BGR copy of `image` with the hypotheses drawn; `folder` holds `base`.
cv::Mat draw_hypotheses(const cv::Mat& image, const ObjectHypotheses& hypotheses, const KnowledgeBase& base,
                        const std::filesystem::path& folder, const HypothesisOverlayOptions& options = {});

}  // namespace visatec::knowledge
