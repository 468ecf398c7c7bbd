#include "visatec/knowledge/database_file.hpp"

#include <cmath>
#include <climits>
#include <cstring>
#include <fstream>
#include <iterator>

#include "visatec/knowledge/knowledge_error.hpp"

namespace visatec::knowledge {

namespace {

constexpr char kMagic[] = "VISATEC-DB\n";
constexpr std::size_t kMagicSize = sizeof(kMagic) - 1;
// A kind name or matrix larger than this is a corrupt length, not data.
constexpr std::uint64_t kLargest = std::uint64_t(1) << 34;

std::uint64_t fnv1a(const char* data, std::size_t size) {
  std::uint64_t hash = 1469598103934665603ull;
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= static_cast<unsigned char>(data[i]);
    hash *= 1099511628211ull;
  }
  return hash;
}

template <class T>
void append(std::vector<char>& bytes, T value) {
  // Little-endian, as every machine this builds on.
  const char* p = reinterpret_cast<const char*>(&value);
  bytes.insert(bytes.end(), p, p + sizeof(T));
}

[[noreturn]] void fail_file(const std::string& name, const std::string& why) {
  throw KnowledgeError("database file '" + name + "': " + why);
}

}  // namespace

void DatabaseWriter::u32(std::uint32_t value) { append(bytes_, value); }
void DatabaseWriter::u64(std::uint64_t value) { append(bytes_, value); }
void DatabaseWriter::f64(double value) { append(bytes_, value); }
void DatabaseWriter::text(const std::string& value) {
  u32(std::uint32_t(value.size()));
  bytes_.insert(bytes_.end(), value.begin(), value.end());
}
void DatabaseWriter::matrix(const cv::Mat& value) {
  const cv::Mat m = value.isContinuous() ? value : value.clone();
  u32(std::uint32_t(m.rows));
  u32(std::uint32_t(m.cols));
  u32(std::uint32_t(m.type()));
  const std::size_t size = m.total() * m.elemSize();
  const char* p = reinterpret_cast<const char*>(m.data);
  bytes_.insert(bytes_.end(), p, p + size);
}

void DatabaseReader::fail(const std::string& why) const {
  throw KnowledgeError("database file '" + source_ + "': " + why);
}
void DatabaseReader::take(void* out, std::size_t size) {
  if (bytes_.size() - offset_ < size) fail("ends early (truncated or corrupt payload)");
  if (size > 0) std::memcpy(out, bytes_.data() + offset_, size);  // an empty matrix's data is null
  offset_ += size;
}
std::uint32_t DatabaseReader::u32() {
  std::uint32_t v;
  take(&v, sizeof v);
  return v;
}
std::uint64_t DatabaseReader::u64() {
  std::uint64_t v;
  take(&v, sizeof v);
  return v;
}
double DatabaseReader::f64() {
  double v;
  take(&v, sizeof v);
  // No database holds a NaN or an infinity; one read would reach the
  // algorithms (a NaN vote weight stopped mean shift: knowledge_files fuzz target).
  if (!std::isfinite(v)) fail("holds a number that is not finite (corrupt)");
  return v;
}
std::string DatabaseReader::text() {
  const std::uint32_t size = u32();
  if (size > bytes_.size() - offset_) fail("ends early (truncated or corrupt payload)");
  std::string s(bytes_.data() + offset_, size);
  offset_ += size;
  return s;
}
cv::Mat DatabaseReader::matrix() {
  const std::uint32_t rows = u32(), cols = u32(), type = u32();
  if (type != CV_32F && type != CV_8U && type != CV_32FC3 && type != CV_8UC3)
    fail("a matrix of unknown type " + std::to_string(type));
  if (std::uint64_t(rows) * cols > kLargest || rows > std::uint32_t(INT_MAX) || cols > std::uint32_t(INT_MAX))
    fail("a matrix of " + std::to_string(rows) + "x" + std::to_string(cols));
  // The header is believed only as far as the payload holds its bytes: a
  // corrupt size must not allocate what it claims.
  if (std::uint64_t(rows) * cols * CV_ELEM_SIZE(type) > bytes_.size() - offset_)
    fail("ends early (truncated or corrupt payload)");
  cv::Mat m(static_cast<int>(rows), static_cast<int>(cols), static_cast<int>(type));
  take(m.data, m.total() * m.elemSize());
  return m;
}

void write_database(const std::filesystem::path& file, const std::string& kind, std::uint32_t version,
                    const DatabaseWriter& payload) {
  std::vector<char> bytes(kMagic, kMagic + kMagicSize);
  append(bytes, std::uint32_t(kind.size()));
  bytes.insert(bytes.end(), kind.begin(), kind.end());
  append(bytes, version);
  append(bytes, std::uint64_t(payload.bytes().size()));
  bytes.insert(bytes.end(), payload.bytes().begin(), payload.bytes().end());
  append(bytes, fnv1a(payload.bytes().data(), payload.bytes().size()));
  const std::filesystem::path temporary = file.string() + ".partial";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    if (!out.flush()) throw KnowledgeError("database file '" + file.string() + "': cannot be written");
  }
  std::filesystem::rename(temporary, file);
}

DatabaseReader read_database(const std::filesystem::path& file, const std::string& kind, std::uint32_t version) {
  const std::string name = file.string();
  auto fail = [&name](const std::string& why) { fail_file(name, why); };
  std::ifstream in(file, std::ios::binary);
  if (!in) fail("cannot be opened (missing?)");
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < kMagicSize || std::memcmp(bytes.data(), kMagic, kMagicSize) != 0)
    fail("is not a visatec estimator database");
  DatabaseReader header(std::vector<char>(bytes.begin() + kMagicSize, bytes.end()), name);
  std::uint32_t kind_size = 0;
  std::string stored_kind;
  std::uint32_t stored_version = 0;
  std::uint64_t payload_size = 0;
  {
    kind_size = header.u32();
    if (kind_size > 256) fail("has a corrupt header");
    std::size_t offset = kMagicSize + 4;
    if (bytes.size() < offset + kind_size + 4 + 8) fail("is truncated (the header ends early)");
    stored_kind.assign(bytes.data() + offset, kind_size);
    offset += kind_size;
    std::memcpy(&stored_version, bytes.data() + offset, 4);
    offset += 4;
    std::memcpy(&payload_size, bytes.data() + offset, 8);
    offset += 8;
    if (stored_kind != kind) fail("holds a '" + stored_kind + "' database, not '" + kind + "'");
    if (stored_version != version)
      fail("is version " + std::to_string(stored_version) + ", this build reads version " + std::to_string(version) +
           ": train the object again");
    if (payload_size > kLargest || bytes.size() < offset + payload_size + 8)
      fail("is truncated (" + std::to_string(bytes.size()) + " bytes, the header promises " +
           std::to_string(offset + payload_size + 8) + ")");
    if (bytes.size() > offset + payload_size + 8) fail("has " + std::to_string(bytes.size() - offset - payload_size - 8) +
                                                       " bytes after its end (corrupt)");
    std::uint64_t checksum = 0;
    std::memcpy(&checksum, bytes.data() + offset + payload_size, 8);
    if (checksum != fnv1a(bytes.data() + offset, payload_size)) fail("is corrupt (checksum mismatch)");
    return DatabaseReader(std::vector<char>(bytes.begin() + std::ptrdiff_t(offset),
                                            bytes.begin() + std::ptrdiff_t(offset + payload_size)),
                          name);
  }
  fail_file(name, "unreachable");
}

}  // namespace visatec::knowledge
