// demonstrator.Log: a CSV row per supervisor iteration, plots of the errors
// against the iteration (seed fig. 6.18) and the final errors in the log.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <spdlog/spdlog.h>

#include "demonstrator_nodes.hpp"
#include "visatec/engine/node.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/plot/plot.hpp"
#include "visatec/demonstrator/supervisor.hpp"

namespace visatec {

namespace {

constexpr double kDegree = M_PI / 180.0;

struct SupervisorLogOptions {
  std::filesystem::path path;
  std::filesystem::path plot;

  template <class Schema>
  static void describe(Schema& s) {
    s.field("path", &SupervisorLogOptions::path, "the CSV file (its folder is created); relative to the graph file")
        .required()
        .output_file();
    s.field("plot", &SupervisorLogOptions::plot,
            "PNG or SVG plot of the angular and roll errors against the iteration; empty: none")
        .output_file({".png", ".svg"});
  }
};

// -1 (not measured) stays -1; radians become degrees.
double degrees(double radians) { return radians < 0 ? -1.0 : radians / kDegree; }
double millimetres(double metres) { return metres < 0 ? -1.0 : metres * 1000.0; }

class SupervisorLogNode : public Node {
 public:
  static constexpr Input<demonstrator::SupervisorStatus> kStatus{"status", "from demonstrator.Supervisor"};

  static NodeSpec spec() {
    return NodeSpec("demonstrator.Log",
                    "Writes one CSV row per supervisor iteration (flushed as it goes) and, at the end, a plot of the "
                    "angular and roll errors against the iteration, and the final errors to the log.")
        .ports(kStatus)
        .options<SupervisorLogOptions>();
  }

  void open(const OpenContext& c) override {
    const auto& o = c.options<SupervisorLogOptions>();
    csv_path_ = o.path;
    plot_path_ = o.plot;
    if (csv_path_.has_parent_path()) std::filesystem::create_directories(csv_path_.parent_path());
    csv_.open(csv_path_, std::ios::trunc);
    if (!csv_) throw std::runtime_error("cannot write '" + csv_path_.string() + "'");
    csv_ << "iteration,state,found,algorithm,confidence,tool_x,tool_y,tool_z,tool_rx,tool_ry,tool_rz,"
            "camera_x,camera_y,camera_z,camera_rx,camera_ry,camera_rz,object_x,object_y,object_z,object_rx,object_ry,"
            "object_rz,image_error_px,view_error_deg,roll_error_deg,truth_position_error_mm,truth_angular_error_deg,"
            "truth_roll_error_deg,estimate_position_error_mm,estimate_angular_error_deg\n";
  }

  void process(ProcessContext& c) override {
    const auto& s = kStatus(c);
    const auto t = s.wMt.to_array(), m = s.wMc.to_array(), o = s.wMo.to_array();
    char row[1024];
    std::snprintf(row, sizeof row,
                  "%lld,%s,%d,%s,%.4f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
                  "%.9g,%.9g,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n",
                  static_cast<long long>(s.iteration), demonstrator::to_string(s.state), int(s.found),
                  s.found ? s.best.algorithm.c_str() : "", s.found ? s.best.confidence : 0.0, t[0], t[1], t[2], t[3],
                  t[4], t[5], m[0], m[1], m[2], m[3], m[4], m[5], o[0], o[1], o[2], o[3], o[4], o[5], s.image_error,
                  degrees(s.view_error), degrees(s.roll_error), millimetres(s.truth_position_error),
                  degrees(s.truth_angular_error), degrees(s.truth_roll_error), millimetres(s.estimate_position_error),
                  degrees(s.estimate_angular_error));
    csv_ << row << std::flush;  // a failure later loses nothing written so far
    if (s.command_rejected) spdlog::warn("supervisor iteration {}: the robot refused the last move", s.iteration);
    const double x = double(s.iteration);
    if (s.truth_angular_error >= 0) {
      angular_.x.push_back(x);
      angular_.y.push_back(std::max(degrees(s.truth_angular_error), 1e-3));
      roll_.x.push_back(x);
      roll_.y.push_back(std::max(degrees(s.truth_roll_error), 1e-3));
    }
    last_ = s;
    ++rows_;
  }

  void close() override {
    csv_.close();
    if (rows_ == 0) {
      spdlog::info("supervisor log: {} (no iterations)", csv_path_.string());
      return;
    }
    spdlog::info("supervisor log: {} ({} iterations, final state {})", csv_path_.string(), rows_,
                 demonstrator::to_string(last_.state));
    if (last_.truth_angular_error >= 0)
      spdlog::info("final errors against the true optimal view: position {:.2f} mm, angular {:.3f} deg, roll {:.3f} deg",
                   millimetres(last_.truth_position_error), degrees(last_.truth_angular_error),
                   degrees(last_.truth_roll_error));
    if (plot_path_.empty() || angular_.x.empty()) return;
    angular_.title = "angular error";
    roll_.title = "roll error";
    plot::LinePlotOptions options;
    options.title = "Camera against the optimal view of the true object";
    options.x_label = "iteration";
    options.y_label = "error (deg)";
    options.log_y = true;
    try {
      plot::write_line_plot(plot_path_, {angular_, roll_}, options);
      spdlog::info("supervisor plot: {}", plot_path_.string());
    } catch (const std::exception& e) {
      spdlog::warn("{}", e.what());
    }
  }

 private:
  std::filesystem::path csv_path_, plot_path_;
  std::ofstream csv_;
  plot::Series angular_, roll_;
  demonstrator::SupervisorStatus last_;
  std::int64_t rows_ = 0;
};

}  // namespace

void add_demonstrator_log_node(Registry& registry) { registry.add<SupervisorLogNode>(); }

}  // namespace visatec
