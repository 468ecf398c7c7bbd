// visatec trace summary | html
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "visatec/engine/trace.hpp"
#include "visatec/tools/trace_html.hpp"

namespace visatec::cli {

void add_trace_commands(CLI::App& app, CommandResult& result) {
  CLI::App* trace = app.add_subcommand("trace", "summarise or draw a trace written by `visatec run --trace`");
  trace->require_subcommand(1);

  auto summary_file = std::make_shared<std::string>();
  CLI::App* summary = trace->add_subcommand(
      "summary", "per node: calls, total, mean, p50, p95, max ms, share of wall time; and the critical path");
  summary->add_option("trace", *summary_file, "the trace JSON file")->required();
  summary->callback([&result, summary_file] {
    try {
      Trace t = read_trace(*summary_file);
      std::cout << format_summary(summarize_trace(t));
    } catch (const std::exception& e) {
      std::cerr << "visatec: error: " << e.what() << "\n";
      result.exit_code = 1;
    }
  });

  auto html_file = std::make_shared<std::string>();
  auto html_out = std::make_shared<std::string>();
  CLI::App* html = trace->add_subcommand("html", "one self-contained HTML page: timeline per thread and the table");
  html->add_option("trace", *html_file, "the trace JSON file")->required();
  html->add_option("-o,--output", *html_out, "the HTML file to write")->required();
  html->callback([&result, html_file, html_out] {
    try {
      Trace t = read_trace(*html_file);
      std::string page = tools::render_trace_html(t, summarize_trace(t));
      std::ofstream out(*html_out, std::ios::binary | std::ios::trunc);
      if (!out) throw std::runtime_error(*html_out + ": cannot write");
      out << page;
      if (!out) throw std::runtime_error(*html_out + ": write failed");
      std::cout << "wrote " << *html_out << " (" << t.events.size() << " events)\n";
    } catch (const std::exception& e) {
      std::cerr << "visatec: error: " << e.what() << "\n";
      result.exit_code = 1;
    }
  });
}

}  // namespace visatec::cli
