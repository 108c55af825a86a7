// A test's own temporary directory: unique (mkdtemp under $TMPDIR, else /tmp), created on
// construction and removed with everything in it on destruction, so two runs at once never
// collide and nothing is left behind. Tests write files only inside one of these.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace bimanual::test {

class TempDir {
 public:
  // `tag` names the directory (bimanual_<tag>_XXXXXX) so a leftover from a crash says whose it is.
  explicit TempDir(const std::string& tag = "test") {
    const char* base = std::getenv("TMPDIR");
    std::string templ = std::string(base != nullptr && *base != '\0' ? base : "/tmp") +
                        "/bimanual_" + tag + "_XXXXXX";
    if (mkdtemp(templ.data()) == nullptr) {
      throw std::runtime_error("TempDir: cannot create " + templ);
    }
    path_ = templ;
  }
  ~TempDir() {
    if (keep_) return;
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  // The path of `name` inside the directory (the file is not created).
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  // Leaves the directory and its files in place, for inspecting a failure by hand (only on an
  // explicit request such as an environment variable; the caller prints the path).
  void keep() { keep_ = true; }

 private:
  std::string path_;
  bool keep_ = false;
};

}  // namespace bimanual::test
