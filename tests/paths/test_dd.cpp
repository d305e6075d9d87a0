// Tests of the floating-point building blocks of the paths, against exact arithmetic (GMP/MPFR):
//  - double-double operations (dd.hpp): relative error within the published bounds (Joldes,
//    Muller, Popescu 2017) that interval.hpp doubles, for both instantiations (with and
//    without fma), on random operands with random exponent gaps and cancellation;
//  - interval operations (interval.hpp): results contain the exact result for points drawn
//    from the operand intervals;
//  - core::hex_dyadic prints exactly what mpfr_asprintf("%Ra") prints;
//  - the irrationality proof never claims "no rational root" for a quartic with one
//    (rational-N constructions), and agrees with the exact path's rationality test.
#define BOOST_TEST_MODULE paths_dd
#include <boost/test/unit_test.hpp>

#include <gmpxx.h>
#include <mpfr.h>

#include <cmath>
#include <random>
#include <string>

#include "alhazen/alhazen.hpp"
#include "core/exact_solver.hpp"
#include "paths/dd.hpp"
#include "core/number_text.hpp"
#include "paths/interval.hpp"
#include "paths/irrationality.hpp"
#include "support/exact_input.hpp"
#include "support/random.hpp"
#include "support/random_cases.hpp"
#include "support/rational_n.hpp"

using namespace alhazen::paths;
using alhazen::core::i128;
using alhazen::core::hex_dyadic;

namespace {

mpq_class q_of(DD a) { return mpq_class(a.h) + mpq_class(a.l); }

DD random_dd(std::mt19937_64& g) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double h = std::ldexp(u(g), static_cast<int>(g() % 40) - 20);
    const double l = std::ldexp(u(g), -53 - static_cast<int>(g() % 20)) * std::fabs(h);
    DD r;
    r.h = two_sum(h, l, r.l);  // normalized
    return r;
}

template <bool F>
void check_ops(std::mt19937_64& g, long n, double& worst) {
    const mpq_class u2 = mpq_class(1) / mpq_class(mpz_class(1) << 106);
    for (long i = 0; i < n; ++i) {
        DD a = random_dd(g), b = random_dd(g);
        if (g() % 4 == 0) {  // cancellation: b close to -a (normalized)
            const double h = -a.h * (1 + std::ldexp(1.0, -static_cast<int>(g() % 50)));
            b.h = two_sum(h, std::ldexp(a.l, -static_cast<int>(g() % 4)), b.l);
        }
        const double d = b.h;
        struct Op {
            const char* name;
            DD got;
            mpq_class exact;
            double bound;
        } ops[] = {{"add", dd_add<F>(a, b), q_of(a) + q_of(b), 3.0 + 1e-10},
                   {"add_d", dd_add_d<F>(a, d), q_of(a) + mpq_class(d), 2.0 + 1e-10},
                   {"mul", dd_mul<F>(a, b), q_of(a) * q_of(b), F ? 4.0 + 1e-10 : 7.0 + 1e-10},
                   {"mul_d", dd_mul_d<F>(a, d), q_of(a) * mpq_class(d), F ? 2.0 + 1e-10 : 3.0 + 1e-10}};
        for (const Op& op : ops) {
            if (op.exact == 0) continue;
            const mpq_class rel = abs(q_of(op.got) - op.exact) / abs(op.exact) / u2;
            worst = std::max(worst, rel.get_d() / op.bound);
            if (!(rel <= op.bound)) BOOST_ERROR(op.name << (F ? " (fma)" : "") << ": relative error " << rel.get_d() << " u^2");
        }
    }
}

}  // namespace

BOOST_AUTO_TEST_CASE(dd_error_bounds) {
    std::mt19937_64 g(alhazen_test::test_seed("dd_error_bounds", 0xdd01));
    double worst = 0;
    const long n = alhazen_test::iterations(20000);
    check_ops<true>(g, n, worst);
    check_ops<false>(g, n, worst);
    std::printf("dd operations: worst error / published bound = %.3f\n", worst);
    BOOST_TEST(worst <= 1.0);
}

