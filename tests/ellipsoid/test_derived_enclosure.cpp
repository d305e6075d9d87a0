// Tests of the certified derived quantities (ellipsoid_derived_enclosures,
// sphere_derived_enclosures; docs/ellipsoid.md, "Certified enclosures of the derived quantities").
// Expected values never come from the code under test: hand derivations with closed forms (each
// in the comment of its case; N rational or a quadratic irrational, the quantities evaluated from
// that N in MPFR at 1400 bits), and on WGS84 an independent N: the geodetic latitude phi of N is
// found directly, by bisection on the reflection law along the meridian curve X(phi) (the case
// lies in a meridian plane, where N lies by symmetry), so the latitude, the normal (cos phi cos
// lam, cos phi sin lam, sin phi) and the rest follow from phi without the KKT system or the
// formula n = D (N - C).  Each enclosure must contain the reference (to 2^-1200 relative, the
// reference's own accuracy), have width <= 2^-bits (bits 64 and 1000), and, where the reference
// decides it, give the correctly rounded double.  Endpoints are read by the test's own exact
// parser (support/exact_input.hpp).
#define BOOST_TEST_MODULE derived_enclosure
#include <boost/test/unit_test.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <gmpxx.h>
#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "alhazen/alhazen.hpp"
#include "alhazen/ellipsoid.hpp"
#include "support/exact_input.hpp"
#include "support/cli.hpp"

using namespace alhazen;

namespace {

constexpr mpfr_prec_t RP = 1400;  // reference precision

// An MPFR number at RP (RAII), with the few operations the references need (round to nearest:
// each reference is accurate to far better than 2^-1200 relative).
struct R {
    mpfr_t v;
    R() { mpfr_init2(v, RP), mpfr_set_zero(v, 1); }
    R(const char* q) : R() {  // an exact rational "p/q" or integer
        mpq_class x(q);
        x.canonicalize();
        mpfr_set_q(v, x.get_mpq_t(), MPFR_RNDN);
    }
    R(const mpq_class& x) : R() { mpfr_set_q(v, x.get_mpq_t(), MPFR_RNDN); }
    R(long x) : R() { mpfr_set_si(v, x, MPFR_RNDN); }
    R(const R& o) : R() { mpfr_set(v, o.v, MPFR_RNDN); }
    R& operator=(const R& o) {
        mpfr_set(v, o.v, MPFR_RNDN);
        return *this;
    }
    ~R() { mpfr_clear(v); }
};
R op(int (*f)(mpfr_ptr, mpfr_srcptr, mpfr_srcptr, mpfr_rnd_t), const R& a, const R& b) {
    R r;
    f(r.v, a.v, b.v, MPFR_RNDN);
    return r;
}
R operator+(const R& a, const R& b) { return op(mpfr_add, a, b); }
R operator-(const R& a, const R& b) { return op(mpfr_sub, a, b); }
R operator*(const R& a, const R& b) { return op(mpfr_mul, a, b); }
R operator/(const R& a, const R& b) { return op(mpfr_div, a, b); }
R operator-(const R& a) { return R(0L) - a; }
R fn(int (*f)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t), const R& a) {
    R r;
    f(r.v, a.v, MPFR_RNDN);
    return r;
}
R rsqrt(const R& a) { return fn(mpfr_sqrt, a); }
R rsin(const R& a) { return fn(mpfr_sin, a); }
R rcos(const R& a) { return fn(mpfr_cos, a); }
R rasin(const R& a) { return fn(mpfr_asin, a); }
R ratan2(const R& y, const R& x) { return op(mpfr_atan2, y, x); }
R deg(const R& rad) {
    R pi;
    mpfr_const_pi(pi.v, MPFR_RNDN);
    return rad * R(180L) / pi;
}
R norm3(const R& x, const R& y, const R& z) { return rsqrt(x * x + y * y + z * z); }

struct Expected {
    R elevation, delay, normal[3], reflected[3], lat, lon;
    bool geodetic = false;
};

struct Counts {
    long checked = 0, rounded = 0;
};

