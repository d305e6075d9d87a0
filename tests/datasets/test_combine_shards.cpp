// One manifest for a sharded dataset (`alhazen generate --combine-shards`,
// datasets::combine_shard_manifests; docs/datasets.md, "Shards"):
//  - three shards of one run (JSONL and CSV), their manifests given out of
//    order: the combined manifest's checksum is what `xxhsum -H3` (the xxhash
//    package's own program, an independent implementation) prints for the
//    concatenation written here, every shard's item has its file's xxhsum and
//    byte offset (the sum of the earlier files' sizes, from stat), and with the
//    "shards" block and "data_file" taken out it is the manifest an unsharded
//    `generate` of the same options writes (an independent run); reading the
//    shard files or the concatenation gives the same bytes;
//  - `verify --check-manifest` passes on it, and on the concatenation with one
//    byte changed inside shard 2 fails naming shard 2/3 and its byte range
//    while shards 1 and 3 are ok; a concatenation in the wrong order fails;
//  - refused: a shard whose file was changed (exit 1, naming it), a missing
//    shard (exit 2, naming its record range, computed here by hand), a shard
//    given twice, a shard of another run (other seed), a range that does not
//    chain (hand-edited first_index), a whole-dataset manifest whose shard
//    offsets do not chain (verify exit 2 naming the item).
// Every file is in a mkdtemp directory.
#define BOOST_TEST_MODULE datasets_combine_shards
#include <boost/test/unit_test.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <string>
#include <vector>

#include "hardening/process.hpp"

using alhazen_test::ProcessResult;
using alhazen_test::slurp_file;
using alhazen_test::TempDir;
using alhazen_test::write_file;

