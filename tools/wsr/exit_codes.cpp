#include "exit_codes.hpp"

#include <cstdio>
#include <exception>

#include "wsr/core/error.hpp"

namespace wsr::cli {

void Fail(const std::string& command, const std::string& message, int exit_code) {
  std::fprintf(stderr, "wsr %s: error: %s\n", command.c_str(), message.c_str());
  throw CLI::RuntimeError(exit_code);
}

std::function<void()> Guarded(const std::string& command, std::function<void()> run) {
  return [command, run = std::move(run)] {
    try {
      run();
    } catch (const CLI::Error&) {
      throw;  // an exit code chosen already, or a parse error
    } catch (const InputError& e) {
      Fail(command, e.what(), kExitUsage);
    } catch (const std::exception& e) {
      Fail(command, e.what(), kExitFailure);
    }
  };
}

int RunApp(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    // CLI11's codes (105, 106, 109, ...) all mean a usage error; its message stays.
    const int code = app.exit(e);
    return code == kExitOk ? kExitOk : kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wsr: error: %s\n", e.what());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace wsr::cli