// v must contain ref (up to the reference's accuracy), be at most 2^-bits wide, and give the
// correctly rounded double of ref when ref decides it.
void check_value(const CertifiedValue& v, const R& ref, int bits, const std::string& what, Counts& c) {
    const auto lo = alhazen_test::parse_exact_text(v.enclosure.lo.text());
    const auto hi = alhazen_test::parse_exact_text(v.enclosure.hi.text());
    BOOST_REQUIRE_MESSAGE(lo && hi, what + ": unparsable endpoints " + v.enclosure.lo.text() + ", " + v.enclosure.hi.text());
    mpfr_t a, b, tol, w;
    mpfr_inits2(RP + 64, a, b, tol, w, static_cast<mpfr_ptr>(nullptr));
    mpfr_set_q(a, lo->get_mpq_t(), MPFR_RNDD);
    mpfr_set_q(b, hi->get_mpq_t(), MPFR_RNDU);
    // tol = 2^-1200 max(1, |ref|)
    mpfr_abs(tol, ref.v, MPFR_RNDU);
    if (mpfr_cmp_ui(tol, 1) < 0) mpfr_set_ui(tol, 1, MPFR_RNDN);
    mpfr_mul_2si(tol, tol, -1200, MPFR_RNDU);
    mpfr_add(w, ref.v, tol, MPFR_RNDU);
    const bool lo_ok = mpfr_cmp(a, w) <= 0;
    mpfr_sub(w, ref.v, tol, MPFR_RNDD);
    const bool hi_ok = mpfr_cmp(b, w) >= 0;
    BOOST_TEST(lo_ok, what << ": lower end " << v.enclosure.lo.text() << " above the reference");
    BOOST_TEST(hi_ok, what << ": upper end " << v.enclosure.hi.text() << " below the reference");
    BOOST_TEST((*lo <= *hi), what << ": empty enclosure");
    mpq_class width = *hi - *lo, bound(1);
    mpq_div_2exp(bound.get_mpq_t(), bound.get_mpq_t(), static_cast<mp_bitcnt_t>(bits));
    BOOST_TEST((width <= bound), what << ": width above 2^-" << bits);
    // The reference's rounding, when ref +- tol round alike.
    mpfr_sub(w, ref.v, tol, MPFR_RNDD);
    const double r1 = mpfr_get_d(w, MPFR_RNDN);
    mpfr_add(w, ref.v, tol, MPFR_RNDU);
    const double r2 = mpfr_get_d(w, MPFR_RNDN);
    if (r1 == r2) {
        BOOST_TEST(v.rounded_ok, what << ": rounding not decided");
        if (v.rounded_ok) BOOST_TEST(v.rounded == r1, what << ": rounded " << v.rounded << " vs " << r1);
        ++c.rounded;
    }
    ++c.checked;
    mpfr_clears(a, b, tol, w, static_cast<mpfr_ptr>(nullptr));
}

void check_all(const DerivedEnclosures& d, const Expected& e, int bits, const std::string& what, Counts& c) {
    BOOST_TEST(d.bits == bits);
    check_value(d.elevation_deg, e.elevation, bits, what + " elevation", c);
    check_value(d.excess_delay, e.delay, bits, what + " delay", c);
    for (int i = 0; i < 3; ++i) {
        check_value(d.normal[i], e.normal[i], bits, what + " normal " + std::to_string(i), c);
        check_value(d.reflected[i], e.reflected[i], bits, what + " reflected " + std::to_string(i), c);
    }
    BOOST_TEST(d.geodetic == e.geodetic, what);
    if (d.geodetic && e.geodetic) {
        check_value(d.lat_deg, e.lat, bits, what + " lat", c);
        check_value(d.lon_deg, e.lon, bits, what + " lon", c);
        check_value(d.h, R(0L), bits, what + " h", c);
        BOOST_TEST(d.h.enclosure.lo.text() == "0x0p+0");  // h is exactly 0: N is on E
        BOOST_TEST(d.h.enclosure.hi.text() == "0x0p+0");
    }
}

// Expected quantities from an independently known N (the references' own formulas: u from L
// or d, v = (S - N)/|S - N|, elevation asin of u.n, the delay from its definition).
Expected from_n(const R N[3], const R n[3], const R S[3], const R L[3], bool at_infinity) {
    Expected e;
    R w[3], r[3];
    for (int i = 0; i < 3; ++i) {
        w[i] = at_infinity ? L[i] : L[i] - N[i];
        r[i] = S[i] - N[i];
    }
    const R wn = norm3(w[0], w[1], w[2]), rn = norm3(r[0], r[1], r[2]);
    R un = (w[0] * n[0] + w[1] * n[1] + w[2] * n[2]) / wn;
    e.elevation = deg(rasin(un));
    if (at_infinity)
        e.delay = rn + (w[0] * r[0] + w[1] * r[1] + w[2] * r[2]) / wn;
    else
        e.delay = wn + rn - norm3(L[0] - S[0], L[1] - S[1], L[2] - S[2]);
    for (int i = 0; i < 3; ++i) {
        e.normal[i] = n[i];
        e.reflected[i] = R(2L) * un * n[i] - w[i] / wn;
    }
    return e;
}

Number num(const char* t) {
    NumberParse p = parse_number(t);
    BOOST_REQUIRE_MESSAGE(p.ok, t);
    return p.value;
}

