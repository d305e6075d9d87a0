// Tests of the command-line tool (src/cli/*.cpp, docs/cli.md), run as a
// separate process at ALHAZEN_CLI_PATH.
//
// Expected values: the hand-derived case S = (2,0,0), L = (0,2,0) has
// N = (sqrt(2)/2, sqrt(2)/2, 0) (the bisector of S and L meets the unit
// circle there), whose correct rounding is 0x1.6a09e667f3bcdp-1 (sqrt(0.5)
// is correctly rounded by IEEE sqrt); the example's statuses are derived
// in docs/cli.md from the shadow predicate of docs/derivation.md; the
// rest checks the documented contract (order, error records, exit codes).
#define BOOST_TEST_MODULE cli
#include <boost/test/unit_test.hpp>

#include <gmpxx.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "alhazen/alhazen.hpp"
#include "support/random.hpp"
#include "support/cli.hpp"

namespace {

using Run = alhazen_test::CliRun;
using alhazen_test::slurp_file;

struct TempDir {
    std::string path;
    TempDir() {
        char tmpl[] = "/tmp/alhazen_cli_test_XXXXXX";
        const char* p = mkdtemp(tmpl);
        BOOST_REQUIRE(p != nullptr);
        path = p;
    }
    ~TempDir() { std::system(("rm -rf '" + path + "'").c_str()); }
    std::string file(const std::string& name, const std::string& content) const {
        std::string f = path + "/" + name;
        std::ofstream(f, std::ios::binary) << content;
        return f;
    }
};

// Runs `alhazen ARGS` with `input` on standard input.
Run run(const std::string& args, const std::string& input = "") {
    return alhazen_test::run_cli_shell(args, input, "cli_test");
}

constexpr auto& lines = alhazen_test::split_lines;

constexpr auto& contains = alhazen_test::has;

// The value of "line" in a JSON Lines record.
long line_of(const std::string& json) {
    const std::string key = "{\"line\":";
    if (json.compare(0, key.size(), key) != 0) return -1;
    return std::strtol(json.c_str() + key.size(), nullptr, 10);
}

// Returns the three [lo, hi] string pairs of "enclosure".
std::vector<std::string> enclosure_strings(const std::string& json) {
    std::vector<std::string> out;
    std::size_t p = json.find("\"enclosure\":[");
    if (p == std::string::npos) return out;
    std::size_t end = json.find("]]", p);
    for (std::size_t q = json.find('"', p + 12); q < end; q = json.find('"', q + 1)) {
        std::size_t r = json.find('"', q + 1);
        out.push_back(json.substr(q + 1, r - q - 1));
        q = r;
    }
    return out;
}

mpq_class exact(const std::string& text) {
    alhazen::NumberParse p = alhazen::parse_number(text);
    BOOST_REQUIRE_MESSAGE(p.ok, "enclosure endpoint '" << text << "': " << p.error);
    return mpq_class(p.value.exact_text(), 10);
}

}  // namespace

BOOST_AUTO_TEST_CASE(help_and_version) {
    for (const char* args : {"--help", "solve --help", "classify --help"}) {
        Run r = run(args);
        BOOST_TEST_INFO("args: " << args);
        BOOST_TEST(r.code == 0);
        BOOST_TEST(contains(r.out, "Usage: alhazen"));
    }
    BOOST_TEST(contains(run("--help").out, "solve"));
    BOOST_TEST(contains(run("--help").out, "classify"));
    BOOST_TEST(contains(run("solve --help").out, "--threads"));
    Run v = run("--version");
    BOOST_TEST(v.code == 0);
    BOOST_TEST(v.out == std::string("alhazen ") + alhazen::version() + "\n");
    BOOST_TEST(contains(run("solve --version").out, std::string("alhazen ") + alhazen::version()));
}

