#pragma once
// What the harnesses share: scratch files for the loaders that take a path, and the one way a harness
// reports a broken invariant (abort: libFuzzer keeps the input as a crash file).

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace wsr::fuzz {

[[noreturn]] inline void Violated(const std::string& what) {
  std::fprintf(stderr, "fuzz invariant violated: %s\n", what.c_str());
  std::abort();
}

// A private directory for this process, removed at exit (libFuzzer exits normally at -max_total_time).
class ScratchDir {
 public:
  ScratchDir() {
    char tmpl[] = "/tmp/wsr-fuzz-XXXXXX";
    if (::mkdtemp(tmpl) == nullptr) Violated("cannot create a scratch directory in /tmp");
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::string& path() const { return path_; }

  // Writes 'data' to 'relative_path' (directories created) and returns the file's path.
  std::string Write(const std::string& relative_path, const uint8_t* data, std::size_t size) const {
    const std::filesystem::path file = std::filesystem::path(path_) / relative_path;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) Violated("cannot write " + file.string());
    return file.string();
  }

 private:
  std::string path_;
};

inline const ScratchDir& Scratch() {
  static const ScratchDir dir;
  return dir;
}

}  // namespace wsr::fuzz
