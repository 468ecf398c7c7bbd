#include <glob.h>

#include <algorithm>
#include <cctype>
#include <regex>
#include <set>

#include "visatec/image/image_paths.hpp"

namespace visatec {

std::vector<std::filesystem::path> expand_image_paths(const std::string& pattern) {
  namespace fs = std::filesystem;
  static const std::set<std::string> extensions{".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm",
                                                ".pbm", ".webp", ".exr", ".hdr"};
  std::vector<fs::path> out;
  std::error_code ec;
  if (fs::is_directory(pattern, ec)) {
    for (const auto& entry : fs::directory_iterator(pattern, ec)) {
      std::string ext = entry.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
      if (entry.is_regular_file() && extensions.count(ext)) out.push_back(entry.path());
    }
  } else if (pattern.find_first_of("*?[") == std::string::npos) {
    if (fs::exists(pattern, ec)) out.emplace_back(pattern);
  } else {
    glob_t matches{};
    if (::glob(pattern.c_str(), 0, nullptr, &matches) == 0)
      for (std::size_t i = 0; i < matches.gl_pathc; ++i) out.emplace_back(matches.gl_pathv[i]);
    ::globfree(&matches);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string format_tick_path(const std::string& pattern, long long tick) {
  static const std::regex field(R"(\{tick(?::0?([0-9]+))?\})");
  std::string out;
  auto begin = pattern.cbegin();
  for (std::sregex_iterator i(pattern.begin(), pattern.end(), field), end; i != end; ++i) {
    out.append(begin, pattern.cbegin() + i->position());
    std::string digits = std::to_string(tick);
    if ((*i)[1].matched) {
      const std::size_t width = std::stoul((*i)[1].str());
      if (digits.size() < width) digits.insert(0, width - digits.size(), '0');
    }
    out += digits;
    begin = pattern.cbegin() + i->position() + i->length();
  }
  out.append(begin, pattern.cend());
  return out;
}

}  // namespace visatec
