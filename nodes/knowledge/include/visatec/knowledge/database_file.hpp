#pragma once
// An estimator's database file: a small binary container so that a truncated,
// corrupt or foreign file is recognised before any of it is used.
//
//   "VISATEC-DB\n"  magic, 11 bytes
//   kind            u32 length + bytes: the estimator ("ncc_nearest_view")
//   version         u32: the estimator's database version
//   payload size    u64
//   payload         bytes
//   checksum        u64: FNV-1a over the payload
//
// Integers are little-endian. Payloads are written and read with
// DatabaseWriter / DatabaseReader, whose reads past the end are errors too.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace visatec::knowledge {

class DatabaseWriter {
 public:
  void u32(std::uint32_t value);
  void u64(std::uint64_t value);
  void f64(double value);
  void text(const std::string& value);
  void matrix(const cv::Mat& value);  // CV_32F or CV_8U, any size
  const std::vector<char>& bytes() const { return bytes_; }

 private:
  std::vector<char> bytes_;
};

class DatabaseReader {
 public:
  DatabaseReader(std::vector<char> bytes, std::string source) : bytes_(std::move(bytes)), source_(std::move(source)) {}
  std::uint32_t u32();
  std::uint64_t u64();
  double f64();  // finite: a NaN or an infinity is refused as corrupt
  std::string text();
  cv::Mat matrix();
  bool at_end() const { return offset_ == bytes_.size(); }
  // Throws KnowledgeError "database file 'SOURCE': WHY".
  [[noreturn]] void fail(const std::string& why) const;

 private:
  void take(void* out, std::size_t size);
  std::vector<char> bytes_;
  std::string source_;
  std::size_t offset_ = 0;
};

// Writes the container (to a temporary file beside `file`, then renamed).
void write_database(const std::filesystem::path& file, const std::string& kind, std::uint32_t version,
                    const DatabaseWriter& payload);
// Reads and checks the container; every failure is a KnowledgeError naming the
// file: missing, not a database, another estimator's, another version,
// truncated, checksum mismatch.
DatabaseReader read_database(const std::filesystem::path& file, const std::string& kind, std::uint32_t version);

}  // namespace visatec::knowledge
