// Fuzz target: the knowledge base's versioned files (nodes/knowledge/README.md).
// The first byte picks the file the rest of the input replaces in a copy of
// the committed test base tests/graphs/valid/data/knowledge/power_socket:
//   0: knowledge.yaml, 1: scene_gt.json, 2: scene_camera.json - read with
//      read_knowledge_base;
//   3..6: an estimator's database file (ncc_nearest_view, tensor, log_polar,
//      two_d) as it is on disk, loaded by the estimator;
//   7..10: the same estimators' payload only, put into a container with the
//      right kind, version and checksum, so that the payload readers are
//      reached (a mutated file almost never has the right checksum).
// Every failure must be a KnowledgeError naming the file; an estimator that
// loads a database must then estimate on a small image without failing.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "fuzz_support.hpp"
#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/knowledge/knowledge_error.hpp"
#include "visatec/pose/pose_estimators.hpp"

namespace {

namespace fs = std::filesystem;
using namespace visatec;

const fs::path& base_folder() {
  static const fs::path folder = [] {
    const fs::path base = fuzz::scratch_folder() / "power_socket";
    fs::copy(fs::path(VISATEC_SOURCE_DIR) / "tests/graphs/valid/data/knowledge/power_socket", base,
             fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    return base;
  }();
  return folder;
}

std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The committed files, restored after each input.
struct Originals {
  std::string manifest, scene_gt, scene_camera;
};
const Originals& originals() {
  static const Originals o{read_bytes(base_folder() / "knowledge.yaml"), read_bytes(base_folder() / "scene_gt.json"),
                           read_bytes(base_folder() / "scene_camera.json")};
  return o;
}

// database_file.cpp's checksum, with its offset basis (not FNV's published
// 14695981039346656037, a digit short: the files on disk are made with this one).
std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t hash = 1469598103934665603ull;
  for (char c : bytes) hash = (hash ^ std::uint8_t(c)) * 1099511628211ull;
  return hash;
}

template <class T>
void append(std::string& out, T value) {
  char bytes[sizeof value];
  std::memcpy(bytes, &value, sizeof value);
  out.append(bytes, sizeof value);
}

// database_file.hpp's container around `payload`.
std::string container(const std::string& kind, std::uint32_t version, std::string_view payload) {
  std::string out = "VISATEC-DB\n";
  append(out, std::uint32_t(kind.size()));
  out += kind;
  append(out, version);
  append(out, std::uint64_t(payload.size()));
  out += payload;
  append(out, fnv1a(payload));
  return out;
}

void fuzz_manifest(int which, std::string_view input) {
  const fs::path& base = base_folder();
  const char* names[] = {"knowledge.yaml", "scene_gt.json", "scene_camera.json"};
  const fs::path file = base / names[which];
  const Originals& o = originals();  // read before the first input replaces one
  fuzz::write_file(file, input);
  try {
    knowledge::read_knowledge_base(base);
  } catch (const knowledge::KnowledgeError& e) {
    fuzz::require_names(e, file.filename().string());
  }
  fuzz::write_file(file, which == 0 ? o.manifest : which == 1 ? o.scene_gt : o.scene_camera);
}

void fuzz_database(int which, bool wrap, std::string_view input) {
  static const knowledge::EstimatorCatalog catalog = pose::pose_estimators();
  static const knowledge::KnowledgeBase base = [] {
    originals();
    return knowledge::read_knowledge_base(base_folder());
  }();
  const char* names[] = {"ncc_nearest_view", "tensor", "log_polar", "two_d"};
  auto estimator = catalog.make(names[which], base.object);
  const fs::path file = fuzz::scratch_folder() / "fuzz.db";
  fuzz::write_file(file, wrap ? container(estimator->name(), estimator->database_version(), input) : std::string(input));
  try {
    estimator->load(file);
  } catch (const knowledge::KnowledgeError& e) {
    fuzz::require_names(e, file.string());
    return;
  }
  // A database that loads must be usable: an estimate on one of the base's views.
  static const cv::Mat view = cv::imread((base_folder() / "rgb/000001.png").string(), cv::IMREAD_COLOR);
  if (view.empty()) std::abort();
  estimator->estimate(view, base.camera, 5);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view input(reinterpret_cast<const char*>(data) + 1, size - 1);
  const int selector = data[0] % 11;
  if (selector < 3)
    fuzz_manifest(selector, input);
  else if (selector < 7)
    fuzz_database(selector - 3, false, input);
  else
    fuzz_database(selector - 7, true, input);
  return 0;
}
