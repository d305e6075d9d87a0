// alhazen core — certified refinement and exact signs at a real algebraic
// number (see refinement.hpp for the method and its proof).
#include "core/refinement.hpp"

#include <algorithm>
#include <climits>
#include <stdexcept>

#include "core/modular.hpp"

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

}  // namespace

mpq_class dyadic_q(const mpz_class& m, long e) {
    mpq_class q(m);
    if (e >= 0)
        mpq_mul_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(e));
    else
        mpq_div_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(-e));
    return q;
}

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
        const USign s = iv_sign(r);
        if (certainly_nonzero(s)) return sign_value(s.get_certain());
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

}  // namespace alhazen::core