BOOST_AUTO_TEST_CASE(usage_errors_exit_2) {
    struct Case {
        const char* args;
        const char* message;
    };
    for (const Case& c : {Case{"", "Usage"}, Case{"frobnicate", "unknown command 'frobnicate'"},
                          Case{"solve --frobnicate", "unknown option '--frobnicate'"},
                          Case{"solve -x", "unknown option '-x'"},
                          Case{"solve --bits 0", "--bits must be an integer from 1 to 100000"},
                          Case{"solve --bits 100001", "--bits must be an integer"},
                          Case{"solve --bits", "option --bits needs a value"},
                          Case{"solve --format xml", "--format must be jsonl or csv"},
                          Case{"solve --path slow", "--path must be certified, exact or fast"},
                          Case{"solve --threads -1", "--threads must be an integer"},
                          Case{"solve --S 1,2,3", "--S needs --L"},
                          Case{"solve --S 1,2 --L 0,2,0", "--S expects three comma-separated numbers"},
                          Case{"solve --S 2,0,0 --L 0,abc,0", "--L component 2 'abc': not a number"},
                          Case{"solve --S 2,0,0 --L 0,2,0 --radius 1/0", "--radius '1/0': division by zero"},
                          Case{"solve --example --S 2,0,0 --L 0,2,0", "give only one input"},
                          Case{"solve a b", "unexpected argument 'b'"},
                          Case{"solve --example=yes", "option --example takes no value"},
                          Case{"classify --bits 10", "unknown option '--bits'"},
                          Case{"solve /nonexistent/file", "cannot open '/nonexistent/file'"}}) {
        Run r = run(c.args);
        BOOST_TEST_INFO("args: " << c.args << " stderr: " << r.err);
        BOOST_TEST(r.code == 2);
        BOOST_TEST(contains(r.err, c.message));
        BOOST_TEST(r.out.empty());
    }
}

BOOST_AUTO_TEST_CASE(hand_derived_case) {
    for (const char* path : {"exact", "certified"}) {
        Run r = run(std::string("solve --S 2,0,0 --L 0,2,0 --path ") + path);
        BOOST_TEST_INFO("path " << path << " stderr: " << r.err);
        BOOST_TEST(r.code == 0);
        auto ls = lines(r.out);
        BOOST_REQUIRE_EQUAL(ls.size(), 1u);
        const std::string& j = ls[0];
        BOOST_TEST(contains(j, "{\"line\":0,\"status\":\"reflects\",\"flags\":[],"));
        BOOST_TEST(contains(j, "\"n\":[\"0x1.6a09e667f3bcdp-1\",\"0x1.6a09e667f3bcdp-1\",\"0x0p+0\"]"));
        BOOST_TEST(contains(j, "\"n_decimal\":[\"0.7071067811865476\",\"0.7071067811865476\",\"0\"]"));
        BOOST_TEST(contains(j, "\"exact\":false"));
        // The enclosures contain sqrt(2)/2: lo^2 <= 1/2 <= hi^2 with 0 < lo, exactly;
        // the z enclosure is the point 0; each width is <= 2^-64.
        auto e = enclosure_strings(j);
        BOOST_REQUIRE_EQUAL(e.size(), 6u);
        const mpq_class half(1, 2), width = mpq_class(1, 1) / mpq_class(mpz_class(1) << 64);
        for (int i = 0; i < 2; ++i) {
            mpq_class lo = exact(e[2 * i]), hi = exact(e[2 * i + 1]);
            BOOST_TEST(lo > 0);
            BOOST_TEST(lo * lo <= half);
            BOOST_TEST(hi * hi >= half);
            BOOST_TEST(hi - lo <= width);
        }
        BOOST_TEST(exact(e[4]) == 0);
        BOOST_TEST(exact(e[5]) == 0);
    }
    // Blanks inside a point option are allowed; the answer is the same.
    Run b = run("solve --S '2, 0, 0' --L ' 0,2 ,0'");
    BOOST_TEST(b.code == 0);
    BOOST_TEST(b.out == run("solve --S 2,0,0 --L 0,2,0").out);
    // The same query on a translated sphere: S-C = (2,0,0), L-C = (0,2,0).
    Run t = run("solve --S 12,10,0 --L 10,12,0 --center 10,10,0 --radius 1 --path exact");
    BOOST_TEST(t.code == 0);
    BOOST_TEST(contains(t.out, "\"status\":\"reflects\""));
    // 10 + sqrt(2)/2 = 10.7071067811865475..., binary64 neighbours are 2^-49 apart.
    BOOST_TEST(contains(t.out, "\"n_decimal\":[\"10.707106781186548\",\"10.707106781186548\",\"0\"]"));
}

BOOST_AUTO_TEST_CASE(rational_solution_is_exact) {
    // S = (2/5, 11/5, 0), L = (2, 1, 0): N = (3/5, 4/5, 0), since S - N = N + u and
    // L - N = N - u with u = (-4/5, 3/5, 0) perpendicular to N (mirror images about N).
    Run r = run("solve --S 0.4,2.2,0 --L 2,1,0 --path exact");
    BOOST_TEST(r.code == 0);
    BOOST_TEST(contains(r.out, "\"n\":[\"0x1.3333333333333p-1\",\"0x1.999999999999ap-1\",\"0x0p+0\"]"));
    BOOST_TEST(contains(r.out, "\"enclosure\":[[\"3/5\",\"3/5\"],[\"4/5\",\"4/5\"],[\"0\",\"0\"]],\"exact\":true"));
}

