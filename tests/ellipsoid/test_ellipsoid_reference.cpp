// The ellipsoid solver against an independent reference that never forms the KKT system, and
// interval checks of its enclosures (docs/ellipsoid.md, "Tests").
//
// Reference: N minimises f(X) = |X - L| + |X - S| over the surface (docs/ellipsoid.md §1).
// Parametrise the surface by X(theta, phi) = (A_i cos phi cos theta, A_j cos phi sin theta,
// A_k sin phi) with the pole axis k chosen away from N (from a coarse 96 x 48 grid in double: a
// heuristic, it only decides which parametrisation is used), then
//  1. a PROVED bracket by branch and bound over the parameter rectangle (below, `bracket`):
//     the cells cover theta in theta0 + [-3218/1024, 3218/1024] (an interval of length > 2 pi)
//     and phi in [-1609/1024, 1609/1024] (contains [-pi/2, pi/2]), so every point of the surface,
//     and in particular the global minimiser N (unique, Theorem E1), is X of a point of some cell.
//     Lipschitz bound of F = f o X on a cell [t0 - h_t, t0 + h_t] x [p0 - h_p, p0 + h_p]:
//     f is 2-Lipschitz in space (|X - L| and |X - S| are 1-Lipschitz; at infinity
//     -d.X is 1-Lipschitz for the unit d), |dX/dtheta| = |cos phi| (A_i^2 sin^2 theta +
//     A_j^2 cos^2 theta)^(1/2) <= max(A_i, A_j) |cos phi| and |dX/dphi| = (sin^2 phi (A_i^2 cos^2
//     theta + A_j^2 sin^2 theta) + A_k^2 cos^2 phi)^(1/2) <= max_m A_m.  Along the path (t0, p0) ->
//     (t, p0) -> (t, p), |F(t, p) - F(t0, p0)| <= 2 max(A_i, A_j) |cos p0| |t - t0| +
//     2 max_m A_m |p - p0|, so on the cell F >= F(t0, p0) - L_t h_t - L_p h_p =: lb with
//     L_t = 2 max(A_i, A_j) max_cell |cos phi| (|cos| attains its maximum over an interval of
//     [-pi, pi] at an endpoint or at 0) and L_p = 2 max_m A_m.  F(t0, p0) is enclosed in this
//     suite's MPFR intervals (directed rounding, support/mpfr_interval.hpp; t0, p0 are dyadic and
//     exact), and lb and the best upper bound ub of min F (the least upper end of an enclosure
//     of F at a centre) are rounded outward.  Near the minimiser a second-order bound (Taylor
//     with a bound M of the second derivatives of F on the cell, `cell_lower_bound`) replaces
//     it, so that the surviving cells stay few.  A cell with lb > ub >= min F contains no
//     minimiser and is discarded; the others are halved across the side with the larger
//     L h until the survivors lie in a box of side <= 1/8 in both parameters.  The box is then
//     proved to contain (a parameter of) N; the certified N is checked to lie in X(box).
//  2. nested golden-section search in MPFR at 256 bits inside that box (outer over theta of the
//     inner minimum over phi) until both brackets are below 2^-118.  The bracket is proved; the
//     convergence of golden section to the minimiser inside it assumes unimodality there (not
//     proved).  The argmin of a smooth minimum is determined to about the square root of the
//     evaluation precision, ~2^-126 relative, so agreement to 2^-80 relative (far beyond double
//     precision) checks the certified enclosures.
// Interval checks (this suite's own MPFR intervals): with the enclosure box of N, q(N) - 1, the
// tangential part (u + v) x n of the reflection law and u.n - v.n contain 0, u.n > 0 (the light
// sees N), and every width is <= 2^-bits.
#define BOOST_TEST_MODULE ellipsoid_reference
#include <boost/test/unit_test.hpp>

#include <gmpxx.h>
#include <mpfr.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "alhazen/ellipsoid.hpp"
#include "support/exact_input.hpp"
#include "support/ellipsoid_enclosure.hpp"
#include "support/mpfr_interval.hpp"

using namespace alhazen;
using alhazen_test::Ival;
using alhazen_test::check_enclosure;
using alhazen_test::num;
using alhazen_test::qv;

