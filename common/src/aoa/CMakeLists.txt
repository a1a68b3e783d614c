# AOA: Bartlett profiles (direct sum and the fast engine), peaks and the reference-compat rules.
# The fast engine's kernels are one source written over vector extensions, compiled once per ISA:
# the portable one with the default flags (SSE2 on x86-64, NEON on aarch64), and on x86-64 also
# AVX2+FMA and AVX-512F variants that the driver selects at run time (WSR_AOA_ISA forces one).
# WSR_AOA_ISA_KERNELS=OFF builds the portable kernel only.
option(WSR_AOA_ISA_KERNELS "Build the AVX2/AVX-512 fast AOA kernels (run-time dispatch) on x86-64" ON)

add_library(wsr_aoa STATIC
  bartlett_profile.cpp
  channel_compression.cpp
  peaks.cpp
  reference_compat.cpp
  fast_bartlett.cpp
  near_field.cpp
  fast_bartlett_portable.cpp
  fast_bartlett_avx2.cpp
  fast_bartlett_avx512.cpp)
target_link_libraries(wsr_aoa PUBLIC wsr_base Threads::Threads)
set_target_properties(wsr_aoa PROPERTIES POSITION_INDEPENDENT_CODE ON)
wsr_target_defaults(wsr_aoa)

# Kernels: contract a·b + c into FMA where the ISA has it; never -ffast-math (the range reduction
# relies on IEEE rounding). GCC contracts the single-channel kernel and the equal-wavenumber group
# kernel alike, so each channel's sums are bitwise equal in both (docs/performance.md); clang 14 fuses
# them differently (unit_fast_bartlett's per-channel identity checks fail), so under clang the kernels
# are not contracted at all: the same separate multiplies and adds in both paths, slower, and only for
# the clang sanitizer and fuzzing build (Debian's packages and CI's Release stage are GCC).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(WSR_KERNEL_FP_CONTRACT -ffp-contract=off)
else()
  set(WSR_KERNEL_FP_CONTRACT -ffp-contract=fast)
endif()
set_property(SOURCE fast_bartlett_portable.cpp fast_bartlett_avx2.cpp fast_bartlett_avx512.cpp
             APPEND PROPERTY COMPILE_OPTIONS ${WSR_KERNEL_FP_CONTRACT})
if(WSR_AOA_ISA_KERNELS AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set_property(SOURCE fast_bartlett_avx2.cpp APPEND PROPERTY COMPILE_OPTIONS -mavx2 -mfma)
  set_property(SOURCE fast_bartlett_avx512.cpp APPEND PROPERTY COMPILE_OPTIONS -mavx512f -mavx2 -mfma)
endif()