Query sphere_query(const char* sx, const char* sy, const char* sz, const char* lx, const char* ly, const char* lz) {
    Query q;
    q.s = {num(sx), num(sy), num(sz)};
    q.l = {num(lx), num(ly), num(lz)};
    return q;
}

EllipsoidQuery as_ellipsoid(const Query& q) {
    EllipsoidQuery e;
    e.s = q.s, e.l = q.l, e.center = q.center;
    e.axes = {q.radius, q.radius, q.radius};
    return e;
}

// Every path and bits of one sphere case: the sphere solver's box and the ellipsoid's.
void run_sphere(const Query& q, const Expected& e, const std::string& what, Counts& c) {
    for (int bits : {64, 1000})
        for (Path p : {Path::certified, Path::exact}) {
            const std::string tag = what + " bits " + std::to_string(bits) + (p == Path::exact ? " exact" : " certified");
            check_all(sphere_derived_enclosures(q, p, bits), e, bits, tag + " (sphere solver)", c);
            check_all(ellipsoid_derived_enclosures(as_ellipsoid(q), p, bits), e, bits, tag + " (ellipsoid R,R,R)", c);
        }
}

void run_ellipsoid(const EllipsoidQuery& q, const Expected& e, const std::string& what, Counts& c) {
    for (int bits : {64, 1000})
        for (Path p : {Path::certified, Path::exact})
            check_all(ellipsoid_derived_enclosures(q, p, bits), e, bits,
                      what + " bits " + std::to_string(bits) + (p == Path::exact ? " exact" : " certified"), c);
}

}  // namespace

// Unit sphere, S = (4, 4, 0) and L = (-4, 4, 0) mirror images in the y axis: N = (0, 1, 0)
// (rational), u = (-4, 3, 0)/5, n = (0, 1, 0): elevation asin(3/5), excess delay 5 + 5 - 8 = 2,
// reflected (4, 3, 0)/5; lat 0 (N_z = 0) and lon 90 exactly (N - C on the +y axis), h = 0.
BOOST_AUTO_TEST_CASE(sphere_mirror_rational) {
    Counts c;
    const Query q = sphere_query("4", "4", "0", "-4", "4", "0");
    Expected e;
    e.elevation = deg(rasin(R("3/5")));
    e.delay = R(2L);
    e.normal[0] = R(0L), e.normal[1] = R(1L), e.normal[2] = R(0L);
    e.reflected[0] = R("4/5"), e.reflected[1] = R("3/5"), e.reflected[2] = R(0L);
    e.geodetic = true;
    e.lat = R(0L), e.lon = R(90L);
    run_sphere(q, e, "sphere mirror", c);
    // Exact values are exact points, and their doubles are decided.
    const DerivedEnclosures d = sphere_derived_enclosures(q, Path::certified, 64);
    BOOST_TEST(d.excess_delay.rounded == 2.0);
    BOOST_TEST(d.lon_deg.enclosure.lo.text() == "0x1.68p+6");  // 90
    BOOST_TEST(d.lon_deg.enclosure.lo.text() == d.lon_deg.enclosure.hi.text());
    BOOST_TEST(d.lat_deg.enclosure.lo.text() == "0x0p+0");
    BOOST_TEST(d.lat_deg.enclosure.hi.text() == "0x0p+0");
    BOOST_TEST(d.normal[1].rounded == 1.0);
    std::printf("sphere mirror: %ld values checked, %ld correctly rounded checked\n", c.checked, c.rounded);
}

// Unit sphere, S = (2, 0, 0), L = (0, 2, 0): N = (k, k, 0), k = sqrt2/2 (symmetry in x = y and the
// reflection law); u = (L - N)/|L - N| with |L - N|^2 = 5 - 2 sqrt2; lat 0 and lon 45 degrees.
BOOST_AUTO_TEST_CASE(sphere_quarter_irrational) {
    Counts c;
    const Query q = sphere_query("2", "0", "0", "0", "2", "0");
    const R k = rsqrt(R(2L)) / R(2L);
    const R N[3] = {k, k, R(0L)}, S[3] = {R(2L), R(0L), R(0L)}, L[3] = {R(0L), R(2L), R(0L)};
    Expected e = from_n(N, N, S, L, false);
    e.geodetic = true;
    e.lat = R(0L), e.lon = R(45L);
    run_sphere(q, e, "sphere quarter", c);
    // The closed forms of the comment, as a second check of the references.
    const R d = R(2L) * rsqrt(R(5L) - R(2L) * rsqrt(R(2L))) - R(2L) * rsqrt(R(2L));
    BOOST_TEST(std::fabs(mpfr_get_d(e.delay.v, MPFR_RNDN) - mpfr_get_d(d.v, MPFR_RNDN)) < 1e-15);
    const DerivedEnclosures de = sphere_derived_enclosures(q, Path::certified, 64);
    BOOST_TEST(de.lon_deg.rounded == 45.0);
    std::printf("sphere quarter: %ld values checked, %ld correctly rounded checked\n", c.checked, c.rounded);
}