namespace {

constexpr mpfr_prec_t P = 256;

struct RefProblem {
    std::array<mpq_class, 3> ax, s, l;  // semi-axes, S - C, L - C (or the unit direction d when inf)
    bool inf = false;                   // light at infinity: f(X) = -d.X + |X - S| (docs/ellipsoid.md §8)
    std::array<mpq_class, 3> dir;       // inf: the exact direction (any positive multiple), for the proved bracket
};

class M {  // a point MPFR number at precision P (round to nearest)
public:
    M() { mpfr_init2(v, P); mpfr_set_zero(v, 1); }
    M(const M& o) { mpfr_init2(v, P); mpfr_set(v, o.v, MPFR_RNDN); }
    M& operator=(const M& o) { mpfr_set(v, o.v, MPFR_RNDN); return *this; }
    ~M() { mpfr_clear(v); }
    mpfr_t v;
};

struct Param {
    int i, j, k;
    std::array<M, 3> A, s, l;
    bool inf = false;
};

// f at (theta, phi) given cos/sin of theta.
void f_at(const Param& p, const M& ct, const M& st, const M& phi, M& out) {
    M cp, sp, x[3], t, acc1, acc2;
    mpfr_sin_cos(sp.v, cp.v, phi.v, MPFR_RNDN);
    mpfr_mul(t.v, cp.v, ct.v, MPFR_RNDN);
    mpfr_mul(x[p.i].v, p.A[p.i].v, t.v, MPFR_RNDN);
    mpfr_mul(t.v, cp.v, st.v, MPFR_RNDN);
    mpfr_mul(x[p.j].v, p.A[p.j].v, t.v, MPFR_RNDN);
    mpfr_mul(x[p.k].v, p.A[p.k].v, sp.v, MPFR_RNDN);
    for (int c = 0; c < 3; ++c) {
        if (p.inf) {
            mpfr_mul(t.v, x[c].v, p.l[c].v, MPFR_RNDN);
            mpfr_sub(acc1.v, acc1.v, t.v, MPFR_RNDN);
        } else {
            mpfr_sub(t.v, x[c].v, p.l[c].v, MPFR_RNDN);
            mpfr_fma(acc1.v, t.v, t.v, acc1.v, MPFR_RNDN);
        }
        mpfr_sub(t.v, x[c].v, p.s[c].v, MPFR_RNDN);
        mpfr_fma(acc2.v, t.v, t.v, acc2.v, MPFR_RNDN);
    }
    if (!p.inf) mpfr_sqrt(acc1.v, acc1.v, MPFR_RNDN);
    mpfr_sqrt(acc2.v, acc2.v, MPFR_RNDN);
    mpfr_add(out.v, acc1.v, acc2.v, MPFR_RNDN);
}

double f_double(const RefProblem& r, int i, int j, int k, double th, double ph, std::array<double, 3>& x) {
    x[i] = r.ax[i].get_d() * std::cos(ph) * std::cos(th);
    x[j] = r.ax[j].get_d() * std::cos(ph) * std::sin(th);
    x[k] = r.ax[k].get_d() * std::sin(ph);
    double a = 0, b = 0;
    for (int c = 0; c < 3; ++c) {
        a += r.inf ? -x[c] * r.l[c].get_d() : (x[c] - r.l[c].get_d()) * (x[c] - r.l[c].get_d());
        b += (x[c] - r.s[c].get_d()) * (x[c] - r.s[c].get_d());
    }
    return (r.inf ? a : std::sqrt(a)) + std::sqrt(b);
}

// Golden-section minimisation of g over [lo, hi] to width < 2^-118; returns the argmin.
template <class G>
void golden(G&& g, M lo, M hi, M& arg, M& val) {
    M invphi, a, b, fa, fb, w, eps;
    mpfr_sqrt_ui(invphi.v, 5, MPFR_RNDN);
    mpfr_sub_ui(invphi.v, invphi.v, 1, MPFR_RNDN);
    mpfr_div_2ui(invphi.v, invphi.v, 1, MPFR_RNDN);  // (sqrt 5 - 1)/2
    auto interior = [&](M& pnt, bool left) {
        mpfr_sub(w.v, hi.v, lo.v, MPFR_RNDN);
        mpfr_mul(w.v, w.v, invphi.v, MPFR_RNDN);
        if (left)
            mpfr_sub(pnt.v, hi.v, w.v, MPFR_RNDN);
        else
            mpfr_add(pnt.v, lo.v, w.v, MPFR_RNDN);
    };
    interior(a, true);
    interior(b, false);
    g(a, fa);
    g(b, fb);
    for (int it = 0; it < 400; ++it) {
        mpfr_sub(w.v, hi.v, lo.v, MPFR_RNDN);
        if (mpfr_cmp_si_2exp(w.v, 1, -118) < 0) break;
        if (mpfr_cmp(fa.v, fb.v) < 0) {
            hi = b;
            b = a;
            fb = fa;
            interior(a, true);
            g(a, fa);
        } else {
            lo = a;
            a = b;
            fa = fb;
            interior(b, false);
            g(b, fb);
        }
    }
    arg = mpfr_cmp(fa.v, fb.v) < 0 ? a : b;
    val = mpfr_cmp(fa.v, fb.v) < 0 ? fa : fb;
}

// ---- 1. the proved bracket (branch and bound; the header's argument) ----

constexpr mpfr_prec_t PB = 128;  // precision of the interval evaluations of the bracket

struct Box {
    double t_lo, t_hi, p_lo, p_hi;  // theta - theta0 and phi ranges (dyadic)
    long cells = 0;                 // cells evaluated
    int survivors = 0;
    bool ok = false;
};

// An upper bound of max |cos phi| over [lo, hi] (within [-pi, pi]: |cos| is monotone on
// [-pi, -pi/2], [-pi/2, 0], [0, pi/2], [pi/2, pi], so the maximum is at an endpoint, or 1 at 0;
// rounding away from zero gives an upper bound of |cos|).
double cos_max(double lo, double hi) {
    if (lo <= 0 && hi >= 0) return 1;
    mpfr_t c;
    mpfr_init2(c, 64);
    double m = 0;
    for (double x : {lo, hi}) {
        mpfr_set_d(c, x, MPFR_RNDN);
        mpfr_cos(c, c, MPFR_RNDA);
        m = std::max(m, std::fabs(mpfr_get_d(c, MPFR_RNDA)));
    }
    mpfr_clear(c);
    return std::min(1.0, m);
}

// sin and cos of theta0 + t (or of p when theta0 = 0), enclosed; cached per value (the cells of
// a column share their theta, those of a row their phi).
struct TrigCache {
    std::unordered_map<double, std::pair<Ival, Ival>> m;
    const std::pair<Ival, Ival>& get(double theta0, double t) {
        auto it = m.find(t);
        if (it != m.end()) return it->second;
        mpfr_t th;
        mpfr_init2(th, PB);
        mpfr_set_d(th, theta0, MPFR_RNDN);
        mpfr_add_d(th, th, t, MPFR_RNDN);  // exact: theta0 = m 2^-6, t a double below 4 (< 2^3 in PB bits)
        Ival sn(PB), cs(PB);
        Ival::sin_cos(th, PB, sn, cs);
        mpfr_clear(th);
        return m.emplace(t, std::make_pair(sn, cs)).first->second;
    }
};

struct Bracketing {
    int i, j, k;
    double theta0;
    bool inf;
    std::array<Ival, 3> A, s, l;  // semi-axes, S - C, L - C (or the unit direction d, enclosed)
    Ival amax, lt_coef, lp;       // max_m A_m, 2 max(A_i, A_j), 2 max_m A_m
    TrigCache ct, cp;
};

// A rigorous lower bound of F over the cell (t, p) +- (ht, hp), and in `f_hi` an upper bound of
// F at its centre.  Two bounds, the larger is used:
//   first order:  F >= F(c) - L_t h_t - L_p h_p (the header's Lipschitz argument);
//   second order: F >= F(c) - |F_t(c)| h_t - |F_p(c)| h_p - (M/2)(h_t + h_p)^2, by Taylor's theorem
//     with the remainder at a point of the (convex) cell, where every second derivative of
//     F = f o X is bounded by M = max_m A_m^2 (1/d_L + 1/d_S) + 2 max_m A_m: F_ab = X_a^T (grad^2 f)
//     X_b + grad f . X_ab with |X_a|, |X_ab| <= max_m A_m (each is a vector of A_m times products of
//     sines and cosines, one per axis), |grad f| <= 2, |grad^2 f| <= 1/|X - L| + 1/|X - S| (grad^2
//     |X - P| = (I - w w^T)/|X - P|, w the unit vector; at infinity -d.X has no second derivative:
//     no 1/d_L term), and d_S, d_L lower bounds of |X - S|, |X - L| on the cell:
//     |X(x) - X(c)| <= max_m A_m (h_t + h_p) (the same path argument).  Used only when d_S, d_L > 0
//     (f is smooth on the cell then).
Ival cell_lower_bound(Bracketing& b, double t, double p, double ht, double hp, mpfr_t f_hi) {
    const auto& [st, ctt] = b.ct.get(b.theta0, t);
    const auto& [sp, cpp] = b.cp.get(0, p);
    const std::size_t i = static_cast<std::size_t>(b.i), j = static_cast<std::size_t>(b.j), k = static_cast<std::size_t>(b.k);
    std::array<Ival, 3> x{Ival(PB), Ival(PB), Ival(PB)}, xt{Ival(PB), Ival(PB), Ival(PB)}, xp{Ival(PB), Ival(PB), Ival(PB)};
    x[i] = b.A[i] * (cpp * ctt);
    x[j] = b.A[j] * (cpp * st);
    x[k] = b.A[k] * sp;
    xt[i] = -(b.A[i] * (cpp * st));  // dX/dtheta
    xt[j] = b.A[j] * (cpp * ctt);
    xp[i] = -(b.A[i] * (sp * ctt));  // dX/dphi
    xp[j] = -(b.A[j] * (sp * st));
    xp[k] = b.A[k] * cpp;
    Ival a(PB), ds2(PB);
    for (std::size_t c = 0; c < 3; ++c) {
        a = b.inf ? a - x[c] * b.l[c] : a + sqr(x[c] - b.l[c]);
        ds2 = ds2 + sqr(x[c] - b.s[c]);
    }
    const Ival dS = sqrt_nonneg(ds2), dL = b.inf ? Ival(PB) : sqrt_nonneg(a);
    const Ival f = (b.inf ? a : dL) + dS;
    mpfr_set(f_hi, f.hi(), MPFR_RNDU);
    const Ival iht = alhazen_test::iv(mpq_class(ht), PB), ihp = alhazen_test::iv(mpq_class(hp), PB);
    const Ival lt = b.lt_coef * alhazen_test::iv(mpq_class(cos_max(p - hp, p + hp)), PB);
    Ival lb = f - (lt * iht + b.lp * ihp);
    // Second order.
    const Ival reach = b.amax * (iht + ihp);  // |X(x) - X(c)| on the cell
    const Ival dS_lo = dS - reach, dL_lo = dL - reach;
    if (!dS_lo.certainly_positive() || (!b.inf && !dL_lo.certainly_positive())) return lb;
    auto low = [](const Ival& v) {  // the point interval at v's lower end (a lower bound)
        return Ival::from_endpoints(v.lo(), v.lo(), v.prec());
    };
    Ival ft(PB), fp(PB);
    for (std::size_t c = 0; c < 3; ++c) {
        Ival g = (x[c] - b.s[c]) / dS;  // grad f = (X - S)/|X - S| + (X - L)/|X - L| (or - d)
        g = b.inf ? g - b.l[c] : g + (x[c] - b.l[c]) / dL;
        ft = ft + g * xt[c];
        fp = fp + g * xp[c];
    }
    Ival inv(PB);
    inv = alhazen_test::iv(mpq_class(1), PB) / low(dS_lo);
    if (!b.inf) inv = inv + alhazen_test::iv(mpq_class(1), PB) / low(dL_lo);
    const Ival M = sqr(b.amax) * inv + b.amax * alhazen_test::iv(mpq_class(2), PB);
    const Ival lb2 = f - (abs(ft) * iht + abs(fp) * ihp + M * sqr(iht + ihp) / alhazen_test::iv(mpq_class(2), PB));
    if (mpfr_greater_p(lb2.lo(), lb.lo())) lb = lb2;
    return lb;
}

Box bracket(const RefProblem& r, int k, double theta0) {
    Bracketing b;
    b.k = k;
    b.i = (k + 1) % 3;
    b.j = (k + 2) % 3;
    b.theta0 = theta0;
    b.inf = r.inf;
    mpq_class amax(0);
    const mpq_class aij = std::max(r.ax[static_cast<std::size_t>(b.i)], r.ax[static_cast<std::size_t>(b.j)]);
    for (std::size_t c = 0; c < 3; ++c) {
        b.A[c] = alhazen_test::iv(r.ax[c], PB);
        b.s[c] = alhazen_test::iv(r.s[c], PB);
        if (r.ax[c] > amax) amax = r.ax[c];
    }
    if (r.inf) {  // the unit direction, enclosed: d / |d|
        Ival n2(PB);
        for (std::size_t c = 0; c < 3; ++c) n2 = n2 + sqr(alhazen_test::iv(r.dir[c], PB));
        const Ival n = sqrt_nonneg(n2);
        for (std::size_t c = 0; c < 3; ++c) b.l[c] = alhazen_test::iv(r.dir[c], PB) / n;
    } else {
        for (std::size_t c = 0; c < 3; ++c) b.l[c] = alhazen_test::iv(r.l[c], PB);
    }
    b.amax = alhazen_test::iv(amax, PB);
    b.lt_coef = alhazen_test::iv(2 * aij, PB);
    b.lp = alhazen_test::iv(2 * amax, PB);
    struct Cell {
        double t, p, ht, hp;
    };
    std::vector<Cell> cells, next;
    const double T = 3218.0 / 1024, Ph = 1609.0 / 1024;  // > pi, > pi/2
    const int nt = 32, np = 16;
    for (int a = 0; a < nt; ++a)
        for (int q = 0; q < np; ++q)
            cells.push_back({-T + T / nt * (2 * a + 1), -Ph + Ph / np * (2 * q + 1), T / nt, Ph / np});
    Box box;
    mpfr_t ub, fh;
    mpfr_inits2(PB, ub, fh, static_cast<mpfr_ptr>(nullptr));
    mpfr_set_inf(ub, 1);
    std::vector<Ival> lbs;
    for (int round = 0; round < 80 && !cells.empty(); ++round) {
        lbs.clear();
        for (const Cell& c : cells) {
            lbs.push_back(cell_lower_bound(b, c.t, c.p, c.ht, c.hp, fh));
            if (mpfr_less_p(fh, ub)) mpfr_set(ub, fh, MPFR_RNDU);
            ++box.cells;
        }
        next.clear();
        box.t_lo = box.p_lo = INFINITY;
        box.t_hi = box.p_hi = -INFINITY;
        for (std::size_t m = 0; m < cells.size(); ++m) {
            if (mpfr_greater_p(lbs[m].lo(), ub)) continue;  // lb > ub >= min F: no minimiser in the cell
            const Cell& c = cells[m];
            next.push_back(c);
            box.t_lo = std::min(box.t_lo, c.t - c.ht);
            box.t_hi = std::max(box.t_hi, c.t + c.ht);
            box.p_lo = std::min(box.p_lo, c.p - c.hp);
            box.p_hi = std::max(box.p_hi, c.p + c.hp);
        }
        box.survivors = static_cast<int>(next.size());
        if (box.t_hi - box.t_lo <= 0.125 && box.p_hi - box.p_lo <= 0.125) {
            box.ok = true;
            break;
        }
        if (next.size() > 20000) break;  // not converging: reported as a failure
        cells.clear();
        bool exact = true;
        for (const Cell& c : next) {
            // The children tile the parent exactly while the centres (|.| < 4, multiples of the
            // half-width) have at most 53 significant bits: half-widths >= 2^-48.
            if (c.ht < std::ldexp(1.0, -48) || c.hp < std::ldexp(1.0, -48)) exact = false;
            // Halve the longer side in units of the parameters' reach (|X_theta| ~ A |cos phi|).
            const double wt = cos_max(c.p - c.hp, c.p + c.hp) * c.ht;
            if (wt >= c.hp) {
                cells.push_back({c.t - c.ht / 2, c.p, c.ht / 2, c.hp});
                cells.push_back({c.t + c.ht / 2, c.p, c.ht / 2, c.hp});
            } else {
                cells.push_back({c.t, c.p - c.hp / 2, c.ht, c.hp / 2});
                cells.push_back({c.t, c.p + c.hp / 2, c.ht, c.hp / 2});
            }
        }
        if (!exact) break;  // reported as a failure (box.ok false)
    }
    mpfr_clears(ub, fh, static_cast<mpfr_ptr>(nullptr));
    return box;
}

// ---- 2. the reference minimiser in the proved bracket ----

struct Reference {
    std::array<M, 3> x;  // the minimiser found, relative to the centre
    Box box;             // the proved bracket (theta - theta0, phi)
    int i = 0, j = 1, k = 2;
    double theta0 = 0;
    bool in_box = false;  // the golden-section argmin lies in the box
};

// True when the point x (relative to the centre, double precision) has a parameter (theta, phi)
// in the box, up to `slack` (the double conversion's error).
bool param_in_box(const Reference& ref, const RefProblem& r, const std::array<double, 3>& x, double slack) {
    const double xi = x[static_cast<std::size_t>(ref.i)] / r.ax[static_cast<std::size_t>(ref.i)].get_d(),
                 xj = x[static_cast<std::size_t>(ref.j)] / r.ax[static_cast<std::size_t>(ref.j)].get_d(),
                 xk = x[static_cast<std::size_t>(ref.k)] / r.ax[static_cast<std::size_t>(ref.k)].get_d();
    const double ph = std::atan2(xk, std::hypot(xi, xj));
    double t = std::atan2(xj, xi) - ref.theta0;
    while (t > M_PI) t -= 2 * M_PI;
    while (t < -M_PI) t += 2 * M_PI;
    for (double tt : {t, t - 2 * M_PI, t + 2 * M_PI})
        if (tt >= ref.box.t_lo - slack && tt <= ref.box.t_hi + slack && ph >= ref.box.p_lo - slack &&
            ph <= ref.box.p_hi + slack)
            return true;
    return false;
}

// The reference minimiser, relative to the centre.
Reference reference(const RefProblem& r) {
    // Coarse grid: pole axis z first, then the axis where |X_k|/A_k is smallest at the best point.
    int k = 2;
    double bt = 0, bp = 0;
    for (int pass = 0; pass < 2; ++pass) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        double best = INFINITY;
        std::array<double, 3> x{};
        for (int a = 0; a < 96; ++a)
            for (int b = 1; b < 48; ++b) {
                const double th = -M_PI + 2 * M_PI * a / 96, ph = -M_PI / 2 + M_PI * b / 48;
                const double v = f_double(r, i, j, k, th, ph, x);
                if (v < best) {
                    best = v;
                    bt = th;
                    bp = ph;
                }
            }
        if (pass == 1) break;
        f_double(r, i, j, k, bt, bp, x);
        int kk = 0;
        double m = INFINITY;
        for (int c = 0; c < 3; ++c)
            if (std::fabs(x[c] / r.ax[c].get_d()) < m) {
                m = std::fabs(x[c] / r.ax[c].get_d());
                kk = c;
            }
        k = kk;
    }
    Reference ref;
    ref.k = k;
    ref.i = (k + 1) % 3;
    ref.j = (k + 2) % 3;
    ref.theta0 = std::round(bt * 64) / 64;  // dyadic: the cells' theta stay exact
    ref.box = bracket(r, k, ref.theta0);
    if (!ref.box.ok) return ref;
    Param p;
    p.inf = r.inf;
    p.k = k;
    p.i = (k + 1) % 3;
    p.j = (k + 2) % 3;
    for (int c = 0; c < 3; ++c) {
        mpfr_set_q(p.A[c].v, r.ax[c].get_mpq_t(), MPFR_RNDN);
        mpfr_set_q(p.s[c].v, r.s[c].get_mpq_t(), MPFR_RNDN);
        mpfr_set_q(p.l[c].v, r.l[c].get_mpq_t(), MPFR_RNDN);
    }
    (void)bp;
    M tlo, thi, plo, phi_hi;  // the proved box (exact: dyadic)
    mpfr_set_d(tlo.v, ref.theta0, MPFR_RNDN);
    mpfr_add_d(tlo.v, tlo.v, ref.box.t_lo, MPFR_RNDN);
    mpfr_set_d(thi.v, ref.theta0, MPFR_RNDN);
    mpfr_add_d(thi.v, thi.v, ref.box.t_hi, MPFR_RNDN);
    mpfr_set_d(plo.v, ref.box.p_lo, MPFR_RNDN);
    mpfr_set_d(phi_hi.v, ref.box.p_hi, MPFR_RNDN);
    M best_phi;
    auto outer = [&](const M& th, M& val) {
        M ct, st, arg;
        mpfr_sin_cos(st.v, ct.v, th.v, MPFR_RNDN);
        golden([&](const M& ph, M& v) { f_at(p, ct, st, ph, v); }, plo, phi_hi, arg, val);
        best_phi = arg;
    };
    M th, val;
    golden(outer, tlo, thi, th, val);
    M dummy;
    outer(th, dummy);  // best_phi for the final theta
    M ct, st, cp, sp, t;
    mpfr_sin_cos(st.v, ct.v, th.v, MPFR_RNDN);
    mpfr_sin_cos(sp.v, cp.v, best_phi.v, MPFR_RNDN);
    std::array<M, 3> x;
    mpfr_mul(t.v, cp.v, ct.v, MPFR_RNDN);
    mpfr_mul(x[p.i].v, p.A[p.i].v, t.v, MPFR_RNDN);
    mpfr_mul(t.v, cp.v, st.v, MPFR_RNDN);
    mpfr_mul(x[p.j].v, p.A[p.j].v, t.v, MPFR_RNDN);
    mpfr_mul(x[p.k].v, p.A[p.k].v, sp.v, MPFR_RNDN);
    ref.x = x;
    // The golden-section argmin inside the proved box (not at an edge it was pushed against).
    M t0;
    mpfr_set_d(t0.v, ref.theta0, MPFR_RNDN);
    mpfr_sub(t0.v, th.v, t0.v, MPFR_RNDN);
    const double tt = mpfr_get_d(t0.v, MPFR_RNDN), pp = mpfr_get_d(best_phi.v, MPFR_RNDN);
    ref.in_box = tt > ref.box.t_lo && tt < ref.box.t_hi && pp > ref.box.p_lo && pp < ref.box.p_hi;
    return ref;
}

