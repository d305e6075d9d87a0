// alhazen paths — Highway's per-target compilation and run-time dispatch of
// the SIMD batch kernel (simd_kernel-inl.h; docs/paths.md, "SIMD batch
// path").  hwy/foreach_target.h re-includes this file once per instruction
// set in HWY_TARGETS (the baseline's one-lane scalar target and every better
// x86 target: SSSE3, SSE4, AVX2, AVX3); HWY_EXPORT makes the table that
// HWY_DYNAMIC_DISPATCH indexes with the best target the CPU supports
// (hwy::SupportedTargets, decided once per process by libhwy).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "paths/simd_fast.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "hwy/highway.h"
#include "paths/simd_kernel-inl.h"

#if HWY_ONCE
#include "paths/simd_fast.hpp"

namespace alhazen::paths {

HWY_EXPORT(FastBlock);
HWY_EXPORT(KernelTarget);
HWY_EXPORT(KernelFma);

void simd_fast_run(const double* const in[10], std::size_t n, double* const out[5]) noexcept {
    HWY_DYNAMIC_DISPATCH(FastBlock)(in, n, out);
}

bool simd_kernel_fma() noexcept { return HWY_DYNAMIC_DISPATCH(KernelFma)(); }

const char* simd_target_name() noexcept { return hwy::TargetName(HWY_DYNAMIC_DISPATCH(KernelTarget)()); }

std::vector<std::int64_t> simd_targets() { return hwy::SupportedAndGeneratedTargets(); }

void simd_force_target(std::int64_t target) { hwy::SetSupportedTargetsForTest(target); }

}  // namespace alhazen::paths
#endif  // HWY_ONCE
