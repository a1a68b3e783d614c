// wsr-bench: the 'wsr bench' subcommand as a standalone program (links only the AOA core), so the
// fast engine can be benchmarked even when other parts of the 'wsr' tool do not build.
//   wsr-bench bench --mode 3d --grid 360x180 --packets 880 --threads 1,2 --reps 200
#include <cstdio>
#include <exception>

#include "aoa_bench.hpp"

int main(int argc, char** argv) {
  CLI::App app{"wsr-bench: fast AOA engine benchmark (same options as 'wsr bench')"};
  app.require_subcommand(1);
  wsr::bench::RegisterBenchCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wsr-bench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
