// alhazen core — certified refinement and exact signs at a real algebraic
// number (see refinement.hpp for the method and its proof).
#include "core/refinement.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <complex>
#include <stdexcept>

namespace alhazen::core {

namespace {

void set_exact(RootBracket& b, const mpq_class& t) {
    b.lo = t;
    b.hi = t;
    b.exact = true;
}

// One exact bisection step.
void bisect(RootBracket& b) {
    mpq_class m = (b.lo + b.hi) / 2;
    int s = sign_at(b.f, m);
    if (s == 0)
        set_exact(b, m);
    else if (s == b.sign_lo)
        b.lo = m;
    else
        b.hi = m;
}

// Exponent E with |x| < 2^E for the bracket's values (for precision).
long magnitude_exp(const RootBracket& b) {
    mpq_class m = abs(b.lo) > abs(b.hi) ? abs(b.lo) : abs(b.hi);
    if (sgn(m) == 0) return 0;
    long e = static_cast<long>(mpz_sizeinbase(m.get_num_mpz_t(), 2)) -
             static_cast<long>(mpz_sizeinbase(m.get_den_mpz_t(), 2)) + 1;
    return std::max(0L, e);
}

// Horner evaluation of f and f' at z, precision of the outputs.
void eval_f_df(const ZPoly& f, const mpfr_t z, mpfr_t F, mpfr_t dF) {
    mpfr_set_z(F, f.back().get_mpz_t(), MPFR_RNDN);
    mpfr_set_zero(dF, 1);
    for (std::size_t i = f.size() - 1; i-- > 0;) {
        mpfr_mul(dF, dF, z, MPFR_RNDN);
        mpfr_add(dF, dF, F, MPFR_RNDN);
        mpfr_mul(F, F, z, MPFR_RNDN);
        mpfr_add_z(F, F, f[i].get_mpz_t(), MPFR_RNDN);
    }
}

// z -> (m, e) with z = m 2^e exactly.
void to_dyadic(const mpfr_t z, mpz_class& m, long& e) {
    if (mpfr_zero_p(z)) {
        m = 0;
        e = 0;
        return;
    }
    e = mpfr_get_z_2exp(m.get_mpz_t(), z);
}

mpq_class dyadic_q(const mpz_class& m, long e) {
    mpq_class q(m);
    if (e >= 0)
        mpq_mul_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(e));
    else
        mpq_div_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(-e));
    return q;
}

