// Test support: queries with a tiny sphere whose centre lies nearly on the segment SL (the shape of
// fuzz_fast_certified_volume's findings, docs/paths.md "Fast path: the a-posteriori error bound"):
// S and L with full mantissas, exponents in [-20, 20]; C = S + tau (L - S) + h p, p a unit vector
// perpendicular to L - S, tau in (0, 1) often near an end, R = 2^-(ratio_min + [0, ratio_span)) (1 + U) min(tau, 1-tau)|L-S| (default 2^-(33..44)),
// h = R (1 + 2^-k), k in [0, 30] (the segment passes just outside the sphere).  Rounding C to
// doubles makes some of them shadowed or invalid; callers count the reflecting ones.  Below
// R/|S-C| ~ 2^-26 the static filter cannot decide them (the SIMD kernel sends them to the scalar path).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "alhazen/types.hpp"

namespace alhazen_test {

inline std::vector<alhazen::DoubleQuery> tiny_sphere_on_segment_queries(std::uint64_t seed, long n, int ratio_min = 33,
                                                                        int ratio_span = 12) {
    std::vector<alhazen::DoubleQuery> out;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), frac(0.0, 1.0);
    for (long i = 0; i < n; ++i) {
        auto vec = [&](double mag) {
            std::array<double, 3> v;
            for (double& x : v) x = std::ldexp(unit(rng), static_cast<int>(mag));
            return v;
        };
        const double e_s = std::floor(frac(rng) * 40.0) - 20.0, e_l = std::floor(frac(rng) * 40.0) - 20.0;
        const std::array<double, 3> S = vec(e_s), L = vec(e_l);
        std::array<double, 3> d{L[0] - S[0], L[1] - S[1], L[2] - S[2]};
        const double dn = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (!(dn > 0.0)) continue;
        // tau in (0, 1), often close to an end (C near S or near L).
        const double tau_raw = std::ldexp(1.0, -static_cast<int>(frac(rng) * 20.0)) * (0.25 + 0.5 * frac(rng));
        const double tau = (i % 2 == 0) ? tau_raw : 1.0 - tau_raw;
        // A unit vector perpendicular to d.
        std::array<double, 3> p = vec(0.0);
        const double pd = (p[0] * d[0] + p[1] * d[1] + p[2] * d[2]) / (dn * dn);
        for (int j = 0; j < 3; ++j) p[j] -= pd * d[j];
        const double pn = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        if (!(pn > 0.0)) continue;
        const double near = std::min(tau, 1.0 - tau) * dn;
        const double r = std::ldexp(near, -ratio_min - static_cast<int>(frac(rng) * ratio_span)) * (1.0 + frac(rng));
        const double h = r * (1.0 + std::ldexp(1.0, -static_cast<int>(frac(rng) * 31.0)));
        alhazen::DoubleQuery dq;
        dq.s = S;
        dq.l = L;
        for (int j = 0; j < 3; ++j) dq.center[j] = S[j] + tau * d[j] + h * p[j] / pn;
        dq.radius = r;
        out.push_back(dq);
    }
    return out;
}

}  // namespace alhazen_test
