// `verify` (src/datasets/verify*.cpp, src/cli/cmd_verify.cpp): it catches
// planted errors — a 2-ulp error, a wrong status, a missing record — and
// sets the exit code from the thresholds; the answers derived from the
// dataset itself pass with 0 ulps; the results formats (indexed text,
// positional text, JSONL), --run with a real program, and the built-in
// implementations work; ulp distances, norm ulps and quantiles are exact
// (hand-derived); results files with contradicting, out-of-order and
// unmatched answers FAIL with their reason; the matching counts of
// ResultsReader on hand-made streams; the line limit; the JSON report has
// no null and no JSON inside strings; datasets, results and manifests that
// are directories, FIFOs, character devices (made with mknod inside the
// test's directory), huge lines, unknown schema or checksum algorithm give
// exit 2 with a clear message.  (Real --run programs:
// tests/hardening/test_verify_run.cpp.)  Every file is in a mkdtemp
// directory.
#define BOOST_TEST_MODULE datasets_verify
#include <boost/test/unit_test.hpp>

#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sys/stat.h>
#include <sstream>

#include "datasets/dataset_record.hpp"
#include "datasets/json_read.hpp"
#include "datasets/verify.hpp"
#include "datasets/verify_io.hpp"
#include "hardening/process.hpp"

using namespace alhazen;
using namespace alhazen::datasets;