// Checks the proved bracket and the golden-section result against the certified result r.
void check_bracket(const Reference& ref, const RefProblem& rp, const EllipsoidQuery& q, const Result& r) {
    BOOST_TEST(ref.box.ok, "branch and bound did not reach a box of side 1/8 (" << ref.box.survivors
                                                                                 << " cells, box " << ref.box.t_lo << ".."
                                                                                 << ref.box.t_hi << " x " << ref.box.p_lo
                                                                                 << ".." << ref.box.p_hi << ")");
    if (!ref.box.ok) return;
    std::printf("  bracket: %ld cells evaluated, %d in the final box %.4g x %.4g rad\n", ref.box.cells,
                ref.box.survivors, ref.box.t_hi - ref.box.t_lo, ref.box.p_hi - ref.box.p_lo);
    BOOST_TEST(ref.in_box, "golden-section argmin outside the proved box");
    std::array<double, 3> n{};
    for (std::size_t i = 0; i < 3; ++i) n[i] = r.n[i] - alhazen_test::to_q(q.center[i]).get_d();
    // The certified N (rounded; the conversion to parameters in double: slack 2^-30 rad).
    BOOST_TEST(param_in_box(ref, rp, n, std::ldexp(1.0, -30)), "the certified N is outside the proved bracket");
}

