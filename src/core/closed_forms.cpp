// alhazen core — the closed-form solutions found by the classification
// (see closed_forms.hpp and predicates.hpp for the derivation).
#include "core/closed_forms.hpp"

#include <stdexcept>

namespace alhazen::core {

namespace {

// Applies the selection rule of Theorem 2 to the root y of r (den(y) != 0):
// y >= 0, x = xnum/den > 0, N.L - 1 = u/den >= 0, N.S - 1 = w/den >= 0.
// Returns false for den(y) == 0 (the pole, handled separately).
bool select_at(const Invariants& v, const Quad& y, const mpq_class& d, Quad& x_out) {
    const mpq_class &a = v.a, &b = v.b, &c = v.c;
    Quad y2 = quad_mul(y, y, d);
    Quad den = quad_add(Quad(mpq_class(1)), quad_scale(y, 2 * b));
    int sd = quad_sign(den, d);
    if (sd == 0) return false;
    if (quad_sign(y, d) < 0) return false;
    Quad xnum = quad_add(quad_add(Quad(mpq_class(1)), y), quad_scale(y2, -2 * c));
    if (quad_sign(xnum, d) * sd <= 0) return false;
    Quad u = quad_add(Quad(b - 1), quad_scale(y, c - b));
    if (quad_sign(u, d) * sd < 0) return false;
    Quad w = quad_add(quad_add(Quad(a - 1), quad_scale(y, a - b)), quad_scale(y2, -2 * (a * c - b * b)));
    if (quad_sign(w, d) * sd < 0) return false;
    x_out = quad_div(xnum, den, d);
    return true;
}

// Primes for the modular square-free certificate.
constexpr unsigned long sqf_primes[] = {2147483647ul, 2147483629ul, 2147483587ul, 2147483579ul};

}  // namespace

// Collapses Q(sqrt d) to Q when d is a rational square (see exact_number.hpp).
void collapse_field(mpq_class& d, Quad& x, Quad& y) {
    mpq_class root;
    if (sgn(d) != 0 && rational_sqrt(d, root)) {
        x = Quad(x.p + x.q * root);
        y = Quad(y.p + y.q * root);
        d = 0;
    }
    if (sgn(d) == 0) {
        x.q = 0;
        y.q = 0;
    }
}

// The pole family (docs/derivation.md §3.1).  Returns true when the solution
// is at y0 = -1/(2b), with x, y in Q(sqrt d).
bool pole_solution(Invariants& v, mpq_class& d, Quad& x, Quad& y) {
    // c = 2b^2 - b  <=>  K R^2 = 2B^2 - B R^2 (times R^4), with b < 0.
    if (sgn(v.Bz) >= 0 || v.Kz * v.R2z != 2 * v.Bz * v.Bz - v.Bz * v.R2z) return false;
    normalize(v);
    const mpq_class &a = v.a, &b = v.b, &c = v.c;
    mpq_class y0 = -1 / (2 * b);
    mpq_class D = 1 - 4 * a * (c * y0 * y0 - 1);
    if (sgn(D) < 0) return false;
    int found = 0;
    for (int sigma : {1, -1}) {
        mpq_class dd = D;
        Quad xx(1 / (2 * a), mpq_class(sigma) / (2 * a)), yy(y0);
        collapse_field(dd, xx, yy);
        if (quad_sign(xx, dd) <= 0) continue;
        Quad nl = quad_add(quad_scale(xx, b), Quad(c * y0 - 1));
        if (quad_sign(nl, dd) < 0) continue;
        Quad ns = quad_add(quad_scale(xx, a), Quad(y0 * b - 1));
        if (quad_sign(ns, dd) < 0) continue;
        if (found++) {
            if (quad_sign(quad_sub(xx, x), dd) != 0)
                throw std::logic_error("two pole candidates pass the selection rule");
            continue;  // D = 0: both signs give the same point
        }
        d = dd;
        x = xx;
        y = yy;
    }
    return found > 0;
}

// Repeated roots of r (docs/derivation.md §3.3).  Sets g = gcd(r, r') and
// returns true when the solution is one of them (not the pole).
bool repeated_solution(Invariants& v, const ZPoly& rz, bool& squarefree, QPoly& g, mpq_class& d, Quad& x, Quad& y) {
    squarefree = true;
    g = {mpq_class(1)};
    for (unsigned long p : sqf_primes)
        if (squarefree_mod(rz, p)) return false;
    normalize(v);
    QPoly r = to_qpoly(rz);
    g = gcd(r, derivative(r));
    if (degree(g) <= 0) {
        g = {mpq_class(1)};
        return false;
    }
    squarefree = false;
    QPoly h = squarefree_part(g);
    if (degree(h) > 2) throw std::logic_error("square-free part of gcd(r, r') has degree > 2");
    int found = 0;
    auto consider = [&](mpq_class dd, Quad yy) {
        Quad xx;
        collapse_field(dd, xx, yy);
        if (!select_at(v, yy, dd, xx)) return;
        if (found++) throw std::logic_error("two repeated roots pass the selection rule");
        d = dd;
        x = xx;
        y = yy;
    };
    if (degree(h) == 1) {
        consider(mpq_class(0), Quad(-h[0] / h[1]));
    } else {
        mpq_class delta = h[1] * h[1] - 4 * h[2] * h[0];
        if (sgn(delta) >= 0) {
            mpq_class half = 1 / (2 * h[2]);
            consider(delta, Quad(-h[1] * half, half));
            consider(delta, Quad(-h[1] * half, -half));
        }
    }
    return found > 0;
}

}  // namespace alhazen::core
