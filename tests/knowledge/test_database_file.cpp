#include <catch2/catch.hpp>

#include <limits>

#include <sys/resource.h>

#include <climits>
#include <fstream>

#include "support/scratch_files.hpp"
#include "visatec/knowledge/database_file.hpp"
#include "visatec/knowledge/knowledge_error.hpp"

using namespace visatec;
using namespace visatec::knowledge;

namespace {

std::string error_of(const std::filesystem::path& file, const std::string& kind = "test_kind", std::uint32_t version = 3) {
  try {
    read_database(file, kind, version);
  } catch (const KnowledgeError& e) {
    return e.what();
  }
  return "";
}

std::string bytes_of(const std::filesystem::path& file) { return test::read_file(file); }
void put(const std::filesystem::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
}

}  // namespace

TEST_CASE("a database round-trips its payload") {
  const auto dir = test::scratch_folder("knowledge/database_round_trip");
  DatabaseWriter w;
  w.text("hello");
  w.u32(7);
  w.u64(1ull << 40);
  w.f64(-2.5);
  cv::Mat m(3, 4, CV_32F);
  cv::randu(m, -1, 1);
  w.matrix(m);
  write_database(dir / "a.db", "test_kind", 3, w);
  DatabaseReader r = read_database(dir / "a.db", "test_kind", 3);
  CHECK(r.text() == "hello");
  CHECK(r.u32() == 7);
  CHECK(r.u64() == (1ull << 40));
  CHECK(r.f64() == -2.5);
  const cv::Mat back = r.matrix();
  CHECK(cv::norm(back, m, cv::NORM_INF) == 0);
  CHECK(r.at_end());
  CHECK_THROWS_WITH(r.u32(), Catch::Contains("a.db") && Catch::Contains("ends early"));
  CHECK_FALSE(std::filesystem::exists(dir / "a.db.partial"));
}

TEST_CASE("truncated, corrupt, foreign and version-mismatched databases are one clear error naming the file") {
  const auto dir = test::scratch_folder("knowledge/database_errors");
  DatabaseWriter w;
  w.text("payload that matters");
  w.f64(1.25);
  write_database(dir / "good.db", "test_kind", 3, w);
  const std::string good = bytes_of(dir / "good.db");
  const std::string name = (dir / "x.db").string();

  put(dir / "x.db", good.substr(0, good.size() - 5));
  CHECK_THAT(error_of(dir / "x.db"), Catch::Contains(name) && Catch::Contains("truncated"));
  put(dir / "x.db", good.substr(0, 14));
  CHECK_THAT(error_of(dir / "x.db"), Catch::Contains(name) && Catch::Contains("truncated"));

  std::string flipped = good;
  flipped[flipped.size() - 12] ^= 0x10;  // inside the payload
  put(dir / "x.db", flipped);
  CHECK_THAT(error_of(dir / "x.db"), Catch::Contains(name) && Catch::Contains("checksum"));

  put(dir / "x.db", good + "junk");
  CHECK_THAT(error_of(dir / "x.db"), Catch::Contains(name) && Catch::Contains("after its end"));

  put(dir / "x.db", "something else entirely");
  CHECK_THAT(error_of(dir / "x.db"), Catch::Contains(name) && Catch::Contains("is not a visatec estimator database"));

  put(dir / "x.db", "");
  CHECK_THAT(error_of(dir / "x.db"), Catch::Contains(name) && Catch::Contains("is not a visatec estimator database"));

  CHECK_THAT(error_of(dir / "good.db", "test_kind", 4),
             Catch::Contains("good.db") && Catch::Contains("is version 3, this build reads version 4"));
  CHECK_THAT(error_of(dir / "good.db", "other_kind", 3),
             Catch::Contains("good.db") && Catch::Contains("holds a 'test_kind' database, not 'other_kind'"));
  CHECK_THAT(error_of(dir / "missing.db"), Catch::Contains("missing.db") && Catch::Contains("cannot be opened"));
}

// Found by the knowledge_files fuzz target: a matrix header is believed only
// as far as the payload holds its bytes, so a corrupt size is an error naming
// the file, not an allocation of what the header claims.
TEST_CASE("a matrix header larger than its payload is refused before anything is allocated") {
  const auto dir = test::scratch_folder("knowledge/database_matrix_header");
  // 2^34 three-channel floats would be 206 GB; 64 GB of address space is far more
  // than the test needs and far less than the header claims.
  rlimit previous{};
  ::getrlimit(RLIMIT_AS, &previous);
  rlimit limited = previous;
  limited.rlim_cur = std::min<rlim_t>(previous.rlim_max, rlim_t(64) << 30);
  ::setrlimit(RLIMIT_AS, &limited);
  const auto read_matrix = [&](std::uint32_t rows, std::uint32_t cols, std::uint32_t type) -> std::string {
    DatabaseWriter w;
    w.u32(rows);
    w.u32(cols);
    w.u32(type);
    w.f64(1.0);  // far fewer bytes than the header claims
    write_database(dir / "m.db", "test_kind", 3, w);
    DatabaseReader r = read_database(dir / "m.db", "test_kind", 3);
    try {
      r.matrix();
    } catch (const KnowledgeError& e) {
      return e.what();
    } catch (const std::exception& e) {
      return std::string("not a KnowledgeError: ") + e.what();
    }
    return "";
  };
  const std::string huge = read_matrix(1u << 17, 1u << 17, CV_32FC3);
  const std::string negative = read_matrix(std::uint32_t(INT_MAX) + 1, 0, CV_8U);
  ::setrlimit(RLIMIT_AS, &previous);
  CHECK_THAT(huge, Catch::Contains("m.db") && Catch::Contains("ends early"));
  CHECK_THAT(negative, Catch::Contains("m.db") && Catch::Contains("a matrix of 2147483648x0"));
}

// Found by the knowledge_files fuzz target (UBSan: memcpy to the null data of an
// empty matrix).
TEST_CASE("an empty matrix reads back empty") {
  const auto dir = test::scratch_folder("knowledge/database_empty_matrix");
  DatabaseWriter w;
  w.matrix(cv::Mat(0, 3, CV_32F));
  w.u32(5);
  write_database(dir / "e.db", "test_kind", 3, w);
  DatabaseReader r = read_database(dir / "e.db", "test_kind", 3);
  const cv::Mat m = r.matrix();
  CHECK(m.empty());
  CHECK(r.u32() == 5);
  CHECK(r.at_end());
}

// Found by the knowledge_files fuzz target: a two_d database with a NaN in its
// descriptors gave a NaN vote weight, and mean shift threw std::invalid_argument.
TEST_CASE("a number that is not finite is refused as corrupt, naming the file") {
  const auto dir = test::scratch_folder("knowledge/database_not_finite");
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()}) {
    DatabaseWriter w;
    w.f64(2.5);
    w.f64(bad);
    write_database(dir / "n.db", "test_kind", 3, w);
    DatabaseReader r = read_database(dir / "n.db", "test_kind", 3);
    CHECK(r.f64() == 2.5);
    CHECK_THROWS_WITH(r.f64(), Catch::Contains("n.db") && Catch::Contains("not finite"));
  }
}