// Unit sphere, a light at infinity along d = (0, 1, 0), S = (2, 0, 0): N = (c, sqrt(1 - c^2), 0)
// with c = (1 + sqrt33)/8 (docs/ellipsoid.md §8: the reflection law reduces to cos th = 2 cos 2th);
// n = N, u = d: elevation asin(sqrt(1 - c^2)), delay |N - S| - N_y.
BOOST_AUTO_TEST_CASE(sphere_glint_light_at_infinity) {
    Counts c;
    EllipsoidQuery q;
    q.s = {num("2"), num("0"), num("0")};
    q.l = {num("0"), num("1"), num("0")};
    q.l_is_direction = true;
    const R cx = (R(1L) + rsqrt(R(33L))) / R(8L), cy = rsqrt(R(1L) - cx * cx);
    const R N[3] = {cx, cy, R(0L)}, S[3] = {R(2L), R(0L), R(0L)}, L[3] = {R(0L), R(1L), R(0L)};
    Expected e = from_n(N, N, S, L, true);
    e.geodetic = true;
    e.lat = R(0L), e.lon = deg(ratan2(cy, cx));
    run_ellipsoid(q, e, "sphere glint", c);
    std::printf("sphere glint: %ld values checked, %ld correctly rounded checked\n", c.checked, c.rounded);
}

// The ellipsoid (3, 2, 1): S = (-4, 3, 0), L = (4, 3, 0) mirror images in the y axis: N = (0, 2, 0),
// n = (0, 1, 0), u = (4, 1, 0)/sqrt17: elevation asin(1/sqrt17), delay 2 sqrt17 - 8, reflected
// (-4, 1, 0)/sqrt17; not a body of revolution (no lat/lon/h).  Normal incidence on the x axis with
// a light at infinity along +x and S = (5, 0, 0): N = (3, 0, 0), elevation 90 and delay 2 + 2 = 4
// exactly, reflected (1, 0, 0).
BOOST_AUTO_TEST_CASE(triaxial_hand_cases) {
    Counts c;
    EllipsoidQuery q;
    q.s = {num("-4"), num("3"), num("0")};
    q.l = {num("4"), num("3"), num("0")};
    q.axes = {num("3"), num("2"), num("1")};
    {
        const R s17 = rsqrt(R(17L));
        Expected e;
        e.elevation = deg(rasin(R(1L) / s17));
        e.delay = R(2L) * s17 - R(8L);
        e.normal[0] = R(0L), e.normal[1] = R(1L), e.normal[2] = R(0L);
        e.reflected[0] = R(-4L) / s17, e.reflected[1] = R(1L) / s17, e.reflected[2] = R(0L);
        run_ellipsoid(q, e, "triaxial mirror", c);
    }
    q.s = {num("5"), num("0"), num("0")};
    q.l = {num("1"), num("0"), num("0")};
    q.l_is_direction = true;
    {
        Expected e;
        e.elevation = R(90L);
        e.delay = R(4L);
        e.normal[0] = R(1L), e.normal[1] = R(0L), e.normal[2] = R(0L);
        e.reflected[0] = R(1L), e.reflected[1] = R(0L), e.reflected[2] = R(0L);
        run_ellipsoid(q, e, "triaxial normal incidence at infinity", c);
        const DerivedEnclosures d = ellipsoid_derived_enclosures(q, Path::certified, 64);
        BOOST_TEST(d.elevation_deg.enclosure.lo.text() == d.elevation_deg.enclosure.hi.text());  // exactly 90
        BOOST_TEST(d.elevation_deg.rounded == 90.0);
        BOOST_TEST(d.excess_delay.rounded == 4.0);
    }
    std::printf("triaxial: %ld values checked, %ld correctly rounded checked\n", c.checked, c.rounded);
}

// Grazing on the unit sphere (docs/cli.md, the built-in example, line 11): S = (0.35, 1.2, 0),
// L = (1.25, 0, 0), N = (4/5, 3/5, 0) the tangency point: elevation 0 and excess delay 0 exactly
// (N on the segment [L, S]), reflected = -u = (N - L)/|N - L| = (-3/5, 4/5, 0), lat 0,
// lon atan2(3, 4).
BOOST_AUTO_TEST_CASE(grazing_exact_zeros) {
    Counts c;
    const Query q = sphere_query("0.35", "1.2", "0", "1.25", "0", "0");
    Expected e;
    e.elevation = R(0L);
    e.delay = R(0L);
    e.normal[0] = R("4/5"), e.normal[1] = R("3/5"), e.normal[2] = R(0L);
    e.reflected[0] = R("-3/5"), e.reflected[1] = R("4/5"), e.reflected[2] = R(0L);
    e.geodetic = true;
    e.lat = R(0L), e.lon = deg(ratan2(R(3L), R(4L)));
    run_sphere(q, e, "grazing", c);
    const DerivedEnclosures d = sphere_derived_enclosures(q, Path::exact, 64);
    BOOST_TEST(d.elevation_deg.enclosure.hi.text() == "0x0p+0");
    BOOST_TEST(d.excess_delay.enclosure.hi.text() == "0x0p+0");
    std::printf("grazing: %ld values checked, %ld correctly rounded checked\n", c.checked, c.rounded);
}

