// AVX-512F fast Bartlett kernels (16 float lanes). This file is compiled with -mavx512f on x86-64
// only (CMakeLists.txt); the driver calls it only when the CPU (and OS) report AVX-512F.
#if defined(__x86_64__) && defined(__AVX512F__)
#define WSR_FAST_AOA_LANES 16
#include "fast_bartlett_kernel_impl.hpp"

namespace wsr::aoa::kernels {
namespace {
constexpr KernelTable kAvx512Table{"avx512", &Row, &RowMulti, &RowLadder, &ZFactor, &NearField};
}  // namespace
const KernelTable* Avx512Kernels() { return &kAvx512Table; }
}  // namespace wsr::aoa::kernels

#else
#include "fast_bartlett_kernel.hpp"
namespace wsr::aoa::kernels {
const KernelTable* Avx512Kernels() { return nullptr; }
}  // namespace wsr::aoa::kernels
#endif
