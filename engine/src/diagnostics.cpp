#include "visatec/engine/diagnostics.hpp"

namespace visatec {

std::string to_string(const SourceLocation& where) {
  if (!where.has_position()) return where.file;
  return where.file + ":" + std::to_string(where.line) + ":" + std::to_string(where.column);
}

std::string format_diagnostic(const Diagnostic& d) {
  std::string out = to_string(d.where) + ": error: " + d.message;
  for (const auto& note : d.notes) out += "\n  note: " + note;
  return out;
}

std::string format_diagnostics(const std::vector<Diagnostic>& diagnostics) {
  std::string out;
  for (const auto& d : diagnostics) out += format_diagnostic(d) + "\n";
  return out;
}

ConfigError::ConfigError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(format_diagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}

}  // namespace visatec