// WGS84 at the pole: S = (0, 0, 7e6), L = (0, 0, 3e7) on the polar axis: N = (0, 0, b) (b = a (1 -
// f), rational), lat 90 exactly, lon 0 by the convention atan2(0, 0) = 0, elevation 90 exactly,
// delay (3e7 - b) + (7e6 - b) - 2.3e7 = 1.4e7 - 2b, normal and reflected (0, 0, 1).
BOOST_AUTO_TEST_CASE(wgs84_pole) {
    Counts c;
    EllipsoidQuery q;
    BOOST_REQUIRE(ellipsoid_datum("wgs84", q.axes));
    q.s = {num("0"), num("0"), num("7e6")};
    q.l = {num("0"), num("0"), num("3e7")};
    mpq_class finv("298257223563/1000000000");
    finv.canonicalize();
    const mpq_class b = mpq_class(6378137) * (1 - 1 / finv);
    Expected e;
    e.elevation = R(90L);
    e.delay = R(mpq_class(14000000 - 2 * b));
    e.normal[0] = R(0L), e.normal[1] = R(0L), e.normal[2] = R(1L);
    e.reflected[0] = R(0L), e.reflected[1] = R(0L), e.reflected[2] = R(1L);
    e.geodetic = true;
    e.lat = R(90L), e.lon = R(0L);
    run_ellipsoid(q, e, "wgs84 pole", c);
    const DerivedEnclosures d = ellipsoid_derived_enclosures(q, Path::certified, 64);
    BOOST_TEST(d.lat_deg.rounded == 90.0);
    BOOST_TEST(d.lat_deg.enclosure.lo.text() == d.lat_deg.enclosure.hi.text());
    std::printf("wgs84 pole: %ld values checked, %ld correctly rounded checked\n", c.checked, c.rounded);
}

