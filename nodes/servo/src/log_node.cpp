// servo.Log: a CSV row per servo iteration and a plot of the image error.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <spdlog/spdlog.h>

#include "servo_nodes.hpp"
#include "visatec/engine/node.hpp"
#include "visatec/plot/plot.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/servo/search_and_center.hpp"

namespace visatec {

namespace {

struct LogOptions {
  std::filesystem::path path;
  std::filesystem::path plot;

  template <class Schema>
  static void describe(Schema& s) {
    s.field("path", &LogOptions::path, "the CSV file (its folder is created); relative to the graph file")
        .required()
        .output_file();
    s.field("plot", &LogOptions::plot, "PNG or SVG plot of the image error; empty: none").output_file({".png", ".svg"});
  }
};

class LogNode : public Node {
 public:
  static constexpr Input<servo::ServoStatus> kStatus{"status", "from servo.SearchAndCenter"};

  static NodeSpec spec() {
    return NodeSpec("servo.Log",
                    "Writes one CSV row per iteration (flushed as it goes) and, at the end, a plot of the image "
                    "error against the iteration.")
        .ports(kStatus)
        .options<LogOptions>();
  }

  void open(const OpenContext& c) override {
    const auto& o = c.options<LogOptions>();
    csv_path_ = o.path;
    plot_path_ = o.plot;
    if (csv_path_.has_parent_path()) std::filesystem::create_directories(csv_path_.parent_path());
    csv_.open(csv_path_, std::ios::trunc);
    if (!csv_) throw std::runtime_error("cannot write '" + csv_path_.string() + "'");
    csv_ << "iteration,state,x,y,z,rx,ry,rz,found,u,v,angle,confidence,image_error\n";
  }

  void process(ProcessContext& c) override {
    const auto& s = kStatus(c);
    const auto p = s.wMt.to_array();
    char row[512];
    std::snprintf(row, sizeof row, "%lld,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%.6f,%.6f,%.6f,%.4f,%.6f\n",
                  static_cast<long long>(s.iteration), servo::to_string(s.state), p[0], p[1], p[2], p[3], p[4], p[5],
                  int(s.estimate.found), s.estimate.position.x, s.estimate.position.y, s.estimate.angle,
                  s.estimate.confidence, s.image_error);
    csv_ << row << std::flush;  // a crash later loses nothing written so far
    if (s.image_error >= 0) {
      errors_.x.push_back(double(s.iteration));
      errors_.y.push_back(std::max(s.image_error, 1e-3));
    }
    last_ = s;
    ++rows_;
  }

  void close() override {
    csv_.close();
    if (rows_ == 0) {
      spdlog::info("servo log: {} (no iterations)", csv_path_.string());
      return;
    }
    spdlog::info("servo log: {} ({} iterations, final state {}, image error {:.3f} px)", csv_path_.string(), rows_,
                 servo::to_string(last_.state), last_.image_error);
    // gnuplot refuses an empty data set: a run that never saw the object has nothing to draw.
    if (plot_path_.empty() || errors_.x.empty()) return;
    errors_.title = "image error";
    plot::LinePlotOptions options;
    options.title = "Centring: image error against iteration";
    options.x_label = "iteration";
    options.y_label = "distance to the principal point (px)";
    options.log_y = true;
    try {
      plot::write_line_plot(plot_path_, {errors_}, options);
      spdlog::info("servo plot: {}", plot_path_.string());
    } catch (const std::exception& e) {
      spdlog::warn("{}", e.what());
    }
  }

 private:
  std::filesystem::path csv_path_, plot_path_;
  std::ofstream csv_;
  plot::Series errors_;
  servo::ServoStatus last_;
  std::int64_t rows_ = 0;
};

}  // namespace

void add_log_node(Registry& registry) { registry.add<LogNode>(); }

}  // namespace visatec
