// Tests of the certified path's continuation in MPFR (src/paths/continuation.cpp, docs/paths.md
// "Certified path" step 8): where the double-double certificate holds but a coordinate's
// enclosure is too wide for 2^-bits (huge |N|: extreme_large; a far centre: extreme_offset; any
// query at bits > 100) or its rounding test declines (near-degenerate families), the answer is
// continued from the certified box; the parallel and pole closed forms' coordinates too wide
// for 2^-bits are enclosed again in MPFR.  Every continued answer is compared with the exact path
// (Path::exact, solve_exact): status, flags, the rounded N and n_exact bit for bit; each
// enclosure contains the exact N (exact sign tests at its endpoints, core/exact_solver.hpp), has
// width <= 2^-bits (GMP) and meets the exact path's enclosure.  A continued answer is counted in
// CertifiedStats::continued and never as a fallback.  Seeded (printed; ALHAZEN_TEST_SEED).
#define BOOST_TEST_MODULE paths_continuation
#include <boost/test/unit_test.hpp>

#include <gmpxx.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "alhazen/alhazen.hpp"
#include "core/exact_solver.hpp"
#include "datasets/families.hpp"
#include "core/exact_number.hpp"
#include "paths/paths_internal.hpp"
#include "support/exact_input.hpp"
#include "support/random.hpp"

using namespace alhazen;

namespace {

struct Tally {
    long cases = 0, continued = 0, fallbacks = 0, checked = 0, irrationality = 0;
};

// Certified (counted) vs exact for q; a continued answer's enclosures are checked exactly.
void compare(const Query& q, const SolveOptions& opt, const std::string& what, Tally& t, bool generic_instance) {
    CertifiedStats st;
    const Result c = generic_instance ? paths::solve_certified_generic(q, opt, &st) : solve_certified(q, opt, &st);
    const Result e = solve_exact(q, opt);
    ++t.cases;
    t.continued += static_cast<long>(st.continued);
    t.fallbacks += static_cast<long>(st.solve_fallbacks);
    t.irrationality += static_cast<long>(st.fallbacks(FallbackReason::irrationality));
    BOOST_TEST_CONTEXT(what) {
        BOOST_TEST(st.queries == 1u);
        BOOST_TEST(st.continued + st.solve_fallbacks <= 1u);  // a continued answer is no fallback
        BOOST_TEST(int(c.classification.status) == int(e.classification.status));
        BOOST_TEST(c.classification.flags.bits == e.classification.flags.bits);
        BOOST_TEST(std::memcmp(c.n.data(), e.n.data(), sizeof(double) * 3) == 0,
                   "N " << c.n[0] << " " << c.n[1] << " " << c.n[2] << " vs " << e.n[0] << " " << e.n[1] << " "
                        << e.n[2]);
        BOOST_TEST(c.n_exact == e.n_exact);
        if (st.continued == 0 || !opt.want_enclosure) return;
        ++t.checked;
        core::ExactSolution sol = core::exact_solution(q);
        const mpq_class width = mpq_class(1) / mpq_class(mpz_class(1) << opt.bits);
        for (int i = 0; i < 3; ++i) {
            const auto lo = alhazen_test::parse_exact_text(c.enclosure[i].lo);
            const auto hi = alhazen_test::parse_exact_text(c.enclosure[i].hi);
            const auto elo = alhazen_test::parse_exact_text(e.enclosure[i].lo);
            const auto ehi = alhazen_test::parse_exact_text(e.enclosure[i].hi);
            if (!lo || !hi || !elo || !ehi) {
                BOOST_ERROR("unparsable enclosure " << c.enclosure[i].lo << " " << c.enclosure[i].hi);
                continue;
            }
            if (c.enclosure[i].lo == c.enclosure[i].hi) {  // N_i = C_i exactly: the exact path's point
                BOOST_TEST(e.enclosure[i].lo == c.enclosure[i].lo);
                continue;
            }
            BOOST_TEST((*lo <= *hi && *hi - *lo <= width), "width of [" << c.enclosure[i].lo << ", " << c.enclosure[i].hi << "]");
            BOOST_TEST((core::coordinate_sign(sol, i, *lo) >= 0 && core::coordinate_sign(sol, i, *hi) <= 0),
                       "N_" << i << " in [" << c.enclosure[i].lo << ", " << c.enclosure[i].hi << "]");
            BOOST_TEST((*lo <= *ehi && *elo <= *hi), "meets the exact path's enclosure");
            // The certified path's form: MPFR's "%Ra" (hex digits, exponent a multiple of 4).
            BOOST_TEST(c.enclosure[i].lo.text().find("0x") != std::string::npos);
        }
    }
}

}  // namespace

