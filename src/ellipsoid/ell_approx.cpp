// alhazen ellipsoid — the approximate KKT point in double (see ell_approx.hpp;
// docs/ellipsoid.md §4 derives the system and its Jacobian).
#include "ellipsoid/ell_approx.hpp"

#include <cmath>

namespace alhazen::ellipsoid {

namespace {

double dot(const V3d& a, const V3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double qf(const V3d& d, const V3d& x) { return d[0] * x[0] * x[0] + d[1] * x[1] * x[1] + d[2] * x[2] * x[2]; }

// g(delta) = q(P + delta) - 1 = (q(P) - 1) + 2 <P, delta> + q(delta), accurate for small delta.
double gfun(const LocalFrame& f, const V3d& dl) {
    double pd = 0;
    for (int i = 0; i < 3; ++i) pd += f.d[i] * f.P[i] * dl[i];
    return f.qP1 + (2.0 * pd + qf(f.d, dl));
}

// Projects X = P + delta radially onto the surface: X' = X / sqrt(1 + g), so
// delta' = delta + (k - 1) X with k - 1 = -g / (sqrt(1 + g) (1 + sqrt(1 + g))).
bool project(const LocalFrame& f, V3d& dl) {
    const double g = gfun(f, dl);
    if (!(g > -1.0) || !std::isfinite(g)) return false;
    const double r = std::sqrt(1.0 + g), km1 = -g / (r * (1.0 + r));
    for (int i = 0; i < 3; ++i) dl[i] += km1 * (f.P[i] + dl[i]);
    return true;
}

struct Eval {
    V3d u, v, n, r;  // unit vectors, normal D X, tangential residual u + v - mu n
    double rl = 0, rs = 0, irl = 0, irs = 0, mu = 0, res = 0;  // irl = 1/rl (0 at infinity), irs = 1/rs
};

bool evaluate(const LocalFrame& f, const V3d& dl, Eval& e) {
    V3d wl, ws;
    for (int i = 0; i < 3; ++i) {
        wl[i] = f.lp[i] - dl[i];
        ws[i] = f.sp[i] - dl[i];
        e.n[i] = f.d[i] * (f.P[i] + dl[i]);
    }
    e.rl = f.inf ? INFINITY : std::sqrt(dot(wl, wl));
    e.rs = std::sqrt(dot(ws, ws));
    if (!(e.rl > 0) || !(e.rs > 0) || (!f.inf && !std::isfinite(e.rl)) || !std::isfinite(e.rs)) return false;
    V3d w;
    e.irl = 1.0 / e.rl;  // (0 at infinity: u = dir)
    e.irs = 1.0 / e.rs;
    for (int i = 0; i < 3; ++i) {
        e.u[i] = f.inf ? f.dir[i] : wl[i] * e.irl;
        e.v[i] = ws[i] * e.irs;
        w[i] = e.u[i] + e.v[i];
    }
    const double nn = dot(e.n, e.n);
    e.mu = dot(w, e.n) / nn;
    for (int i = 0; i < 3; ++i) e.r[i] = w[i] - e.mu * e.n[i];
    e.res = std::sqrt(dot(e.r, e.r));
    return std::isfinite(e.res);
}

// The Jacobian of F at (X, mu) = (P + dl, e.mu) and the right-hand side -F of Newton's step:
// dF/dX = -(I - u u^T)/rl - (I - v v^T)/rs - mu D (symmetric), dF/dmu = -n; last row (n^T, 0).
void kkt_system(const LocalFrame& f, const V3d& dl, const Eval& e, double J[4][4], double rhs[4]) {
    const double irl = e.irl, irs = e.irs;
    for (int i = 0; i < 3; ++i) {
        J[i][i] = -(1.0 - e.u[i] * e.u[i]) * irl - (1.0 - e.v[i] * e.v[i]) * irs - e.mu * f.d[i];
        for (int j = i + 1; j < 3; ++j) J[i][j] = J[j][i] = e.u[i] * e.u[j] * irl + e.v[i] * e.v[j] * irs;
        J[i][3] = -e.n[i];
        J[3][i] = e.n[i];
        rhs[i] = -e.r[i];
    }
    J[3][3] = 0.0;
    rhs[3] = -gfun(f, dl) / 2.0;
}

double vmax(const V3d& a) { return max_abs3(a.data()); }

bool newton(const LocalFrame& f, V3d& dl, double& mu, bool& quadratic) {
    if (!project(f, dl)) return false;
    Eval e;
    if (!evaluate(f, dl, e)) return false;
    // Convergence is judged on the size of the corrections relative to |X|.
    double last_dx = INFINITY, last_taken = INFINITY, prev_dx = INFINITY;
    bool quad_seen = false;
    V3d X;
    for (int iter = 0; iter < 60; ++iter) {
        double J[4][4], rhs[4], z[4];
        kkt_system(f, dl, e, J, rhs);
        if (!solve_linear4(J, rhs, z)) return false;
        for (int i = 0; i < 3; ++i) X[i] = f.P[i] + dl[i];
        const double xs = vmax(X);
        prev_dx = last_dx;
        last_dx = max_abs3(z) / xs;
        if (last_dx <= 0x1p-36 && (last_dx == 0 || last_dx <= 0x1p20 * prev_dx * prev_dx)) quad_seen = true;
        double step = 1.0;
        bool accepted = false;
        V3d dn;
        Eval en;
        for (int h = 0; h < 30; ++h, step *= 0.5) {
            for (int i = 0; i < 3; ++i) dn[i] = dl[i] + step * z[i];
            if (!project(f, dn) || !evaluate(f, dn, en)) continue;
            if (en.res < e.res || en.res == 0.0 || (h == 0 && en.res <= e.res * (1 + 1e-3))) {
                accepted = true;
                break;
            }
        }
        if (!accepted) {
            // No decrease: at the floating-point floor (or stuck).  Near convergence the
            // computed correction is still the best estimate: take it.
            if (last_dx <= 0x1p-26) {
                for (int i = 0; i < 3; ++i) dn[i] = dl[i] + z[i];
                if (project(f, dn) && evaluate(f, dn, en)) {
                    dl = dn;
                    e = en;
                }
            }
            break;
        }
        V3d ch;
        for (int i = 0; i < 3; ++i) ch[i] = dn[i] - dl[i];
        last_taken = vmax(ch) / xs;
        dl = dn;
        e = en;
        if (last_taken <= 0x1p-52) break;
    }
    mu = e.mu;
    // Evidence of quadratic convergence (for the fast path, which returns this value): some
    // correction <= 2^-36 was at most 2^20 times the square of the one before, and the last
    // one is <= 2^-36 (linear convergence, e.g. near grazing, fails this even with tiny steps).
    quadratic = mu > 0 && quad_seen && last_dx <= 0x1p-36;
    // Converged to a KKT point with mu > 0: the last Newton correction taken, or the last one
    // computed (at the floating-point floor no step decreases the residual), was small.  The
    // residual is no measure: near grazing the system is ill-conditioned.
    return mu > 0 && (last_dx <= 0x1p-30 || last_taken <= 0x1p-30);
}

}  // namespace

bool newton_quick(const LocalFrame& f, V3d& dl, double& mu, double J[4][4]) noexcept {
    if (!project(f, dl)) return false;
    Eval e;
    if (!evaluate(f, dl, e)) return false;
    bool converged = false;
    for (int iter = 0; iter < 12; ++iter) {
        double rhs[4], z[4];
        kkt_system(f, dl, e, J, rhs);
        if (converged) {  // J is the Jacobian at the final iterate
            mu = e.mu;
            return mu > 0 && std::isfinite(mu);
        }
        if (!solve_kkt(J, rhs, z)) return false;
        V3d X;
        for (int i = 0; i < 3; ++i) X[i] = f.P[i] + dl[i];
        // A correction <= 2^-30 relative: quadratic convergence puts the next iterate near the
        // double floor; the step is taken and the loop ends after J is formed there (the
        // double-double steps that follow remove what is left; 2^-20 measured too coarse:
        // the double-double steps then stall on ill-conditioned GNSS geometry).
        converged = max_abs3(z) <= 0x1p-30 * vmax(X);
        for (int i = 0; i < 3; ++i) dl[i] += z[i];
        if (!project(f, dl) || !evaluate(f, dl, e)) return false;
    }
    return false;
}

void start_point(const LocalFrame& f, V3d& dl) noexcept {
    V3d sp, lp;
    for (int i = 0; i < 3; ++i) {
        const double r = std::sqrt(f.d[i]);
        sp[i] = (f.P[i] + f.sp[i]) * r;
        lp[i] = (f.P[i] + f.lp[i]) * r;
    }
    dl = {0.0, 0.0, 0.0};
    const double ns = std::sqrt(dot(sp, sp)), nl = std::sqrt(dot(lp, lp));
    if (!(ns > 0 && nl > 0 && std::isfinite(ns) && std::isfinite(nl))) return;
    double hs = std::fmax(ns - 1.0, 0.0), hl = std::fmax(nl - 1.0, 0.0);
    if (f.inf) hs = 0.0, hl = 1.0;
    V3d w;
    for (int i = 0; i < 3; ++i) w[i] = hl * sp[i] / ns + hs * lp[i] / nl;
    if (!(dot(w, w) > 0)) w = sp;
    const double wn = std::sqrt(qf(f.d, {w[0] / std::sqrt(f.d[0]), w[1] / std::sqrt(f.d[1]), w[2] / std::sqrt(f.d[2])}));
    if (hs == 0.0 || hl == 0.0 || !(wn > 0)) return;
    for (int i = 0; i < 3; ++i) dl[i] = w[i] / std::sqrt(f.d[i]) / wn - f.P[i];
    // Refined in T-coordinates: the reflection point of s' and l' on the unit sphere (it lies
    // on the great circle through their directions), by Newton's method on the angle along that
    // circle (a rotation by atan(delta) per step, no trigonometric call), from the flat-mirror
    // direction w.  It differs from the answer on E by about the flattening: Newton's method on
    // the KKT system then needs fewer steps.  Any failure keeps the flat-mirror start.
    const V3d sh{sp[0] / ns, sp[1] / ns, sp[2] / ns}, lh{lp[0] / nl, lp[1] / nl, lp[2] / nl};
    const double ct = dot(sh, lh);
    V3d eh{lh[0] - ct * sh[0], lh[1] - ct * sh[1], lh[2] - ct * sh[2]};
    const double st = std::sqrt(dot(eh, eh));
    if (!(st > 0x1p-20)) return;
    for (double& x : eh) x /= st;
    const double wl = std::sqrt(dot(w, w));
    double c = dot(w, sh) / wl, s = dot(w, eh) / wl;
    const double lc = nl * ct, ls = nl * st;  // l' in the (sh, eh) plane; s' = (ns, 0)
    bool done = false;
    for (int k = 0; k < 8 && !done; ++k) {
        const double ax = c - ns, ay = s, bx = c - lc, by = s - ls;
        const double a = std::sqrt(ax * ax + ay * ay), b = std::sqrt(bx * bx + by * by);
        const double pa = -s * ax + c * ay, pb = -s * bx + c * by;  // X' . A, X' . B with X' = (-s, c)
        const double g = pa / a + pb / b;
        const double gp = (1.0 - (c * ax + s * ay)) / a - pa * pa / (a * a * a) + (1.0 - (c * bx + s * by)) / b -
                          pb * pb / (b * b * b);
        const double delta = -g / gp;
        if (!(gp > 0) || !std::isfinite(delta) || std::fabs(delta) > 0.5) return;
        const double r = 1.0 / std::sqrt(1.0 + delta * delta), cn = (c - s * delta) * r;
        s = (s + c * delta) * r;
        c = cn;
        done = std::fabs(delta) <= 0x1p-14;  // far below the flattening: enough for a start
    }
    if (!done) return;
    V3d t;
    for (int i = 0; i < 3; ++i) t[i] = (c * sh[i] + s * eh[i]) / std::sqrt(f.d[i]);
    for (int i = 0; i < 3; ++i) dl[i] = t[i] - f.P[i];
}

bool approximate_kkt(const LocalFrame& f, V3d& dl, double& mu, bool* quadratic) noexcept {
    bool qd = false;
    auto newton = [&](const LocalFrame& fr, V3d& d, double& m) {
        const bool ok = ::alhazen::ellipsoid::newton(fr, d, m, qd);
        if (quadratic) *quadratic = ok && qd;
        return ok;
    };
    // Start: in E's unit-ball coordinates, the flat-mirror split of the heights.
    V3d sp, lp;
    for (int i = 0; i < 3; ++i) {
        const double r = std::sqrt(f.d[i]);
        sp[i] = (f.P[i] + f.sp[i]) * r;
        lp[i] = (f.P[i] + f.lp[i]) * r;
    }
    const double ns = std::sqrt(dot(sp, sp)), nl = std::sqrt(dot(lp, lp));
    if (ns > 0 && nl > 0 && std::isfinite(ns) && std::isfinite(nl)) {
        start_point(f, dl);
        if (newton(f, dl, mu)) return true;
        dl = {0.0, 0.0, 0.0};  // the foot P itself
        if (newton(f, dl, mu)) return true;
        if (!f.inf) {
            // Near grazing: the point of [L, S] where q is least (the tangency point in the limit).
            V3d sl;
            double qs = 0, ql = 0, b = 0;
            for (int i = 0; i < 3; ++i) sl[i] = f.sp[i] - f.lp[i];  // s - l
            for (int i = 0; i < 3; ++i) {
                const double si = f.P[i] + f.sp[i], li = f.P[i] + f.lp[i];
                qs += f.d[i] * si * si;
                ql += f.d[i] * li * li;
                b += f.d[i] * si * li;
            }
            double t = (ql - b) / (qs - 2 * b + ql);
            if (!(t >= 0)) t = 0;
            if (t > 1) t = 1;
            for (int i = 0; i < 3; ++i) dl[i] = f.lp[i] + t * sl[i];
            if (newton(f, dl, mu)) return true;
        }
    }
    // Fallback: the best of 256 points of a Fibonacci lattice on the ball, mapped to E.
    double best = INFINITY;
    V3d bx{};
    const double golden = 2.399963229728653;  // pi (3 - sqrt 5)
    for (int k = 0; k < 256; ++k) {
        const double z = 1.0 - (2.0 * k + 1.0) / 256.0, r = std::sqrt(1.0 - z * z), t = golden * k;
        // cos/sin only choose a start: the answer never depends on them.
        const V3d p{r * std::cos(t) / std::sqrt(f.d[0]), r * std::sin(t) / std::sqrt(f.d[1]), z / std::sqrt(f.d[2])};
        V3d a, b;
        for (int i = 0; i < 3; ++i) {
            a[i] = p[i] - f.P[i] - f.lp[i];
            b[i] = p[i] - f.P[i] - f.sp[i];
        }
        const double v = (f.inf ? dot(p, f.dir) * -1.0 : std::sqrt(dot(a, a))) + std::sqrt(dot(b, b));
        if (v < best) {
            best = v;
            bx = p;
        }
    }
    for (int i = 0; i < 3; ++i) dl[i] = bx[i] - f.P[i];
    return newton(f, dl, mu);
}

}  // namespace alhazen::ellipsoid
