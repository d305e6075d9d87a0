// A light at infinity in the sphere solver (`solve|classify --L-direction x,y,z` and
// `--L-is-direction` on the sphere record forms; docs/cli.md, docs/ellipsoid.md §8).
//
// Expected values are hand-derived or come from an independent method, never from the code
// under test:
//   - rational N by construction: N on the sphere, d the direction towards the light, the
//     reflected direction v = 2 (d.n) n - d (n = (N - C)/R), S = N + t v; then N is the
//     reflection point (docs/ellipsoid.md §8: a KKT point with mu > 0 of -d.X + |X - S|);
//     Pythagorean quadruples (2, 1, 2)/3 make N, d, v rational;
//   - the irrational closed form of S = (2, 0, 0) with the light from +y (4c^2 - c - 2 = 0),
//     evaluated in MPFR here;
//   - shadow, grazing, invalid and the flags from Corollary E3 by hand;
//   - the limit: a point light L = C + 2^k d solved by the sphere's own quartic solver (the
//     seed's derivation, which shares nothing with the ellipsoid's KKT certificate) tends to the
//     direction's N as k grows;
//   - the sphere forms against the 12-field `--ellipsoid R,R,R` records on random records
//     (every path, JSONL and CSV, --derived): the same bytes.
#define BOOST_TEST_MODULE sphere_direction
#include <boost/test/unit_test.hpp>

#include <gmpxx.h>
#include <mpfr.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>
#include "support/cli.hpp"

namespace {

using Run = alhazen_test::CliRun;
using alhazen_test::slurp_file;

Run run(const std::string& args, const std::string& input = "") {
    return alhazen_test::run_cli_shell(args, input, "sphere_dir");
}

constexpr auto& lines = alhazen_test::split_lines;

using alhazen_test::has;

// The k-th quoted string after `key` in a JSON line ("n":["a","b","c"] -> k = 0, 1, 2).
std::string quoted(const std::string& line, const std::string& key, int k) {
    std::size_t p = line.find("\"" + key + "\":");
    BOOST_REQUIRE(p != std::string::npos);
    p += key.size() + 3;
    for (int i = 0; i <= k; ++i) {
        p = line.find('"', p);
        const std::size_t q = line.find('"', p + 1);
        if (i == k) return line.substr(p + 1, q - p - 1);
        p = q + 1;
    }
    return {};
}

std::array<double, 3> n_of(const std::string& line) {
    std::array<double, 3> n{};
    for (int i = 0; i < 3; ++i) n[i] = std::strtod(quoted(line, "n", i).c_str(), nullptr);
    return n;
}

// An enclosure endpoint (a hex float of any length, an integer or p/q) as an exact rational.
mpq_class endpoint(const std::string& t) {
    mpq_class q;
    if (t.find("0x") == std::string::npos) {
        BOOST_REQUIRE(q.set_str(t, 10) == 0);
        q.canonicalize();
        return q;
    }
    mpfr_t x;
    mpfr_init2(x, 4096);
    BOOST_REQUIRE(mpfr_set_str(x, t.c_str(), 0, MPFR_RNDN) == 0);  // exact: < 4096 bits
    mpfr_get_q(q.get_mpq_t(), x);
    mpfr_clear(x);
    return q;
}

// True when the record's enclosure of coordinate i contains the rational v.
bool encloses(const std::string& line, int i, const mpq_class& v) {
    const mpq_class lo = endpoint(quoted(line, "enclosure", 2 * i)), hi = endpoint(quoted(line, "enclosure", 2 * i + 1));
    return lo <= v && v <= hi;
}

double rn(const mpq_class& v) {  // round to nearest binary64 (exact rational in, correctly rounded out)
    mpfr_t x;
    mpfr_init2(x, 53);
    mpfr_set_q(x, v.get_mpq_t(), MPFR_RNDN);
    const double d = mpfr_get_d(x, MPFR_RNDN);
    mpfr_clear(x);
    return d;
}

std::string hex(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%a", v);
    return b;
}

bool within_ulp(double a, double b) {
    return a == b || std::nextafter(b, INFINITY) == a || std::nextafter(b, -INFINITY) == a;
}

const char* const paths[] = {"certified", "exact", "fast"};

}  // namespace

