// The command line in ellipsoid mode (src/cli/ellipsoid_cli.*, docs/ellipsoid.md, "Command
// line"): single queries, 6- and 12-field records, datums, CSV, classify, error records naming
// line and field, usage errors.  Expected N values are hand-derived (docs in each case).
#define BOOST_TEST_MODULE ellipsoid_cli
#include <boost/test/unit_test.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include "support/cli.hpp"

namespace {

using Run = alhazen_test::CliRun;
using alhazen_test::slurp_file;

Run run(const std::string& args, const std::string& input = "") {
    return alhazen_test::run_cli_shell(args, input, "ell_cli");
}

constexpr auto& lines = alhazen_test::split_lines;

using alhazen_test::has;

}  // namespace

BOOST_AUTO_TEST_CASE(single_query_and_records) {
    // S, L on the x axis of the ellipsoid (3,2,1): N = (3, 0, 0).
    Run r = run("solve --S 5,0,0 --L 7,0,0 --ellipsoid 3,2,1");
    BOOST_TEST(r.code == 0);
    BOOST_TEST(has(r.out, "{\"line\":0,\"status\":\"reflects\",\"flags\":[\"parallel\"],\"n\":[\"0x1.8p+1\",\"0x0p+0\",\"0x0p+0\"]"));
    // Centred elsewhere: the same geometry moved by (10, 20, 30).
    r = run("solve --S 15,20,30 --L 17,20,30 --center 10,20,30 --ellipsoid 3,2,1 --path fast");
    BOOST_TEST(has(r.out, "\"n\":[\"0x1.ap+3\",\"0x1.4p+4\",\"0x1.ep+4\"]"));
    // Records: a 6-field record (the --ellipsoid body), a 12-field record with its own body
    // (the mirror pair about x = 0 on (3,2,1): N = (0, 2, 0)), a grazing record (N = (9/5, 8/5, 0)
    // exactly), comments, a header, a bad field, a wrong field count.
    const std::string in = "sx sy sz lx ly lz\n"
                           "# comment\n"
                           "5 0 0 7 0 0\n"
                           "-4,3,0, 4,3,0, 0,0,0, 3,2,1\n"
                           "19/5 3/5 0 -1/5 13/5 0 0 0 0 3 2 1\n"
                           "1 2 x 4 5 6\n"
                           "1 2 3 4 5 6 7\n";
    r = run("solve --ellipsoid 3,2,1", in);
    const auto l = lines(r.out);
    BOOST_REQUIRE(l.size() == 5u);
    BOOST_TEST(has(l[0], "{\"line\":3,\"status\":\"reflects\""));
    BOOST_TEST(has(l[1], "\"n\":[\"0x0p+0\",\"0x1p+1\",\"0x0p+0\"]"));
    BOOST_TEST(has(l[2], "\"flags\":[\"grazing\"]"));
    BOOST_TEST(has(l[2], "[\"9/5\",\"9/5\"]"));
    BOOST_TEST(has(l[2], "\"exact\":true"));
    BOOST_TEST(has(l[3], "{\"line\":6,\"status\":\"error\",\"message\":\"line 6: field 3 (sz) 'x': "));
    BOOST_TEST(has(l[4], "line 7: expected 6 or 12 fields"));
    BOOST_TEST(r.code == 1);
    // classify and CSV.
    r = run("classify --ellipsoid 3,2,1 --format csv", "-5 0.1 0 5 0 0\n0.5 0 0 1 0 0\n");
    const auto c = lines(r.out);
    BOOST_REQUIRE(c.size() == 3u);
    BOOST_TEST(has(c[1], "shadowed"));
    BOOST_TEST(has(c[2], "invalid"));
    BOOST_TEST(r.code == 0);
}

BOOST_AUTO_TEST_CASE(datums_and_usage) {
    // Above the North pole of WGS84, S and L on the z axis: N = (0, 0, b), b = 6356752.314245...
    Run r = run("solve --S 0,0,7e6 --L 0,0,3e7 --ellipsoid wgs84");
    BOOST_TEST(r.code == 0);
    BOOST_TEST(has(r.out, "\"n_decimal\":[\"0\",\"0\",\"6356752.314245179\"]"));
    r = run("solve --S 0,0,7e6 --L 0,0,3e7 --ellipsoid grs80");
    BOOST_TEST(has(r.out, "\"n_decimal\":[\"0\",\"0\",\"6356752.314140356\"]"));
    BOOST_TEST(run("solve --S 1,2,3 --L 4,5,6 --ellipsoid 1,2").code == 2);
    BOOST_TEST(has(run("solve --S 1,2,3 --L 4,5,6 --ellipsoid 1,2,x").err, "--ellipsoid component 3 'x'"));
    BOOST_TEST(run("solve --S 1,2,3 --L 4,5,6 --ellipsoid 1,2,3 --radius 2").code == 2);
    BOOST_TEST(run("solve --example --ellipsoid wgs84").code == 2);
    BOOST_TEST(run("solve --S 1,2,3 --L 4,5,6 --ellipsoid 1,2,3 --algebraic").code == 2);
}