// Tries to shrink b to width <= 2^-k by Newton's iteration and a certified
// bracket around the result.  Returns true on success; on failure b may
// still have shrunk (every change is certified by exact signs).
bool newton_refine(RootBracket& b, long k) {
    const long mag = magnitude_exp(b);
    const mpfr_prec_t pfinal = static_cast<mpfr_prec_t>(k + mag + 16);
    const mpfr_prec_t pcap = 4 * pfinal + 64;  // extra room for ill-conditioned roots
    // Start at the precision the current bracket already has (the midpoint
    // must be representable), then double as Newton's accuracy grows.
    const long wl = std::max(0L, width_log2(b));
    mpfr_prec_t p = std::min<mpfr_prec_t>(std::max<mpfr_prec_t>(64, static_cast<mpfr_prec_t>(wl + mag + 32)), pfinal);
    MpfrVar z(p + 8), F(p + 8), dF(p + 8), dz(p + 8);
    mpq_class mid = (b.lo + b.hi) / 2;
    mpfr_set_q(z, mid.get_mpq_t(), MPFR_RNDN);
    bool converged = false;
    long prev = LONG_MIN / 4, acc16 = 0;
    for (int iter = 0; iter < 200; ++iter) {
        mpfr_prec_round(z, p + 8, MPFR_RNDN);
        mpfr_set_prec(F, p);
        mpfr_set_prec(dF, p);
        mpfr_set_prec(dz, p);
        eval_f_df(b.f, z, F, dF);
        if (mpfr_zero_p(dF) || !mpfr_number_p(F) || !mpfr_number_p(dF)) break;
        mpfr_div(dz, F, dF, MPFR_RNDN);
        mpfr_sub(z, z, dz, MPFR_RNDN);
        if (mpfr_cmp_q(z, b.lo.get_mpq_t()) < 0 || mpfr_cmp_q(z, b.hi.get_mpq_t()) > 0) break;
        // Absolute size of the step: |dz| < 2^-acc.
        long acc = mpfr_zero_p(dz) ? LONG_MAX / 4 : -static_cast<long>(mpfr_get_exp(dz));
        if (acc >= k + 3 && p >= pfinal) {
            converged = true;
            break;
        }
        // Linear convergence (a root just outside the bracket, f' ~ 0):
        // fewer than 32 bits in 16 steps; bisection (refine) is cheaper.
        if (iter % 16 == 0) {
            if (iter > 0 && acc < acc16 + 32) break;
            acc16 = acc;
        }
        const bool exhausted = 2 * acc >= static_cast<long>(p) - mag - 8;
        const bool stagnating = acc > 16 && acc <= prev;
        if (exhausted || stagnating) {
            if (p >= pcap) break;
            p = std::min<mpfr_prec_t>(2 * p, std::max(pfinal, stagnating ? 2 * p : p));
            if (p > pcap) p = pcap;
        }
        prev = acc;
    }
    bool ok = false;
    if (converged) {
        mpz_class m;
        long e;
        to_dyadic(z, m, e);
        long de = -(k + 1);  // delta = 2^de
        long E = std::min(e, de);
        mpz_class zm = m, one = 1;
        mpz_mul_2exp(zm.get_mpz_t(), zm.get_mpz_t(), static_cast<mp_bitcnt_t>(e - E));
        mpz_mul_2exp(one.get_mpz_t(), one.get_mpz_t(), static_cast<mp_bitcnt_t>(de - E));
        mpz_class am = zm - one, bm = zm + one;
        mpq_class aq = dyadic_q(am, E), bq = dyadic_q(bm, E);
        int sa, sb;
        if (aq <= b.lo) {
            aq = b.lo;
            sa = b.sign_lo;
        } else {
            sa = sign_at_dyadic(b.f, am, E);
        }
        if (bq >= b.hi) {
            bq = b.hi;
            sb = -b.sign_lo;
        } else {
            sb = sign_at_dyadic(b.f, bm, E);
        }
        if (sa == 0) {
            set_exact(b, aq);
            ok = true;
        } else if (sb == 0) {
            set_exact(b, bq);
            ok = true;
        } else if (sa == b.sign_lo && sb == -b.sign_lo) {
            b.lo = aq;
            b.hi = bq;
            ok = true;
        } else if (sa == -b.sign_lo) {
            b.hi = aq;  // y* < aq
        } else {
            b.lo = bq;  // y* > bq
        }
    }
    return ok;
}

// Primes for the modular rational-root filter.
constexpr unsigned long small_primes[] = {5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89, 97, 101, 103, 107, 109, 113, 127, 131};

// Returns true when f certainly has no rational root: for a prime p not
// dividing lc(f), a rational root P/Q (Q | lc(f)) gives a root mod p.
bool no_rational_root_mod(const ZPoly& f) {
    for (unsigned long p : small_primes) {
        unsigned long c[8];
        if (f.size() > 8) return false;
        for (std::size_t i = 0; i < f.size(); ++i) c[i] = mpz_fdiv_ui(f[i].get_mpz_t(), p);
        if (c[f.size() - 1] == 0) continue;
        bool has_root = false;
        for (unsigned long t = 0; t < p && !has_root; ++t) {
            unsigned long acc = c[f.size() - 1];
            for (std::size_t i = f.size() - 1; i-- > 0;) acc = (acc * t + c[i]) % p;
            has_root = acc == 0;
        }
        if (!has_root) return true;
    }
    return false;
}

}  // namespace

RootBracket make_bracket(const ZPoly& f, const IsolatedRoot& r) {
    RootBracket b;
    b.f = f;
    b.lo = r.lo;
    b.hi = r.hi;
    b.exact = r.exact;
    if (!b.exact) {
        b.sign_lo = sign_at(f, b.lo);
        if (b.sign_lo == 0 || sign_at(f, b.hi) != -b.sign_lo)
            throw std::logic_error("isolating interval without a sign change");
    }
    return b;
}

