// wsr-aoa-engine: answers bearing requests for this robot from the pairing-service's link windows.
#include "aoa_engine_app.hpp"
#include "wsr/service/service_main.hpp"

#include <malloc.h>

#include <cstring>

namespace {
// Link windows are ~0.8 MB each and pass through several buffers (pairs, the DDS sample, its
// serialization, the aperture). Fresh pages cost a page fault on first touch — measured ~9 us per 4 KB
// page on the 2-vCPU VM, i.e. ~2 ms per buffer and window, more than the pairing itself. So every
// thread allocates from one heap that is never trimmed or unmapped, pre-faulted once at start.
constexpr std::size_t kPrefaultBytes = 8u << 20;  // the largest dynamic footprint measured: 7 MB
void KeepHeapWarm() {
  mallopt(M_ARENA_MAX, 1);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  if (void* p = std::malloc(kPrefaultBytes)) {
    std::memset(p, 1, kPrefaultBytes);
    asm volatile("" : : "r"(p) : "memory");  // the stores must happen
    std::free(p);
  }
}
}  // namespace

int main(int argc, char** argv) {
  KeepHeapWarm();
  return wsr::service::RunService(argc, argv, "aoa-engine", [](const wsr::service::ServiceContext& context) {
    return std::make_unique<wsr::engine::AoaEngineApp>(context);
  });
}
