#pragma once
// The training views at a glance: one thumbnail per view, a row per theta and
// a column per phi, each labelled with its angles.
#include <filesystem>
#include <vector>

#include <opencv2/core.hpp>

#include "visatec/knowledge/view_grid.hpp"

namespace visatec::knowledge {

// `images[i]` shows `labels[i]`; thumbnails are `cell_width` pixels wide.
cv::Mat contact_sheet(const std::vector<cv::Mat>& images, const std::vector<ViewLabel>& labels, int cell_width = 96);

}  // namespace visatec::knowledge
