// AVX2+FMA fast Bartlett kernels (8 float lanes). This file is compiled with -mavx2 -mfma on x86-64
// only (CMakeLists.txt); the driver calls it only when the CPU reports AVX2 and FMA.
#if defined(__x86_64__) && defined(__AVX2__) && defined(__FMA__)
#define WSR_FAST_AOA_LANES 8
#include "fast_bartlett_kernel_impl.hpp"

namespace wsr::aoa::kernels {
namespace {
constexpr KernelTable kAvx2Table{"avx2", &Row, &RowMulti, &RowLadder, &ZFactor, &NearField};
}  // namespace
const KernelTable* Avx2Kernels() { return &kAvx2Table; }
}  // namespace wsr::aoa::kernels

#else
#include "fast_bartlett_kernel.hpp"
namespace wsr::aoa::kernels {
const KernelTable* Avx2Kernels() { return nullptr; }
}  // namespace wsr::aoa::kernels
#endif
