// Tests of the ellipsoid solver (include/alhazen/ellipsoid.hpp, docs/ellipsoid.md).
// Expected values come from: the sphere solver (a separate implementation: the quartic of
// docs/derivation.md, CGAL isolation), on A = B = C3 over every dataset family; hand derivations
// (axes, symmetry, tangency, normals; each derivation in the comment of its case); an
// independent reference that never forms the KKT system (nested golden-section minimisation of
// |X - L| + |X - S| over a spherical-angle parametrisation of the surface in MPFR); and interval
// checks, with this suite's own MPFR intervals (tests/support/mpfr_interval.hpp), that the
// enclosures meet the surface and satisfy the reflection law.
#define BOOST_TEST_MODULE ellipsoid
#include <boost/test/unit_test.hpp>

#include <gmpxx.h>
#include <mpfr.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "alhazen/alhazen.hpp"
#include "alhazen/ellipsoid.hpp"
#include "datasets/families.hpp"
#include "core/interval.hpp"
#include "ellipsoid/ell_certify.hpp"
#include "ellipsoid/ell_filter.hpp"
#include "ellipsoid/ell_internal.hpp"
#include "support/ellipsoid_enclosure.hpp"
#include "support/exact_input.hpp"
#include "support/mpfr_interval.hpp"
#include "support/random.hpp"

using namespace alhazen;
using alhazen_test::Ival;