long width_log2(const RootBracket& b) {
    if (b.exact) return LONG_MAX / 4;
    // The largest k with w = n/d <= 2^-k, i.e. n 2^k <= d (exact).
    mpq_class w = b.hi - b.lo;
    const mpz_class &n = w.get_num(), &d = w.get_den();
    long k = static_cast<long>(mpz_sizeinbase(d.get_mpz_t(), 2)) - static_cast<long>(mpz_sizeinbase(n.get_mpz_t(), 2));
    auto fits = [&](long kk) {  // n 2^kk <= d
        if (kk >= 0) {
            mpz_class t = n;
            mpz_mul_2exp(t.get_mpz_t(), t.get_mpz_t(), static_cast<mp_bitcnt_t>(kk));
            return t <= d;
        }
        mpz_class t = d;
        mpz_mul_2exp(t.get_mpz_t(), t.get_mpz_t(), static_cast<mp_bitcnt_t>(-kk));
        return n <= t;
    };
    while (!fits(k)) --k;
    while (fits(k + 1)) ++k;
    return k;
}

void refine(RootBracket& b, long k) {
    // Each failed Newton attempt (e.g. another root just outside the
    // bracket: Newton then gains about a bit per step) doubles the exact
    // bisection steps before the next attempt (4, 8, ..., 256), so a run of
    // failures costs about as much as the bisection it replaces.
    int steps = 4;
    while (!b.exact && width_log2(b) < k) {
        if (newton_refine(b, k)) {
            steps = 4;
            continue;
        }
        for (int i = 0; i < steps && !b.exact; ++i) bisect(b);
        steps = std::min(2 * steps, 256);
    }
}

int sign_at_root(RootBracket& b, const QPoly& h0) {
    QPoly h(h0);
    trim(h);
    if (h.empty()) return 0;
    if (h.size() == 1) return sgn(h[0]);
    if (b.exact) return sgn(eval(h, b.lo));
    bool gcd_done = false;
    for (int round = 0;; ++round) {
        long wl = std::max(0L, width_log2(b));
        mpfr_prec_t p = static_cast<mpfr_prec_t>(std::max(64L, wl + magnitude_exp(b) + 32));
        Ival y(p), r(p);
        iv_set(y, b.lo, b.hi);
        iv_eval(r, h, y);
        int s = iv_sign(r);
        if (s == 1 || s == -1) return s;
        if (!gcd_done && round >= 1) {
            gcd_done = true;
            QPoly g = gcd(to_qpoly(b.f), h);
            if (degree(g) >= 1) {
                ZPoly gz = primitive(g);
                if (sign_at(gz, b.lo) * sign_at(gz, b.hi) < 0) return 0;
            }
        }
        refine(b, std::max(64L, 2 * wl));
        if (b.exact) return sgn(eval(h, b.lo));
    }
}

void enclose_root(Ival& y, const RootBracket& b) { iv_set(y, b.lo, b.hi); }

bool rational_root(RootBracket& b, mpq_class& v) {
    if (b.exact) {
        v = b.lo;
        return true;
    }
    if (degree(b.f) == 1) {
        v = mpq_class(-b.f[0], b.f[1]);
        v.canonicalize();
        set_exact(b, v);
        return true;
    }
    if (no_rational_root_mod(b.f)) return false;
    mpz_class lc = abs(b.f.back());
    long k = static_cast<long>(mpz_sizeinbase(lc.get_mpz_t(), 2)) + 1;
    refine(b, k);
    if (b.exact) {
        v = b.lo;
        return true;
    }
    mpq_class lo = b.lo * lc;
    mpz_class kint;
    mpz_cdiv_q(kint.get_mpz_t(), lo.get_num_mpz_t(), lo.get_den_mpz_t());
    mpq_class t(kint, lc);
    t.canonicalize();
    if (t <= b.hi && sign_at(b.f, t) == 0) {
        set_exact(b, t);
        v = t;
        return true;
    }
    return false;
}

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