EllipsoidQuery make(const std::array<std::string, 12>& f) {
    EllipsoidQuery q;
    for (int i = 0; i < 3; ++i) {
        q.s[i] = num(f[i]);
        q.l[i] = num(f[3 + i]);
        q.center[i] = num(f[6 + i]);
        q.axes[i] = num(f[9 + i]);
    }
    return q;
}

}  // namespace

BOOST_AUTO_TEST_CASE(reference_and_enclosures) {
    // GNSS geometry on WGS84 (the datum's exact b), and triaxial bodies off the origin.
    Point w;
    BOOST_REQUIRE(ellipsoid_datum("wgs84", w));
    const std::string b = w[2].exact_text();
    const std::vector<std::array<std::string, 12>> cases = {
        // LEO receiver ~500 km above (40N, 10E); GPS transmitter ~20200 km up at (55N, 20W).
        {"5.18881e6", "9.14927e5", "4.42109e6", "1.43214e7", "-5.21256e6", "2.17657e7", "0", "0", "0", "6378137", "6378137", b},
        // aircraft ~13 km up and a receiver ~1.2 km up, same place and transmitter.
        {"4.81462e6", "8.48948e5", "4.10227e6", "1.43214e7", "-5.21256e6", "2.17657e7", "0", "0", "0", "6378137", "6378137", b},
        {"4.80595e6", "8.47418e5", "4.09488e6", "1.43214e7", "-5.21256e6", "2.17657e7", "0", "0", "0", "6378137", "6378137", b},
        // southern hemisphere (30S, 100E), ~20 km up; transmitter at (10S, 120E).
        {"-9.60953e5", "5.44983e6", "-3.195e6", "-1.30837e7", "2.26616e7", "-4.61401e6", "0", "0", "0", "6378137", "6378137", b},
        // triaxial, off-centre.
        {"4", "1", "2", "-1", "5", "3", "1/2", "-1/4", "1/8", "3", "2", "1"},
        {"0.3", "-4", "7", "2.5", "1", "-6", "0", "0", "0", "1", "2", "5"},
        // near grazing (the hand case of test_ellipsoid.cpp with S lifted by 1/100), and far away.
        {"19/5", "0.61", "0.01", "-1/5", "13/5", "0", "0", "0", "0", "3", "2", "1"},
        {"1e4", "2e4", "-3e3", "-5e3", "7e3", "9e3", "0", "0", "0", "3", "2", "1"},
    };
    int agreed = 0;
    long cells = 0;
    for (std::size_t c = 0; c < cases.size(); ++c) {
        BOOST_TEST_CONTEXT("case " << c) {
            const EllipsoidQuery q = make(cases[c]);
            SolveOptions o;
            o.bits = 100;
            const Result r = solve_ellipsoid(q, Path::certified, o);
            BOOST_REQUIRE(int(r.classification.status) == int(Status::reflects));
            check_enclosure(q, r, o.bits);
            RefProblem rp;
            mpq_class scale(0);
            for (int i = 0; i < 3; ++i) {
                const mpq_class ctr = alhazen_test::to_q(q.center[i]);
                rp.ax[i] = alhazen_test::to_q(q.axes[i]);
                rp.s[i] = alhazen_test::to_q(q.s[i]) - ctr;
                rp.l[i] = alhazen_test::to_q(q.l[i]) - ctr;
                if (rp.ax[i] > scale) scale = rp.ax[i];
            }
            const Reference ref = reference(rp);
            check_bracket(ref, rp, q, r);
            BOOST_REQUIRE(ref.box.ok);
            const std::array<M, 3>& x = ref.x;
            cells += ref.box.cells;
            bool ok = true;
            for (int i = 0; i < 3; ++i) {
                // |ref - enclosure| <= 2^-80 scale.
                M lo, hi, d, tol;
                const mpq_class ctr = alhazen_test::to_q(q.center[i]);
                const mpq_class elo = qv(r.enclosure[i].lo) - ctr, ehi = qv(r.enclosure[i].hi) - ctr;
                mpfr_set_q(lo.v, elo.get_mpq_t(), MPFR_RNDN);
                mpfr_set_q(hi.v, ehi.get_mpq_t(), MPFR_RNDN);
                mpfr_set_q(tol.v, scale.get_mpq_t(), MPFR_RNDN);
                mpfr_div_2ui(tol.v, tol.v, 80, MPFR_RNDN);
                mpfr_sub(d.v, lo.v, x[i].v, MPFR_RNDN);
                const bool below = mpfr_cmp(d.v, tol.v) > 0;
                mpfr_sub(d.v, x[i].v, hi.v, MPFR_RNDN);
                const bool above = mpfr_cmp(d.v, tol.v) > 0;
                BOOST_TEST(!(below || above), "N_" << i << " disagrees with the reference");
                ok = ok && !below && !above;
                // The fast path agrees to about double precision.
            }
            // The fast path: about double precision on the GNSS and generic cases; near grazing
            // (case 6) the problem is ill-conditioned and only 1e-9 relative is asserted.
            const FastResult f = solve_ellipsoid_fast(q);
            const double ftol = (c == 6 ? 1e-9 : 4e-15) * scale.get_d();
            for (int i = 0; i < 3; ++i) BOOST_TEST(std::fabs(f.n[i] - r.n[i]) <= ftol, "fast N_" << i);
            agreed += ok;
        }
    }
    std::printf("reference (proved bracket by branch and bound, %ld cells; nested golden section, 256 bits): "
                "%d of %zu cases agree to 2^-80 relative\n",
                cells, agreed, cases.size());
}