// WGS84, a LEO receiver and a GPS-altitude transmitter in the meridian plane of longitude
// lam = atan2(4, 3) (S = (rho_S 3/5, rho_S 4/5, z_S), likewise L, integers): by the symmetry in that
// plane N lies in it, at some geodetic latitude phi: X(phi) = (r cos phi cos lam, r cos phi sin lam,
// r (1 - e^2) sin phi), r = a / sqrt(1 - e^2 sin^2 phi), whose outward unit normal is n(phi) = (cos
// phi cos lam, cos phi sin lam, sin phi) and whose tangent along the meridian is t(phi) = (-sin phi
// cos lam, -sin phi sin lam, cos phi).  f(phi) = |X - L| + |X - S| has f' = -(u + v).X'(phi) with
// X' a positive multiple of t, so N is where (u + v).t changes sign: bracketed by a scan of f in
// double over (-90, 90) degrees, then bisection in MPFR to 2^-1300.  lat = phi, lon = lam; normal
// n(phi); the rest from N = X(phi).  No KKT system, no D (N - C).
namespace {

// (cos lam, sin lam) = (cq, sq), rational with cq^2 + sq^2 = 1.
void wgs84_meridian(long rho_s, long z_s, long rho_l, long z_l, const mpq_class& cq, const mpq_class& sq,
                    const std::string& what) {
    Counts c;
    const R a(6378137L), f = R(1L) / R("298257223563/1000000000"), e2 = f * (R(2L) - f);
    BOOST_REQUIRE(cq * cq + sq * sq == 1);
    const R cl(cq), sl(sq);
    EllipsoidQuery q;
    BOOST_REQUIRE(ellipsoid_datum("wgs84", q.axes));
    // Integers below 2^53: exact doubles.
    const double rs = static_cast<double>(rho_s), zs = static_cast<double>(z_s), rl = static_cast<double>(rho_l),
                 zl = static_cast<double>(z_l);
    q.s = {alhazen_test::to_number(rho_s * cq), alhazen_test::to_number(rho_s * sq), Number(zs)};
    q.l = {alhazen_test::to_number(rho_l * cq), alhazen_test::to_number(rho_l * sq), Number(zl)};
    // In the plane: coordinates (rho, z).
    auto point = [&](const R& phi, R& rho, R& z) {
        const R s = rsin(phi), r = a / rsqrt(R(1L) - e2 * s * s);
        rho = r * rcos(phi);
        z = r * (R(1L) - e2) * s;
    };
    auto g = [&](const R& phi) {  // (u + v).t in the plane
        R rho, z;
        point(phi, rho, z);
        const R ul0 = R(rho_l) - rho, ul1 = R(z_l) - z, us0 = R(rho_s) - rho, us1 = R(z_s) - z;
        const R nl = rsqrt(ul0 * ul0 + ul1 * ul1), ns = rsqrt(us0 * us0 + us1 * us1);
        const R t0 = -rsin(phi), t1 = rcos(phi);
        return (ul0 / nl + us0 / ns) * t0 + (ul1 / nl + us1 / ns) * t1;
    };
    // Coarse scan of f in double.
    const double ad = 6378137.0, fd = 1 / 298.257223563, e2d = fd * (2 - fd);
    int best = 0;
    double fbest = 1e300;
    const int steps = 3600;
    for (int k = 1; k < steps; ++k) {
        const double phi = (-90.0 + 180.0 * k / steps) * M_PI / 180, s = std::sin(phi);
        const double r = ad / std::sqrt(1 - e2d * s * s), rho = r * std::cos(phi), z = r * (1 - e2d) * s;
        const double v = std::hypot(rl - rho, zl - z) + std::hypot(rs - rho, zs - z);
        if (v < fbest) fbest = v, best = k;
    }
    R lo((-90L * steps + 180L * (best - 2))), hi((-90L * steps + 180L * (best + 2)));
    R pi;
    mpfr_const_pi(pi.v, MPFR_RNDN);
    lo = lo / R(long(steps)) * pi / R(180L);
    hi = hi / R(long(steps)) * pi / R(180L);
    BOOST_REQUIRE(mpfr_sgn(g(lo).v) > 0);  // f decreasing at lo, increasing at hi
    BOOST_REQUIRE(mpfr_sgn(g(hi).v) < 0);
    for (int it = 0; it < 1320; ++it) {
        const R mid = (lo + hi) / R(2L);
        (mpfr_sgn(g(mid).v) > 0 ? lo : hi) = mid;
    }
    const R phi = (lo + hi) / R(2L);
    R rho, z;
    point(phi, rho, z);
    const R N[3] = {rho * cl, rho * sl, z};
    const R n[3] = {rcos(phi) * cl, rcos(phi) * sl, rsin(phi)};
    const R S[3] = {R(rho_s) * cl, R(rho_s) * sl, R(z_s)}, L[3] = {R(rho_l) * cl, R(rho_l) * sl, R(z_l)};
    Expected e = from_n(N, n, S, L, false);
    e.geodetic = true;
    e.lat = deg(phi);
    e.lon = deg(ratan2(sl, cl));
    std::printf("%s: N at geodetic latitude %.15f deg, elevation %.12f deg, excess delay %.6f m\n", what.c_str(),
                mpfr_get_d(e.lat.v, MPFR_RNDN), mpfr_get_d(e.elevation.v, MPFR_RNDN), mpfr_get_d(e.delay.v, MPFR_RNDN));
    run_ellipsoid(q, e, what, c);
    // Today's --derived values (from the rounded N) against the correctly rounded ones.
    const Result r = solve_ellipsoid(q);
    const DerivedQuantities today = ellipsoid_derived(q, r.n);
    const DerivedEnclosures d = ellipsoid_derived_enclosures(q, Path::certified, 64);
    int same = 0, total = 0;
    auto cmp = [&](double t, const CertifiedValue& v) {
        ++total;
        BOOST_TEST(v.rounded_ok);
        same += t == v.rounded;
        BOOST_TEST(std::fabs(t - v.rounded) <= 1e-9 * std::max(1.0, std::fabs(t)));  // N's rounding only
    };
    cmp(today.elevation_deg, d.elevation_deg);
    cmp(today.excess_delay, d.excess_delay);
    for (int i = 0; i < 3; ++i) cmp(today.normal[i], d.normal[i]), cmp(today.reflected[i], d.reflected[i]);
    cmp(today.lat_deg, d.lat_deg);
    cmp(today.lon_deg, d.lon_deg);
    std::printf("%s: %d of %d of today's --derived doubles equal the correctly rounded ones\n", what.c_str(), same,
                total);
    std::printf("%s: %ld values checked, %ld correctly rounded checked\n", what.c_str(), c.checked, c.rounded);
}

}  // namespace