BOOST_AUTO_TEST_CASE(interval_containment) {
    std::mt19937_64 g(alhazen_test::test_seed("interval_containment", 0xdd02));
    const long n = alhazen_test::iterations(5000);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (long i = 0; i < n; ++i) {
        const DI a{random_dd(g), std::ldexp(std::fabs(u(g)), -100)}, b{random_dd(g), std::ldexp(std::fabs(u(g)), -90)};
        const double t1 = u(g), t2 = u(g);
        const mpq_class pa = q_of(a.m) + mpq_class(t1) * mpq_class(a.r), pb = q_of(b.m) + mpq_class(t2) * mpq_class(b.r);
        auto inside = [](const DI& z, const mpq_class& v) { return abs(v - q_of(z.m)) <= mpq_class(z.r); };
        BOOST_TEST(inside(di_add<true>(a, b), pa + pb));
        BOOST_TEST(inside(di_sub<false>(a, b), pa - pb));
        BOOST_TEST(inside(di_mul<true>(a, b), pa * pb));
        BOOST_TEST(inside(di_mul<false>(a, b), pa * pb));
        BOOST_TEST(inside(di_mul_d<true>(a, b.m.h), pa * mpq_class(b.m.h)));
        const Iv x{a.m.h, std::fabs(a.m.l) + a.r}, y{b.m.h, std::fabs(b.m.l) + b.r};
        const Iv p = iv_mul(x, y), s = iv_sub(x, y);
        BOOST_TEST(abs(pa * pb - mpq_class(p.m)) <= mpq_class(p.r));
        BOOST_TEST(abs(pa - pb - mpq_class(s.m)) <= mpq_class(s.r));
    }
}

BOOST_AUTO_TEST_CASE(hex_text_matches_mpfr) {
    std::mt19937_64 g(alhazen_test::test_seed("hex_text_matches_mpfr", 0xdd03));
    const long n = alhazen_test::iterations(3000);
    mpfr_t x;
    mpfr_init2(x, 200);
    for (long i = 0; i < n; ++i) {
        const int bits = 1 + static_cast<int>(g() % 120);
        i128 k = static_cast<i128>(g() >> (bits < 64 ? 64 - bits : 0));
        if (bits > 64) k = (k << (bits - 64)) | static_cast<i128>(g() >> (128 - bits));
        if (g() & 1) k = -k;
        const int e = static_cast<int>(g() % 400) - 200;
        const mpz_class kz = [&] {
            mpz_class hi(static_cast<unsigned long>(static_cast<unsigned long long>((k < 0 ? -k : k) >> 64)));
            mpz_class lo(static_cast<unsigned long>(static_cast<unsigned long long>(k < 0 ? -k : k)));
            mpz_class v = (hi << 64) + lo;
            return k < 0 ? mpz_class(-v) : v;
        }();
        mpfr_set_z_2exp(x, kz.get_mpz_t(), e, MPFR_RNDN);
        char* s = nullptr;
        mpfr_asprintf(&s, "%Ra", x);
        BOOST_TEST(hex_dyadic(k, e) == std::string(s));
        mpfr_free_str(s);
    }
    mpfr_clear(x);
    BOOST_TEST(hex_dyadic(0, 5) == "0x0p+0");
}

BOOST_AUTO_TEST_CASE(irrationality_proof_is_sound) {
    alhazen_test::RandomCases g(alhazen_test::test_seed("irrationality_proof_is_sound", 0xdd04));
    const long n = alhazen_test::iterations(300);
    long proved = 0, reflecting = 0;
    for (long i = 0; i < n; ++i) {
        // Rational N: r has the rational root y*; no proof may pass.
        const alhazen_test::RationalNCase rc = alhazen_test::make_rational_n(g, true);
        alhazen::DoubleQuery dq;
        for (int j = 0; j < 3; ++j) {
            dq.s[j] = rc.e.s[j].get_d();
            dq.l[j] = rc.e.l[j].get_d();
            dq.center[j] = rc.e.c[j].get_d();
        }
        dq.radius = rc.e.r.get_d();
        BOOST_TEST(!quartic_has_no_rational_root(dq));
        // Random generic input: a proof implies the exact path finds y* irrational.
        const alhazen_test::ExactCase e = g.next(alhazen_test::RandomKind::cube);
        alhazen::DoubleQuery q2;
        for (int j = 0; j < 3; ++j) {
            q2.s[j] = e.s[j].get_d();
            q2.l[j] = e.l[j].get_d();
        }
        const alhazen::Query q = alhazen::to_query(q2);
        if (alhazen::classify(q).status != alhazen::Status::reflects || !alhazen::classify(q).flags.empty()) continue;
        ++reflecting;
        if (quartic_has_no_rational_root(q2)) {
            ++proved;
            BOOST_TEST(!alhazen::solve_exact(q).n_exact);
        }
    }
    std::printf("irrationality proved for %ld of %ld generic reflecting inputs\n", proved, reflecting);
    BOOST_TEST(proved * 100 >= reflecting * 98);
}