BOOST_AUTO_TEST_CASE(derived_option) {
    // The mirror pair on (3,2,1) (hand values in test_ellipsoid.cpp, derived_quantities).
    Run r = run("solve --S -4,3,0 --L 4,3,0 --ellipsoid 3,2,1 --derived");
    BOOST_TEST(r.code == 0);
    BOOST_TEST(has(r.out, ",\"derived\":{\"elevation_deg\":14.03624346792"));
    BOOST_TEST(has(r.out, "\"normal\":[0,1,0]"));
    // Geodetic coordinates for a datum: above the North pole, latitude 90.
    r = run("solve --S 0,0,7e6 --L 0,0,3e7 --ellipsoid wgs84 --derived");
    BOOST_TEST(has(r.out, "\"lat_deg\":90,\"lon_deg\":0,\"h\":0}"));
    // Not for shadowed records.
    r = run("solve --ellipsoid 3,2,1 --derived", "-5 0.1 0 5 0 0\n");
    BOOST_TEST(!has(r.out, "derived"));
}

// The number after "key": in a JSON text (or NAN when absent).
double json_number(const std::string& text, const std::string& key) {
    const auto at = text.find("\"" + key + "\":");
    return at == std::string::npos ? NAN : std::strtod(text.c_str() + at + key.size() + 3, nullptr);
}

std::vector<std::string> cells(const std::string& row) {
    std::vector<std::string> out;
    std::string cur;
    bool quoted = false;
    for (char c : row) {
        if (c == '"') quoted = !quoted;
        if (c == ',' && !quoted) {
            out.push_back(cur);
            cur.clear();
        } else {
            cur.push_back(c);
        }
    }
    out.push_back(cur);
    return out;
}

BOOST_AUTO_TEST_CASE(undecided_flag) {
    // docs/ellipsoid.md §6 (b): the receiver 1e-60 off the tangent line from L to (3,2,1) at
    // (19/5, 3/5, 0)'s side: Newton's method converges linearly past the precision cap. The
    // status and flags are exact (the classifier's), N is not reported: NaN, no enclosure.
    const std::string q = "--S 19/5,0.6000000000000000000000000000000000000000000000000000000000001,0 --L -1/5,13/5,0 "
                          "--ellipsoid 3,2,1";
    for (const char* path : {"certified", "exact", "fast"}) {  // fast: its certified fallback
        Run r = run("solve " + q + " --path " + path);
        BOOST_TEST(r.code == 0, r.err);
        BOOST_TEST(has(r.out, "\"status\":\"reflects\",\"flags\":[\"undecided\"],\"n\":[\"NaN\",\"NaN\",\"NaN\"]"), r.out);
        BOOST_TEST(!has(r.out, "enclosure"));
    }
    // verify skips such a dataset record (no certified N): test_ellipsoid_families.cpp.
    Run c = run("classify " + q);
    BOOST_TEST(has(c.out, "\"status\":\"reflects\",\"flags\":[]"), c.out);
}