// A LEO receiver ~550 km up at ~45 degrees and a GPS-altitude transmitter (elevation ~77 degrees),
// and a LEO receiver over the equator with the transmitter low over its horizon (elevation ~0.37
// degrees, where the direct excess delay cancels).
BOOST_AUTO_TEST_CASE(wgs84_meridian_independent) {
    const mpq_class c35(3, 5), s45(4, 5);
    wgs84_meridian(4900000, 4900000, 15000000, 22000000, c35, s45, "wgs84 meridian high");
    wgs84_meridian(6878000, 0, -3300000, 26000000, c35, s45, "wgs84 meridian low");
    // The southern hemisphere in the third quadrant (lon atan2(-4, -3) ~ -126.87 degrees).
    wgs84_meridian(4900000, -4900000, 15000000, -22000000, -c35, -s45, "wgs84 meridian south-west");
}

// Next to the antimeridian: the meridian plane of (cos lam, sin lam) = (-(1 - t^2), 2t)/(1 + t^2)
// with t = +-2^-100, so N_y ~ +-5e-24 m: N's box at 64 bits (width 2^-64 ~ 5e-20) straddles y = 0
// with x < 0, where lon is near 180 or near -180 by the sign of N_y: the longitude must not be
// decided there (its enclosure passes 180), and N's precision grows until it is: lon rounds to
// 180 for t > 0 and to -180 for t < 0.
BOOST_AUTO_TEST_CASE(wgs84_antimeridian) {
    for (int sign : {1, -1}) {
        mpq_class t(sign);
        mpq_div_2exp(t.get_mpq_t(), t.get_mpq_t(), 100);
        const mpq_class cq = -(1 - t * t) / (1 + t * t), sq = 2 * t / (1 + t * t);
        wgs84_meridian(4900000, 4900000, 15000000, 22000000, cq, sq, sign > 0 ? "antimeridian +" : "antimeridian -");
        EllipsoidQuery q;
        BOOST_REQUIRE(ellipsoid_datum("wgs84", q.axes));
        q.s = {alhazen_test::to_number(4900000 * cq), alhazen_test::to_number(4900000 * sq), Number(4900000.0)};
        q.l = {alhazen_test::to_number(15000000 * cq), alhazen_test::to_number(15000000 * sq), Number(22000000.0)};
        const DerivedEnclosures d = ellipsoid_derived_enclosures(q, Path::certified, 64);
        BOOST_TEST(d.lon_deg.rounded_ok);
        BOOST_TEST(d.lon_deg.rounded == (sign > 0 ? 180.0 : -180.0));
    }
}

// On the unit sphere at the origin the unit normal is N itself, so its correctly rounded doubles
// are the solver's correctly rounded N (the sphere solver, not the code under test).  This query
// (from the sphere families, seed 5) has N_z = -0x1.7ffffffffffda80000000005bd...p-50, within
// 2^-84 relative of a midpoint between two doubles: its rounding needs a much tighter enclosure
// than 2^-64 (and more endpoint bits than bits + 16), at bits 64 too.
BOOST_AUTO_TEST_CASE(near_midpoint_rounding) {
    const Query q = sphere_query("0x1.0000000000004p+0", "0", "0", "3", "1", "-3");
    const Result r = solve(q, Path::exact);
    BOOST_REQUIRE(r.classification.status == Status::reflects);
    for (int bits : {64, 1000})
        for (Path p : {Path::certified, Path::exact}) {
            const DerivedEnclosures d = sphere_derived_enclosures(q, p, bits);
            for (int i = 0; i < 3; ++i) {
                BOOST_TEST(d.normal[i].rounded_ok, "bits " << bits << " normal " << i);
                BOOST_TEST(d.normal[i].rounded == r.n[i], "bits " << bits << " normal " << i);
            }
        }
}

// The longitude across the antimeridian and the usage errors.
BOOST_AUTO_TEST_CASE(antimeridian_and_errors) {
    // S and L mirror images in the x-z plane about the -x axis of the unit sphere: S = (-3, 1, 0),
    // L = (-3, -1, 0), N = (-1, 0, 0) exactly (the symmetry fixes N_y = 0): lon 180 exactly.
    const Query q = sphere_query("-3", "1", "0", "-3", "-1", "0");
    const DerivedEnclosures d = sphere_derived_enclosures(q, Path::certified, 64);
    BOOST_TEST(d.lon_deg.enclosure.lo.text() == "0x1.68p+7");  // 180
    BOOST_TEST(d.lon_deg.enclosure.hi.text() == "0x1.68p+7");
    BOOST_TEST(d.lon_deg.rounded_ok);
    // Not reflecting, the fast path, bits out of range.
    BOOST_CHECK_THROW(sphere_derived_enclosures(sphere_query("-3", "0.5", "0", "3", "0", "0")), std::invalid_argument);
    BOOST_CHECK_THROW(sphere_derived_enclosures(q, Path::fast), std::invalid_argument);
    BOOST_CHECK_THROW(sphere_derived_enclosures(q, Path::certified, 0), std::invalid_argument);
}

