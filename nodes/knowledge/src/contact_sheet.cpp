#include "visatec/knowledge/contact_sheet.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace visatec::knowledge {

namespace {
// Sorted distinct values (within 1e-9).
std::vector<double> distinct(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  std::vector<double> out;
  for (double v : values)
    if (out.empty() || v - out.back() > 1e-9) out.push_back(v);
  return out;
}
std::size_t index_of(const std::vector<double>& values, double v) {
  return std::size_t(std::lower_bound(values.begin(), values.end(), v - 1e-9) - values.begin());
}
}  // namespace

cv::Mat contact_sheet(const std::vector<cv::Mat>& images, const std::vector<ViewLabel>& labels, int cell_width) {
  if (images.empty()) return {};
  std::vector<double> thetas, phis;
  for (const auto& l : labels) thetas.push_back(l.theta), phis.push_back(l.phi);
  const auto rows = distinct(thetas), cols = distinct(phis);
  const int cell_height = std::max(1, int(std::lround(cell_width * double(images[0].rows) / images[0].cols)));
  cv::Mat sheet(int(rows.size()) * cell_height, int(cols.size()) * cell_width, CV_8UC3, cv::Scalar::all(40));
  constexpr double kDegree = 180.0 / 3.14159265358979323846;
  for (std::size_t i = 0; i < images.size() && i < labels.size(); ++i) {
    cv::Mat colour;
    if (images[i].channels() == 1)
      cv::cvtColor(images[i], colour, cv::COLOR_GRAY2BGR);
    else
      colour = images[i];
    const cv::Rect cell(int(index_of(cols, labels[i].phi)) * cell_width, int(index_of(rows, labels[i].theta)) * cell_height,
                        cell_width, cell_height);
    cv::resize(colour, sheet(cell), cell.size(), 0, 0, cv::INTER_AREA);
    char text[48];
    std::snprintf(text, sizeof text, "t%.0f p%.0f", labels[i].theta * kDegree, labels[i].phi * kDegree);
    cv::putText(sheet, text, cell.tl() + cv::Point(2, 10), cv::FONT_HERSHEY_PLAIN, 0.7, cv::Scalar(0, 220, 255), 1,
                cv::LINE_AA);
    cv::rectangle(sheet, cell, cv::Scalar::all(80), 1);
  }
  return sheet;
}

}  // namespace visatec::knowledge