namespace {

Number num(const char* t) {
    NumberParse p = parse_number(t);
    BOOST_REQUIRE_MESSAGE(p.ok, t);
    return p.value;
}

EllipsoidQuery eq(const char* sx, const char* sy, const char* sz, const char* lx, const char* ly, const char* lz,
                  const char* a, const char* b, const char* c) {
    EllipsoidQuery q;
    q.s = {num(sx), num(sy), num(sz)};
    q.l = {num(lx), num(ly), num(lz)};
    q.axes = {num(a), num(b), num(c)};
    return q;
}

EllipsoidQuery from_sphere(const Query& s) {
    EllipsoidQuery q;
    q.s = s.s;
    q.l = s.l;
    q.center = s.center;
    q.axes = {s.radius, s.radius, s.radius};
    return q;
}

mpq_class Q(const std::string& text) {
    NumberParse p = parse_number(text);
    BOOST_REQUIRE_MESSAGE(p.ok, text);
    return alhazen_test::to_q(p.value);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
// One ulp at x: the larger gap to a neighbouring double.
double ulp_of(double x) {
    return std::fmax(std::fabs(std::nextafter(x, INFINITY) - x), std::fabs(x - std::nextafter(x, -INFINITY)));
}

}  // namespace

// ---- 1. The sphere is the ellipsoid A = B = C3: status, flags and rounded N identical ----------
BOOST_AUTO_TEST_CASE(sphere_families_identical) {
    long compared = 0, reflecting = 0, undecided = 0;
    for (datasets::Family f : datasets::all_families()) {
        const long per_family = alhazen_test::iterations(6);  // ALHAZEN_TEST_MULTIPLIER scales it
        for (std::uint64_t i = 0; i < static_cast<std::uint64_t>(per_family); ++i) {
            const Query q = to_query(datasets::make_case(f, 13, i));
            const EllipsoidQuery e = from_sphere(q);
            const std::string what = std::string(datasets::family_name(f)) + " #" + std::to_string(i);
            BOOST_TEST_CONTEXT(what) {
                const Classification cs = classify(q), ce = classify_ellipsoid(e);
                BOOST_TEST(int(cs.status) == int(ce.status));
                BOOST_TEST(cs.flags.bits == ce.flags.bits);
                const Result rs = solve(q, Path::certified);
                const Result re = solve_ellipsoid(e, Path::certified);
                if (re.classification.flags.has(Flag::undecided)) {
                    // The documented "undecided" outcome (docs/ellipsoid.md §6): allowed only on the
                    // families built a few ulps from the grazing boundary, counted and printed; the
                    // status and the other flags are still exact, N is NaN.
                    const std::string fam = datasets::family_name(f);
                    const bool near_grazing = fam == "shadow_boundary_near" || fam == "on_sphere_near";
                    BOOST_TEST(near_grazing, "undecided");
                    BOOST_TEST(int(rs.classification.status) == int(re.classification.status));
                    BOOST_TEST((rs.classification.flags.bits | static_cast<std::uint16_t>(Flag::undecided)) ==
                               re.classification.flags.bits);
                    BOOST_TEST((std::isnan(re.n[0]) && std::isnan(re.n[1]) && std::isnan(re.n[2])));
                    ++undecided;
                    std::printf("undecided: %s\n", what.c_str());
                    continue;
                }
                BOOST_TEST(int(rs.classification.status) == int(re.classification.status));
                BOOST_TEST(rs.classification.flags.bits == re.classification.flags.bits);
                if (rs.classification.status == Status::reflects) {
                    ++reflecting;
                    for (int k = 0; k < 3; ++k)
                        BOOST_TEST(same_bits(rs.n[k], re.n[k]), "N_" << k << " " << rs.n[k] << " vs " << re.n[k]);
                }
                const FastResult fe = solve_ellipsoid_fast(e);
                BOOST_TEST(int(fe.classification.status) == int(cs.status));
                BOOST_TEST(fe.classification.flags.bits == cs.flags.bits);
                ++compared;
            }
        }
    }
    std::printf("sphere identity: %ld records compared (%ld reflecting) over %zu families; %ld undecided\n", compared,
                reflecting, datasets::all_families().size(), undecided);
    BOOST_TEST(undecided <= compared / 100);
}

// ---- 2. Hand-derived cases on the ellipsoid (3, 2, 1) at the origin ------------------------------
BOOST_AUTO_TEST_CASE(hand_cases) {
    // S, L on the positive x axis: the axis is a normal line at (3, 0, 0); N = (3, 0, 0)
    // (N_y = N_z = 0 by the symmetries y -> -y, z -> -z and uniqueness; N_x = 3 the foot).
    {
        const Result r = solve_ellipsoid(eq("5", "0", "0", "7", "0", "0", "3", "2", "1"));
        BOOST_TEST(int(r.classification.status) == int(Status::reflects));
        BOOST_TEST(r.classification.flags.has(Flag::parallel));
        BOOST_TEST(r.n[0] == 3.0);
        BOOST_TEST(r.n[1] == 0.0);
        BOOST_TEST(r.n[2] == 0.0);
    }
    // S = L = (0, 5, 0): the nearest point (0, 2, 0).
    {
        const Result r = solve_ellipsoid(eq("0", "5", "0", "0", "5", "0", "3", "2", "1"));
        BOOST_TEST(r.classification.flags.has(Flag::receiver_at_light));
        BOOST_TEST(r.n[0] == 0.0);
        BOOST_TEST(r.n[1] == 2.0);
        BOOST_TEST(r.n[2] == 0.0);
    }
    // S = (-4, 3, 0), L = (4, 3, 0): the mirror x -> -x swaps S and L, so N_x = 0; N = (0, 2, 0),
    // whose tangent plane y = 2 has both points above it.
    {
        const Result r = solve_ellipsoid(eq("-4", "3", "0", "4", "3", "0", "3", "2", "1"));
        BOOST_TEST(r.classification.flags.empty());
        BOOST_TEST(r.n[0] == 0.0);
        BOOST_TEST(r.n[1] == 2.0);
        BOOST_TEST(r.n[2] == 0.0);
    }
    // Grazing: T = (9/5, 8/5, 0) is on the surface (9/25 + 16/25 = 1), its normal D T =
    // (1/5, 2/5, 0) is orthogonal to w = (2, -1, 0); L = T - w, S = T + w: the segment touches E
    // at T only.  N = T exactly.
    {
        const Result r = solve_ellipsoid(eq("19/5", "3/5", "0", "-1/5", "13/5", "0", "3", "2", "1"));
        BOOST_TEST(int(r.classification.status) == int(Status::reflects));
        BOOST_TEST(r.classification.flags.has(Flag::grazing));
        BOOST_TEST(r.n_exact);
        BOOST_TEST(r.enclosure[0].lo == "9/5");
        BOOST_TEST(r.enclosure[1].lo == "8/5");
        // S moved off the tangent line, towards the body: shadowed; away from it: reflects, not grazing.
        BOOST_TEST(int(classify_ellipsoid(eq("19/5", "1/2", "0", "-1/5", "13/5", "0", "3", "2", "1")).status) ==
                   int(Status::shadowed));
        const Classification c = classify_ellipsoid(eq("19/5", "7/10", "0", "-1/5", "13/5", "0", "3", "2", "1"));
        BOOST_TEST(int(c.status) == int(Status::reflects));
        BOOST_TEST(!c.flags.has(Flag::grazing));
    }
    // A common normal line: T = (9/5, 8/5, 0), normal n = (1/5, 2/5, 0); L = T + 5n = (14/5, 18/5, 0),
    // S = T + 10n = (19/5, 28/5, 0): the ray from L along -n reflects back along n; N = T.
    {
        const Result r = solve_ellipsoid(eq("19/5", "28/5", "0", "14/5", "18/5", "0", "3", "2", "1"));
        BOOST_TEST(r.classification.flags.empty());
        BOOST_TEST(same_bits(r.n[0], 1.8));
        BOOST_TEST(same_bits(r.n[1], 1.6));
        BOOST_TEST(r.n[2] == 0.0);
    }
    // A rational N not fixed by a symmetry (Lemma E5): on (1,2,3), S = (7,0,-8), L = (4,0,4):
    // N = (1,0,0) (normal (1,0,0); L - N = (3,0,4) and S - N = (6,0,-8) make equal angles with it,
    // 3/5 = 6/10, on opposite sides).  N_z = 0 is a rounding boundary: decided exactly.
    {
        const Result r = solve_ellipsoid(eq("7", "0", "-8", "4", "0", "4", "1", "2", "3"));
        BOOST_TEST(r.n_exact);
        BOOST_TEST(r.n[0] == 1.0);
        BOOST_TEST(r.n[2] == 0.0);
        BOOST_TEST(r.enclosure[2].lo == "0");
    }
    // The fast path rounds C + X once: N_x = C_x = 1/10 by symmetry, RN(1/10) = 0x1.999999999999ap-4.
    {
        EllipsoidQuery q = eq("0.1", "1", "5", "0.1", "3", "5", "3", "2", "1");
        q.center = {num("0.1"), num("0"), num("0")};
        BOOST_TEST(same_bits(solve_ellipsoid_fast(q).n[0], 0.1));
    }
    // Shadowed through the body; invalid light inside; receiver inside.
    BOOST_TEST(int(classify_ellipsoid(eq("-5", "0.1", "0", "5", "0", "0", "3", "2", "1")).status) ==
               int(Status::shadowed));
    {
        const Classification c = classify_ellipsoid(eq("0.5", "0", "0", "1", "0", "0", "3", "2", "1"));
        BOOST_TEST(int(c.status) == int(Status::invalid));
        BOOST_TEST(c.flags.has(Flag::light_not_outside));
        BOOST_TEST(c.flags.has(Flag::receiver_inside));
        BOOST_TEST(c.flags.has(Flag::parallel));
    }
    // Receiver on the surface at the pole (0, 0, 1): L = (0, 1, 5) sees it (s.D.l = 5 >= 1): N = S;
    // L = (0, 3, 0.5): s.D.l = 1/2 < 1, shadowed.
    {
        const Result r = solve_ellipsoid(eq("0", "0", "1", "0", "1", "5", "3", "2", "1"));
        BOOST_TEST(r.classification.flags.has(Flag::receiver_on_sphere));
        BOOST_TEST(r.n_exact);
        BOOST_TEST(r.n[2] == 1.0);
        BOOST_TEST(int(classify_ellipsoid(eq("0", "0", "1", "0", "3", "0.5", "3", "2", "1")).status) ==
                   int(Status::shadowed));
    }
    // A zero semi-axis: bad_radius, invalid; a negative one too.
    BOOST_TEST(classify_ellipsoid(eq("5", "0", "0", "7", "0", "0", "3", "0", "1")).flags.has(Flag::bad_radius));
    BOOST_TEST(int(classify_ellipsoid(eq("5", "0", "0", "7", "0", "0", "3", "-2", "1")).status) ==
               int(Status::invalid));
    // Bad input: NaN names the field; bits out of range.
    {
        EllipsoidQuery q = eq("5", "0", "0", "7", "0", "0", "3", "2", "1");
        q.axes[1] = Number(std::nan(""));
        BOOST_CHECK_EXCEPTION(classify_ellipsoid(q), std::invalid_argument, [](const std::invalid_argument& e) {
            return std::string(e.what()).find("input b is NaN") != std::string::npos;
        });
        SolveOptions o;
        o.bits = 0;
        BOOST_CHECK_THROW(solve_ellipsoid(eq("5", "0", "0", "7", "0", "0", "3", "2", "1"), Path::certified, o),
                          std::invalid_argument);
    }
}

BOOST_AUTO_TEST_CASE(datums) {
    Point w, g;
    BOOST_REQUIRE(ellipsoid_datum("wgs84", w));
    BOOST_REQUIRE(ellipsoid_datum("grs80", g));
    BOOST_TEST(!ellipsoid_datum("clarke1866", g) == true);
    BOOST_REQUIRE(ellipsoid_datum("grs80", g));
    // b = a (1 - f), f = 1/298.257223563 (WGS84), 1/298.257222101 (GRS80), by hand in rationals.
    const mpq_class a(6378137);
    const mpq_class fw = 1 / Q("298.257223563"), fg = 1 / Q("298.257222101");
    BOOST_TEST(alhazen_test::to_q(w[0]) == a);
    BOOST_TEST(alhazen_test::to_q(w[1]) == a);
    BOOST_TEST(alhazen_test::to_q(w[2]) == a * (1 - fw));
    BOOST_TEST(alhazen_test::to_q(g[2]) == a * (1 - fg));
    BOOST_TEST(std::fabs(w[2].as_double() - 6356752.314245) < 1e-6);  // the published value of b
}

// ---- 4. Derived quantities -------------------------------------------------------------------
BOOST_AUTO_TEST_CASE(derived_quantities) {
    // The mirror pair on (3,2,1): N = (0,2,0), u = (4,1,0)/sqrt(17), n = (0,1,0): elevation
    // asin(1/sqrt 17), excess delay 2 sqrt(17) - 8, reflected (-4,1,0)/sqrt(17); not a body of
    // revolution, so no geodetic coordinates.
    {
        const EllipsoidQuery q = eq("-4", "3", "0", "4", "3", "0", "3", "2", "1");
        const DerivedQuantities d = ellipsoid_derived(q, solve_ellipsoid(q).n);
        const double r17 = std::sqrt(17.0);
        BOOST_TEST(std::fabs(d.elevation_deg - std::asin(1 / r17) * 180 / M_PI) < 1e-12);
        BOOST_TEST(std::fabs(d.excess_delay - (2 * r17 - 8)) < 1e-14);
        BOOST_TEST(d.normal[1] == 1.0);
        BOOST_TEST(std::fabs(d.reflected[0] + 4 / r17) < 1e-15);
        BOOST_TEST(std::fabs(d.reflected[1] - 1 / r17) < 1e-15);
        BOOST_TEST(!d.geodetic);
    }
    // Normal incidence on the x axis: elevation 90 degrees, excess delay 4 + 2 - 2 = 4.
    {
        const EllipsoidQuery q = eq("5", "0", "0", "7", "0", "0", "3", "2", "1");
        const DerivedQuantities d = ellipsoid_derived(q, solve_ellipsoid(q).n);
        BOOST_TEST(std::fabs(d.elevation_deg - 90.0) < 1e-12);
        BOOST_TEST(d.excess_delay == 4.0);
        BOOST_TEST(d.reflected[0] == 1.0);
    }
    // WGS84, the worked example: latitude against the classical iterative conversion of
    // Cartesian to geodetic coordinates (long double, h -> 0 since N is on the surface).
    {
        Point w;
        BOOST_REQUIRE(ellipsoid_datum("wgs84", w));
        EllipsoidQuery q;
        q.s = {num("5.18881e6"), num("9.14927e5"), num("4.42109e6")};
        q.l = {num("1.43214e7"), num("-5.21256e6"), num("2.17657e7")};
        q.axes = w;
        const Result r = solve_ellipsoid(q);
        const DerivedQuantities d = ellipsoid_derived(q, r.n);
        BOOST_REQUIRE(d.geodetic);
        const long double a = 6378137.0L, f = 1.0L / 298.257223563L, e2 = f * (2 - f);
        const long double x = r.n[0], y = r.n[1], z = r.n[2], p = std::hypot(x, y);
        long double lat = std::atan2(z, p * (1 - e2)), h = 0;
        for (int it = 0; it < 10; ++it) {
            const long double Nr = a / std::sqrt(1 - e2 * std::sin(lat) * std::sin(lat));
            h = p / std::cos(lat) - Nr;
            lat = std::atan2(z, p * (1 - e2 * Nr / (Nr + h)));
        }
        BOOST_TEST(std::fabs(d.lat_deg - static_cast<double>(lat * 180 / 3.14159265358979323846L)) < 1e-11);
        BOOST_TEST(std::fabs(d.lon_deg - std::atan2(r.n[1], r.n[0]) * 180 / M_PI) < 1e-12);
        BOOST_TEST(std::fabs(static_cast<double>(h)) < 1e-6);  // N is on the surface
        // The reflection law in the derived directions: u and the reflected ray make the same
        // angle with the normal (elevation from either side).
        double vn = 0;
        for (int i = 0; i < 3; ++i) vn += d.reflected[i] * d.normal[i];
        BOOST_TEST(std::fabs(std::asin(vn) * 180 / M_PI - d.elevation_deg) < 1e-10);
    }
}

// ---- 5. The floating-point filter (docs/ellipsoid.md §9) against the MPFR-only path ------------
// Each query is solved twice: Path::certified (the double-double Krawczyk filter, falling back to
// MPFR) and Path::exact (the MPFR method alone, which never runs the filter).  Status, flags,
// rounded N and n_exact must be identical; each enclosure must contain N, so the two enclosures
// of a coordinate must intersect, and the filter's must have width <= 2^-bits.  The fast path must
// give the certified N (the same double-double approximation) and never NaN on a reflecting query.
namespace {

mpq_class endpoint_q(const Endpoint& e) {
    NumberParse p = parse_number(e.text());
    BOOST_REQUIRE_MESSAGE(p.ok, e.text());
    return alhazen_test::to_q(p.value);
}

struct FilterCounts {
    long compared = 0, reflecting = 0, by_filter = 0, continued = 0;
};

void compare_paths(const EllipsoidQuery& e, const std::string& what, int bits, FilterCounts& fc) {
    BOOST_TEST_CONTEXT(what) {
        SolveOptions opt;
        opt.bits = bits;
        CertifiedStats st;
        Result rc, rx;
        rx = solve_ellipsoid(e, Path::exact, opt);
        if (rx.classification.flags.has(Flag::undecided)) return;  // §6: no N to compare
        rc = solve_ellipsoid(e, Path::certified, opt, &st);
        ++fc.compared;
        BOOST_TEST(st.queries == 1u);
        BOOST_TEST(int(rc.classification.status) == int(rx.classification.status));
        BOOST_TEST(rc.classification.flags.bits == rx.classification.flags.bits);
        BOOST_TEST(rc.n_exact == rx.n_exact);
        const FastResult fr = solve_ellipsoid_fast(e);
        BOOST_TEST(int(fr.classification.status) == int(rx.classification.status));
        BOOST_TEST(fr.classification.flags.bits == rx.classification.flags.bits);
        if (rx.classification.status != Status::reflects) return;
        ++fc.reflecting;
        // Answered by the filter (steps 1-5, or continued in MPFR from its point: step 6).
        const bool filtered = st.solve_fallbacks == 0 && st.classify_fallbacks == 0;
        fc.by_filter += filtered;
        fc.continued += static_cast<long>(st.continued);
        BOOST_TEST(st.continued + st.solve_fallbacks <= 1u);
        for (int k = 0; k < 3; ++k) {
            BOOST_TEST(same_bits(rc.n[k], rx.n[k]), "N_" << k << " " << rc.n[k] << " vs " << rx.n[k]);
            BOOST_TEST(std::isfinite(fr.n[k]));
            // The fast path rounds the double-double point that steps 4-5 certify; where step 6 was
            // needed that point did not decide, and the fast N is checked to 1 ulp.
            if (filtered && st.continued == 0) BOOST_TEST(same_bits(fr.n[k], rc.n[k]), "fast N_" << k);
            if (st.continued) BOOST_TEST(std::fabs(fr.n[k] - rc.n[k]) <= ulp_of(rc.n[k]), "fast N_" << k);
            const mpq_class clo = endpoint_q(rc.enclosure[k].lo), chi = endpoint_q(rc.enclosure[k].hi);
            const mpq_class xlo = endpoint_q(rx.enclosure[k].lo), xhi = endpoint_q(rx.enclosure[k].hi);
            BOOST_TEST(clo <= chi);
            BOOST_TEST((clo <= xhi && xlo <= chi), "enclosures of N_" << k << " are disjoint");
            mpq_class w = chi - clo, lim(1);
            mpq_div_2exp(lim.get_mpq_t(), lim.get_mpq_t(), static_cast<mp_bitcnt_t>(bits));
            BOOST_TEST(w <= lim);
        }
        // A box from step 6's continuation is also checked against §1 in the suite's own
        // intervals (on the surface, the reflection law), not only against the MPFR path's box.
        if (st.continued && !e.l_is_direction)
            alhazen_test::check_enclosure(e, rc, bits, !rc.classification.flags.has(Flag::grazing));
    }
}

}  // namespace

BOOST_AUTO_TEST_CASE(filter_matches_mpfr_path) {
    Point wgs;
    BOOST_REQUIRE(ellipsoid_datum("wgs84", wgs));
    // GNSS geometry on WGS84 (the filter's target): it must answer nearly all of it itself.
    FilterCounts gnss;
    const long per_gnss = alhazen_test::iterations(60);
    for (datasets::Family f : {datasets::Family::gnss_leo, datasets::Family::gnss_aircraft, datasets::Family::gnss_surface,
                               datasets::Family::gnss_offcenter}) {
        for (std::uint64_t i = 0; i < static_cast<std::uint64_t>(per_gnss); ++i) {
            const Query q = to_query(datasets::make_case(f, 17, i));
            EllipsoidQuery e = from_sphere(q);
            e.axes = wgs;
            compare_paths(e, std::string("wgs84 ") + datasets::family_name(f) + " #" + std::to_string(i), i % 4 ? 64 : 20,
                          gnss);
        }
    }
    std::printf("filter vs MPFR, GNSS on WGS84: %ld compared, %ld reflecting, %ld answered by the filter\n",
                gnss.compared, gnss.reflecting, gnss.by_filter);
    BOOST_TEST(gnss.reflecting >= gnss.compared / 3);
    BOOST_TEST(gnss.by_filter * 100 >= gnss.reflecting * 98);
    // Every family on a mildly triaxial ellipsoid (semi-axes R, R (1 - 2^-7), R (1 + 2^-6)): the
    // degenerate and extreme families exercise the filter's declines (each must still agree).
    FilterCounts all;
    for (datasets::Family f : datasets::all_families()) {
        for (std::uint64_t i = 0; i < static_cast<std::uint64_t>(alhazen_test::iterations(4)); ++i) {
            const Query q = to_query(datasets::make_case(f, 19, i));
            EllipsoidQuery e = from_sphere(q);
            const double r = q.radius.as_double();
            e.axes = {Number(r), Number(r - std::ldexp(r, -7)), Number(r + std::ldexp(r, -6))};
            compare_paths(e, std::string("triaxial ") + datasets::family_name(f) + " #" + std::to_string(i), 64, all);
        }
    }
    std::printf("filter vs MPFR, all families triaxial: %ld compared, %ld reflecting, %ld answered by the filter\n",
                all.compared, all.reflecting, all.by_filter);
    BOOST_TEST(all.by_filter > 0);
}

// Near-horizon geometry on WGS84, where the double-double enclosure of §9 step 5 is too wide at
// 64 bits (Y ~ 1/mu magnifies F's rounding bound) and the filter continues in MPFR from its
// point (step 6).  Each query is built so that its answer is known to reflect: N0 is a point of
// WGS84 at geodetic latitude phi and longitude lam (N0 = (r cos phi cos lam, r cos phi sin lam,
// r (1 - e^2) sin phi), r = a / sqrt(1 - e^2 sin^2 phi)), whose outward normal is
// n = (cos phi cos lam, cos phi sin lam, sin phi); with t a unit tangent at N0,
// L = N0 + 2e7 (cos th t + sin th n) and S = N0 + rho (-cos th t + sin th n) are mirror images
// in the normal line, so the reflection law holds at N0 with elevation th, and both lie strictly
// above the tangent plane (th > 0), which supports E: the segment misses int E (Theorem E1).  (S
// and L are rounded to doubles, so N is only near N0: the test compares with Path::exact, not
// with N0.)  Status, flags, rounded N, n_exact and the enclosures are checked as above.
BOOST_AUTO_TEST_CASE(filter_continues_near_horizon) {
    Point wgs;
    BOOST_REQUIRE(ellipsoid_datum("wgs84", wgs));
    const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2 - f);
    std::mt19937_64 rng(alhazen_test::test_seed("filter_continues_near_horizon", 29));
    std::uniform_real_distribution<double> U(0.0, 1.0);
    FilterCounts fc;
    long built = 0;
    for (long k = 0; k < alhazen_test::iterations(24); ++k) {
        const double phi = (U(rng) * 170 - 85) * M_PI / 180, lam = (U(rng) * 360 - 180) * M_PI / 180;
        const double az = U(rng) * 2 * M_PI;
        // elevations 0.0002-0.05 degrees (log-uniform: the GNSS queries that needed step 6 had
        // 0.0001-0.034), receivers 20-3000 km from N0 along the ray
        const double th = 0.0002 * std::pow(250.0, U(rng)) * M_PI / 180, rho = 2e4 * std::pow(150.0, U(rng));
        const double r = a / std::sqrt(1 - e2 * std::sin(phi) * std::sin(phi));
        const double N0[3] = {r * std::cos(phi) * std::cos(lam), r * std::cos(phi) * std::sin(lam),
                              r * (1 - e2) * std::sin(phi)};
        const double n[3] = {std::cos(phi) * std::cos(lam), std::cos(phi) * std::sin(lam), std::sin(phi)};
        const double east[3] = {-std::sin(lam), std::cos(lam), 0.0};
        const double north[3] = {-std::sin(phi) * std::cos(lam), -std::sin(phi) * std::sin(lam), std::cos(phi)};
        EllipsoidQuery e;
        e.axes = wgs;
        for (int i = 0; i < 3; ++i) {
            const double t = std::cos(az) * east[i] + std::sin(az) * north[i];
            e.l[i] = Number(N0[i] + 2e7 * (std::cos(th) * t + std::sin(th) * n[i]));
            e.s[i] = Number(N0[i] + rho * (-std::cos(th) * t + std::sin(th) * n[i]));
        }
        BOOST_TEST(int(classify_ellipsoid(e).status) == int(Status::reflects));
        ++built;
        compare_paths(e, "near horizon #" + std::to_string(k), 64, fc);
    }
    // Queries of the GNSS families (seed 11) whose double-double enclosure was too wide at 64
    // bits (they fell back to the whole MPFR path before step 6).
    const double cases[][6] = {
        // gnss_leo #2836, gnss_leo #5611, gnss_aircraft #9432, gnss_aircraft #11272, gnss_surface #102, gnss_surface #2368
        {0x1.40aff980ccc0ep+22, 0x1.01d406dbf0f4bp+21, 0x1.e02b9b5e0092bp+21, -0x1.13387f0a52d34p+24, -0x1.ecab4e1d1d7b2p+21, 0x1.243a334525693p+24},
        {0x1.9a5b33218fbe5p+22, -0x1.21ea6185ba10ep+20, 0x1.b5e4b77ed7306p+18, -0x1.e0c542e90c91ep+22, -0x1.1535538f29c8ap+24, 0x1.0eece4b8d2cbfp+24},
        {-0x1.e194f0b196a0ep+21, 0x1.a54c093531873p+21, 0x1.bbcf3cac688dep+21, 0x1.6efe535aeeccp+22, 0x1.7860842c92927p+24, -0x1.e04f6c5d0f4f3p+22},
        {0x1.784641db16acdp+22, 0x1.f2c88bee9fbbap+18, 0x1.7ccbeedb54701p+20, 0x1.2a758c50d3c0ap+21, -0x1.1682acdc3544fp+24, 0x1.24c43c0080d4ap+24},
        {0x1.7e3e5abbdfeecp+21, 0x1.cf2bdef9d6747p+21, -0x1.ee2d7e29e9017p+21, 0x1.742624730a1a7p+24, -0x1.4356067c29fe3p+23, -0x1.bb864fcb47c8fp+17},
        {0x1.7d0d3f74f5a2fp+21, -0x1.1b599653fbf64p+21, 0x1.3481f8d7e7a9ep+22, -0x1.3857f0ac4d3c9p+24, -0x1.12e7bb00a1a61p+23, 0x1.b64ef5286c2bfp+23}
    };
    for (const auto& c : cases) {
        EllipsoidQuery e;
        e.axes = wgs;
        for (int i = 0; i < 3; ++i) {
            e.s[i] = Number(c[i]);
            e.l[i] = Number(c[3 + i]);
        }
        compare_paths(e, "gnss near horizon", 64, fc);
    }
    std::printf("near horizon on WGS84: %ld compared, %ld reflecting, %ld by the filter, %ld of them continued in MPFR\n",
                fc.compared, fc.reflecting, fc.by_filter, fc.continued);
    BOOST_TEST(fc.compared == built + static_cast<long>(sizeof cases / sizeof cases[0]));
    BOOST_TEST(fc.continued > 0);  // the step is exercised
    BOOST_TEST(fc.by_filter == fc.reflecting);  // none needed the whole MPFR path
}

