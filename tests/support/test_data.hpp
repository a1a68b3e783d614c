#pragma once
// Locating real test data. RealRunsDir() always succeeds: the full development subset when it is present,
// else the two-run fixture inside the repository (tests/data/wsr-dataset-fixture: LOS A_L1 and NLOS A_L1, the
// runs of the compat anchors). RequireDevDataset() and RequireCsitool() need data kept outside the repository:
// when it is absent (a user's clone), the test case prints why and exits with 77 (ctest: skipped).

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

inline std::string DevDatasetDir() { return EnvOr("WSR_DATASET_DIR", WSR_TEST_DATASET_DIR); }
inline std::string CsitoolDir() { return EnvOr("WSR_CSITOOL_DIR", WSR_TEST_CSITOOL_DIR); }

[[noreturn]] inline void Skip(const std::string& why) {
  std::printf("SKIPPED: %s\n", why.c_str());
  std::fflush(stdout);
  std::exit(77);
}

inline std::string FixtureDir() { return WSR_TEST_FIXTURE_DIR; }

// All 24 development runs (tests whose figures are over the whole subset, or that use other runs).
inline std::string RequireDevDataset() {
  const std::string d = DevDatasetDir();
  if (!PathExists(d + "/Dataset")) Skip("WSR dev dataset not found at " + d + " (set WSR_DATASET_DIR)");
  return d;
}

// A dataset root holding at least the fixture's two runs, in the dataset's layout: never skips.
inline std::string RealRunsDir() {
  const std::string d = DevDatasetDir();
  return PathExists(d + "/Dataset") ? d : FixtureDir();
}

inline std::string RequireCsitool() {
  const std::string d = CsitoolDir();
  if (!PathExists(d + "/log.all_csi.6.7.6")) Skip("CSI-tool samples not found at " + d + " (set WSR_CSITOOL_DIR)");
  return d;
}

}  // namespace wsr::test
