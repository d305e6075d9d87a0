// alhazen core — double-precision approximation of real roots (see
// root_approx.hpp for the method and its degenerate cases).
#include "core/root_approx.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <complex>
#include <utility>

namespace alhazen::core {

ScaledPoly::ScaledPoly(const ZPoly& h, long sigma) {
    std::vector<long> ex(h.size());
    std::vector<double> m(h.size());
    long emax = LONG_MIN;
    for (std::size_t i = 0; i < h.size(); ++i) {
        if (sgn(h[i]) == 0) {
            m[i] = 0;
            ex[i] = LONG_MIN;
            continue;
        }
        long e;
        m[i] = mpz_get_d_2exp(&e, h[i].get_mpz_t());
        ex[i] = e + sigma * static_cast<long>(i);
        emax = std::max(emax, ex[i]);
    }
    g.resize(h.size());
    for (std::size_t i = 0; i < h.size(); ++i) {
        long d = ex[i] == LONG_MIN ? -100000 : ex[i] - emax;
        g[i] = d < -2000 ? 0.0 : std::ldexp(m[i], static_cast<int>(d));
    }
}

double ScaledPoly::operator()(double z) const {
    double acc = 0;
    for (std::size_t i = g.size(); i-- > 0;) acc = acc * z + g[i];
    return acc;
}

double ScaledPoly::derivative(double z) const {
    double acc = 0;
    for (std::size_t i = g.size(); i-- > 1;) acc = acc * z + static_cast<double>(i) * g[i];
    return acc;
}

long balancing_exponent(const ZPoly& f) {
    std::size_t lo = 0;
    while (lo < f.size() && sgn(f[lo]) == 0) ++lo;
    const long n = static_cast<long>(f.size()) - 1 - static_cast<long>(lo);
    if (n <= 0) return 0;
    long e0, en;
    mpz_get_d_2exp(&e0, f[lo].get_mpz_t());
    mpz_get_d_2exp(&en, f.back().get_mpz_t());
    double s = static_cast<double>(e0 - en) / static_cast<double>(n);
    return static_cast<long>(std::lround(s));
}

std::vector<long> root_scales(const ZPoly& f) {
    std::vector<std::pair<long, double>> pts;  // (i, log2 |f_i|)
    for (std::size_t i = 0; i < f.size(); ++i) {
        if (sgn(f[i]) == 0) continue;
        long e;
        double m = mpz_get_d_2exp(&e, f[i].get_mpz_t());
        pts.emplace_back(static_cast<long>(i), static_cast<double>(e) + std::log2(std::abs(m)));
    }
    std::vector<long> out;
    if (pts.size() < 2) return out;
    // Upper convex hull (monotone chain), left to right.
    std::vector<std::pair<long, double>> hull;
    for (const auto& p : pts) {
        while (hull.size() >= 2) {
            const auto &a = hull[hull.size() - 2], &b = hull.back();
            double cross = static_cast<double>(b.first - a.first) * (p.second - a.second) -
                           (b.second - a.second) * static_cast<double>(p.first - a.first);
            if (cross >= 0)
                hull.pop_back();
            else
                break;
        }
        hull.push_back(p);
    }
    for (std::size_t k = 0; k + 1 < hull.size(); ++k) {
        double slope = (hull[k].second - hull[k + 1].second) / static_cast<double>(hull[k + 1].first - hull[k].first);
        long s = std::lround(slope);
        bool near = false;
        for (long t : out) near = near || std::labs(t - s) < 40;
        if (!near) out.push_back(s);
    }
    return out;
}

namespace {

// At one scale, coefficients that underflow belong to roots of other
// magnitudes: drops them (top: roots near infinity; bottom: near 0).
// Negligible means below 2^-120 of the largest: such a coefficient moves
// the roots at this scale by a relative ~2^-120 (certification decides).
void drop_negligible(std::vector<double>& g) {
    double gmax = 0;
    for (double v : g) gmax = std::max(gmax, std::abs(v));
    const double tiny = gmax * 0x1p-120;
    while (!g.empty() && std::abs(g.back()) <= tiny) g.pop_back();
    std::size_t low = 0;
    while (low < g.size() && std::abs(g[low]) <= tiny) ++low;
    g.erase(g.begin(), g.begin() + static_cast<std::ptrdiff_t>(low));
}

// Runs Aberth's simultaneous iteration on g (degree n = g.size() - 1 >= 1)
// and returns its n approximations of the complex roots.  Initial points on
// a circle of radius |g0/gn|^(1/n), off the axes; at most 100 sweeps,
// fewer when the relative steps drop below 1e-15 or stall in rounding
// noise.  Complex arithmetic is written out (std::complex division follows
// C99 Annex G and is slow); the iteration is a heuristic, certified later.
std::vector<std::complex<double>> aberth_roots(const std::vector<double>& g) {
    using C = std::complex<double>;
    const int n = static_cast<int>(g.size()) - 1;
    std::vector<C> z(static_cast<std::size_t>(n));
    double rho = 1.0;
    if (g[0] != 0.0) rho = std::pow(std::abs(g[0] / g.back()), 1.0 / n);
    if (!(rho > 1e-200 && rho < 1e200)) rho = 1.0;
    for (int k = 0; k < n; ++k) z[static_cast<std::size_t>(k)] = std::polar(rho, 0.4 + 6.283185307179586 * k / n);
    std::vector<double> zr(static_cast<std::size_t>(n)), zi(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) zr[static_cast<std::size_t>(k)] = z[static_cast<std::size_t>(k)].real(),
                                 zi[static_cast<std::size_t>(k)] = z[static_cast<std::size_t>(k)].imag();
    double prev_worst = 1e300;
    int stalls = 0;
    for (int iter = 0; iter < 100; ++iter) {
        double worst = 0;
        for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k) {
            const double xr = zr[k], xi = zi[k];
            double vr = 0, vi = 0, dr = 0, di = 0;
            for (std::size_t i = g.size(); i-- > 0;) {
                double ndr = dr * xr - di * xi + vr, ndi = dr * xi + di * xr + vi;
                double nvr = vr * xr - vi * xi + g[i], nvi = vr * xi + vi * xr;
                dr = ndr, di = ndi, vr = nvr, vi = nvi;
            }
            if (vr == 0 && vi == 0) continue;
            double dd = dr * dr + di * di;
            if (!(dd > 0)) continue;
            double wr = (vr * dr + vi * di) / dd, wi = (vi * dr - vr * di) / dd;  // w = v/d
            double sr = 0, si = 0;
            for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) {
                if (j == k) continue;
                double ar = xr - zr[j], ai = xi - zi[j], aa = ar * ar + ai * ai;
                if (!(aa > 0)) continue;
                sr += ar / aa, si -= ai / aa;
            }
            double br = 1 - (wr * sr - wi * si), bi = -(wr * si + wi * sr), bb = br * br + bi * bi;
            if (!(bb > 0)) continue;
            double str = (wr * br + wi * bi) / bb, sti = (wi * br - wr * bi) / bb;
            if (!std::isfinite(str) || !std::isfinite(sti)) continue;
            zr[k] -= str, zi[k] -= sti;
            double mag = std::sqrt(zr[k] * zr[k] + zi[k] * zi[k]) + 1e-300;
            worst = std::max(worst, std::sqrt(str * str + sti * sti) / mag);
        }
        if (worst < 1e-15) break;
        if (worst < 1e-9 && worst >= 0.5 * prev_worst) {
            if (++stalls >= 4) break;  // rounding noise: no further progress in double
        } else {
            stalls = 0;
        }
        prev_worst = worst;
    }
    for (int k = 0; k < n; ++k) z[static_cast<std::size_t>(k)] = C(zr[static_cast<std::size_t>(k)], zi[static_cast<std::size_t>(k)]);
    return z;
}