namespace {

std::string xxhsum_path() {
    for (const char* p : {"/usr/bin/xxhsum", "/usr/local/bin/xxhsum"})
        if (::access(p, X_OK) == 0) return p;
    return "";
}

// `xxhsum -H3 FILE` prints "XXH3 (FILE) = <16 hex digits>"; returns the digits.
std::string xxhsum_h3(const TempDir& d, const std::string& file) {
    const std::string prog = xxhsum_path();
    BOOST_TEST_REQUIRE(!prog.empty(), "xxhsum not found: install the xxhash package (scripts/install-deps.sh)");
    ProcessResult r = alhazen_test::run_process({prog, "-H3", file}, "", d, 60);
    BOOST_TEST_REQUIRE((r.exited && r.code == 0), "xxhsum failed: " << r.err);
    const std::string prefix = "XXH3 (" + file + ") = ";
    BOOST_TEST_REQUIRE(r.out.compare(0, prefix.size(), prefix) == 0, r.out);
    std::string hex = r.out.substr(prefix.size(), 16);
    BOOST_TEST_REQUIRE(hex.size() == 16u, r.out);
    return hex;
}

ProcessResult cli(const TempDir& d, std::vector<std::string> args) {
    args.insert(args.begin(), ALHAZEN_CLI_PATH);
    return alhazen_test::run_process(args, "", d, 120);
}

bool has(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

std::uint64_t file_size(const std::string& p) {
    struct stat st {};
    BOOST_TEST_REQUIRE(::stat(p.c_str(), &st) == 0, p);
    return static_cast<std::uint64_t>(st.st_size);
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
    const std::size_t at = s.find(from);
    BOOST_TEST_REQUIRE(at != std::string::npos, from);
    return s.replace(at, from.size(), to);
}

// The manifest without its "data_file" line and its "shards" block.
std::string without_data_file_and_shards(std::string m) {
    const std::size_t df = m.find("  \"data_file\": ");
    if (df != std::string::npos) m.erase(df, m.find('\n', df) + 1 - df);
    const std::size_t sh = m.find(",\n  \"shards\": [");
    if (sh != std::string::npos) m = m.substr(0, sh) + "\n}\n";
    return m;
}

// A sharded run: shard files s1..s3 (+ manifests) and their concatenation whole.FMT.
struct Run {
    std::string fmt;
    std::vector<std::string> files, manifests;
    std::string whole;
};

Run make_run(const TempDir& d, const std::string& fmt, const std::string& seed = "5", const std::string& tag = "s") {
    Run r;
    r.fmt = fmt;
    std::string cat;
    for (int k = 1; k <= 3; ++k) {
        const std::string f = d.file(tag + std::to_string(k) + "." + fmt);
        ProcessResult g = cli(d, {"generate", "--count", "7", "--families", "generic_mid,pole", "--seed", seed, "--format",
                                  fmt, "--shard", std::to_string(k) + "/3", "--threads", "1", "--no-progress", "--output", f});
        BOOST_TEST_REQUIRE((g.exited && g.code == 0), g.err);
        r.files.push_back(f);
        r.manifests.push_back(f + ".manifest.json");
        cat += slurp_file(f);
    }
    r.whole = d.file(tag + "whole." + fmt);
    write_file(r.whole, cat);
    return r;
}

}  // namespace

BOOST_AUTO_TEST_CASE(combined_manifest_is_xxhsum_of_the_concatenation_and_lists_every_shard) {
    for (const std::string fmt : {"jsonl", "csv"}) {
        TempDir d("combine");
        const Run r = make_run(d, fmt);
        const std::string out = r.whole + ".manifest.json";
        // Manifests out of order; the concatenation read.
        ProcessResult c = cli(d, {"generate", "--combine-shards", r.manifests[2], r.manifests[0], r.manifests[1], "--data",
                                  r.whole, "--output", out});
        BOOST_TEST_REQUIRE((c.exited && c.code == 0), fmt << ": " << c.err);
        const std::string m = slurp_file(out);
        BOOST_TEST(has(m, "\"checksum\": {\"algorithm\": \"xxh3_64\", \"value\": \"" + xxhsum_h3(d, r.whole) + "\"}"), m);
        BOOST_TEST(has(m, "\"data_file\": \"swhole." + fmt + "\""), m);
        std::uint64_t offset = 0;
        for (int k = 1; k <= 3; ++k) {
            const std::string& f = r.files[static_cast<std::size_t>(k - 1)];
            const std::string item = "{\"k\": " + std::to_string(k) + ", \"n\": 3, ";
            BOOST_TEST_REQUIRE(has(m, item), m);
            const std::string line = m.substr(m.find(item), m.find('\n', m.find(item)) - m.find(item));
            BOOST_TEST(has(line, "\"offset\": " + std::to_string(offset) + ", \"bytes\": " + std::to_string(file_size(f))),
                       line);
            BOOST_TEST(has(line, "\"value\": \"" + xxhsum_h3(d, f) + "\""), line);
            BOOST_TEST(has(line, "\"data_file\": \"" + f + "\""), line);  // as its manifest names it
            offset += file_size(f);
        }
        BOOST_TEST(offset == file_size(r.whole));
        // The unsharded run of the same options writes the same manifest (but for data_file and shards).
        const std::string single = d.file("single." + fmt);
        ProcessResult g = cli(d, {"generate", "--count", "7", "--families", "generic_mid,pole", "--seed", "5", "--format", fmt,
                                  "--threads", "1", "--no-progress", "--output", single});
        BOOST_TEST_REQUIRE((g.exited && g.code == 0), g.err);
        BOOST_TEST(slurp_file(single) == slurp_file(r.whole));
        BOOST_TEST(without_data_file_and_shards(m) == without_data_file_and_shards(slurp_file(single + ".manifest.json")));
        // Reading the shard files instead of the concatenation: the same manifest.
        const std::string out2 = d.file("again/swhole." + fmt + ".manifest.json");
        BOOST_TEST_REQUIRE(::mkdir(d.file("again").c_str(), 0700) == 0);
        ProcessResult c2 = cli(d, {"generate", "--combine-shards", r.manifests[1], r.manifests[2], r.manifests[0], "-o", out2});
        BOOST_TEST_REQUIRE((c2.exited && c2.code == 0), c2.err);
        BOOST_TEST(slurp_file(out2) == m);
        // verify checks the whole and every shard's range.
        ProcessResult v = cli(d, {"verify", "--check-manifest", out});
        BOOST_TEST((v.exited && v.code == 0), v.out << v.err);
        BOOST_TEST(has(v.out, "result: PASS"), v.out);
        for (int k = 1; k <= 3; ++k) BOOST_TEST(has(v.out, "shard " + std::to_string(k) + "/3: bytes ["), v.out);
    }
}

BOOST_AUTO_TEST_CASE(a_changed_byte_of_the_whole_names_its_shard) {
    TempDir d("combine");
    const Run r = make_run(d, "jsonl");
    const std::string out = r.whole + ".manifest.json";
    ProcessResult c = cli(d, {"generate", "--combine-shards", r.manifests[0], r.manifests[1], r.manifests[2], "--data",
                              r.whole, "--output", out});
    BOOST_TEST_REQUIRE((c.exited && c.code == 0), c.err);
    const std::uint64_t a = file_size(r.files[0]), b = a + file_size(r.files[1]);
    // Change one byte in the middle of shard 2's range (a digit of a hex float: same length).
    std::string w = slurp_file(r.whole);
    std::size_t at = w.find("0x1.", static_cast<std::size_t>(a + (b - a) / 2));
    BOOST_TEST_REQUIRE((at != std::string::npos && at + 4 < b));
    w[at + 4] = w[at + 4] == '0' ? '1' : '0';
    write_file(r.whole, w);
    ProcessResult v = cli(d, {"verify", "--check-manifest", out});
    BOOST_TEST((v.exited && v.code == 1), v.out << v.err);
    const std::string range2 = "shard 2/3: bytes [" + std::to_string(a) + ", " + std::to_string(b) + ")";
    BOOST_TEST(has(v.out, "result: FAIL (checksum of the data file differ from the manifest; differing " + range2), v.out);
    auto line_of = [&](const std::string& start) {
        const std::size_t p = v.out.find(start);
        return p == std::string::npos ? std::string() : v.out.substr(p, v.out.find('\n', p) - p);
    };
    BOOST_TEST(has(line_of(range2), "MISMATCH"), v.out);
    BOOST_TEST(has(line_of("shard 1/3: bytes [0, " + std::to_string(a) + ")"), "  ok"), v.out);
    BOOST_TEST(has(line_of("shard 3/3: bytes [" + std::to_string(b) + ", "), "  ok"), v.out);
    // The concatenation in the wrong order: shards 1 and 2 differ.
    write_file(r.whole, slurp_file(r.files[1]) + slurp_file(r.files[0]) + slurp_file(r.files[2]));
    ProcessResult v2 = cli(d, {"verify", "--check-manifest", out});
    BOOST_TEST((v2.exited && v2.code == 1), v2.out << v2.err);
    BOOST_TEST(has(v2.out, "differing shard 1/3: bytes [0, "), v2.out);
    ProcessResult c2 = cli(d, {"generate", "--combine-shards", r.manifests[0], r.manifests[1], r.manifests[2], "--data",
                               r.whole, "--output", d.file("x.manifest.json")});
    BOOST_TEST((c2.exited && c2.code == 1), c2.err);
    BOOST_TEST(has(c2.err, "MISMATCH"), c2.err);
    BOOST_TEST(::access(d.file("x.manifest.json").c_str(), F_OK) != 0, "a manifest was written for a wrong concatenation");
}

BOOST_AUTO_TEST_CASE(shards_that_do_not_match_or_do_not_chain_are_refused) {
    TempDir d("combine");
    const Run r = make_run(d, "jsonl");
    const std::string out = d.file("whole.manifest.json");
    // A changed shard file (same length): exit 1 naming the shard and its file.
    const std::string keep = slurp_file(r.files[1]);
    write_file(r.files[1], replaced(keep, "\"status\":\"reflects\"", "\"status\":\"reflectz\""));
    ProcessResult t = cli(d, {"generate", "--combine-shards", r.manifests[0], r.manifests[1], r.manifests[2], "-o", out});
    BOOST_TEST((t.exited && t.code == 1), t.err);
    BOOST_TEST(has(t.err, "shard 2/3 ('" + r.files[1] + "'"), t.err);
    BOOST_TEST(has(t.err, "MISMATCH"), t.err);
    write_file(r.files[1], keep);
    // 14 records in 3 shards: shard 2 is [floor(14/3), floor(28/3)) = [4, 9).
    ProcessResult miss = cli(d, {"generate", "--combine-shards", r.manifests[0], r.manifests[2], "-o", out});
    BOOST_TEST((miss.exited && miss.code == 2), miss.err);
    BOOST_TEST(has(miss.err, "shard 2/3 is missing (its records [4, 9)"), miss.err);
    ProcessResult twice = cli(d, {"generate", "--combine-shards", r.manifests[0], r.manifests[1], r.manifests[1],
                                  r.manifests[2], "-o", out});
    BOOST_TEST((twice.exited && twice.code == 2), twice.err);
    BOOST_TEST(has(twice.err, "shard 2/3 is given twice"), twice.err);
    // A shard of another run (seed 6).
    const Run other = make_run(d, "jsonl", "6", "o");
    ProcessResult mixed = cli(d, {"generate", "--combine-shards", r.manifests[0], other.manifests[1], r.manifests[2], "-o", out});
    BOOST_TEST((mixed.exited && mixed.code == 2), mixed.err);
    BOOST_TEST(has(mixed.err, "are not shards of one run: 'seed' is 5 and 6"), mixed.err);
    // A range that does not chain (shard 2 said to start one record later).
    const std::string m2 = slurp_file(r.manifests[1]);
    write_file(r.manifests[1], replaced(m2, "\"first_index\": 4, \"end_index\": 9", "\"first_index\": 5, \"end_index\": 9"));
    ProcessResult gap = cli(d, {"generate", "--combine-shards", r.manifests[0], r.manifests[1], r.manifests[2], "-o", out});
    BOOST_TEST((gap.exited && gap.code == 2), gap.err);
    BOOST_TEST(has(gap.err, "shard 2/3 ('" + r.manifests[1] + "') covers records [5, 9), but the previous shard ended at 4 (a gap)"),
               gap.err);
    write_file(r.manifests[1], m2);
    BOOST_TEST(::access(out.c_str(), F_OK) != 0, "a manifest was written for refused shards");
    // A whole-dataset manifest whose shard offsets do not chain: verify refuses it (exit 2).
    ProcessResult ok = cli(d, {"generate", "--combine-shards", r.manifests[0], r.manifests[1], r.manifests[2], "--data",
                               r.whole, "-o", out});
    BOOST_TEST_REQUIRE((ok.exited && ok.code == 0), ok.err);
    const std::string m = slurp_file(out);
    const std::string a = std::to_string(file_size(r.files[0]));
    write_file(out, replaced(m, "\"offset\": " + a, "\"offset\": 1" + a));
    ProcessResult bad = cli(d, {"verify", "--check-manifest", out, r.whole});
    BOOST_TEST((bad.exited && bad.code == 2), bad.out << bad.err);
    BOOST_TEST(has(bad.err, "field 'shards' item 2 (shard 2/3) starts at byte 1" + a + ", not at " + a), bad.err);
}
