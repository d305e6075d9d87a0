// alhazen core — fast certified isolation of y* without CGAL (see
// isolation_fast.hpp for the method and its degenerate cases).
#include "core/isolation_fast.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/interval.hpp"
#include "core/root_approx.hpp"

namespace alhazen::core {

SelectionPolys::SelectionPolys(const Invariants& v) {
    const mpz_class &A = v.Az, &B = v.Bz, &K = v.Kz, &R2 = v.R2z;
    xnum = {R2, R2, -2 * K};
    den = {R2, 2 * B};
    u = {B - R2, K - B};
    w = {R2 * (A - R2), R2 * (A - B), -2 * (A * K - B * B)};
    for (ZPoly* p : {&xnum, &den, &u, &w})
        while (!p->empty() && sgn(p->back()) == 0) p->pop_back();
}

namespace {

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

}  // namespace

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
        if (sign_change_bracket(f, z - delta, z + delta, sigma, out)) return true;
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

// Returns G(s) = 2^(kn) f((m + s)/2^k) (trimmed), the exact integer Taylor
// shift of f (degree n >= 1) to the dyadic centre c = z 2^sigma = m 2^-k
// (z finite, nonzero), and sets m and k >= 0.
ZPoly taylor_shift(const ZPoly& f, double z, long sigma, mpz_class& m, long& k) {
    // c = z 2^sigma = m 2^-k exactly.
    int ez;
    double fz = std::frexp(z, &ez);
    m = mpz_class(std::ldexp(fz, 53));
    long e = ez - 53 + sigma;
    k = 0;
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
    return G;
}

void cluster_rec(const ZPoly& f, const ShiftFrame& fr, double z, long sigma, int depth, int& nodes,
                 std::vector<RootBracket>& out) {
    if (!std::isfinite(z) || z == 0.0 || f.size() < 2) return;
    if (++nodes > max_cluster_shifts) return;
    mpz_class m;
    long k = 0;
    const ZPoly G = taylor_shift(f, z, sigma, m, k);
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

// Returns true when f has exactly one root in (lo, hi) (f(lo), f(hi) != 0):
// Descartes' rule of signs gives one sign variation for
// P(x) = (1+x)^n f((lo + hi x)/(1+x)), whose positive roots are f's roots in
// (lo, hi) (the map x -> y is a bijection of (0, inf) onto (lo, hi)).
bool one_root_in(const ZPoly& f, const mpq_class& lo, const mpq_class& hi) {
    const QPoly num = {lo, hi}, onex = {mpq_class(1), mpq_class(1)};
    const std::size_t n = f.size() - 1;
    std::vector<QPoly> pw_num(n + 1), pw_one(n + 1);
    pw_num[0] = pw_one[0] = QPoly{mpq_class(1)};
    for (std::size_t i = 1; i <= n; ++i) {
        pw_num[i] = mul(pw_num[i - 1], num);
        pw_one[i] = mul(pw_one[i - 1], onex);
    }
    QPoly P;
    for (std::size_t i = 0; i <= n; ++i) P = add(P, scale(mul(pw_num[i], pw_one[n - i]), mpq_class(f[i])));
    int variations = 0, last = 0;
    for (const mpq_class& c : P) {
        const int sc = sgn(c);
        if (sc == 0) continue;
        if (last != 0 && sc != last) ++variations;
        last = sc;
    }
    return variations == 1;
}

// Used by fast_select when the interval filter cannot decide, e.g. near
// grazing, where N.L - 1 (u) nearly vanishes at y*, and by the CGAL path.
bool selection_exact(RootBracket& b, const SelectionPolys& sp, int& den_sign) {
    const QPoly y_poly = {mpq_class(0), mpq_class(1)};
    const int sd = sign_at_root(b, to_qpoly(sp.den));
    if (sd == 0 || sign_at_root(b, y_poly) < 0) return false;
    if (sign_at_root(b, to_qpoly(sp.xnum)) * sd <= 0) return false;
    if (sign_at_root(b, to_qpoly(sp.u)) * sd < 0) return false;
    if (sign_at_root(b, to_qpoly(sp.w)) * sd < 0) return false;
    den_sign = sd;
    return true;
}

namespace {

// Returns true when the selection rule holds strictly on the whole bracket
// (interval evaluation): y > 0, xnum den > 0, u den > 0, w den > 0.  The
// bracket must have a sign change of f; it is refined (which keeps a sign
// change) and the evaluation repeated at higher precision a few times
// before giving up.
bool selection_holds_on(RootBracket& b, const SelectionPolys& sp) {
    for (int attempt = 0; attempt < 3; ++attempt) {
        if (attempt > 0) {
            if (b.exact) return false;  // exact rational roots are left to the exact path
            refine(b, std::max(64L, width_log2(b) + 64));
        }
        if (sgn(b.lo) <= 0 && sgn(b.hi) <= 0) return false;
        if (sgn(b.lo) <= 0) continue;
        // Relative width of the bracket in bits (a cluster's roots differ in
        // their selection signs only at that scale), at least 64 << attempt.
        const long rel = width_log2(b) + static_cast<long>(mpz_sizeinbase(b.hi.get_num_mpz_t(), 2)) -
                         static_cast<long>(mpz_sizeinbase(b.hi.get_den_mpz_t(), 2));
        const mpfr_prec_t prec = static_cast<mpfr_prec_t>(std::max(64L << attempt, std::min(rel + 64, 1L << 24)));
        Ival y(prec), t(prec);
        iv_set(y, b.lo, b.hi);
        iv_eval(t, sp.den, y);
        const USign usd = iv_sign(t);
        if (!certainly_nonzero(usd)) continue;
        const Sign sd = usd.get_certain();
        bool undecided = false, fails = false;
        for (const ZPoly* p : {&sp.xnum, &sp.u, &sp.w}) {
            iv_eval(t, *p, y);
            const USign s = iv_sign(t);
            if (!certainly_nonzero(s))
                undecided = true;
            else if (!s.is(sd))
                fails = true;
        }
        if (fails) return false;
        if (!undecided) return true;
    }
    return false;
}


}  // namespace

// Fast path: approximate the roots of f in double, and certify the one that
// passes the selection rule.  Proof that the bracket isolates y*: f changes
// sign on [lo, hi], so f has a root there; every root of f in [lo, hi] is a
// root of r with den != 0 at which the selection rule holds strictly (the
// interval signs), hence a reflection point (Theorem 2) with its (x, y);
// the reflection point is unique (Theorem 1) and determines (x, y) (S, L
// independent), so exactly one root of f lies in [lo, hi], and it is y*.
// Clusters of close roots (near-degenerate input) that double evaluation
// cannot separate are resolved by an exact shift to the cluster's centre
// (cluster_brackets).
bool fast_select(const ZPoly& f, const SelectionPolys& sp, RootBracket& out) {
    // Candidates (z, sigma) with y ~ z 2^sigma, from every root scale.
    std::vector<std::pair<double, long>> cands;
    std::vector<long> scales = root_scales(f);
    if (scales.empty()) scales.push_back(balancing_exponent(f));
    for (long sigma : scales) {
        ScaledPoly den(sp.den, sigma), xn(sp.xnum, sigma), u(sp.u, sigma), w(sp.w, sigma);
        std::vector<double> zs = approximate_real_roots(f, sigma);
        // Candidates that pass the rule in double first (an ordering only).
        auto ok = [&](double z) {
            double d = den(z);
            return z > 0 && xn(z) * d > 0 && u(z) * d > 0 && w(z) * d > 0;
        };
        std::stable_sort(zs.begin(), zs.end(), [&](double a, double b) { return ok(a) && !ok(b); });
        for (double z : zs)
            if (z > 0) cands.emplace_back(z, sigma);
    }
    std::vector<RootBracket> undecided;  // certified brackets the interval filter rejected
    for (const auto& c : cands) {
        RootBracket b;
        if (!certify_bracket(f, c.first, c.second, b)) continue;
        if (selection_holds_on(b, sp)) {
            out = std::move(b);
            return true;
        }
        undecided.push_back(std::move(b));
    }
    // The interval filter could not decide (a selection polynomial nearly
    // vanishes at the root): where the bracket provably holds one root of f,
    // apply the rule exactly; a root passing it is y* (Theorem 2, and the
    // reflection point is unique).
    for (RootBracket& b : undecided) {
        int sd = 0;
        if (one_root_in(f, b.lo, b.hi) && selection_exact(b, sp, sd)) {
            out = std::move(b);
            return true;
        }
    }
    for (const auto& c : cands) {
        for (RootBracket& b : cluster_brackets(f, c.first, c.second)) {
            if (b.exact) continue;
            if (selection_holds_on(b, sp)) {
                out = std::move(b);
                return true;
            }
        }
    }
    return false;
}

}  // namespace alhazen::core
