// verify's distance in metres (src/datasets/distance.*; docs/datasets.md, "Metrics"):
//  - distance_upper / distance_exceeds on hand-derived cases: (3, 4, 0) is exactly 5 away,
//    (2, 2, 0) is 2 sqrt 2 away, which no double equals (whether RN(2 sqrt 2) is below it is
//    decided here in GMP rationals), a Pythagorean triple near 2^52 whose 64-bit upper bound
//    exceeds the exact distance (so only the rational comparison can say "not farther"),
//    overflow, subnormals, non-finite answers;
//  - `verify --max-error-m X` on a WGS84 dataset with answers = the certified N moved by exactly
//    2 m along x (n_x + 2 is exact for |n_x| < 2^52 * 2^-31: checked in rationals): FAIL at 1 m
//    and at the double just below 2, PASS at 2 (not above) and 3; moved by (2, 2, 0) m: the
//    verdict at X = RN(2 sqrt 2) is the exact one; the report's max_error is 2; --max-error and
//    --max-error-m together are a usage error.  Every file is in a mkdtemp directory.
#define BOOST_TEST_MODULE datasets_verify_metres
#include <boost/test/unit_test.hpp>

#include <gmpxx.h>

#include <cfloat>
#include <cmath>
#include <sstream>

#include "datasets/dataset_record.hpp"
#include "datasets/distance.hpp"
#include "hardening/process.hpp"

using namespace alhazen;
using namespace alhazen::datasets;
using V = std::array<double, 3>;

