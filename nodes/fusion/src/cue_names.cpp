#include "visatec/fusion/cue_names.hpp"

#include <algorithm>
#include <stdexcept>

namespace visatec::fusion {

namespace {

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::vector<std::string> parse_cue_names(const std::string& text, const std::vector<std::string>& known) {
  std::vector<std::string> names;
  if (trimmed(text).empty()) return names;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string name = trimmed(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (name.empty()) throw std::invalid_argument("an empty name in '" + text + "' (known: " + joined(known) + ")");
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw std::invalid_argument("'" + name + "' is not an input (known: " + joined(known) + ")");
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return names;
}

}  // namespace visatec::fusion
