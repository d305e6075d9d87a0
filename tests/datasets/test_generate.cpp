// `generate` (src/datasets/generate.*, src/cli/cmd_generate.cpp):
//  - the N shards concatenate byte for byte to the unsharded output (JSONL
//    and CSV, N up to more shards than records);
//  - the output does not depend on threads or batch size, and is the same on
//    every run; the summary's checksum is the XXH3-64 of the bytes (the
//    one-shot XXH3 over the whole text; test_checksum.cpp checks that one
//    against xxHash's published vectors and against xxhsum);
//  - every record is re-checked by independent methods: its inputs are the
//    family's case, its status and flags agree with an exact classification
//    written in the test (exact_classify.hpp) and with the MPFR cap criterion
//    of tests/support/crosscheck.hpp, its N with that reference's bisection
//    (never forming the quartic), and its enclosure with the geometric
//    checks of tests/support/result_checks.hpp;
//  - the CLI's file protocol (FILE.tmp renamed, manifest) and usage errors.
#define BOOST_TEST_MODULE datasets_generate
#include <boost/test/unit_test.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "datasets/checksum.hpp"
#include "datasets/dataset_record.hpp"
#include "datasets/exact_classify.hpp"
#include "datasets/generate.hpp"
#include "datasets/json_read.hpp"
#include "support/crosscheck.hpp"
#include "support/result_checks.hpp"
#include "support/watchdog.hpp"

using namespace alhazen;
using namespace alhazen::datasets;

namespace {

std::string run_generate(const GenerateOptions& opt, GenerateSummary* summary = nullptr) {
    alhazen_test::Watched w("generate seed=" + std::to_string(opt.seed) + " count=" + std::to_string(opt.count) +
                            " shard " + std::to_string(opt.shard_k) + "/" + std::to_string(opt.shard_n));
    std::FILE* f = std::tmpfile();
    BOOST_TEST_REQUIRE(f != nullptr);
    GenerateSummary s = generate(opt, f);
    std::rewind(f);
    std::string text;
    char buf[65536];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
    std::fclose(f);
    if (summary) *summary = s;
    return text;
}

std::uint64_t xxh3(const std::string& s) { return xxh3_64(s.data(), s.size()); }

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> v;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) v.push_back(line);
    return v;
}

GenerateOptions small_all_families(std::uint64_t count) {
    GenerateOptions o;
    o.seed = 77;
    o.count = count;
    o.families = all_families();
    o.threads = 2;
    return o;
}

std::string cli() { return ALHAZEN_CLI_PATH; }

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

}  // namespace

BOOST_AUTO_TEST_CASE(shards_concatenate_to_the_unsharded_output) {
    for (DataFormat fmt : {DataFormat::jsonl, DataFormat::csv}) {
        GenerateOptions o = small_all_families(5);
        o.format = fmt;
        const std::string whole = run_generate(o);
        BOOST_TEST_REQUIRE(!whole.empty());
        for (std::uint64_t n : {2u, 3u, 7u, 200u}) {
            std::string cat;
            for (std::uint64_t k = 1; k <= n; ++k) {
                GenerateOptions s = o;
                s.shard_k = k;
                s.shard_n = n;
                cat += run_generate(s);
            }
            BOOST_TEST((cat == whole), to_string(fmt) << " with " << n << " shards");
        }
    }
}

BOOST_AUTO_TEST_CASE(output_independent_of_threads_batches_and_runs) {
    GenerateOptions o = small_all_families(4);
    GenerateSummary s1;
    const std::string ref = run_generate(o, &s1);
    BOOST_TEST(s1.checksum == xxh3(ref));
    BOOST_TEST(s1.bytes == ref.size());
    BOOST_TEST(s1.end - s1.first == 4 * family_count);
    for (unsigned threads : {1u, 3u})
        for (std::size_t batch : {1u, 7u, 1000u}) {
            GenerateOptions v = o;
            v.threads = threads;
            v.batch_records = batch;
            BOOST_TEST((run_generate(v) == ref), "threads " << threads << " batch " << batch);
        }
    GenerateOptions other = o;
    other.seed = 78;
    BOOST_TEST((run_generate(other) != ref));
}

