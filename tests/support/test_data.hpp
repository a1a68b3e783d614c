#pragma once
// Locating the shared test data. Tests that need it call RequireDataset()/RequireCsitool(): when the
// data is absent (a user's clone), the test case prints why and exits with 77 (ctest: skipped).

#include <sys/stat.h>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace wsr::test {

inline bool PathExists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0;
}

inline std::string EnvOr(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : std::string(fallback);
}

inline std::string DatasetDir() { return EnvOr("WSR_DATASET_DIR", WSR_TEST_DATASET_DIR); }
inline std::string CsitoolDir() { return EnvOr("WSR_CSITOOL_DIR", WSR_TEST_CSITOOL_DIR); }

[[noreturn]] inline void Skip(const std::string& why) {
  std::printf("SKIPPED: %s\n", why.c_str());
  std::fflush(stdout);
  std::exit(77);
}

inline std::string RequireDataset() {
  const std::string d = DatasetDir();
  if (!PathExists(d + "/Dataset")) Skip("WSR dev dataset not found at " + d + " (set WSR_DATASET_DIR)");
  return d;
}

inline std::string RequireCsitool() {
  const std::string d = CsitoolDir();
  if (!PathExists(d + "/log.all_csi.6.7.6")) Skip("CSI-tool samples not found at " + d + " (set WSR_CSITOOL_DIR)");
  return d;
}

}  // namespace wsr::test
