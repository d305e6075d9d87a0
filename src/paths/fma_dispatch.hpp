// alhazen paths — the one run-time choice between the kernels' two
// instantiations, with and without the FMA instruction (docs/paths.md, top).
//
// A kernel template K<bool Fma> is instantiated twice: K<false> in the
// translation unit's default instruction set, K<true> inside a function
// marked ALHAZEN_TARGET_FMA (x86 "avx2,fma" with GCC or Clang).  The choice
// is made once per process from the CPU's feature bits; both instantiations
// meet every stated bound (both are tested), so the choice changes speed,
// never a guarantee.  Degenerate case: on other targets or compilers
// cpu_has_fma() is false and the FMA instantiation is never called (it is
// still compiled, without the attribute).
#pragma once

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#define ALHAZEN_FMA_DISPATCH 1
#define ALHAZEN_TARGET_FMA __attribute__((target("avx2,fma")))
#else
#define ALHAZEN_FMA_DISPATCH 0
#define ALHAZEN_TARGET_FMA
#endif

namespace alhazen::paths {

/// Returns true when the CPU has FMA and AVX2 (decided once, thread-safe),
/// guaranteed false where ALHAZEN_FMA_DISPATCH is 0.
inline bool cpu_has_fma() noexcept {
#if ALHAZEN_FMA_DISPATCH
    static const bool has = [] {
        __builtin_cpu_init();
        return __builtin_cpu_supports("fma") && __builtin_cpu_supports("avx2");
    }();
    return has;
#else
    return false;
#endif
}

/// Returns `fma` when cpu_has_fma(), else `generic`.
template <class Fn>
Fn pick_instantiation(Fn generic, Fn fma) noexcept {
    return cpu_has_fma() ? fma : generic;
}

}  // namespace alhazen::paths