// §9 step 6's seeded certifier: Krawczyk's test accepts any centre, so any seed either
// certifies or falls back to Newton's method from there (Certifier::certify), and whatever it
// certifies encloses N: its enclosure must meet the MPFR path's.  Seeds: the filter's own point,
// that point moved by 2^-30 relative (one Newton step does not reach the box's precision), and a
// point far off (X at 0.9 of the filter's point, mu = 1).
BOOST_AUTO_TEST_CASE(certify_from_any_seed) {
    Point wgs;
    BOOST_REQUIRE(ellipsoid_datum("wgs84", wgs));
    long certified = 0, far = 0;
    for (std::uint64_t i = 0; i < 3; ++i) {
        EllipsoidQuery e = from_sphere(to_query(datasets::make_case(datasets::Family::gnss_leo, 31, i)));
        e.axes = wgs;
        ellipsoid::DoubleSetup ds;
        Classification c;
        BOOST_REQUIRE(ellipsoid::make_double_setup(e, ds));
        if (!ellipsoid::classify_double(ds, c) || c.status != Status::reflects) continue;
        ellipsoid::KktPoint m;
        BOOST_REQUIRE(ellipsoid::approximate_dd(ds, m));
        const Result rx = solve_ellipsoid(e, Path::exact);
        const ellipsoid::ExactSetup st = ellipsoid::make_setup(e, false);
        const long shift = std::ilogb(ds.up) - st.e;
        for (int seed = 0; seed < 3; ++seed) {
            double hi[3], lo[3];
            for (int k = 0; k < 3; ++k) {
                hi[k] = seed == 2 ? 0.9 * m.x[k].h : m.x[k].h * (seed == 1 ? 1 + 0x1p-30 : 1.0);
                lo[k] = seed == 0 ? m.x[k].l : 0.0;
            }
            ellipsoid::Certifier cert(st);
            const bool ok = cert.certify_from(hi, lo, seed == 2 ? 1.0 : m.mu, shift, 64);
            if (seed < 2) BOOST_TEST(ok, "query " << i << " seed " << seed);
            if (!ok) continue;
            ++certified;
            far += seed == 2;
            for (int k = 0; k < 3; ++k) {
                core::MpfrVar a(256), b(256);
                cert.get(k, a, b);
                const mpq_class xlo = endpoint_q(rx.enclosure[k].lo), xhi = endpoint_q(rx.enclosure[k].hi);
                BOOST_TEST((mpfr_cmp_q(a, xhi.get_mpq_t()) <= 0 && mpfr_cmp_q(b, xlo.get_mpq_t()) >= 0),
                           "query " << i << " seed " << seed << ": enclosures of N_" << k << " are disjoint");
            }
        }
    }
    std::printf("certify_from: %ld seeded certificates (of 3 seeds on each reflecting query), %ld from the far seed\n",
                certified, far);
    BOOST_TEST(certified >= 2);
}