namespace {

std::string cli() { return ALHAZEN_CLI_PATH; }

alhazen_test::TempDir& test_dir() {
    static alhazen_test::TempDir d("test_verify");
    return d;
}

// Runs the CLI with argv (no shell), stdout/stderr captured in the test's directory.
alhazen_test::ProcessResult run_cli(std::vector<std::string> args) {
    args.insert(args.begin(), ALHAZEN_CLI_PATH);
    return alhazen_test::run_process(args, "", test_dir(), 120);
}

bool has(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

// Every value in the tree: no null anywhere, and no string that holds a JSON object or array.
void check_plain_json(const JsonValue& v, const std::string& where) {
    BOOST_TEST((v.kind != JsonValue::Kind::null), "null at " << where);
    if (v.is_string()) BOOST_TEST(!(v.text.size() > 1 && (v.text[0] == '{' || v.text[0] == '[')), "JSON in a string at " << where);
    for (std::size_t i = 0; i < v.items.size(); ++i) check_plain_json(v.items[i], where + "[" + std::to_string(i) + "]");
    for (const auto& m : v.members) check_plain_json(m.second, where + "." + m.first);
}

int shell(const std::string& cmd) {
    int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

void spit(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string tmp(const std::string& name) { return test_dir().file(name); }

// Where the shell sends the CLI's output in these tests (inside the test's directory).
std::string sink() { return " > '" + tmp("sink.txt") + "' 2>&1"; }

struct Fixture {
    std::string dataset = tmp("data.jsonl");
    std::vector<DatasetRecord> records;
    Fixture() {
        int rc = shell(cli() + " generate --count 15 --families generic_near,pole,on_sphere,shadowed,invalid --seed 11 "
                               "--no-progress --output " + dataset);
        BOOST_TEST_REQUIRE(rc == 0);
        std::istringstream in(slurp(dataset));
        std::string line;
        while (std::getline(in, line)) {
            DatasetRecord r;
            std::string err;
            BOOST_TEST_REQUIRE(parse_record_jsonl(line, r, err), err);
            records.push_back(r);
        }
    }
    ~Fixture() {
        std::remove(dataset.c_str());
        std::remove((dataset + ".manifest.json").c_str());
    }
    // The certified answers as an indexed text results file; `edit` may change a line or drop it ("").
    std::string results(const std::function<std::string(std::size_t, const std::string&)>& edit = {}) const {
        std::string out = "# index status nx ny nz\n";
        for (std::size_t i = 0; i < records.size(); ++i) {
            const auto& r = records[i];
            Answer::Kind k = r.classification.status == Status::reflects ? Answer::Kind::reflects
                           : r.classification.status == Status::shadowed ? Answer::Kind::shadowed
                                                                          : Answer::Kind::invalid;
            std::string line = std::to_string(r.key.index) + " " + answer_text(k, r.n);
            if (edit) line = edit(i, line);
            if (!line.empty()) out += line + "\n";
        }
        return out;
    }
    std::size_t first_reflecting(Family f) const {
        for (std::size_t i = 0; i < records.size(); ++i)
            if (records[i].key.family == f && records[i].classification.status == Status::reflects) return i;
        return records.size();
    }
};

std::string hex_of(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%a", v);
    return b;
}

JsonValue report_of(const std::string& path) {
    JsonValue v;
    std::string err;
    BOOST_TEST_REQUIRE(parse_json(slurp(path), v, err), err);
    return v;
}

const JsonValue* family_of(const JsonValue& report, const char* name) {
    for (const auto& f : report.find("families")->items)
        if (f.find("name")->text == name) return &f;
    return nullptr;
}

}  // namespace

BOOST_AUTO_TEST_CASE(ulp_distance_and_quantiles_hand_derived) {
    BOOST_TEST(ulp_distance(1.0, 1.0) == 0u);
    BOOST_TEST(ulp_distance(0.0, -0.0) == 0u);
    BOOST_TEST(ulp_distance(1.0, std::nextafter(1.0, 2.0)) == 1u);
    BOOST_TEST(ulp_distance(1.0, 2.0) == (std::uint64_t{1} << 52));  // 2^52 doubles in [1, 2)
    BOOST_TEST(ulp_distance(-0x1p-1074, 0x1p-1074) == 2u);          // -tiny, 0, +tiny
    BOOST_TEST(ulp_distance(1.0, NAN) == UINT64_MAX);
    BOOST_TEST(ulp_distance(INFINITY, 1.0) == UINT64_MAX);
    UlpHistogram h;
    for (int i = 0; i < 98; ++i) h.add(0);
    h.add(3);
    h.add(5000);  // bucket [4096, 8192)
    bool exact = false;
    BOOST_TEST(h.quantile(0.5, exact) == 0u);
    BOOST_TEST(exact);
    BOOST_TEST(h.quantile(0.99, exact) == 3u);  // rank 99 of 100
    BOOST_TEST(exact);
    BOOST_TEST(h.quantile(1.0, exact) == 4096u);
    BOOST_TEST(!exact);
    BOOST_TEST(h.max == 5000u);
}

BOOST_AUTO_TEST_CASE(answer_lines) {
    Answer a;
    bool has_index = false;
    std::uint64_t ix = 0;
    BOOST_TEST(parse_answer_line("12 reflects 0x1p-1 0.25 -1e-3", a, has_index, ix));
    BOOST_TEST((a.kind == Answer::Kind::reflects));
    BOOST_TEST(has_index);
    BOOST_TEST(ix == 12u);
    BOOST_TEST(a.n[0] == 0.5);
    BOOST_TEST(a.n[2] == -0.001);
    BOOST_TEST(parse_answer_line("none", a, has_index, ix));
    BOOST_TEST((a.kind == Answer::Kind::none));
    BOOST_TEST(!has_index);
    BOOST_TEST(parse_answer_line("{\"line\":3,\"status\":\"reflects\",\"n\":[\"0x1p+0\",2,\"nan\"]}", a, has_index, ix));
    BOOST_TEST((a.kind == Answer::Kind::reflects));
    BOOST_TEST(std::isnan(a.n[2]));
    BOOST_TEST(parse_answer_line("reflects 1 2", a, has_index, ix));  // two coordinates only
    BOOST_TEST((a.kind == Answer::Kind::unparsable));
    BOOST_TEST(parse_answer_line("shadowed 0 0 0", a, has_index, ix));  // three numbers after a status without N: ignored
    BOOST_TEST((a.kind == Answer::Kind::shadowed));
    BOOST_TEST(parse_answer_line("shadowed 0 0", a, has_index, ix));
    BOOST_TEST((a.kind == Answer::Kind::unparsable));
    BOOST_TEST(parse_answer_line("3 invalid x y z", a, has_index, ix));
    BOOST_TEST((a.kind == Answer::Kind::unparsable));
    BOOST_TEST(parse_answer_line("{\"line\":4,\"status\":\"error\",\"message\":\"m\"}", a, has_index, ix));
    BOOST_TEST((a.kind == Answer::Kind::unparsable));  // an error answer is no answer
    BOOST_TEST(a.has_seq);
    BOOST_TEST(a.seq == 4u);
    BOOST_TEST(parse_answer_line("7 sideways", a, has_index, ix));
    BOOST_TEST((a.kind == Answer::Kind::unparsable));
    BOOST_TEST(!parse_answer_line("  # comment", a, has_index, ix));
    BOOST_TEST(!parse_answer_line("", a, has_index, ix));
}

BOOST_AUTO_TEST_CASE(norm_ulps_hand_derived) {
    double err = -1;
    // |d| = 2^-52 on the unit sphere: 2^-52 * 2^53 = 2 norm ulps.
    BOOST_TEST(norm_ulps({1.0, 0x1p-52, 0.0}, {1.0, 0.0, 0.0}, 1.0, err) == 2.0);
    BOOST_TEST(err == 0x1p-52);
    // d = (3, 4, 0) * 2^-53: |d| = 5 * 2^-53 (a 3-4-5 triangle): 5 norm ulps for R = 1, 10 for R = 1/2.
    const std::array<double, 3> n{0.5, 0.25, 0.0}, a{0.5 + 3 * 0x1p-53, 0.25 + 4 * 0x1p-53, 0.0};
    BOOST_TEST(norm_ulps(a, n, 1.0, err) == 5.0);
    BOOST_TEST(err == 5 * 0x1p-53);
    BOOST_TEST(norm_ulps(a, n, 0.5, err) == 10.0);
    // The case: a 1e-17 error on a coordinate of 1e-18 is more than 10^16 ulps, but 1e-17 * 2^53 ~ 0.09 norm ulps.
    const std::array<double, 3> z{0.6, 0.8, 1e-18}, zb{0.6, 0.8, 1e-18 + 1e-17};
    BOOST_TEST(ulp_distance(zb[2], z[2]) > std::uint64_t{10000000000000000});
    const double nu = norm_ulps(zb, z, 1.0, err);
    BOOST_TEST(nu > 0.09);
    BOOST_TEST(nu < 0.0901);  // 1e-17 * 9007199254740992 = 0.090072 (the subtraction rounds 1.1e-17 - 1e-18 a little)
    // Non-finite answers: infinite; a finite answer never is (capped at DBL_MAX).
    BOOST_TEST(std::isinf(norm_ulps({NAN, 0, 0}, {1, 0, 0}, 1.0, err)));
    BOOST_TEST(std::isinf(err));
    BOOST_TEST(norm_ulps({-1e308, 0, 0}, {1e308, 0, 0}, 1.0, err) == DBL_MAX);
    BOOST_TEST(err == DBL_MAX);
    BOOST_TEST(norm_ulps(n, n, 1.0, err) == 0.0);
    BOOST_TEST(err == 0.0);
}

BOOST_AUTO_TEST_CASE(line_reader_limit) {
    std::istringstream in(std::string(10, 'a') + "\n" + std::string(11, 'b') + "\nc\n" + std::string(3, '\0') + "\nlast");
    LineReader r(istream_fill(in), 10);
    std::string line;
    BOOST_TEST((r.next(line) == LineReader::Status::line));
    BOOST_TEST(line == std::string(10, 'a'));  // exactly the limit: accepted
    BOOST_TEST((r.next(line) == LineReader::Status::too_long));  // one byte more: refused, skipped to its end
    BOOST_TEST(line == std::string(10, 'b'));
    BOOST_TEST((r.next(line) == LineReader::Status::line));
    BOOST_TEST(line == "c");
    BOOST_TEST(r.line_number() == 3u);
    BOOST_TEST((r.next(line) == LineReader::Status::line));
    BOOST_TEST(line == std::string(3, '\0'));
    BOOST_TEST((r.next(line) == LineReader::Status::line));  // a last line without a newline
    BOOST_TEST(line == "last");
    BOOST_TEST((r.next(line) == LineReader::Status::end));
    BOOST_TEST(line_limit == std::size_t{1} << 20);
}

namespace {

struct Matched {
    std::vector<Answer::Kind> kinds;
    MatchStats st;
};

// Matches the answers `text` to records with indices `ix`, in order.
Matched match(const std::string& text, const std::vector<std::uint64_t>& ix) {
    std::istringstream in(text);
    ResultsReader r(in);
    Matched m;
    for (auto i : ix) m.kinds.push_back(r.answer_for(i).kind);
    m.st = r.finish();
    return m;
}

}  // namespace

BOOST_AUTO_TEST_CASE(matching_counts_hand_derived) {
    using K = Answer::Kind;
    // Duplicate: record 1's answer twice (equal), then a contradicting one for 2.
    Matched m = match("0 none\n1 shadowed\n1 shadowed\n2 invalid\n2 none\n", {0, 1, 2});
    BOOST_TEST((m.kinds == std::vector<K>{K::none, K::shadowed, K::invalid}));
    BOOST_TEST(m.st.lines == 5u);
    BOOST_TEST(m.st.matched == 3u);
    BOOST_TEST(m.st.duplicates == 2u);
    BOOST_TEST(m.st.contradicting == 1u);
    BOOST_TEST(m.st.extra == 0u);
    // Out of order: 2 before 1; record 1 is missing, answer 1 is extra.
    m = match("0 none\n2 none\n1 none\n", {0, 1, 2});
    BOOST_TEST((m.kinds == std::vector<K>{K::none, K::missing, K::none}));
    BOOST_TEST(m.st.out_of_order == 1u);
    BOOST_TEST(m.st.extra == 1u);
    BOOST_TEST(m.st.matched == 2u);
    // An index no record has: extra; the records it skipped over are missing.
    m = match("5 none\n", {0, 1, 2});
    BOOST_TEST((m.kinds == std::vector<K>{K::missing, K::missing, K::missing}));
    BOOST_TEST(m.st.extra == 1u);
    BOOST_TEST(m.st.out_of_order == 0u);
    // Mixed: a positional line in an indexed stream is extra.
    m = match("0 none\nnone\n1 none\n", {0, 1});
    BOOST_TEST((m.kinds == std::vector<K>{K::none, K::none}));
    BOOST_TEST(m.st.mixed == 1u);
    BOOST_TEST(m.st.extra == 1u);
    // An unreadable line without an index in an indexed stream: extra and unparsable.
    m = match("0 none\ngarbage\n1 none\n", {0, 1});
    BOOST_TEST(m.st.extra == 1u);
    BOOST_TEST(m.st.unparsable_unmatched == 1u);
    BOOST_TEST(m.st.mixed == 0u);
    // Positional: garbage takes a position; answers beyond the last record are extra.
    m = match("none\ngarbage\nnone\nnone\n", {7, 8, 9});
    BOOST_TEST((m.kinds == std::vector<K>{K::none, K::unparsable, K::none}));
    BOOST_TEST(m.st.extra == 1u);
    BOOST_TEST(!m.st.indexed);
    // Positional with solve's "line": a repeated line is a duplicate (takes no position), a smaller one out of order.
    m = match("{\"line\":1,\"status\":\"shadowed\"}\n{\"line\":1,\"status\":\"invalid\"}\n"
              "{\"line\":3,\"status\":\"invalid\"}\n{\"line\":2,\"status\":\"shadowed\"}\n",
              {0, 1, 2});
    BOOST_TEST((m.kinds == std::vector<K>{K::shadowed, K::invalid, K::shadowed}));
    BOOST_TEST(m.st.duplicates == 1u);
    BOOST_TEST(m.st.contradicting == 1u);
    BOOST_TEST(m.st.out_of_order == 1u);
    BOOST_TEST(m.st.extra == 0u);
    // A line longer than the limit: one unparsable answer (positional), in bounded memory.
    m = match(std::string(line_limit + 5, 'x') + "\nnone\n", {0, 1});
    BOOST_TEST((m.kinds == std::vector<K>{K::unparsable, K::none}));
    BOOST_TEST(m.st.too_long == 1u);
    // A dataset whose indices do not ascend cannot be matched to indexed answers.
    std::istringstream in("1 none\n0 none\n");
    ResultsReader r(in);
    r.answer_for(1);
    BOOST_TEST(r.dataset_order_error().empty());
    r.answer_for(0);
    BOOST_TEST(has(r.dataset_order_error(), "do not ascend (index 0 after 1)"));
}

BOOST_FIXTURE_TEST_SUITE(planted, Fixture)

BOOST_AUTO_TEST_CASE(exact_answers_pass_with_zero_ulps) {
    const std::string res = tmp("ok.txt"), rep = tmp("ok.json");
    spit(res, results());
    BOOST_TEST(shell(cli() + " verify " + dataset + " --results " + res +
                     " --max-ulps 0 --max-misclassified 0 --report-json " + rep + sink()) == 0);
    JsonValue r = report_of(rep);
    BOOST_TEST(r.find("pass")->boolean);
    for (const auto& f : r.find("families")->items) {
        BOOST_TEST(f.find("misclassified")->text == "0");
        BOOST_TEST(f.find("missing")->text == "0");
        if (f.find("ulps")->find("max")) BOOST_TEST(f.find("ulps")->find("max")->text == "0");
    }
    // Positional answers (no index) and "none" for the records that do not reflect pass too.
    std::string pos = results([&](std::size_t i, const std::string& line) {
        std::string body = line.substr(line.find(' ') + 1);
        return records[i].classification.status == Status::reflects ? body : std::string("none");
    });
    spit(res, pos);
    BOOST_TEST(shell(cli() + " verify " + dataset + " --results " + res + " --max-ulps 0 --max-misclassified 0 " + sink()) == 0);
    std::remove(res.c_str());
    std::remove(rep.c_str());
}

BOOST_AUTO_TEST_CASE(two_ulp_error_is_caught) {
    const std::size_t victim = first_reflecting(Family::generic_near);
    BOOST_TEST_REQUIRE(victim < records.size());
    const std::string res = tmp("ulp.txt"), rep = tmp("ulp.json");
    spit(res, results([&](std::size_t i, const std::string& line) {
        if (i != victim) return line;
        std::array<double, 3> n = records[i].n;
        n[1] = std::nextafter(std::nextafter(n[1], INFINITY), INFINITY);
        return std::to_string(records[i].key.index) + " " + answer_text(Answer::Kind::reflects, n);
    }));
    BOOST_TEST(shell(cli() + " verify " + dataset + " --results " + res + " --max-ulps 1 --report-json " + rep + sink()) == 1);
    JsonValue r = report_of(rep);
    BOOST_TEST(!r.find("pass")->boolean);
    const JsonValue* f = family_of(r, "generic_near");
    BOOST_TEST_REQUIRE(f);
    BOOST_TEST(f->find("ulps")->find("max")->text == "2");
    BOOST_TEST(f->find("over_max_ulps")->text == "1");
    const auto& worst = f->find("worst")->items;
    BOOST_TEST_REQUIRE(worst.size() == 1u);
    BOOST_TEST(worst[0].find("ulps")->text == "2");
    // The worst case is reproducible: it is the dataset record itself.
    DatasetRecord back;
    std::string err;
    const JsonValue* rec_obj = worst[0].find("record");
    BOOST_TEST_REQUIRE(rec_obj->is_object());  // a nested object, not JSON inside a string
    BOOST_TEST(rec_obj->find("index")->text == std::to_string(records[victim].key.index));
    BOOST_TEST(rec_obj->find("family_index")->text == std::to_string(records[victim].key.family_index));
    BOOST_TEST(rec_obj->find("s")->items[0].text == hex_of(records[victim].query.s[0]));
    const JsonValue* ans_obj = worst[0].find("answer");
    BOOST_TEST_REQUIRE(ans_obj->is_object());
    BOOST_TEST(ans_obj->find("status")->text == "reflects");
    BOOST_TEST(ans_obj->find("n")->items[1].text == hex_of(std::nextafter(std::nextafter(records[victim].n[1], INFINITY), INFINITY)));
    (void)back;
    (void)err;
    BOOST_TEST(shell(cli() + " verify " + dataset + " --results " + res + " --max-ulps 2 " + sink()) == 0);
    std::remove(res.c_str());
    std::remove(rep.c_str());
}

BOOST_AUTO_TEST_CASE(wrong_status_is_caught) {
    const std::size_t victim = first_reflecting(Family::pole);
    BOOST_TEST_REQUIRE(victim < records.size());
    const std::string res = tmp("status.txt"), rep = tmp("status.json");
    spit(res, results([&](std::size_t i, const std::string& line) {
        return i == victim ? std::to_string(records[i].key.index) + " shadowed" : line;
    }));
    BOOST_TEST(shell(cli() + " verify " + dataset + " --results " + res + " --max-misclassified 0 --report-json " + rep +
                     sink()) == 1);
    JsonValue r = report_of(rep);
    const JsonValue* f = family_of(r, "pole");
    BOOST_TEST_REQUIRE(f);
    BOOST_TEST(f->find("misclassified")->text == "1");
    BOOST_TEST(f->find("confusion")->find("reflects")->find("shadowed")->text == "1");
    BOOST_TEST(f->find("misclassified_cases")->items.size() == 1u);
    BOOST_TEST(shell(cli() + " verify " + dataset + " --results " + res + " --max-misclassified 1 " + sink()) == 0);
    std::remove(res.c_str());
    std::remove(rep.c_str());
}

BOOST_AUTO_TEST_CASE(missing_record_is_caught) {
    const std::string res = tmp("missing.txt"), rep = tmp("missing.json");
    const std::size_t victim = records.size() / 2;
    spit(res, results([&](std::size_t i, const std::string& line) { return i == victim ? std::string() : line; }));
    BOOST_TEST(shell(cli() + " verify " + dataset + " --results " + res + " --max-misclassified 0 --report-json " + rep +
                     sink()) == 1);
    JsonValue r = report_of(rep);
    const JsonValue* f = family_of(r, family_name(records[victim].key.family));
    BOOST_TEST_REQUIRE(f);
    BOOST_TEST(f->find("missing")->text == "1");
    std::remove(res.c_str());
    std::remove(rep.c_str());
}

BOOST_AUTO_TEST_CASE(run_program_and_builtins) {
    // A real program: the library's own CLI on the fast path, reading the inputs from stdin.
    // (solve reads decimals as exact decimal fractions, so it gets hex floats.)
    BOOST_TEST(shell(cli() + " verify " + dataset + " --run '" + cli() +
                     " solve --path fast --threads 1' --run-input hex --max-misclassified 0 " + sink()) == 0);
    // Decimal inputs read back exactly: a program answering N = S is exact where S is on the sphere and lit.
    const std::string rep = tmp("run.json");
    BOOST_TEST(shell(cli() + " verify " + dataset + " --run \"awk '{print \\\"reflects\\\", \\$1, \\$2, \\$3}'\" --report-json " +
                     rep + sink()) == 0);
    JsonValue r = report_of(rep);
    const JsonValue* f = family_of(r, "on_sphere");
    BOOST_TEST_REQUIRE(f);
    std::size_t lit = 0;
    for (const auto& rec : records) lit += rec.key.family == Family::on_sphere && rec.classification.status == Status::reflects;
    BOOST_TEST_REQUIRE(lit > 0u);
    BOOST_TEST(f->find("ulps")->find("count")->text == std::to_string(lit));
    BOOST_TEST(f->find("ulps")->find("max")->text == "0");
    std::remove(rep.c_str());
    // A program that answers nothing: every record is missing.
    BOOST_TEST(shell(cli() + " verify " + dataset + " --run 'cat > " + tmp("run_sink") + "' --max-misclassified 0 " + sink()) == 1);
    // The exact path reproduces the dataset bit for bit.
    BOOST_TEST(shell(cli() + " verify " + dataset + " --implementation exact --max-ulps 0 --max-misclassified 0 " + sink()) == 0);
    BOOST_TEST(shell(cli() + " verify " + dataset + " --implementation fast --max-misclassified 0 " + sink()) == 0);
    BOOST_TEST(shell(cli() + " verify " + dataset + " --implementation nope " + sink()) == 2);
    BOOST_TEST(shell(cli() + " verify " + dataset + sink()) == 2);
    BOOST_TEST(shell(cli() + " verify /nonexistent --implementation fast " + sink()) == 2);
}

BOOST_AUTO_TEST_CASE(results_files_contradicting_out_of_order_unmatched) {
    const std::string res = tmp("m.txt");
    // Contradicting: record 3's answer followed by another status for it.
    spit(res, results([&](std::size_t i, const std::string& line) {
        return i == 3 ? line + "\n" + std::to_string(records[i].key.index) + " none" : line;
    }));
    alhazen_test::ProcessResult r = run_cli({"verify", dataset, "--results", res, "--quiet"});
    BOOST_TEST(r.code == 1, r.out << r.err);
    BOOST_TEST(has(r.out, "result: FAIL\nreason: 1 answer repeats the previous answer's record (duplicated; 1 contradicting it)\n"), r.out);
    BOOST_TEST(has(r.out, "answers: " + std::to_string(records.size()) + " records, " + std::to_string(records.size()) +
                              " answered, 0 missing, 0 extra, 1 duplicated (1 contradicting)"), r.out);
    // Out of order: records 5 and 6 swapped.
    std::vector<std::string> body;
    {
        std::istringstream in(results());
        for (std::string l; std::getline(in, l);) body.push_back(l);
    }
    std::swap(body[1 + 5], body[1 + 6]);  // line 0 is the comment
    std::string swapped;
    for (const auto& l : body) swapped += l + "\n";
    spit(res, swapped);
    r = run_cli({"verify", dataset, "--results", res, "--quiet"});
    BOOST_TEST(r.code == 1);
    BOOST_TEST(has(r.out, "reason: 1 answer is out of order"), r.out);
    BOOST_TEST(has(r.out, "reason: 1 record has no answer (missing; --allow-missing accepts that)"), r.out);
    BOOST_TEST(has(r.out, "reason: 1 answer matches no record (extra"), r.out);
    // --allow-missing does not excuse the out-of-order answer.
    r = run_cli({"verify", dataset, "--results", res, "--quiet", "--allow-missing"});
    BOOST_TEST(r.code == 1);
    BOOST_TEST(!has(r.out, "no answer"), r.out);
    BOOST_TEST(has(r.out, "reason: 1 answer is out of order"), r.out);
    // The answers on standard input.
    spit(res, results());
    alhazen_test::ProcessResult in = alhazen_test::run_process({ALHAZEN_CLI_PATH, "verify", dataset, "--results", "-", "--quiet"},
                                                               res, test_dir(), 120);
    BOOST_TEST(in.code == 0, in.out << in.err);
    BOOST_TEST(has(in.out, "result: PASS\n"));
    // Unmatched: an index no record has (the dataset has 0..74).
    spit(res, results() + "1000000 shadowed\n");
    r = run_cli({"verify", dataset, "--results", res, "--quiet"});
    BOOST_TEST(r.code == 1);
    BOOST_TEST(has(r.out, "0 missing, 1 extra,"), r.out);
    BOOST_TEST(has(r.out, "reason: 1 answer matches no record (extra"), r.out);
    // An unparsable line with an index is that record's answer, unparsable.
    spit(res, results([&](std::size_t i, const std::string& line) {
        return i == 2 ? std::to_string(records[i].key.index) + " reflects 1 2" : line;
    }));
    r = run_cli({"verify", dataset, "--results", res, "--quiet"});
    BOOST_TEST(r.code == 1);
    BOOST_TEST(has(r.out, "reason: 1 answer is unparsable\n"), r.out);
}

BOOST_AUTO_TEST_CASE(norm_and_absolute_error_thresholds) {
    const std::size_t victim = first_reflecting(Family::generic_near);  // unit sphere: R = 1
    BOOST_TEST_REQUIRE(victim < records.size());
    const std::string res = tmp("norm.txt"), rep = tmp("norm.json");
    std::array<double, 3> n = records[victim].n;
    const double moved = std::nextafter(std::nextafter(n[1], INFINITY), INFINITY);
    spit(res, results([&](std::size_t i, const std::string& line) {
        if (i != victim) return line;
        std::array<double, 3> m = n;
        m[1] = moved;
        return std::to_string(records[i].key.index) + " " + answer_text(Answer::Kind::reflects, m);
    }));
    // By hand: the error is |moved - n_y| (one coordinate), exact in double; R = 1.
    const double abs_err = moved - n[1];
    const double expect_norm = abs_err * 0x1p53;
    BOOST_TEST(shell(cli() + " verify " + dataset + " --results " + res + " --report-json " + rep + sink()) == 0);
    JsonValue r = report_of(rep);
    const JsonValue* f = family_of(r, "generic_near");
    BOOST_TEST_REQUIRE(f);
    BOOST_TEST(std::strtod(f->find("norm_ulps")->find("max")->text.c_str(), nullptr) == expect_norm);
    BOOST_TEST(std::strtod(f->find("error")->find("max")->text.c_str(), nullptr) == abs_err);
    char lo[64], hi[64];
    std::snprintf(lo, sizeof lo, "%.17g", expect_norm * 0.999);
    std::snprintf(hi, sizeof hi, "%.17g", expect_norm);
    alhazen_test::ProcessResult p = run_cli({"verify", dataset, "--results", res, "--quiet", "--max-norm-ulps", lo});
    BOOST_TEST(p.code == 1);
    BOOST_TEST(has(p.out, "reason: 1 answer is more than --max-norm-ulps"), p.out);
    BOOST_TEST(run_cli({"verify", dataset, "--results", res, "--quiet", "--max-norm-ulps", hi}).code == 0);
    std::snprintf(lo, sizeof lo, "%.17g", abs_err * 0.999);
    std::snprintf(hi, sizeof hi, "%.17g", abs_err);
    p = run_cli({"verify", dataset, "--results", res, "--quiet", "--max-error", lo});
    BOOST_TEST(p.code == 1);
    BOOST_TEST(has(p.out, "reason: 1 answer is farther than --max-error"), p.out);
    BOOST_TEST(run_cli({"verify", dataset, "--results", res, "--quiet", "--max-error", hi}).code == 0);
    BOOST_TEST(run_cli({"verify", dataset, "--results", res, "--max-error", "-1"}).code == 2);
    BOOST_TEST(run_cli({"verify", dataset, "--results", res, "--max-norm-ulps", "nan"}).code == 2);
}

BOOST_AUTO_TEST_CASE(json_report_is_plain_with_explicit_infinity) {
    const std::size_t victim = first_reflecting(Family::pole);
    BOOST_TEST_REQUIRE(victim < records.size());
    const std::string res = tmp("nan.txt"), rep = tmp("nan.json");
    spit(res, results([&](std::size_t i, const std::string& line) {
        return i == victim ? std::to_string(records[i].key.index) + " reflects nan 0 inf" : line;
    }));
    BOOST_TEST(shell(cli() + " verify " + dataset + " --results " + res + " --report-json " + rep + sink()) == 0);
    const std::string text = slurp(rep);
    BOOST_TEST(!has(text, "null"));
    JsonValue r = report_of(rep);
    check_plain_json(r, "report");
    BOOST_TEST(r.find("schema")->text == "2");
    const JsonValue* th = r.find("thresholds");
    BOOST_TEST(th->find("max_ulps")->text == "inf");
    BOOST_TEST(th->find("max_ulps")->is_string());
    BOOST_TEST(th->find("max_norm_ulps")->text == "inf");
    BOOST_TEST(th->find("max_error")->text == "inf");
    BOOST_TEST(!th->find("allow_missing")->boolean);
    const JsonValue* f = family_of(r, "pole");
    BOOST_TEST(f->find("ulps")->find("max")->text == "inf");
    BOOST_TEST(f->find("ulps")->find("infinite")->text == "1");
    BOOST_TEST(f->find("norm_ulps")->find("max")->text == "inf");
    BOOST_TEST(f->find("error")->find("max")->text == "inf");
    const JsonValue& w = f->find("worst")->items.at(0);
    BOOST_TEST(w.find("answer")->find("n")->items[0].text == "nan");
    BOOST_TEST(w.find("answer")->find("n")->items[2].text == "inf");
    BOOST_TEST(w.find("record")->is_object());
    const JsonValue* a = r.find("answers");
    BOOST_TEST(a->find("records")->text == std::to_string(records.size()));
    BOOST_TEST(a->find("missing")->text == "0");
    BOOST_TEST(r.find("pass")->boolean);
}

BOOST_AUTO_TEST_CASE(summary_under_quiet_states_counts_and_reasons) {
    const std::string res = tmp("q.txt");
    spit(res, results([&](std::size_t i, const std::string& line) { return i < 4 ? std::string() : line; }));
    alhazen_test::ProcessResult r = run_cli({"verify", dataset, "--results", res, "--quiet"});
    BOOST_TEST(r.code == 1);
    const std::string n = std::to_string(records.size());
    BOOST_TEST(r.out == "answers: " + n + " records, " + std::to_string(records.size() - 4) +
                            " answered, 4 missing, 0 extra, 0 duplicated (0 contradicting), 0 out of order, 0 unparsable\n"
                            "result: FAIL\nreason: 4 records have no answer (missing; --allow-missing accepts that)\n");
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_CASE(inputs_attacked_give_exit_2) {
    alhazen_test::TempDir d("verify_inputs");
    BOOST_TEST_REQUIRE(!d.path.empty());
    BOOST_TEST_REQUIRE(::mkdir(d.file("dir").c_str(), 0700) == 0);
    // A directory.
    alhazen_test::ProcessResult r = run_cli({"verify", d.file("dir"), "--implementation", "fast"});
    BOOST_TEST(r.code == 2);
    BOOST_TEST(has(r.err, "is a directory"), r.err);
    BOOST_TEST(!has(r.out, "PASS"));
    // An empty dataset: nothing checked is no PASS.
    spit(d.file("empty.jsonl"), "");
    r = run_cli({"verify", d.file("empty.jsonl"), "--implementation", "fast"});
    BOOST_TEST(r.code == 2);
    BOOST_TEST(has(r.err, "has no records"), r.err);
    // A huge line (2 MiB): a clear error naming the line and the limit, not bad_alloc.
    spit(d.file("huge.jsonl"), "{\"schema\":1," + std::string(2 << 20, ' ') + "}\n");
    r = run_cli({"verify", d.file("huge.jsonl"), "--implementation", "fast"});
    BOOST_TEST(r.code == 2);
    BOOST_TEST(has(r.err, "dataset line 1: longer than the line limit of 1048576 bytes"), r.err);
    // Garbage.
    spit(d.file("g.jsonl"), "\n\nnot json\n");
    r = run_cli({"verify", d.file("g.jsonl"), "--implementation", "fast"});
    BOOST_TEST(r.code == 2);
    BOOST_TEST(has(r.err, "dataset line 3:"), r.err);
    // --results on a directory.
    spit(d.file("one.jsonl"), "{\"schema\":1,\"index\":0,\"family\":\"pole\",\"family_index\":0,\"s\":[\"0x1p+1\",\"0x0p+0\",\"0x0p+0\"],"
                              "\"l\":[\"0x0p+0\",\"0x1p+1\",\"0x0p+0\"],\"s_decimal\":[\"2\",\"0\",\"0\"],\"l_decimal\":[\"0\",\"2\",\"0\"],"
                              "\"status\":\"shadowed\",\"flags\":[]}\n");
    r = run_cli({"verify", d.file("one.jsonl"), "--results", d.file("dir")});
    BOOST_TEST(r.code == 2);
    BOOST_TEST(has(r.err, "results: '" + d.file("dir") + "' is a directory"), r.err);
    // A FIFO: read as a stream (garbage in it is an input error); with --run it is refused (read twice).
    BOOST_TEST_REQUIRE(::mkfifo(d.file("fifo").c_str(), 0600) == 0);
    const std::string feeder = "printf 'garbage\\n' > '" + d.file("fifo") + "' &";
    BOOST_TEST(shell(feeder) == 0);
    r = run_cli({"verify", d.file("fifo"), "--implementation", "fast"});
    BOOST_TEST(r.code == 2);
    BOOST_TEST(has(r.err, "dataset line 1:"), r.err);
    r = run_cli({"verify", d.file("fifo"), "--run", "cat"});
    BOOST_TEST(r.code == 2);
    BOOST_TEST(has(r.err, "is a FIFO, not a regular file (--run reads the dataset twice)"), r.err);
    // A character device (like /dev/zero, made here; needs root).
    if (::mknod(d.file("zero").c_str(), S_IFCHR | 0600, makedev(1, 5)) == 0) {
        r = run_cli({"verify", d.file("zero"), "--implementation", "fast"});
        BOOST_TEST(r.code == 2);
        BOOST_TEST(has(r.err, "is a character device"), r.err);
        r = run_cli({"verify", d.file("one.jsonl"), "--results", d.file("zero")});
        BOOST_TEST(r.code == 2);
        BOOST_TEST(has(r.err, "is a character device"), r.err);
        r = run_cli({"verify", "--check-manifest", d.file("zero")});
        BOOST_TEST(r.code == 2);
        BOOST_TEST(has(r.err, "manifest: '" + d.file("zero") + "' is a character device"), r.err);
    } else {
        BOOST_TEST_MESSAGE("mknod needs root: the character-device cases were not run");
    }
}

BOOST_AUTO_TEST_CASE(check_manifest_rejects_what_it_cannot_check) {
    alhazen_test::TempDir d("verify_manifest");
    BOOST_TEST_REQUIRE(!d.path.empty());
    const std::string data = d.file("m.jsonl");
    BOOST_TEST_REQUIRE(shell(cli() + " generate --count 2 --families pole --seed 3 --no-progress --output " + data + sink()) == 0);
    const std::string manifest = slurp(data + ".manifest.json");
    alhazen_test::ProcessResult r = run_cli({"verify", "--check-manifest", data + ".manifest.json"});
    BOOST_TEST(r.code == 0, r.out << r.err);
    BOOST_TEST(has(r.out, "result: PASS"));
    auto with = [&](const std::string& from, const std::string& to) {
        std::string m = manifest;
        const std::size_t at = m.find(from);
        BOOST_TEST_REQUIRE(at != std::string::npos);
        m.replace(at, from.size(), to);
        spit(d.file("x.manifest.json"), m);
        return run_cli({"verify", "--check-manifest", d.file("x.manifest.json"), data});
    };
    r = with("\"schema\": 1", "\"schema\": 99");
    BOOST_TEST(r.code == 2);
    BOOST_TEST(has(r.err, "unsupported schema version 99"), r.err);
    // The families against the schema: an ellipsoid family in a schema-1 manifest, and a
    // schema-2 manifest naming no ellipsoid family, are rejected naming the fields.
    r = with("\"name\": \"pole\"", "\"name\": \"wgs84_leo\"");
    BOOST_TEST(r.code == 2);
    BOOST_TEST(has(r.err, "field 'families' item 1 'wgs84_leo' is an ellipsoid family, but field 'schema' is 1"), r.err);
    r = with("\"schema\": 1", "\"schema\": 2");
    BOOST_TEST(r.code == 2);
    BOOST_TEST(has(r.err, "field 'schema' is 2 (ellipsoids), but field 'families' names no ellipsoid family"), r.err);
    r = with("xxh3_64", "md5");
    BOOST_TEST(r.code == 2);
    BOOST_TEST(has(r.err, "unknown checksum algorithm \"md5\""), r.err);
    r = with("\"value\": \"", "\"value\": \"zz");
    BOOST_TEST(r.code == 2);
    BOOST_TEST(has(r.err, "checksum.value"), r.err);
    r = with("\"bytes\": ", "\"bytes\": -");
    BOOST_TEST(r.code == 2);
    // The manifest or the data a directory.
    BOOST_TEST_REQUIRE(::mkdir(d.file("dir").c_str(), 0700) == 0);
    r = run_cli({"verify", "--check-manifest", d.file("dir")});
    BOOST_TEST(r.code == 2);
    BOOST_TEST(has(r.err, "is a directory"), r.err);
    r = run_cli({"verify", "--check-manifest", data + ".manifest.json", d.file("dir")});
    BOOST_TEST(r.code == 2);
    BOOST_TEST(has(r.err, "is a directory"), r.err);
    // A changed byte is a mismatch (exit 1).
    std::string changed = slurp(data);
    changed[10] = changed[10] == '1' ? '2' : '1';
    spit(d.file("changed.jsonl"), changed);
    r = run_cli({"verify", "--check-manifest", data + ".manifest.json", d.file("changed.jsonl")});
    BOOST_TEST(r.code == 1);
    BOOST_TEST(has(r.out, "checksum  manifest"));
    BOOST_TEST(has(r.out, "MISMATCH"));
}

BOOST_AUTO_TEST_CASE(reports_identical_for_any_thread_count) {
    // More records than one batch (4096 lines), every family, and implementations whose answers
    // differ from the dataset (seed: misclassified records and ulp errors, so the kept worst
    // cases and misclassified cases are exercised; fast; a results file answered by fast): the
    // text and JSON reports are byte for byte the same on 1, 2 and 8 threads.
    alhazen_test::TempDir d("verify_threads");
    BOOST_TEST_REQUIRE(!d.path.empty());
    const std::string data = d.file("all.jsonl");
    BOOST_TEST_REQUIRE(shell(cli() + " generate --count 170 --seed 21 --no-progress --output " + data + sink()) == 0);
    const std::string csv = d.file("all.csv");
    BOOST_TEST_REQUIRE(shell(cli() + " generate --count 170 --seed 21 --format csv --no-progress --output " + csv + sink()) == 0);
    std::size_t lines = 0;
    for (char c : slurp(data)) lines += c == '\n';
    BOOST_TEST_REQUIRE(lines > 4096u);
    struct Case {
        std::vector<std::string> args;
    };
    std::vector<Case> cases = {{{data, "--implementation", "seed"}}, {{data, "--implementation", "fast"}},
                               {{csv, "--implementation", "seed", "--worst", "3"}}};
    for (const Case& c : cases) {
        std::string first_text, first_json;
        for (const char* t : {"1", "2", "8"}) {
            std::vector<std::string> args = {"verify"};
            args.insert(args.end(), c.args.begin(), c.args.end());
            for (const std::string& extra : {std::string("--threads"), std::string(t), std::string("--report-json"),
                                             d.file(std::string("r") + t + ".json")})
                args.push_back(extra);
            alhazen_test::ProcessResult r = run_cli(args);
            BOOST_TEST((r.code == 0 || r.code == 1), r.err);
            BOOST_TEST(has(r.out, "result: "), r.out);
            const std::string json = slurp(d.file(std::string("r") + t + ".json"));
            if (first_text.empty()) {
                first_text = r.out;
                first_json = json;
                BOOST_TEST(!json.empty());
                continue;
            }
            BOOST_TEST((r.out == first_text), c.args[2] << " " << c.args[0] << ": text report differs at --threads " << t);
            BOOST_TEST((json == first_json), c.args[2] << " " << c.args[0] << ": JSON report differs at --threads " << t);
        }
    }
}