// Rational N by construction (the header's recipe).  Unit sphere: N = (2/3, 1/3, 2/3), d = (0, 0, 1):
// d.n = 2/3, v = (4/3) N - d = (8/9, 4/9, -1/9), S = N + 3 v = (10/3, 5/3, 1/3).  Moved and
// scaled: C = (10, -20, 30), R = 3, N = C + 3 (2/3, 1/3, 2/3) = (12, -19, 32), S = C + 3 (10/3,
// 5/3, 1/3) = (20, -15, 31), d = (0, 0, 7) (any positive multiple).  Second plane: N = (3/5, 4/5, 0),
// d = (0, 1, 0): d.n = 4/5, v = (8/5) N - d = (24/25, 7/25, 0), S = N + v = (39/25, 27/25, 0).
BOOST_AUTO_TEST_CASE(rational_n_by_construction) {
    struct Case {
        std::string args, rec;
        mpq_class n[3];
        bool binary64;
    };
    const std::vector<Case> cases = {
        {"--S 10/3,5/3,1/3 --L-direction 0,0,1", "10/3 5/3 1/3 0 0 1", {mpq_class(2, 3), mpq_class(1, 3), mpq_class(2, 3)}, false},
        {"--S 20,-15,31 --L-direction 0,0,7 --center 10,-20,30 --radius 3", "20 -15 31 0 0 7 10 -20 30 3",
         {mpq_class(12), mpq_class(-19), mpq_class(32)}, true},
        {"--S 1.56,1.08,0 --L-direction 0,1,0", "1.56 1.08 0 0 1 0", {mpq_class(3, 5), mpq_class(4, 5), mpq_class(0)}, false},
    };
    for (const Case& c : cases) {
        for (const char* path : paths) {
            if (std::string(path) == "fast" && !c.binary64) continue;
            BOOST_TEST_CONTEXT(c.args << " --path " << path) {
                const Run single = run("solve " + c.args + " --path " + path);
                BOOST_TEST(single.code == 0);
                const Run recs = run(std::string("solve --L-is-direction --path ") + path, c.rec + "\n");
                BOOST_TEST(recs.code == 0);
                for (const Run* r : {&single, &recs}) {
                    const auto l = lines(r->out);
                    BOOST_REQUIRE(l.size() == 1u);
                    BOOST_TEST(has(l[0], "\"status\":\"reflects\",\"flags\":[]"));
                    const auto n = n_of(l[0]);
                    for (int i = 0; i < 3; ++i) {
                        if (std::string(path) == "fast") {  // not certified: within 1 ulp (docs/ellipsoid.md §7)
                            BOOST_TEST(within_ulp(n[i], rn(c.n[i])), "N_" << i);
                        } else {
                            BOOST_TEST(n[i] == rn(c.n[i]), "N_" << i);
                            BOOST_TEST(encloses(l[0], i, c.n[i]), "enclosure " << i);
                        }
                    }
                }
            }
        }
    }
    // Fast path: binary64 inputs only, as for point lights (the error record names the field).
    const Run f = run("solve --L-is-direction --path fast", "1.56 1.08 0 0 1 0\n");
    BOOST_TEST(f.code == 1);
    BOOST_TEST(has(f.out, "field sx of this record is not a binary64 value"));
}