// The one query of the GNSS benchmark (gnss_leo, seed 7, #228) where the fast path of before
// returned NaN: its double Newton iteration converged, but its test for evidence of quadratic
// convergence (ell_approx.hpp) rejected the value.  The fast path now finishes with a
// double-double step (never that test), and falls back to the certified N rather than NaN.
BOOST_AUTO_TEST_CASE(fast_path_never_nan) {
    Point wgs;
    BOOST_REQUIRE(ellipsoid_datum("wgs84", wgs));
    EllipsoidQuery e;
    e.s = {Number(-0x1.d2239df46f9efp+18), Number(-0x1.aef0e3709201ep+21), Number(0x1.6769f54b3979fp+22)};
    e.l = {Number(0x1.77d903e6fa53cp+24), Number(-0x1.101efaedcd51dp+23), Number(-0x1.1f7746f117d43p+22)};
    e.axes = wgs;
    const Result rx = solve_ellipsoid(e, Path::exact);
    BOOST_REQUIRE(int(rx.classification.status) == int(Status::reflects));
    const FastResult fr = solve_ellipsoid_fast(e);
    for (int k = 0; k < 3; ++k) BOOST_TEST(same_bits(fr.n[k], rx.n[k]), "N_" << k << " " << fr.n[k] << " vs " << rx.n[k]);
}