// The command line: --derived-enclosure on the sphere solver and with --ellipsoid, JSON and CSV.
namespace {

using Run = alhazen_test::CliRun;
using alhazen_test::slurp_file;

Run run(const std::string& args, const std::string& input = "") {
    return alhazen_test::run_cli_shell(args, input, "derived_enc");
}

using alhazen_test::has;

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out(1);
    for (char ch : s) {
        if (ch == sep)
            out.emplace_back();
        else
            out.back().push_back(ch);
    }
    return out;
}

}  // namespace

BOOST_AUTO_TEST_CASE(command_line) {
    // The sphere mirror pair (sphere_mirror_rational): delay exactly 2, lon exactly 90, lat 0.
    for (const char* mode : {"", " --path exact", " --ellipsoid 1,1,1"}) {
        const Run r = run(std::string("solve --S 4,4,0 --L -4,4,0 --derived --derived-enclosure") + mode);
        BOOST_TEST(r.code == 0, mode << r.err);
        BOOST_TEST(has(r.out, ",\"derived\":{"), mode);
        BOOST_TEST(has(r.out, "},\"derived_enclosure\":{\"elevation_deg\":{\"enclosure\":[\"0x"), mode << r.out);
        BOOST_TEST(has(r.out, "\"correctly_rounded\":2},\"normal\":[{"), mode << r.out);  // the delay
        if (std::string(mode).find("ellipsoid") == std::string::npos)  // the sphere solver's N is exact here: the delay is the point 2
            BOOST_TEST(has(r.out, "\"excess_delay\":{\"enclosure\":[\"0x1p+1\",\"0x1p+1\"],\"correctly_rounded\":2}"), r.out);
        BOOST_TEST(has(r.out, "\"lat_deg\":{\"enclosure\":[\"0x0p+0\",\"0x0p+0\"],\"correctly_rounded\":0}"), mode);
        BOOST_TEST(has(r.out, "\"lon_deg\":{\"enclosure\":[\"0x1.68p+6\",\"0x1.68p+6\"],\"correctly_rounded\":90}"), mode);
        BOOST_TEST(has(r.out, "\"h\":{\"enclosure\":[\"0x0p+0\",\"0x0p+0\"],\"correctly_rounded\":0}}}"), mode);
    }
    // Off a body of revolution: no lat/lon/h; a shadowed record: no member.
    Run r = run("solve --ellipsoid 3,2,1 --derived-enclosure", "-4 3 0 4 3 0\n-5 0.1 0 5 0 0\n");
    BOOST_TEST(r.code == 0, r.err);
    BOOST_TEST(!has(r.out, "lat_deg"));
    BOOST_TEST(has(r.out, "\"normal\":[{\"enclosure\":[\"0x0p+0\",\"0x0p+0\"],\"correctly_rounded\":0},{"), r.out);
    const auto rows = split(r.out, '\n');
    BOOST_REQUIRE(rows.size() >= 2u);
    BOOST_TEST(!has(rows[1], "derived_enclosure"));
    // CSV: 33 columns after the others, in every row; empty for a shadowed and an error row.
    for (const char* mode : {"", " --ellipsoid 1,1,1"}) {
        const Run c = run(std::string("solve --derived-enclosure --format csv") + mode, "4 4 0 -4 4 0\n3 0 0 -3 0.5 0\nbad\n");
        BOOST_TEST(c.code == 1, mode);  // the bad record
        const auto l = split(c.out, '\n');
        BOOST_REQUIRE(l.size() >= 4u);
        const auto h = split(l[0], ',');
        BOOST_REQUIRE(h.size() > 33u);
        BOOST_TEST(h[h.size() - 33] == "elevation_deg_lo");
        BOOST_TEST(h[h.size() - 31] == "elevation_deg_cr");
        BOOST_TEST(h.back() == "h_cr");
        const auto row = split(l[1], ',');
        BOOST_TEST(row.size() == h.size(), mode);
        if (*mode == '\0') BOOST_TEST(row[h.size() - 30] == "0x1p+1");  // excess_delay_lo (exact N)
        BOOST_TEST(row[h.size() - 28] == "2");       // excess_delay_cr
        BOOST_TEST(split(l[2], ',')[h.size() - 33].empty());  // shadowed
    }
    // Usage: not with the fast path.
    const Run f = run("solve --S 4,4,0 --L -4,4,0 --derived-enclosure --path fast");
    BOOST_TEST(f.code == 2);
    BOOST_TEST(has(f.err, "--derived-enclosure"), f.err);
    // Without the option nothing changes.
    BOOST_TEST(!has(run("solve --S 4,4,0 --L -4,4,0 --derived").out, "derived_enclosure"));
}