// The irrational closed form: unit sphere, S = (2, 0, 0), light from +y.  N = (c, s, 0) with
// angle t from the x axis: the incidence angle from the normal is pi/2 - t (d = (0,1,0)),
// the reflected ray makes the angle pi - 2t... with S - N along v: the law reduces to
// cos t = 2 cos 2t, i.e. 4c^2 - c - 2 = 0, c = (1 + sqrt 33)/8, s = sqrt(1 - c^2).
BOOST_AUTO_TEST_CASE(irrational_closed_form_every_path_and_format) {
    mpfr_t c, s;
    mpfr_inits2(200, c, s, static_cast<mpfr_ptr>(nullptr));
    mpfr_sqrt_ui(c, 33, MPFR_RNDN);
    mpfr_add_ui(c, c, 1, MPFR_RNDN);
    mpfr_div_ui(c, c, 8, MPFR_RNDN);
    mpfr_sqr(s, c, MPFR_RNDN);
    mpfr_ui_sub(s, 1, s, MPFR_RNDN);
    mpfr_sqrt(s, s, MPFR_RNDN);
    const double nc = mpfr_get_d(c, MPFR_RNDN), ns = mpfr_get_d(s, MPFR_RNDN);
    mpfr_clears(c, s, static_cast<mpfr_ptr>(nullptr));
    for (const char* path : paths) {
        BOOST_TEST_CONTEXT(path) {
            const Run r = run(std::string("solve --S 2,0,0 --L-direction 0,1,0 --path ") + path);
            BOOST_TEST(r.code == 0);
            const auto n = n_of(r.out);
            const bool fast = std::string(path) == "fast";
            BOOST_TEST((fast ? within_ulp(n[0], nc) : n[0] == nc));
            BOOST_TEST((fast ? within_ulp(n[1], ns) : n[1] == ns));
            BOOST_TEST(n[2] == 0.0);
            // CSV: the same doubles in n_x, n_y, n_z (columns 4-6).
            const Run csv = run(std::string("solve --S 2,0,0 --L-direction 0,1,0 --format csv --path ") + path);
            const auto l = lines(csv.out);
            BOOST_REQUIRE(l.size() == 2u);
            BOOST_TEST(has(l[1], "0,reflects,," + hex(n[0]) + "," + hex(n[1]) + ",0x0p+0,"));
        }
    }
    // --derived: the excess delay of the limit is |N - S| + d.(S - N) = |N - S| - s; the
    // elevation is asin(d.n) = asin(s).
    const Run d = run("solve --S 2,0,0 --L-direction 0,1,0 --derived");
    const double dist = std::hypot(2 - nc, ns);
    const std::string key = "\"excess_delay\":";
    const std::size_t p = d.out.find(key);
    BOOST_REQUIRE(p != std::string::npos);
    BOOST_TEST(std::strtod(d.out.c_str() + p + key.size(), nullptr) == dist - ns, boost::test_tools::tolerance(1e-14));
    const std::size_t q = d.out.find("\"elevation_deg\":");
    BOOST_REQUIRE(q != std::string::npos);
    BOOST_TEST(std::strtod(d.out.c_str() + q + 16, nullptr) == std::asin(ns) * 180 / M_PI,
               boost::test_tools::tolerance(1e-13));
}