// Both instantiations of the filter's double-double stages (with and without FMA; the CPU picks
// one at run time, so the other is checked here): on GNSS geometry each certifies, and its
// enclosures round to the MPFR path's N (computed without the filter).
BOOST_AUTO_TEST_CASE(filter_instantiations_agree) {
    Point wgs;
    BOOST_REQUIRE(ellipsoid_datum("wgs84", wgs));
    long certified[2] = {0, 0}, reflecting = 0;
    for (std::uint64_t i = 0; i < static_cast<std::uint64_t>(alhazen_test::iterations(40)); ++i) {
        const Query q = to_query(datasets::make_case(datasets::Family::gnss_leo, 23, i));
        EllipsoidQuery e = from_sphere(q);
        e.axes = wgs;
        ellipsoid::DoubleSetup ds;
        Classification c;
        BOOST_REQUIRE(ellipsoid::make_double_setup(e, ds));
        BOOST_REQUIRE(ellipsoid::classify_double(ds, c));
        if (c.status != Status::reflects) continue;
        ++reflecting;
        SolveOptions o;
        o.want_enclosure = false;
        const Result rx = solve_ellipsoid(e, Path::exact, o);
        for (int fma = 0; fma < 2; ++fma) {
            ellipsoid::KktPoint m;
            std::array<paths::DI, 3> n;
            if (!ellipsoid::approximate_dd(ds, m, fma == 1) || !ellipsoid::certify_dd(ds, m, n, fma == 1)) continue;
            bool same = true;
            for (int k = 0; k < 3; ++k) {
                double v = 0;
                if (paths::di_round_nearest(n[k], v)) same = same && same_bits(v, rx.n[k]);
                // an enclosure always contains N: the MPFR N is within one rounding of its midpoint
                const double mid = n[k].m.h + n[k].m.l;
                BOOST_TEST(std::fabs(mid - rx.n[k]) <= std::fabs(std::nextafter(rx.n[k], 0.0) - rx.n[k]));
            }
            BOOST_TEST(same, "#" << i << " fma " << fma);
            ++certified[fma];
        }
    }
    std::printf("filter instantiations: %ld reflecting, certified %ld (generic) and %ld (FMA if the CPU has it)\n",
                reflecting, certified[0], certified[1]);
    BOOST_TEST(certified[0] * 100 >= reflecting * 98);
    BOOST_TEST(certified[1] * 100 >= reflecting * 98);
}
