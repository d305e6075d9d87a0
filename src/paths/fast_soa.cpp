// alhazen paths — the structure-of-arrays entry point and the batch's
// blocks (docs/paths.md, "SIMD batch path").
//
// The SIMD kernel (simd_kernel-inl.h) repeats the scalar fast path's generic
// case operation for operation with the arithmetic of one scalar
// instantiation (FMA iff simd_kernel_fma()); every query it does not decide
// (code 0) is answered here by that same scalar instantiation.  So each
// output is the scalar instantiation's answer, and when that instantiation is
// the one solve_fast uses (simd_kernel_fma() == cpu_has_fma(), true on every
// x86 CPU Highway knows: its AVX2 and AVX-512 targets need FMA, and a CPU
// with AVX2 and FMA runs its AVX2 target unless it lacks BMI2 or F16C)
// solve_fast_soa equals solve_fast bit for bit; otherwise it is the scalar
// loop.  Degenerate cases: n == 0 touches no array; a last partial vector is
// padded inside the kernel.
#include <cstddef>
#include <cstdint>

#include "alhazen/alhazen.hpp"
#include "paths/fma_dispatch.hpp"
#include "paths/paths_internal.hpp"
#include "paths/simd_fast.hpp"

namespace alhazen {
namespace paths {

namespace {

DoubleQuery query_at(const FastSoaInput& in, std::size_t i) noexcept {
    DoubleQuery q;
    q.s = {in.sx[i], in.sy[i], in.sz[i]};
    q.l = {in.lx[i], in.ly[i], in.lz[i]};
    q.center = {in.cx[i], in.cy[i], in.cz[i]};
    q.radius = in.r[i];
    return q;
}

void put(const FastSoaOutput& out, std::size_t i, const FastResult& r) noexcept {
    out.status[i] = r.classification.status;
    out.flags[i] = r.classification.flags.bits;
    out.nx[i] = r.n[0];
    out.ny[i] = r.n[1];
    out.nz[i] = r.n[2];
}

// Queries [i0, i0 + m), m <= fast_block_size: the kernel, then the scalar
// instantiation `fma` on its undecided queries, in index order.
std::size_t run_block(const FastSoaInput& in, std::size_t i0, std::size_t m, const FastSoaOutput& out, bool fma) {
    const double* const pin[10] = {in.sx + i0, in.sy + i0, in.sz + i0, in.lx + i0, in.ly + i0,
                                   in.lz + i0, in.cx + i0, in.cy + i0, in.cz + i0, in.r + i0};
    double code[fast_block_size], flags[fast_block_size];
    double* const pout[5] = {code, flags, out.nx + i0, out.ny + i0, out.nz + i0};
    simd_fast_run(pin, m, pout);
    std::size_t decided = 0;
    for (std::size_t k = 0; k < m; ++k) {
        if (code[k] != 0.0) {
            out.status[i0 + k] = static_cast<Status>(static_cast<int>(code[k]) - 1);
            out.flags[i0 + k] = static_cast<std::uint16_t>(flags[k]);
            ++decided;
        } else {
            put(out, i0 + k, solve_fast_instantiation(query_at(in, i0 + k), fma));
        }
    }
    return decided;
}

}  // namespace

std::size_t solve_fast_soa_kernel(const FastSoaInput& in, const FastSoaOutput& out) {
    const bool fma = simd_kernel_fma();
    std::size_t decided = 0;
    for (std::size_t i = 0; i < in.n; i += fast_block_size)
        decided += run_block(in, i, in.n - i < fast_block_size ? in.n - i : fast_block_size, out, fma);
    return decided;
}

void solve_fast_block(const DoubleQuery* q, std::size_t m, FastResult* out) {
    double a[10][fast_block_size];
    for (std::size_t k = 0; k < m; ++k) {
        for (int j = 0; j < 3; ++j) {
            a[j][k] = q[k].s[j];
            a[3 + j][k] = q[k].l[j];
            a[6 + j][k] = q[k].center[j];
        }
        a[9][k] = q[k].radius;
    }
    Status st[fast_block_size];
    std::uint16_t fl[fast_block_size];
    double n[3][fast_block_size];
    const FastSoaInput in{a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], a[9], m};
    solve_fast_soa(in, FastSoaOutput{st, fl, n[0], n[1], n[2]});
    for (std::size_t k = 0; k < m; ++k) {
        out[k].classification.status = st[k];
        out[k].classification.flags.bits = fl[k];
        out[k].n = {n[0][k], n[1][k], n[2][k]};
    }
}

}  // namespace paths

void solve_fast_soa(const FastSoaInput& in, const FastSoaOutput& out) {
    if (paths::simd_kernel_fma() == paths::cpu_has_fma()) {
        paths::solve_fast_soa_kernel(in, out);
        return;
    }
    for (std::size_t i = 0; i < in.n; ++i) paths::put(out, i, solve_fast(paths::query_at(in, i)));
}

}  // namespace alhazen
