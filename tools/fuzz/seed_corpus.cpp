#include "seed_corpus.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace visatec::fuzz {

namespace {

std::string read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// database_file.hpp: magic (11), kind (u32 + bytes), version (u32), payload
// size (u64), payload, checksum (u64).
std::string database_payload(const std::string& bytes, const std::string& where) {
  constexpr std::size_t kMagic = 11;
  std::uint32_t kind = 0;
  if (bytes.size() < kMagic + 4) throw std::runtime_error(where + ": not an estimator database");
  std::memcpy(&kind, bytes.data() + kMagic, 4);
  const std::size_t begin = kMagic + 4 + kind + 4 + 8;
  if (bytes.size() < begin + 8) throw std::runtime_error(where + ": not an estimator database");
  return bytes.substr(begin, bytes.size() - 8 - begin);
}

std::string corpus_name(const std::filesystem::path& relative, int prefix, bool payload) {
  std::string name = relative.string();
  std::replace(name.begin(), name.end(), '/', '_');
  if (prefix >= 0) name = std::to_string(prefix) + "@" + name;
  return payload ? name + ".payload" : name;
}

}  // namespace

std::vector<Seed> read_seed_list(const std::filesystem::path& list, const std::filesystem::path& source_dir) {
  std::ifstream in(list);
  if (!in) throw std::runtime_error("cannot read the seed list " + list.string());
  std::vector<Seed> seeds;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    const std::string where = list.string() + ":" + std::to_string(number);
    int prefix = -1;
    if (const auto at = line.find('@'); at != std::string::npos) {
      prefix = std::stoi(line.substr(0, at));
      if (prefix < 0 || prefix > 255) throw std::runtime_error(where + ": the first byte must be 0..255");
      line = line.substr(at + 1);
    }
    bool payload = false;
    if (const auto bang = line.rfind("!payload"); bang != std::string::npos && bang + 8 == line.size()) {
      payload = true;
      line.resize(bang);
    }
    const std::filesystem::path path = source_dir / line;
    std::vector<std::filesystem::path> files;
    if (std::filesystem::is_directory(path)) {
      for (const auto& entry : std::filesystem::directory_iterator(path))
        if (entry.is_regular_file()) files.push_back(entry.path());
      std::sort(files.begin(), files.end());
    } else if (std::filesystem::is_regular_file(path)) {
      files.push_back(path);
    } else {
      throw std::runtime_error(where + ": no file or folder " + path.string());
    }
    for (const auto& file : files) {
      std::string bytes = read_bytes(file);
      if (payload) bytes = database_payload(bytes, where);
      if (prefix >= 0) bytes.insert(bytes.begin(), char(prefix));
      seeds.push_back({corpus_name(std::filesystem::relative(file, source_dir), prefix, payload), std::move(bytes)});
    }
  }
  return seeds;
}

}  // namespace visatec::fuzz