BOOST_AUTO_TEST_CASE(example_statuses) {
    // Derivation of each status: docs/cli.md, "The built-in example".
    const std::vector<std::pair<long, std::string>> expected = {
        {3, "\"status\":\"reflects\",\"flags\":[]"},
        {5, "\"status\":\"reflects\",\"flags\":[]"},
        {7, "\"status\":\"reflects\",\"flags\":[]"},
        {9, "\"status\":\"shadowed\",\"flags\":[]"},
        {11, "\"status\":\"reflects\",\"flags\":[\"grazing\""},
        {13, "\"status\":\"reflects\",\"flags\":[\"pole\""},
        {15, "\"status\":\"invalid\",\"flags\":[\"light_not_outside\"]"}};
    for (const char* cmd : {"solve --example --path exact", "solve --example", "classify --example"}) {
        Run r = run(cmd);
        BOOST_TEST_INFO("command: " << cmd << " stderr: " << r.err);
        BOOST_TEST(r.code == 0);
        auto ls = lines(r.out);
        BOOST_REQUIRE_EQUAL(ls.size(), expected.size());
        for (std::size_t i = 0; i < ls.size(); ++i) {
            BOOST_TEST_INFO("record " << i << ": " << ls[i]);
            BOOST_TEST(line_of(ls[i]) == expected[i].first);
            BOOST_TEST(contains(ls[i], expected[i].second));
        }
    }
    // The grazing record's N is the tangency point (4/5, 3/5, 0), exactly.
    Run g = run("solve --S 0.35,1.2,0 --L 1.25,0,0 --path exact");
    BOOST_TEST(contains(g.out, "\"enclosure\":[[\"4/5\",\"4/5\"],[\"3/5\",\"3/5\"],[\"0\",\"0\"]],\"exact\":true"));
}

BOOST_AUTO_TEST_CASE(error_records_and_exit_codes) {
    const std::string input = "# comment\n2 0 0 0 2 0\n1 2 3\n2 0 0 0 2 0 extra 1 2 3 4\n2 0 0 zero 2 0\n\n2,0,0,0,2,0\n";
    for (const char* fmt : {"jsonl", "csv"}) {
        Run r = run(std::string("solve --format ") + fmt, input);
        BOOST_TEST_INFO("format " << fmt);
        BOOST_TEST(r.code == 1);
        auto ls = lines(r.out);
        if (std::string(fmt) == "jsonl") {
            BOOST_REQUIRE_EQUAL(ls.size(), 5u);
            BOOST_TEST(contains(ls[0], "{\"line\":2,\"status\":\"reflects\""));
            BOOST_TEST(ls[1] == "{\"line\":3,\"status\":\"error\",\"message\":\"line 3: expected 6 or 10 fields "
                                "(sx sy sz lx ly lz [cx cy cz r]), got 3\"}");
            BOOST_TEST(ls[2] == "{\"line\":4,\"status\":\"error\",\"message\":\"line 4: expected 6 or 10 fields "
                                "(sx sy sz lx ly lz [cx cy cz r]), got 11\"}");
            BOOST_TEST(ls[3] == "{\"line\":5,\"status\":\"error\",\"message\":\"line 5: field 4 (lx) 'zero': not a number\"}");
            BOOST_TEST(contains(ls[4], "{\"line\":7,\"status\":\"reflects\""));
        } else {
            BOOST_REQUIRE_EQUAL(ls.size(), 6u);
            BOOST_TEST(ls[0] == "line,status,flags,n_x,n_y,n_z,n_decimal_x,n_decimal_y,n_decimal_z,enclosure_x_lo,"
                                "enclosure_x_hi,enclosure_y_lo,enclosure_y_hi,enclosure_z_lo,enclosure_z_hi,exact,"
                                "algebraic_kind,algebraic_factor,algebraic_lo,algebraic_hi,algebraic_x,message");
            BOOST_TEST(ls[1].rfind("2,reflects,,0x1.6a09e667f3bcdp-1,0x1.6a09e667f3bcdp-1,0x0p+0,0.7071067811865476,", 0) == 0u);
            BOOST_TEST(ls[4] == "5,error" + std::string(20, ',') + "line 5: field 4 (lx) 'zero': not a number");
        }
    }
    // Every record fine: exit 0, also from a file and from '-'.
    TempDir dir;
    std::string f = dir.file("ok.txt", "2 0 0 0 2 0\n-3 0.5 0 3 0 0");
    Run a = run("solve '" + f + "'");
    Run b = run("solve -", "2 0 0 0 2 0\n-3 0.5 0 3 0 0");
    BOOST_TEST(a.code == 0);
    BOOST_TEST(b.code == 0);
    BOOST_TEST(a.out == b.out);
    BOOST_TEST(lines(a.out).size() == 2u);
    // A read error part-way (FILE is a directory): exit 2 with the reason.
    Run d = run("solve '" + dir.path + "'");
    BOOST_TEST(d.code == 2);
    BOOST_TEST(contains(d.err, "read error"));
    // Empty input: no output, exit 0.
    Run e = run("solve", "");
    BOOST_TEST(e.code == 0);
    BOOST_TEST(e.out.empty());
    // classify has the same error records and exit code.
    Run c = run("classify", input);
    BOOST_TEST(c.code == 1);
    auto cl = lines(c.out);
    BOOST_REQUIRE_EQUAL(cl.size(), 5u);
    BOOST_TEST(cl[0] == "{\"line\":2,\"status\":\"reflects\",\"flags\":[]}");
    BOOST_TEST(cl[3] == "{\"line\":5,\"status\":\"error\",\"message\":\"line 5: field 4 (lx) 'zero': not a number\"}");
    // The fast path takes binary64 inputs only: 0.1 is an error record there.
    Run fast = run("solve --path fast", "2 0 0 0 2 0\n0.1 3 0 0 2 0\n");
    BOOST_TEST(fast.code == 1);
    auto fl = lines(fast.out);
    BOOST_REQUIRE_EQUAL(fl.size(), 2u);
    BOOST_TEST(contains(fl[0], "\"status\":\"reflects\""));
    BOOST_TEST(!contains(fl[0], "enclosure"));
    BOOST_TEST(contains(fl[1], "{\"line\":2,\"status\":\"error\",\"message\":\"line 2: --path fast takes binary64 inputs only"));
}