// Corollary E3 with a = |s|^2, beta = s.d, G = (a - 1)|d|^2 - beta^2 (unit sphere unless given):
// shadowed <=> beta < 0 and G < 0; grazing <=> beta <= 0 and G = 0 (N = S + t* d, t* = -beta/|d|^2).
BOOST_AUTO_TEST_CASE(classification_by_hand) {
    struct Case {
        std::string rec, status, flags, n;  // n: the expected "n" array text, or empty
    };
    const std::vector<Case> cases = {
        // beta = -2 < 0, G = 3 - 4 < 0: the ray from S towards -x... towards the light (-x) crosses.
        {"2 0 0 -1 0 0", "shadowed", "\"antiparallel\"", ""},
        // beta = -2, G = (5 - 1) - 4 = 0: grazing at S + 2 d = (0, 1, 0).
        {"2 1 0 -1 0 0", "reflects", "\"grazing\"", "[\"0x0p+0\",\"0x1p+0\",\"0x0p+0\"]"},
        // The same scaled: C = (1, 1, 1), R = 2, S = C + (4, 2, 0), d = (-3, 0, 0): beta = -12/4,
        // a = 5, G = 4 * 9/4 - 9 = 0: N = C + (0, 2, 0) = (1, 3, 1).
        {"5 3 1 -3 0 0 1 1 1 2", "reflects", "\"grazing\"", "[\"0x1p+0\",\"0x1.8p+1\",\"0x1p+0\"]"},
        // S on the ray's far side: beta = 2 > 0, reflects; S and d on a common ray from C: parallel, N = (1,0,0).
        {"3 0 0 1 0 0", "reflects", "\"parallel\"", "[\"0x1p+0\",\"0x0p+0\",\"0x0p+0\"]"},
        // beta = 0, G = 3 > 0: reflects (a point of the ray-plane problem, N irrational: not compared).
        {"2 0 0 0 0 1", "reflects", "", ""},
        // d = 0: no light (light_not_outside, invalid).
        {"2 0 0 0 0 0", "invalid", "\"light_not_outside\"", ""},
        // S inside (a = 1/4).
        {"0.5 0 0 0 1 0", "invalid", "\"receiver_inside\"", ""},
        // S on the sphere, the light above its tangent plane (beta = 1 > 0 ... beta = s.d = 0,
        // G = 0 * 1 - 0 = 0 with beta <= 0: grazing at t* = 0, N = S).
        {"1 0 0 0 1 0", "reflects", "\"receiver_on_sphere\",\"grazing\"", "[\"0x1p+0\",\"0x0p+0\",\"0x0p+0\"]"},
        // S on the sphere lit from outside (beta = 1 > 0): N = S.
        {"1 0 0 1 1 0", "reflects", "\"receiver_on_sphere\"", "[\"0x1p+0\",\"0x0p+0\",\"0x0p+0\"]"},
        // S on the sphere, the light below the horizon (beta = -1 < 0, G = -1 < 0): shadowed.
        {"1 0 0 -1 1 0", "shadowed", "\"receiver_on_sphere\"", ""},
        // Zero and negative radius: bad_radius, invalid.
        {"2 0 0 0 1 0 0 0 0 0", "invalid", "\"bad_radius\"", ""},
        {"2 0 0 0 1 0 0 0 0 -1", "invalid", "\"bad_radius\"", ""},
    };
    std::string in;
    for (const Case& c : cases) in += c.rec + "\n";
    for (const char* path : paths) {
        BOOST_TEST_CONTEXT(path) {
            const Run r = run(std::string("solve --L-is-direction --path ") + path, in);
            BOOST_TEST(r.code == 0);
            const Run cl = run("classify --L-is-direction", in);
            BOOST_TEST(cl.code == 0);
            const auto l = lines(r.out), k = lines(cl.out);
            BOOST_REQUIRE(l.size() == cases.size());
            BOOST_REQUIRE(k.size() == cases.size());
            for (std::size_t i = 0; i < cases.size(); ++i) {
                const std::string head = "\"status\":\"" + cases[i].status + "\",\"flags\":[" + cases[i].flags + "]";
                BOOST_TEST(has(l[i], head), cases[i].rec << ": " << l[i]);
                BOOST_TEST(has(k[i], head), cases[i].rec << ": " << k[i]);
                if (!cases[i].n.empty()) BOOST_TEST(has(l[i], "\"n\":" + cases[i].n), cases[i].rec << ": " << l[i]);
                // Closed forms (docs/ellipsoid.md §3, §8): grazing N = S + t* d, N = S on the surface.
                if (!cases[i].n.empty() && (has(cases[i].flags, "grazing") || has(cases[i].flags, "receiver_on_sphere")))
                    if (std::string(path) != "fast") BOOST_TEST(has(l[i], "\"exact\":true"), cases[i].rec);
            }
        }
    }
}

