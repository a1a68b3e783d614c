#pragma once
// Error type of the core: one exception for bad input that the caller cannot continue with
// (a whole file or argument is unusable). Per-record problems are returned as diagnostics instead.

#include <stdexcept>
#include <string>

namespace wsr {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace wsr