BOOST_AUTO_TEST_CASE(continued_answers_equal_the_exact_path) {
    const std::uint64_t seed = alhazen_test::test_seed("continued_answers_equal_the_exact_path", 0xc011);
    using datasets::Family;
    struct Plan {
        Family f;
        long n64, n1000;
    };
    // extreme_large / extreme_offset: the double-double enclosure is too wide (2^-64 absolute at
    // |N| up to 1e300, or |C| up to 2^50); the _near families and shadow_boundary: declines of
    // the rounding test or the width near degeneracies; generic_mid at bits 1000 and 300.
    const Plan plans[] = {{Family::extreme_large, 160, 12},       {Family::extreme_offset, 400, 12},
                          {Family::shadow_boundary, 200, 6},      {Family::shadow_boundary_near, 200, 6},
                          {Family::on_sphere_near, 200, 6},       {Family::pole_near, 200, 6},
                          {Family::parallel_near, 200, 6},        {Family::repeated_root_near, 200, 6},
                          {Family::generic_mid, 0, 24},           {Family::extreme_small, 0, 12},
                          {Family::parallel, 400, 12},            {Family::pole, 400, 12},
                          {Family::repeated_root, 200, 6},        {Family::extreme_ratio, 0, 24}};
    for (const Plan& p : plans) {
        Tally t64, t1000;
        const long n64 = alhazen_test::iterations(p.n64), n1000 = alhazen_test::iterations(p.n1000);
        for (long i = 0; i < n64 || i < n1000; ++i) {
            const DoubleQuery dq = datasets::make_case(p.f, seed, static_cast<std::uint64_t>(i));
            const Query q = to_query(dq);
            const std::string what = std::string(datasets::family_name(p.f)) + " #" + std::to_string(i);
            if (i < n64) compare(q, SolveOptions{}, what + " bits 64", t64, i % 2 == 1);
            if (i < n1000) {
                SolveOptions o;
                o.bits = i % 3 == 2 ? 300 : 1000;
                compare(q, o, what + " bits " + std::to_string(o.bits), t1000, i % 2 == 1);
                SolveOptions ne = o;
                ne.want_enclosure = false;
                Tally dummy;
                compare(q, ne, what + " no enclosure", dummy, false);
            }
        }
        std::printf("  %-21s bits 64: %ld cases, %ld continued (%ld enclosures checked), %ld fallbacks "
                    "(%ld irrationality); bits 300/1000: %ld cases, %ld continued, %ld fallbacks\n",
                    datasets::family_name(p.f), t64.cases, t64.continued, t64.checked, t64.fallbacks,
                    t64.irrationality, t1000.cases, t1000.continued, t1000.fallbacks);
        // shadow_boundary: the tangent line's rational root y_T no longer blocks the
        // irrationality proof (the cofactor's test, irrationality.hpp).
        if (p.f == Family::shadow_boundary) BOOST_TEST(t64.irrationality * 50 <= t64.cases);
        // The closed forms' MPFR enclosures (closed_form_enclosure): large |N| on parallel and pole.
        if (p.f == Family::parallel || p.f == Family::pole) BOOST_TEST(t64.continued > 0);
        // The continuation is exercised where it is meant to serve.
        if (p.f == Family::extreme_large || p.f == Family::extreme_offset) {
            BOOST_TEST(t64.continued > 0);
            BOOST_TEST(t64.fallbacks * 100 <= t64.cases);  // measured: 0
        }
        // bits 300/1000 on generic inputs: every reflecting answer is continued (measured 23 of 24;
        // the other one does not reflect), none falls back.
        if (p.f == Family::generic_mid) BOOST_TEST((t1000.continued * 10 >= t1000.cases * 9 && t1000.fallbacks == 0));
        // extreme_ratio at bits 300/1000: Newton's schedule reaches the goal (dataset seed 1, 40
        // queries at bits 1000: 20 fell back to the exact path before the schedule, none after).
        if (p.f == Family::extreme_ratio) BOOST_TEST((t1000.continued * 10 >= t1000.cases * 9 && t1000.fallbacks == 0));
    }
}

// core::ra_text (the continued endpoints' text, written from the limbs) against MPFR's own printf
// ("%Ra"), the independent method: random significands at precisions 1-2300 and exponents
// +-3000 (every residue of the exponent mod 4, every lead-digit length, fraction digits ending
// at every nibble offset across limb boundaries), both signs, and powers of two.
BOOST_AUTO_TEST_CASE(ra_text_equals_mpfr_printf) {
    const std::uint64_t seed = alhazen_test::test_seed("ra_text_equals_mpfr_printf", 0x7a11);
    std::mt19937_64 rng(seed);
    long checked = 0;
    auto check = [&](mpfr_srcptr z) {
        char* s = nullptr;
        BOOST_REQUIRE(mpfr_asprintf(&s, "%Ra", z) >= 0 && s);
        const std::string want(s);
        mpfr_free_str(s);
        const std::string got = core::ra_text(z);
        if (got != want) BOOST_ERROR("ra_text " << got << " vs mpfr_asprintf " << want);
        ++checked;
    };
    const long n = alhazen_test::iterations(4000);
    for (long it = 0; it < n; ++it) {
        const mpfr_prec_t p = static_cast<mpfr_prec_t>(1 + rng() % 2300);
        mpfr_t z;
        mpfr_init2(z, p);
        // Random bits, a random number of trailing zeros (so the last 1 bit lands anywhere).
        mpz_class m = 0;
        for (long b = 0; b < p; b += 64) m = (m << 64) + mpz_class(std::to_string(rng()));
        m = m >> static_cast<mp_bitcnt_t>((p + 63) / 64 * 64 - p);
        mpz_setbit(m.get_mpz_t(), static_cast<mp_bitcnt_t>(p - 1));  // exactly p bits
        const mp_bitcnt_t tz = static_cast<mp_bitcnt_t>(rng() % static_cast<std::uint64_t>(p));
        mpz_fdiv_q_2exp(m.get_mpz_t(), m.get_mpz_t(), tz);
        mpz_mul_2exp(m.get_mpz_t(), m.get_mpz_t(), tz);
        if (rng() & 1) m = -m;
        const long e = static_cast<long>(rng() % 6001) - 3000;
        BOOST_REQUIRE(mpfr_set_z_2exp(z, m.get_mpz_t(), e, MPFR_RNDN) == 0);  // exact: p bits
        check(z);
        mpfr_set_ui_2exp(z, 1, e, MPFR_RNDN);  // a power of two
        check(z);
        mpfr_neg(z, z, MPFR_RNDN);
        check(z);
        mpfr_clear(z);
    }
    BOOST_TEST(checked == 3 * n);
}