BOOST_AUTO_TEST_CASE(records_rechecked_independently) {
    GenerateOptions o = small_all_families(12);
    const auto lines = lines_of(run_generate(o));
    BOOST_TEST_REQUIRE(lines.size() == 12 * family_count);
    long ref_checked = 0, ref_undecided = 0, rounding_undecided = 0;
    for (std::size_t g = 0; g < lines.size(); ++g) {
        DatasetRecord rec;
        std::string err;
        BOOST_TEST_REQUIRE(parse_record_jsonl(lines[g], rec, err), err);
        BOOST_TEST_REQUIRE(!rec.error, rec.message);
        const Family fam = all_families()[g / 12];
        BOOST_TEST(rec.key.index == g);
        BOOST_TEST((rec.key.family == fam));
        BOOST_TEST(rec.key.family_index == g % 12);
        Case c = make_case_with_intent(fam, o.seed, g % 12);
        BOOST_TEST(std::memcmp(&c.query, &rec.query, sizeof c.query) == 0, "inputs of record " << g);
        // Exact classification written in the test.
        auto fx = alhazen_test::exact_facts(rec.query);
        const std::uint16_t quartic_bits =
            static_cast<std::uint16_t>(Flag::pole) | static_cast<std::uint16_t>(Flag::multiple_root);
        BOOST_TEST((fx.status == rec.classification.status), "record " << g << ": " << lines[g]);
        BOOST_TEST((fx.flags.bits & ~quartic_bits) == (rec.classification.flags.bits & ~quartic_bits),
                   "record " << g << ": " << lines[g]);
        if (c.intent.known) {
            BOOST_TEST((c.intent.status == rec.classification.status), lines[g]);
            BOOST_TEST((rec.classification.flags.bits & c.intent.flag_mask) == c.intent.flags.bits, lines[g]);
        }
        // The MPFR reference (angles; no quartic).
        auto e = alhazen_test::from_doubles(rec.query.s, rec.query.l, rec.query.center, rec.query.radius);
        auto rc = alhazen_test::ref::classify(e);
        if (rc.status == alhazen_test::ref::RefStatus::undecided) {
            ++ref_undecided;
            BOOST_TEST((rec.classification.flags.has(Flag::grazing) || rec.classification.status == Status::reflects),
                       "undecided by the reference but not grazing: " << lines[g]);
        } else {
            BOOST_TEST(alhazen_test::ref::name(rc.status) == to_string(rec.classification.status), lines[g]);
        }
        if (rec.classification.status != Status::reflects) continue;
        BOOST_TEST_REQUIRE(rec.has_enclosure);
        Result r;
        r.classification = rec.classification;
        r.n = rec.n;
        r.enclosure = rec.enclosure;
        r.n_exact = rec.exact;
        auto box = alhazen_test::parse_box(r, err);
        BOOST_TEST_REQUIRE(box.has_value(), err);
        for (const auto& f : alhazen_test::check_enclosure_contract(r, *box, o.solve.bits)) BOOST_TEST(false, f << ": " << lines[g]);
        auto geo = alhazen_test::check_geometry(e, *box, rec.classification.flags);
        for (const auto& f : geo.failures) BOOST_TEST(false, f << ": " << lines[g]);
        auto sol = rc.status == alhazen_test::ref::RefStatus::undecided ? alhazen_test::ref::solve_grazing(e)
                                                                          : alhazen_test::ref::solve(e, rc);
        if (!sol.ok) continue;
        std::vector<std::string> fails;
        alhazen_test::check_against_reference(r, *box, sol.n, fails, rounding_undecided);
        for (const auto& f : fails) BOOST_TEST(false, f << ": " << lines[g]);
        ++ref_checked;
    }
    BOOST_TEST_MESSAGE("reference-checked " << ref_checked << " reflecting records; " << ref_undecided
                                            << " undecided classifications; " << rounding_undecided
                                            << " coordinates with undecided reference rounding");
    BOOST_TEST(ref_checked > static_cast<long>(lines.size() / 3));
}

BOOST_AUTO_TEST_CASE(cli_file_protocol_and_manifest) {
    const std::string dir = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp");
    const std::string out = dir + "/alhazen_test_generate_" + std::to_string(::getpid()) + ".jsonl";
    BOOST_TEST_REQUIRE(shell(cli() + " generate --count 3 --families pole,parallel --seed 5 --no-progress --output " + out) == 0);
    const std::string data = slurp(out);
    BOOST_TEST(lines_of(data).size() == 6u);
    BOOST_TEST(!std::ifstream(out + ".tmp").good());
    JsonValue m;
    std::string err;
    BOOST_TEST_REQUIRE(parse_json(slurp(out + ".manifest.json"), m, err), err);
    BOOST_TEST(m.find("schema")->text == "1");
    BOOST_TEST(m.find("seed")->text == "5");
    BOOST_TEST(m.find("format")->text == "jsonl");
    BOOST_TEST(m.find("records")->text == "6");
    BOOST_TEST(m.find("bytes")->text == std::to_string(data.size()));
    char hex[32];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(xxh3(data)));
    BOOST_TEST(m.find("checksum")->find("value")->text == hex);
    BOOST_TEST(m.find("checksum")->find("algorithm")->text == "xxh3_64");
    BOOST_TEST(m.find("manifest_version")->text == "2");
    const JsonValue* fams = m.find("families");
    BOOST_TEST_REQUIRE(fams->items.size() == 2u);
    BOOST_TEST(fams->items[0].find("name")->text == "parallel");
    BOOST_TEST(fams->items[0].find("records")->text == "3");
    BOOST_TEST(fams->items[1].find("reflects")->text == "3");  // pole cases reflect by construction
    // verify --check-manifest recomputes bytes, records and checksum, and notices a change.
    BOOST_TEST(shell(cli() + " verify --check-manifest " + out + ".manifest.json > /dev/null") == 0);
    { std::ofstream(out, std::ios::app) << " "; }
    BOOST_TEST(shell(cli() + " verify --check-manifest " + out + ".manifest.json > /dev/null") == 1);
    { std::ofstream(out, std::ios::binary | std::ios::trunc) << data; }
    // The same data on standard output, sharded through the CLI.
    BOOST_TEST(shell(cli() + " generate --count 3 --families pole,parallel --seed 5 --shard 1/2 > " + out + ".1") == 0);
    BOOST_TEST(shell(cli() + " generate --count 3 --families pole,parallel --seed 5 --shard 2/2 > " + out + ".2") == 0);
    BOOST_TEST((slurp(out + ".1") + slurp(out + ".2") == data));
    for (const char* bad : {"--shard 0/3", "--shard 4/3", "--shard x", "--families bogus", "--format xml", "--count -1",
                            "--bits 0", "--frobnicate"})
        BOOST_TEST(shell(cli() + " generate " + bad + " > /dev/null 2>&1") == 2, bad);
    BOOST_TEST(shell(cli() + " generate --families bogus 2>&1 | grep -q \"unknown family 'bogus'\"") == 0);
    for (const char* suffix : {"", ".manifest.json", ".1", ".2"}) std::remove((out + suffix).c_str());
}