// Returns x after at most three Newton steps on the real axis; stops early
// at a large step, which means a cluster (p' ~ 0): Aberth's value is the
// better centre there (cluster_brackets shifts to it).
double polish_real(const ScaledPoly& p, double x) {
    for (int i = 0; i < 3; ++i) {
        double d = p.derivative(x);
        if (d == 0.0) break;
        double nx = x - p(x) / d;
        if (!std::isfinite(nx)) break;
        if (std::abs(nx - x) > 1e-6 * std::abs(x)) break;
        x = nx;
    }
    return x;
}

}  // namespace

std::vector<double> approximate_real_roots(const ZPoly& f, long sigma) {
    std::vector<double> out;
    if (degree(f) < 1) return out;
    ScaledPoly p(f, sigma);
    drop_negligible(p.g);
    if (static_cast<int>(p.g.size()) - 1 < 1) return out;
    std::vector<std::pair<double, double>> cand;  // (|Im|/|z|, Re)
    for (const std::complex<double>& r : aberth_roots(p.g)) {
        double rel = std::abs(r.imag()) / (std::abs(r) + 1e-300);
        if (rel > 1e-6 || !std::isfinite(r.real())) continue;
        cand.emplace_back(rel, polish_real(p, r.real()));
    }
    std::sort(cand.begin(), cand.end());
    for (auto& c : cand) out.push_back(c.second);
    return out;
}

}  // namespace alhazen::core
