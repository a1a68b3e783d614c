#include "progress_bar.hpp"

#include <unistd.h>

#include <cstdio>

namespace wsr::cli {

ProgressBar::ProgressBar(std::string label, std::size_t total)
    : label_(std::move(label)), total_(total), tty_(::isatty(STDERR_FILENO) != 0) {}

void ProgressBar::Advance(const std::string& item) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  const double frac = total_ ? static_cast<double>(done_) / total_ : 1.0;
  if (tty_) {
    const int width = 30, fill = static_cast<int>(frac * width);
    std::fprintf(stderr, "\r%s [%.*s%*s] %zu/%zu %-40.40s", label_.c_str(), fill,
                 "==============================", width - fill, "", done_, total_, item.c_str());
    std::fflush(stderr);
    return;
  }
  const int decile = static_cast<int>(frac * 10);
  if (decile != last_decile_) {
    last_decile_ = decile;
    std::fprintf(stderr, "%s: %zu/%zu (%d%%)\n", label_.c_str(), done_, total_, decile * 10);
  }
}

void ProgressBar::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace wsr::cli