namespace {

alhazen_test::TempDir& test_dir() {
    static alhazen_test::TempDir d("test_verify_metres");
    return d;
}

alhazen_test::ProcessResult run_cli(std::vector<std::string> args) {
    args.insert(args.begin(), ALHAZEN_CLI_PATH);
    return alhazen_test::run_process(args, "", test_dir(), 300 * alhazen_test::timeout_scale());
}

bool has(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

std::string hex(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%a", v);
    return b;
}

// RN(2 sqrt 2) and whether it is below 2 sqrt 2 (its square below 8, in rationals).
double two_root_two(bool& below) {
    const double x = 2 * std::sqrt(2.0);  // sqrt is correctly rounded, times 2 exact
    const mpq_class q(x);
    below = q * q < 8;
    return x;
}

}  // namespace

BOOST_AUTO_TEST_CASE(hand_derived_distances) {
    const V o{0, 0, 0};
    BOOST_TEST(distance_upper(V{3, 4, 0}, o) == 5.0);  // 9 + 16 = 25 and sqrt 25 are exact
    BOOST_TEST(!distance_exceeds(V{3, 4, 0}, o, 5.0));
    BOOST_TEST(distance_exceeds(V{3, 4, 0}, o, std::nextafter(5.0, 0.0)));
    BOOST_TEST(distance_upper(V{1, 2, 3}, V{1, 2, 3}) == 0.0);
    BOOST_TEST(distance_upper(V{-0.0, 0, 0}, o) == 0.0);
    bool below = false;
    const double x = two_root_two(below);
    BOOST_TEST(distance_exceeds(V{2, 2, 0}, o, x) == below);
    BOOST_TEST(distance_upper(V{2, 2, 0}, o) >= x);
    BOOST_TEST(distance_upper(V{2, 2, 0}, o) <= std::nextafter(std::nextafter(x, 4.0), 4.0));
    // A Pythagorean triple (m^2 - n^2, 2mn, m^2 + n^2), m = 2^26 + 1, n = 2^25 + 3: every side is
    // an integer below 2^53 (an exact double) and the distance is exactly the hypotenuse; the
    // squares (~2^105) do not fit the bound's 64 bits, so the bound is above the hypotenuse and
    // the verdict at X = the hypotenuse must come from the exact comparison.
    const mpz_class m = (mpz_class(1) << 26) + 1, n = (mpz_class(1) << 25) + 3;
    const mpz_class leg_a = m * m - n * n, leg_b = 2 * m * n, hyp = m * m + n * n;
    const bool pythagorean = leg_a * leg_a + leg_b * leg_b == hyp * hyp && hyp < (mpz_class(1) << 53);
    BOOST_REQUIRE(pythagorean);
    const V legs{leg_a.get_d(), leg_b.get_d(), 0};
    const double c = hyp.get_d();
    const double bound = distance_upper(legs, o);
    BOOST_TEST(bound > c);  // the case the exact comparison exists for
    BOOST_TEST(!distance_exceeds(legs, o, c));
    BOOST_TEST(distance_exceeds(legs, o, std::nextafter(c, 0.0)));
    // Cancellation-free at any scale: 2e300 apart, and beyond binary64 (the bound is +inf).
    BOOST_TEST(distance_upper(V{1e300, 0, 0}, V{-1e300, 0, 0}) >= 2e300);
    BOOST_TEST(std::isinf(distance_upper(V{DBL_MAX, 0, 0}, V{-DBL_MAX, 0, 0})));
    BOOST_TEST(distance_exceeds(V{DBL_MAX, 0, 0}, V{-DBL_MAX, 0, 0}, DBL_MAX));
    const double tiny = std::nextafter(0.0, 1.0);  // 2^-1074
    BOOST_TEST(distance_upper(V{tiny, 0, 0}, o) >= tiny);
    BOOST_TEST(distance_exceeds(V{tiny, 0, 0}, o, 0.0));
    BOOST_TEST(!distance_exceeds(V{tiny, 0, 0}, o, tiny));
    BOOST_TEST(std::isinf(distance_upper(V{NAN, 0, 0}, o)));
    BOOST_TEST(distance_exceeds(V{INFINITY, 0, 0}, o, DBL_MAX));
}

BOOST_AUTO_TEST_CASE(max_error_m_verdicts) {
    const std::string d = test_dir().file("wgs.jsonl");
    auto g = run_cli({"generate", "--families", "wgs84_leo,wgs84_surface", "--count", "20", "--seed", "4", "--output", d});
    BOOST_REQUIRE_MESSAGE(g.code == 0, g.err);
    std::istringstream in(alhazen_test::slurp_file(d));
    std::string line, err, by2, by22;
    int reflecting = 0;
    while (std::getline(in, line)) {
        DatasetRecord r;
        BOOST_REQUIRE(parse_record_jsonl(line, r, err));
        const std::string idx = std::to_string(r.key.index) + " ";
        if (r.classification.status != Status::reflects) {
            by2 += idx + to_string(r.classification.status) + "\n";
            by22 += idx + to_string(r.classification.status) + "\n";
            continue;
        }
        ++reflecting;
        const double x2 = r.n[0] + 2.0, y2 = r.n[1] + 2.0;
        BOOST_REQUIRE(mpq_class(x2) - mpq_class(r.n[0]) == 2);  // the move is exactly 2 m
        BOOST_REQUIRE(mpq_class(y2) - mpq_class(r.n[1]) == 2);
        by2 += idx + "reflects " + hex(x2) + " " + hex(r.n[1]) + " " + hex(r.n[2]) + "\n";
        by22 += idx + "reflects " + hex(x2) + " " + hex(y2) + " " + hex(r.n[2]) + "\n";
    }
    BOOST_REQUIRE(reflecting > 20);
    const std::string p2 = test_dir().file("by2.txt"), p22 = test_dir().file("by22.txt");
    alhazen_test::write_file(p2, by2);
    alhazen_test::write_file(p22, by22);
    auto verify = [&](const std::string& results, const std::string& x) {
        return run_cli({"verify", d, "--results", results, "--max-error-m", x});
    };
    const std::string n = std::to_string(reflecting);
    auto f1 = verify(p2, "1");
    BOOST_TEST(f1.code == 1);
    BOOST_TEST(has(f1.out, "reason: " + n + " answers are farther than --max-error-m 1 m from N"), f1.out);
    BOOST_TEST(has(f1.out, "max_error: metres, an upper bound rounded up"));
    BOOST_TEST(verify(p2, "3").code == 0);
    BOOST_TEST(verify(p2, "2").code == 0);  // exactly 2 m is not above 2 m
    auto below2 = verify(p2, "1.9999999999999998");  // the double just below 2
    BOOST_TEST(below2.code == 1);
    BOOST_TEST(has(below2.out, n + " answers are farther"), below2.out);
    // The report's max_error: the bound of a distance of exactly 2 is 2.
    BOOST_TEST(has(f1.out, "           2 "), f1.out);
    bool below = false;
    const double x = two_root_two(below);
    auto diag = verify(p22, hex(x));
    BOOST_TEST(diag.code == (below ? 1 : 0), "X = RN(2 sqrt 2) " << (below ? "<" : ">") << " 2 sqrt 2: " << diag.out);
    BOOST_TEST(verify(p22, "2.8284271247461903").code == (below ? 1 : 0));  // the same double in decimal
    auto both = run_cli({"verify", d, "--results", p2, "--max-error-m", "1", "--max-error", "1"});
    BOOST_TEST(both.code == 2);
    BOOST_TEST(has(both.err, "give only one of --max-error and --max-error-m"), both.err);
}
