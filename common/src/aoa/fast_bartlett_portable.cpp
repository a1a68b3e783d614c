// Portable fast Bartlett kernels: 4 float lanes, which the compiler maps to the baseline vector unit
// (SSE2 on any x86-64, NEON on aarch64) with the project's default flags.
#define WSR_FAST_AOA_LANES 4
#define WSR_FAST_AOA_UNROLL 3        // measured ~5% faster than 2 with SSE2
#define WSR_FAST_AOA_MULTI_BLOCKS 2  // row_multi: 2 blocks × 2 weight sets measured as fast as any (SSE2)
#define WSR_FAST_AOA_MULTI_WEIGHTS 2
#include "fast_bartlett_kernel_impl.hpp"

namespace wsr::aoa::kernels {
namespace {
constexpr KernelTable kPortableTable{"portable", &Row, &RowMulti, &RowLadder, &ZFactor, &NearField};
}  // namespace

const KernelTable* PortableKernels() { return &kPortableTable; }

}  // namespace wsr::aoa::kernels