std::vector<double> approximate_real_roots(const ZPoly& f, long sigma) {
    using C = std::complex<double>;
    std::vector<double> out;
    if (degree(f) < 1) return out;
    ScaledPoly p(f, sigma);
    // At this scale, coefficients that underflow belong to roots of other
    // magnitudes: drop them (top: roots near infinity; bottom: near 0).
    // Negligible means below 2^-120 of the largest: such a coefficient moves
    // the roots at this scale by a relative ~2^-120 (certification decides).
    double gmax = 0;
    for (double v : p.g) gmax = std::max(gmax, std::abs(v));
    const double tiny = gmax * 0x1p-120;
    while (!p.g.empty() && std::abs(p.g.back()) <= tiny) p.g.pop_back();
    std::size_t low = 0;
    while (low < p.g.size() && std::abs(p.g[low]) <= tiny) ++low;
    p.g.erase(p.g.begin(), p.g.begin() + static_cast<std::ptrdiff_t>(low));
    const int n = static_cast<int>(p.g.size()) - 1;
    if (n < 1) return out;
    std::vector<C> z(static_cast<std::size_t>(n));
    // Initial points on a circle of radius |g0/gn|^(1/n), off the axes.
    double rho = 1.0;
    if (p.g[0] != 0.0) rho = std::pow(std::abs(p.g[0] / p.g.back()), 1.0 / n);
    if (!(rho > 1e-200 && rho < 1e200)) rho = 1.0;
    for (int k = 0; k < n; ++k) z[static_cast<std::size_t>(k)] = std::polar(rho, 0.4 + 6.283185307179586 * k / n);
    // Complex arithmetic written out (std::complex division follows C99
    // Annex G and is slow); the iteration is a heuristic, certified later.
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
            for (std::size_t i = p.g.size(); i-- > 0;) {
                double ndr = dr * xr - di * xi + vr, ndi = dr * xi + di * xr + vi;
                double nvr = vr * xr - vi * xi + p.g[i], nvi = vr * xi + vi * xr;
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
    std::vector<std::pair<double, double>> cand;  // (|Im|/|z|, Re)
    for (const C& r : z) {
        double rel = std::abs(r.imag()) / (std::abs(r) + 1e-300);
        if (rel > 1e-6 || !std::isfinite(r.real())) continue;
        double x = r.real();
        for (int i = 0; i < 3; ++i) {  // Newton polishing on the real axis
            double d = p.derivative(x);
            if (d == 0.0) break;
            double nx = x - p(x) / d;
            if (!std::isfinite(nx)) break;
            // A large step means a cluster (p' ~ 0): Aberth's value is the
            // better centre there; keep it (cluster_brackets shifts to it).
            if (std::abs(nx - x) > 1e-6 * std::abs(x)) break;
            x = nx;
        }
        cand.emplace_back(rel, x);
    }
    std::sort(cand.begin(), cand.end());
    for (auto& c : cand) out.push_back(c.second);
    return out;
}

bool certify_bracket(const ZPoly& f, double z, long sigma, RootBracket& out) {
    if (!std::isfinite(z) || z == 0.0) return false;
    ScaledPoly p(f, sigma);
    double d = p.derivative(z);
    double err = d != 0.0 ? std::abs(p(z) / d) : std::abs(z) * 1e-8;
    // The scaled evaluation can overflow (huge coefficient ratios): a
    // non-finite estimate gives no bracket (the caller then uses CGAL).
    // Converting a non-finite double to mpz would raise SIGFPE in GMP.
    if (!std::isfinite(err)) return false;
    for (int attempt = 0; attempt < 2; ++attempt) {
        double delta = (8 * err + std::abs(z) * 0x1p-48) * (attempt ? 1024.0 : 1.0);
        double lo = z - delta, hi = z + delta;
        if (!std::isfinite(lo) || !std::isfinite(hi)) continue;
        int elo, ehi;
        double flo = std::frexp(lo, &elo), fhi = std::frexp(hi, &ehi);
        mpz_class mlo(std::ldexp(flo, 53)), mhi(std::ldexp(fhi, 53));  // exact 53-bit integers
        long eL = elo - 53 + sigma, eH = ehi - 53 + sigma;
        int slo = sign_at_dyadic(f, mlo, eL), shi = sign_at_dyadic(f, mhi, eH);
        if (slo == 0 || shi == 0 || slo == shi) continue;
        out.f = f;
        out.lo = dyadic_q(mlo, eL);
        out.hi = dyadic_q(mhi, eH);
        out.exact = false;
        out.sign_lo = slo;
        return true;
    }
    return false;
}

namespace {

constexpr int max_cluster_shifts = 4096;

// The variable s of a shifted polynomial G and the original y:
// y = off + s 2^-E (E >= 0); G(s) = (positive power of two) f(y), so G and
// f have the same signs at corresponding points.
struct ShiftFrame {
    const ZPoly& top;  // the original f
    mpq_class off;
    long E = 0;
};

mpq_class frame_y(const ShiftFrame& fr, const mpq_class& s) {
    mpq_class y = s;
    if (fr.E > 0) mpq_div_2exp(y.get_mpq_t(), y.get_mpq_t(), static_cast<mp_bitcnt_t>(fr.E));
    return y + fr.off;
}

// Certified bracket [lo, hi] 2^sigma of a root of f when f's exact signs
// at the two (dyadic) endpoints differ.
bool sign_change_bracket(const ZPoly& f, double lo, double hi, long sigma, RootBracket& out) {
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) return false;
    int elo, ehi;
    double flo = std::frexp(lo, &elo), fhi = std::frexp(hi, &ehi);
    mpz_class mlo(std::ldexp(flo, 53)), mhi(std::ldexp(fhi, 53));  // exact 53-bit integers
    long eL = elo - 53 + sigma, eH = ehi - 53 + sigma;
    int slo = sign_at_dyadic(f, mlo, eL), shi = sign_at_dyadic(f, mhi, eH);
    if (slo == 0 || shi == 0 || slo == shi) return false;
    out.f = f;
    out.lo = dyadic_q(mlo, eL);
    out.hi = dyadic_q(mhi, eH);
    out.exact = false;
    out.sign_lo = slo;
    return true;
}

void cluster_rec(const ZPoly& f, const ShiftFrame& fr, double z, long sigma, int depth, int& nodes,
                 std::vector<RootBracket>& out) {
    if (!std::isfinite(z) || z == 0.0 || f.size() < 2) return;
    if (++nodes > max_cluster_shifts) return;
    // c = z 2^sigma = m 2^-k exactly.
    int ez;
    double fz = std::frexp(z, &ez);
    mpz_class m(std::ldexp(fz, 53));
    long e = ez - 53 + sigma;
    long k = 0;
    if (e >= 0)
        mpz_mul_2exp(m.get_mpz_t(), m.get_mpz_t(), static_cast<mp_bitcnt_t>(e));
    else
        k = -e;
    const std::size_t n = f.size() - 1;
    // F_i = f_i 2^(k(n-i)); then G(s) = F(m + s) by synthetic division (Taylor shift).
    ZPoly G(f.size());
    for (std::size_t i = 0; i <= n; ++i)
        mpz_mul_2exp(G[i].get_mpz_t(), f[i].get_mpz_t(), static_cast<mp_bitcnt_t>(k * static_cast<long>(n - i)));
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = n - 1; j + 1 > i; --j) {
            G[j] += m * G[j + 1];
            if (j == 0) break;
        }
    while (!G.empty() && sgn(G.back()) == 0) G.pop_back();
    if (G.size() < 2) return;
    // The frame of G: s_parent = (m + s) 2^-k.
    ShiftFrame sub{fr.top, frame_y(fr, mpq_class(m) / (mpq_class(1) << static_cast<mp_bitcnt_t>(k))), fr.E + k};
    if (sgn(G[0]) == 0) {  // c itself is a root of f: an exact rational root
        RootBracket b;
        b.f = fr.top;
        b.lo = b.hi = sub.off;
        b.exact = true;
        out.push_back(std::move(b));
        return;
    }
    auto to_y = [&](const RootBracket& bs) {  // s-bracket of G -> y-bracket of the original f
        RootBracket b;
        b.f = fr.top;
        b.lo = frame_y(sub, bs.lo);
        b.hi = frame_y(sub, bs.hi);
        b.exact = bs.exact;
        b.sign_lo = bs.sign_lo;  // same signs (positive factor)
        out.push_back(std::move(b));
    };
    // The cluster shifted to is the group of G's roots nearest to s = 0:
    // G's smallest root scale.  Only its roots are certified or shifted
    // again; the roots at the other scales (the rest of f's roots, far from
    // c) are left to their own candidates (the caller's), which keeps one
    // chain of shifts per cluster and each root reported once.
    std::vector<long> scales = root_scales(G);
    if (scales.empty()) scales.push_back(balancing_exponent(G));
    const long smallest = *std::min_element(scales.begin(), scales.end());
    auto close = [](double u, double t) { return std::abs(u - t) <= 1e-6 * std::max(std::abs(u), std::abs(t)); };
    std::vector<double> ts = approximate_real_roots(G, smallest);
    std::sort(ts.begin(), ts.end());
    // Groups of near-equal approximations: a group of two or more is a
    // cluster still unresolved at this centre; only the one nearest to the
    // centre (the cluster being resolved) is shifted to again.  A single
    // approximation near the centre (|t| <= 2^26 at this scale; farther
    // ones are f's other roots, left to their own candidates) is bracketed
    // by certify_bracket or else by the midpoints to its neighbours
    // (separated roots: a sign change there).
    double nearest = 0;
    bool have_group = false;
    std::vector<std::pair<std::size_t, std::size_t>> groups;
    for (std::size_t i = 0; i < ts.size();) {
        std::size_t j = i + 1;
        while (j < ts.size() && close(ts[j - 1], ts[j])) ++j;
        groups.emplace_back(i, j);
        if (j - i >= 2) {
            const double c = (ts[i] + ts[j - 1]) / 2;
            if (!have_group || std::abs(c) < std::abs(nearest)) nearest = c;
            have_group = true;
        }
        i = j;
    }
    for (const auto& g : groups) {
        const std::size_t i = g.first, j = g.second;
        if (j - i >= 2) continue;
        const double t = ts[i];
        if (!(std::abs(t) <= 0x1p26)) continue;
        RootBracket bs;
        bool ok = certify_bracket(G, t, smallest, bs);
        if (!ok && (i > 0 || j < ts.size())) {
            double lo = i > 0 ? (ts[i - 1] + t) / 2 : t - (ts[j] - t) / 2;
            double hi = j < ts.size() ? (t + ts[j]) / 2 : t + (t - ts[i - 1]) / 2;
            ok = sign_change_bracket(G, lo, hi, smallest, bs);
        }
        if (ok) to_y(bs);
    }
    if (have_group && depth > 0) cluster_rec(G, sub, nearest, smallest, depth - 1, nodes, out);
}

}  // namespace

// A cluster of roots at relative distance 2^-D needs about D/26 nested
// shifts (a double root's centre is accurate to about half of double
// precision in double arithmetic), e.g. S and L orthogonal about the centre
// and 2^8000 radii away; each shift adds about 26 n bits to G's
// coefficients.  Nested shifts are bounded by `depth` and by a count of
// shifts for the whole call (near-equal approximations of one cluster are
// shifted once), so the work is bounded; the record's budget
// (resources.hpp) bounds it too.  Brackets are mapped straight to the
// original y (one frame per level, never copied up the chain).
std::vector<RootBracket> cluster_brackets(const ZPoly& f, double z, long sigma) {
    return cluster_brackets(f, z, sigma, 1024);
}

std::vector<RootBracket> cluster_brackets(const ZPoly& f, double z, long sigma, int depth) {
    std::vector<RootBracket> out;
    int nodes = 0;
    const ShiftFrame top{f, mpq_class(0), 0};
    cluster_rec(f, top, z, sigma, depth, nodes, out);
    return out;
}

}  // namespace alhazen::core