BOOST_AUTO_TEST_CASE(widths_up_to_10000_bits) {
    const EllipsoidQuery q = make({"4", "1", "2", "-1", "5", "3", "1/2", "-1/4", "1/8", "3", "2", "1"});
    SolveOptions o;
    Result prev;
    for (int bits : {1, 53, 300, 10000}) {
        o.bits = bits;
        const Result r = solve_ellipsoid(q, Path::certified, o);
        check_enclosure(q, r, bits);
        if (bits > 1)
            for (int i = 0; i < 3; ++i) BOOST_TEST(r.n[i] == prev.n[i]);  // the rounded N does not depend on bits
        prev = r;
    }
}

// A light at infinity (docs/ellipsoid.md §8): the certified N against the reference minimising
// -d.X + |X - S|, and against the closed form on the unit sphere: S = (2, 0, 0), light from +y:
// N = (c, sqrt(1 - c^2), 0) with c = (1 + sqrt 33)/8 (the reflection law reduces to
// cos t = 2 cos 2t, i.e. 4c^2 - c - 2 = 0).
BOOST_AUTO_TEST_CASE(light_at_infinity) {
    {
        EllipsoidQuery q = make({"2", "0", "0", "0", "1", "0", "0", "0", "0", "1", "1", "1"});
        q.l_is_direction = true;
        const Result r = solve_ellipsoid(q);
        BOOST_REQUIRE(int(r.classification.status) == int(Status::reflects));
        mpfr_t c, s;
        mpfr_inits2(200, c, s, static_cast<mpfr_ptr>(nullptr));
        mpfr_sqrt_ui(c, 33, MPFR_RNDN);
        mpfr_add_ui(c, c, 1, MPFR_RNDN);
        mpfr_div_ui(c, c, 8, MPFR_RNDN);
        mpfr_sqr(s, c, MPFR_RNDN);
        mpfr_ui_sub(s, 1, s, MPFR_RNDN);
        mpfr_sqrt(s, s, MPFR_RNDN);
        BOOST_TEST(r.n[0] == mpfr_get_d(c, MPFR_RNDN));
        BOOST_TEST(r.n[1] == mpfr_get_d(s, MPFR_RNDN));
        BOOST_TEST(r.n[2] == 0.0);
        mpfr_clears(c, s, static_cast<mpfr_ptr>(nullptr));
        // The limit: a light at 10^12 along +y moves N by about 10^-12.
        const Result far = solve_ellipsoid(make({"2", "0", "0", "0", "1e12", "0", "0", "0", "0", "1", "1", "1"}));
        BOOST_TEST(std::fabs(far.n[0] - r.n[0]) < 1e-10);
    }
    // WGS84 glint: a receiver ~500 km up, the sun from (1, 0.3, 0.8); and a triaxial body.
    Point w;
    BOOST_REQUIRE(ellipsoid_datum("wgs84", w));
    const std::vector<std::array<std::string, 12>> cases = {
        {"5.18881e6", "9.14927e5", "4.42109e6", "1", "0.3", "0.8", "0", "0", "0", "6378137", "6378137", w[2].exact_text()},
        {"4", "1", "2", "-1", "2", "0.5", "1/2", "-1/4", "1/8", "3", "2", "1"},
    };
    for (std::size_t c = 0; c < cases.size(); ++c) {
        BOOST_TEST_CONTEXT("infinity case " << c) {
            EllipsoidQuery q = make(cases[c]);
            q.l_is_direction = true;
            SolveOptions o;
            o.bits = 100;
            const Result r = solve_ellipsoid(q, Path::certified, o);
            BOOST_REQUIRE(int(r.classification.status) == int(Status::reflects));
            RefProblem rp;
            rp.inf = true;
            mpq_class scale(0), dn(0);
            for (int i = 0; i < 3; ++i) {
                const mpq_class ctr = alhazen_test::to_q(q.center[i]);
                rp.ax[i] = alhazen_test::to_q(q.axes[i]);
                rp.s[i] = alhazen_test::to_q(q.s[i]) - ctr;
                if (rp.ax[i] > scale) scale = rp.ax[i];
            }
            double d2 = 0;
            for (int i = 0; i < 3; ++i) d2 += alhazen_test::to_q(q.l[i]).get_d() * alhazen_test::to_q(q.l[i]).get_d();
            // The unit direction to 256 bits (the reference only needs it to its own precision).
            for (int i = 0; i < 3; ++i) {
                mpfr_t t;
                mpfr_init2(t, 256);
                mpfr_set_q(t, alhazen_test::to_q(q.l[i]).get_mpq_t(), MPFR_RNDN);
                mpfr_t n2;
                mpfr_init2(n2, 256);
                mpfr_set_zero(n2, 1);
                for (int k = 0; k < 3; ++k) {
                    mpfr_t lk;
                    mpfr_init2(lk, 256);
                    mpfr_set_q(lk, alhazen_test::to_q(q.l[k]).get_mpq_t(), MPFR_RNDN);
                    mpfr_fma(n2, lk, lk, n2, MPFR_RNDN);
                    mpfr_clear(lk);
                }
                mpfr_sqrt(n2, n2, MPFR_RNDN);
                mpfr_div(t, t, n2, MPFR_RNDN);
                mpfr_get_q(rp.l[static_cast<std::size_t>(i)].get_mpq_t(), t);
                mpfr_clear(t);
                mpfr_clear(n2);
            }
            (void)d2;
            for (std::size_t i = 0; i < 3; ++i) rp.dir[i] = alhazen_test::to_q(q.l[i]);
            const Reference ref = reference(rp);
            check_bracket(ref, rp, q, r);
            BOOST_REQUIRE(ref.box.ok);
            const std::array<M, 3>& x = ref.x;
            for (int i = 0; i < 3; ++i) {
                M lo, hi, d, tol;
                const mpq_class ctr = alhazen_test::to_q(q.center[i]);
                const mpq_class elo = qv(r.enclosure[i].lo) - ctr, ehi = qv(r.enclosure[i].hi) - ctr;
                mpfr_set_q(lo.v, elo.get_mpq_t(), MPFR_RNDN);
                mpfr_set_q(hi.v, ehi.get_mpq_t(), MPFR_RNDN);
                mpfr_set_q(tol.v, scale.get_mpq_t(), MPFR_RNDN);
                mpfr_div_2ui(tol.v, tol.v, 80, MPFR_RNDN);
                mpfr_sub(d.v, lo.v, x[i].v, MPFR_RNDN);
                const bool below = mpfr_cmp(d.v, tol.v) > 0;
                mpfr_sub(d.v, x[i].v, hi.v, MPFR_RNDN);
                const bool above = mpfr_cmp(d.v, tol.v) > 0;
                BOOST_TEST(!(below || above), "N_" << i << " disagrees with the reference");
            }
        }
    }
    // Classification at infinity: shadowed behind the body, grazing exactly (N = (0, 1, 0)), no
    // light for the zero direction.
    {
        EllipsoidQuery q = make({"2", "0", "0", "-1", "0", "0", "0", "0", "0", "1", "1", "1"});
        q.l_is_direction = true;
        BOOST_TEST(int(classify_ellipsoid(q).status) == int(Status::shadowed));
        q = make({"2", "1", "0", "-1", "0", "0", "0", "0", "0", "1", "1", "1"});
        q.l_is_direction = true;
        const Result g = solve_ellipsoid(q);
        BOOST_TEST(g.classification.flags.has(Flag::grazing));
        BOOST_TEST(g.n_exact);
        BOOST_TEST(g.n[1] == 1.0);
        q.l = {Number(0.0), Number(0.0), Number(0.0)};
        BOOST_TEST(classify_ellipsoid(q).flags.has(Flag::light_not_outside));
    }
}