// Many records (more than one internal batch of 4096), with comments and
// error records mixed in: the output is in input order, one record per
// input record, and the same bytes for 1 and 2 threads.
BOOST_AUTO_TEST_CASE(batch_order_and_thread_independence) {
    std::mt19937_64 rng(alhazen_test::test_seed("batch_order_and_thread_independence", 1234));
    std::uniform_real_distribution<double> coord(-4.0, 4.0);
    const long n = alhazen_test::iterations(5000);
    std::string input;
    std::vector<long> record_lines;
    std::vector<bool> is_error;
    long line = 0;
    char buf[256];
    for (long i = 0; i < n; ++i) {
        if (i % 50 == 0) {
            input += "# comment\n";
            ++line;
        }
        ++line;
        record_lines.push_back(line);
        if (i % 97 == 13) {
            input += "1 2 oops 4 5 6\n";
            is_error.push_back(true);
            continue;
        }
        double s[3], l[3];
        for (int k = 0; k < 3; ++k) {
            s[k] = coord(rng);
            l[k] = coord(rng);
        }
        std::snprintf(buf, sizeof buf, "%a %a %a %a %a %a\n", s[0], s[1], s[2], l[0], l[1], l[2]);
        input += buf;
        is_error.push_back(false);
    }
    Run one = run("solve --threads 1", input);
    Run two = run("solve --threads 2", input);
    BOOST_TEST(one.code == 1);
    BOOST_TEST(two.code == 1);
    BOOST_TEST(one.out == two.out);
    auto ls = lines(one.out);
    BOOST_REQUIRE_EQUAL(ls.size(), record_lines.size());
    for (std::size_t i = 0; i < ls.size(); ++i) {
        if (line_of(ls[i]) != record_lines[i] || contains(ls[i], "\"status\":\"error\"") != is_error[i]) {
            BOOST_ERROR("record " << i << " out of order or wrong kind: " << ls[i]);
            break;
        }
    }
    Run c1 = run("classify --format csv", input);
    BOOST_TEST(c1.code == 1);
    BOOST_TEST(lines(c1.out).size() == record_lines.size() + 1);
    Run f1 = run("solve --path fast --threads 1", input);
    Run f2 = run("solve --path fast --threads 2", input);
    BOOST_TEST(f1.out == f2.out);
    BOOST_TEST(lines(f1.out).size() == record_lines.size());
}
