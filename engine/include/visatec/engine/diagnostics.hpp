#pragma once
// Diagnostics: every configuration problem as `FILE:LINE:COL: error: MESSAGE`,
// collected in full before anything runs, as a compiler does.
#include <stdexcept>
#include <string>
#include <vector>

namespace visatec {

struct SourceLocation {
  std::string file;
  int line = 1;    // 1-based
  int column = 1;  // 1-based
};

struct Diagnostic {
  SourceLocation where;
  std::string message;
  std::vector<std::string> notes;  // printed on their own lines after the error
};

// "FILE:LINE:COL: error: MESSAGE" followed by "  note: ..." lines.
std::string format_diagnostic(const Diagnostic& diagnostic);
std::string format_diagnostics(const std::vector<Diagnostic>& diagnostics);

// Thrown where a caller wants an exception rather than a list.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace visatec