BOOST_AUTO_TEST_CASE(usage) {
    BOOST_TEST(run("solve --S 5,0,0 --L 1,2,3 --L-direction 1,0,0").code == 2);
    const Run a = run("solve --S 5,0,0 --L-direction 1,0,0 --algebraic");
    BOOST_TEST(a.code == 2);
    BOOST_TEST(has(a.err, "--algebraic is not available with a light at infinity"));
    const Run e = run("solve --example --L-is-direction");
    BOOST_TEST(e.code == 2);
    BOOST_TEST(has(e.err, "--L-is-direction does not apply to --example"));
    // Malformed records: the sphere reader's messages (6 or 10 fields; the field's name).
    const Run m = run("solve --L-is-direction", "1 2 3 4 5 6 7\n2 0 0 x 1 0\n");
    BOOST_TEST(m.code == 1);
    BOOST_TEST(has(m.out, "line 1: expected 6 or 10 fields"));
    BOOST_TEST(has(m.out, "line 2: field 4 (lx) 'x': not a number"));
    // A CSV header is skipped as for point lights.
    const Run h = run("solve --L-is-direction", "sx,sy,sz,lx,ly,lz\n3,0,0,1,0,0\n");
    BOOST_TEST(h.code == 0);
    BOOST_TEST(has(h.out, "{\"line\":2,\"status\":\"reflects\",\"flags\":[\"parallel\"]"));
}

namespace {

struct Rec {
    double s[3], d[3], c[3], r;
};

std::vector<Rec> random_records(std::size_t count) {
    std::mt19937_64 g(20261224);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Rec> out;
    while (out.size() < count) {
        Rec x;
        double w[3], n2 = 0;
        for (int i = 0; i < 3; ++i) {
            w[i] = u(g);
            n2 += w[i] * w[i];
        }
        if (n2 < 1e-4) continue;
        x.r = std::ldexp(std::round(std::ldexp(0.5 + 3.5 * (u(g) + 1) / 2, 20)), -20);
        const double h = 1.02 + 4 * (u(g) + 1) / 2;
        for (int i = 0; i < 3; ++i) {
            x.c[i] = std::ldexp(std::round(std::ldexp(10 * u(g), 30)), -30);
            x.s[i] = x.c[i] + x.r * h * w[i] / std::sqrt(n2);  // binary64 values, |S - C| about h R
            x.d[i] = u(g);
        }
        out.push_back(x);
    }
    return out;
}

}  // namespace

// The sphere forms against the ellipsoid solver's 12-field records on (R, R, R): the same
// output bytes on every path and format, with --derived, and the same classification.
BOOST_AUTO_TEST_CASE(sphere_forms_equal_ellipsoid_records) {
    const std::vector<Rec> recs = random_records(160);
    std::string sphere, ell;
    for (const Rec& x : recs) {
        std::string common;
        for (double v : x.s) common += hex(v) + " ";
        for (double v : x.d) common += hex(v) + " ";
        for (double v : x.c) common += hex(v) + " ";
        sphere += common + hex(x.r) + "\n";
        ell += common + hex(x.r) + " " + hex(x.r) + " " + hex(x.r) + "\n";
    }
    int reflecting = 0;
    for (const char* path : paths)
        for (const char* fmt : {"jsonl", "csv"}) {
            BOOST_TEST_CONTEXT(path << " " << fmt) {
                const std::string opts = std::string(" --L-is-direction --derived --path ") + path + " --format " + fmt;
                const Run a = run("solve" + opts, sphere), b = run("solve --ellipsoid 1,1,1" + opts, ell);
                BOOST_TEST(a.code == 0);
                BOOST_TEST(b.code == 0);
                BOOST_TEST(lines(a.out).size() == recs.size() + (std::string(fmt) == "csv" ? 1u : 0u));
                BOOST_TEST((a.out == b.out));
                if (std::string(path) == "certified" && std::string(fmt) == "jsonl")
                    for (const std::string& l : lines(a.out)) reflecting += has(l, "\"reflects\"");
            }
        }
    BOOST_TEST(reflecting > 40);
    const Run a = run("classify --L-is-direction", sphere), b = run("classify --ellipsoid 1,1,1 --L-is-direction", ell);
    BOOST_TEST((a.out == b.out));
    {  // --derived-enclosure (certified enclosures of the derived quantities) on 20 records
        std::string s20, e20;
        std::istringstream si(sphere), ei(ell);
        std::string l;
        for (int m = 0; m < 20 && std::getline(si, l); ++m) s20 += l + "\n";
        for (int m = 0; m < 20 && std::getline(ei, l); ++m) e20 += l + "\n";
        const Run c = run("solve --L-is-direction --derived-enclosure", s20),
                  d = run("solve --ellipsoid 1,1,1 --L-is-direction --derived-enclosure", e20);
        BOOST_TEST(c.code == 0);
        BOOST_TEST((c.out == d.out));
        int with = 0;
        for (const std::string& x : lines(c.out)) with += has(x, "\"derived_enclosure\":{");
        BOOST_TEST(with > 10);
    }
    std::printf("sphere --L-is-direction vs --ellipsoid R,R,R: %zu records (%d reflecting) x 3 paths x 2 formats\n",
                recs.size(), reflecting);
}

