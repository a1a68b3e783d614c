#pragma once
// A progress bar on stderr: redrawn in place on a terminal, a line per 10 % otherwise.

#include <cstddef>
#include <mutex>
#include <string>

namespace wsr::cli {

class ProgressBar {
 public:
  ProgressBar(std::string label, std::size_t total);
  void Advance(const std::string& item);  // thread-safe
  void Finish();

 private:
  std::string label_;
  std::size_t total_, done_ = 0;
  int last_decile_ = -1;
  bool tty_;
  std::mutex mutex_;
};

}  // namespace wsr::cli
