#pragma once
// A private folder (mode 0700, unique name) removed with everything in it when
// the object goes away, unless keep() was called.
#include <filesystem>

namespace visatec::sim {

class TemporaryDirectory {
 public:
  explicit TemporaryDirectory(const std::string& prefix = "visatec-sim-");
  ~TemporaryDirectory();
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;

  const std::filesystem::path& path() const { return path_; }
  void keep() { keep_ = true; }

 private:
  std::filesystem::path path_;
  bool keep_ = false;
};

}  // namespace visatec::sim