// The limit: the point light L = C + 2^k d, solved by the sphere's quartic solver, approaches the
// direction's N: |N_k - N| <= 2^(24 - k) (|S - C| + R) for k = 32, 48, 64, and within one ulp
// (both correctly rounded, the exact values 2^-100-close) at k = 100.
BOOST_AUTO_TEST_CASE(limit_of_point_lights) {
    const std::vector<Rec> recs = random_records(60);
    std::string dir_in;
    for (const Rec& x : recs) {
        for (double v : x.s) dir_in += hex(v) + " ";
        for (double v : x.d) dir_in += hex(v) + " ";
        for (double v : x.c) dir_in += hex(v) + " ";
        dir_in += hex(x.r) + "\n";
    }
    const auto inf = lines(run("solve --L-is-direction", dir_in).out);
    BOOST_REQUIRE(inf.size() == recs.size());
    int compared = 0;
    for (int k : {32, 48, 64, 100}) {
        std::string in;
        std::vector<std::size_t> idx;
        for (std::size_t j = 0; j < recs.size(); ++j) {
            if (!has(inf[j], "\"reflects\",\"flags\":[]")) continue;
            const Rec& x = recs[j];
            idx.push_back(j);
            for (double v : x.s) in += hex(v) + " ";
            for (int i = 0; i < 3; ++i) {  // C_i + 2^k d_i, exactly, as a rational
                mpq_class l = mpq_class(x.c[i]) + mpq_class(x.d[i]) * (mpq_class(1) << k);
                l.canonicalize();
                in += l.get_str() + " ";
            }
            for (double v : x.c) in += hex(v) + " ";
            in += hex(x.r) + "\n";
        }
        const auto pt = lines(run("solve", in).out);
        BOOST_REQUIRE(pt.size() == idx.size());
        for (std::size_t m = 0; m < idx.size(); ++m) {
            const Rec& x = recs[idx[m]];
            BOOST_REQUIRE(has(pt[m], "\"reflects\""));
            const auto a = n_of(pt[m]), b = n_of(inf[idx[m]]);
            double sc = 0;
            for (int i = 0; i < 3; ++i) sc += (x.s[i] - x.c[i]) * (x.s[i] - x.c[i]);
            const double bound = std::ldexp(std::sqrt(sc) + x.r, 24 - k);
            for (int i = 0; i < 3; ++i) {
                if (k < 100)
                    BOOST_TEST(std::fabs(a[i] - b[i]) <= bound, "k " << k << " record " << idx[m] << " N_" << i);
                else
                    BOOST_TEST(std::fabs(a[i] - b[i]) <= std::fabs(std::nextafter(b[i], INFINITY) - b[i]),
                               "k 100 record " << idx[m] << " N_" << i);
            }
            ++compared;
        }
    }
    BOOST_TEST(compared > 40);
    std::printf("limit: %d (record, k) pairs, point light at C + 2^k d vs the direction\n", compared);
}
