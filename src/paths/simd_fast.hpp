// alhazen paths — the SIMD batch kernel's entry points (docs/paths.md, "SIMD
// batch path"): simd_fast.cpp compiles simd_kernel-inl.h (with simd_pack-inl.h) once per instruction
// set (Highway: SSSE3, SSE4, AVX2, AVX-512 and a one-lane scalar fallback) and
// picks the best the CPU has at run time (HWY_DYNAMIC_DISPATCH); fast_soa.cpp
// sends the lanes it does not decide to the scalar fast path.  Only
// simd_fast.cpp includes Highway.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace alhazen::paths {

/// Runs the kernel of the chosen target on queries [0, n): in[0..9] are the
/// arrays sx, sy, sz, lx, ly, lz, cx, cy, cz, r; out[0..4] receive per query
/// the code (0: not decided, the caller runs the scalar path; else 1 + Status),
/// the flags (when decided) and N (x, y, z; 0 unless reflects), all as doubles.
void simd_fast_run(const double* const in[10], std::size_t n, double* const out[5]) noexcept;

/// Returns true when the chosen target's kernel computes what the scalar
/// instantiation with FMA computes (false: the one without FMA).
bool simd_kernel_fma() noexcept;

/// Returns the name of the chosen target ("AVX3", "AVX2", "SSE4", "SSSE3", "SCALAR").
const char* simd_target_name() noexcept;

/// Returns every target compiled in and supported by this CPU (Highway's
/// HWY_* bits), best first.
std::vector<std::int64_t> simd_targets();

/// Tests: makes `target` (one of simd_targets()) the chosen one; 0 restores
/// the normal choice.  Not thread-safe (Highway's global choice).
void simd_force_target(std::int64_t target);

}  // namespace alhazen::paths
