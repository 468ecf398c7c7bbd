#pragma once
// Diagnostics: every configuration problem as `FILE:LINE:COL: error: MESSAGE`,
// collected in full before anything runs, as a compiler does.
#include <stdexcept>
#include <string>
#include <vector>

namespace visatec {

struct SourceLocation {
  std::string file;
  int line = 1;    // 1-based; 0 for a place that is no file position
  int column = 1;  // 1-based
  // A place named in words, for graphs built in code: "<builder>:node 'blur'".
  static SourceLocation unknown(std::string label) { return SourceLocation{std::move(label), 0, 0}; }
  bool has_position() const { return line > 0; }
};

// "FILE:LINE:COL", or the label of a place without a position.
std::string to_string(const SourceLocation& where);

struct Diagnostic {
  SourceLocation where;
  std::string message;
  std::vector<std::string> notes;  // printed on their own lines after the error
};

// "FILE:LINE:COL: error: MESSAGE" (or "LABEL: error: MESSAGE") followed by
// "  note: ..." lines.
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