BOOST_AUTO_TEST_CASE(derived_on_the_sphere_solver_and_in_csv) {
    // Hand-derived on the unit sphere: S = (2,0,0), L = (0,2,0), N = (r, r, 0) with r = sqrt2/2; the
    // normal is N; L - N = (-r, 2 - r, 0), |L - N|^2 = 5 - 2 sqrt2, u.n = (sqrt2 - 1)/|L - N|;
    // excess delay 2 |L - N| - |L - S| = 2 sqrt(5 - 2 sqrt2) - 2 sqrt2; latitude 0, longitude 45.
    const double r2 = std::sqrt(2.0), ln = std::sqrt(5 - 2 * r2);
    const double elev = std::asin((r2 - 1) / ln) * 180 / M_PI, delay = 2 * ln - 2 * r2;
    Run r = run("solve --S 2,0,0 --L 0,2,0 --derived");  // the sphere solver, no --ellipsoid
    BOOST_TEST(r.code == 0, r.err);
    BOOST_TEST(json_number(r.out, "elevation_deg") == elev, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(json_number(r.out, "excess_delay") == delay, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(json_number(r.out, "lon_deg") == 45.0, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(std::fabs(json_number(r.out, "lat_deg")) < 1e-12);
    BOOST_TEST(has(r.out, "\"normal\":[0.7071067811865"));
    // The sphere solver and --ellipsoid R,R,R give the same N and derived fields (enclosure
    // endpoints may differ: each is a valid enclosure).
    Run a = run("solve --S 3,1,2 --L -1,4,2.5 --center 0.5,0.25,0 --radius 2 --derived");
    Run b = run("solve --S 3,1,2 --L -1,4,2.5 --center 0.5,0.25,0 --ellipsoid 2,2,2 --derived");
    BOOST_TEST(a.code == 0);
    BOOST_TEST(has(a.out, "\"derived\":{"));
    auto part = [](const std::string& t, const std::string& from, const std::string& to) {
        const auto i = t.find(from);
        return i == std::string::npos ? std::string("(none)") : t.substr(i, t.find(to, i) - i);
    };
    BOOST_TEST(part(a.out, "\"n\":", "]") == part(b.out, "\"n\":", "]"));
    BOOST_TEST(part(a.out, "\"derived\":", "}") == part(b.out, "\"derived\":", "}"));
    // CSV: the derived columns after the result's, in every row (empty where nothing is derived).
    for (const char* mode : {"", " --ellipsoid 1,1,1", " --path fast"}) {
        Run c = run(std::string("solve --derived --format csv") + mode, "2 0 0 0 2 0\n3 0 0 -3 0.5 0\nbad\n");
        BOOST_TEST(c.code == 1, mode);  // the bad record
        const auto l = lines(c.out);
        BOOST_REQUIRE(l.size() == 4u);
        const auto h = cells(l[0]);
        BOOST_TEST(h[h.size() - 11] == "elevation_deg");
        BOOST_TEST(h.back() == "h");
        for (std::size_t i = 1; i < 4; ++i) BOOST_TEST(cells(l[i]).size() == h.size(), mode << " row " << i);
        const auto row = cells(l[1]);
        BOOST_TEST(std::strtod(row[h.size() - 11].c_str(), nullptr) == elev, boost::test_tools::tolerance(1e-12));
        BOOST_TEST(std::strtod(row[h.size() - 10].c_str(), nullptr) == delay, boost::test_tools::tolerance(1e-12));
        BOOST_TEST(cells(l[2])[h.size() - 11].empty());  // shadowed
        BOOST_TEST(cells(l[3])[h.size() - 11].empty());  // error row
    }
}

BOOST_AUTO_TEST_CASE(light_direction) {
    // Normal incidence from +x on (3,2,1) at (3,0,0); the excess delay of the limit is
    // |N - S| + u.(S - N) = 2 + 2 = 4.
    Run r = run("solve --S 5,0,0 --L-direction 1,0,0 --ellipsoid 3,2,1 --derived");
    BOOST_TEST(r.code == 0);
    BOOST_TEST(has(r.out, "\"n\":[\"0x1.8p+1\",\"0x0p+0\",\"0x0p+0\"]"));
    BOOST_TEST(has(r.out, "\"excess_delay\":4,"));
    // Records with --L-is-direction: the light from -x, S = (2,1,0) on the unit sphere grazes at (0,1,0).
    r = run("solve --ellipsoid 1,1,1 --L-is-direction", "2 1 0 -1 0 0\n2 0 0 -1 0 0\n");
    const auto l = lines(r.out);
    BOOST_REQUIRE(l.size() == 2u);
    BOOST_TEST(has(l[0], "\"flags\":[\"grazing\"]"));
    BOOST_TEST(has(l[1], "\"status\":\"shadowed\""));
    // Without --ellipsoid: the sphere solver (unit sphere), S and the light on the +x axis: N = (1, 0, 0).
    r = run("solve --S 5,0,0 --L-direction 1,0,0");
    BOOST_TEST(r.code == 0);
    BOOST_TEST(has(r.out, "\"flags\":[\"parallel\"],\"n\":[\"0x1p+0\",\"0x0p+0\",\"0x0p+0\"]"));
    BOOST_TEST(run("solve --S 5,0,0 --L 1,2,3 --L-direction 1,0,0 --ellipsoid 1,1,1").code == 2);
    BOOST_TEST(has(run("classify --S 5,0,0 --L-direction 0,0,0 --ellipsoid 1,1,1").out, "light_not_outside"));
}
