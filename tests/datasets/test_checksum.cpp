// The manifest checksums (src/datasets/checksum.*, manifest.*; docs/datasets.md, "Checksum"):
//  - XXH3-64 against xxHash's published sanity vectors (cli/xsum_sanity_check.c
//    of xxHash 0.8.1: seed 0, the pseudorandom test buffer), through the one-shot
//    call and the stream fed whole, byte by byte and in uneven pieces;
//  - FNV-1a 64 against the published vectors of its authors;
//  - compute_data_facts and generate's manifest against `xxhsum -H3`, the
//    xxhash package's own program (an independent implementation), on files
//    written here (empty, short, around XXH3's size classes, across the 1 MiB
//    read blocks, a generated dataset);
//  - --check-manifest: a tampered byte (same length) fails naming the field and
//    the shard; a version-1 manifest (FNV-1a, written here by hand) still passes
//    and fails on a change; a manifest version and algorithm that do not belong
//    together, or an unknown manifest version, are errors naming the field.
// Every file is in a mkdtemp directory.
#define BOOST_TEST_MODULE datasets_checksum
#include <boost/test/unit_test.hpp>

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "datasets/checksum.hpp"
#include "datasets/manifest.hpp"
#include "hardening/process.hpp"

using namespace alhazen::datasets;
using alhazen_test::ProcessResult;
using alhazen_test::TempDir;

namespace {

// xxHash's sanity buffer: byteGen = PRIME32, buffer[i] = byteGen >> 56, byteGen *= PRIME64.
std::string sanity_buffer(std::size_t n) {
    std::string b(n, '\0');
    std::uint64_t gen = 2654435761U;
    for (std::size_t i = 0; i < n; ++i) {
        b[i] = static_cast<char>(static_cast<unsigned char>(gen >> 56));
        gen *= 11400714785074694797ULL;
    }
    return b;
}

struct Vector {
    std::size_t len;
    std::uint64_t xxh3;
};

// XSUM_testXXH3(sanityBuffer, len, 0, value) lines of xsum_sanity_check.c (xxHash 0.8.1).
const Vector xxh3_vectors[] = {
    {0, 0x2D06800538D394C2ULL},    {1, 0xC44BDFF4074EECDBULL},    {6, 0x27B56A84CD2D7325ULL},
    {12, 0xA713DAF0DFBB77E7ULL},   {24, 0xA3FE70BF9D3510EBULL},   {48, 0x397DA259ECBA1F11ULL},
    {80, 0xBCDEFBBB2C47C90AULL},   {195, 0xCD94217EE362EC3AULL},  {403, 0xCDEB804D65C6DEA4ULL},
    {512, 0x617E49599013CB6BULL},  {2048, 0xDD59E2C3A5F038E0ULL}, {2240, 0x6E73A90539CF2948ULL},
    {2367, 0xCB37AEB9E5D361EDULL},
};

std::uint64_t streamed(const std::string& data, std::size_t piece) {
    Xxh3Stream s;
    for (std::size_t at = 0; at < data.size(); at += piece)
        s.update(data.data() + at, std::min(piece, data.size() - at));
    return s.digest();
}

// The xxhsum program of the xxhash package (scripts/install-deps.sh).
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
    std::string hex = r.out.substr(prefix.size());
    while (!hex.empty() && (hex.back() == '\n' || hex.back() == '\r')) hex.pop_back();
    BOOST_TEST_REQUIRE(hex.size() == 16u, r.out);
    return hex;
}

ProcessResult cli(const TempDir& d, std::vector<std::string> args) {
    args.insert(args.begin(), ALHAZEN_CLI_PATH);
    return alhazen_test::run_process(args, "", d, 120);
}

bool has(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

std::string replaced(std::string s, const std::string& from, const std::string& to) {
    const std::size_t at = s.find(from);
    BOOST_TEST_REQUIRE(at != std::string::npos, from);
    return s.replace(at, from.size(), to);
}

}  // namespace

BOOST_AUTO_TEST_CASE(xxh3_matches_the_published_vectors) {
    const std::string buf = sanity_buffer(2367);
    for (const Vector& v : xxh3_vectors) {
        const std::string data = buf.substr(0, v.len);
        BOOST_TEST(xxh3_64(data.data(), data.size()) == v.xxh3, "length " << v.len);
        for (std::size_t piece : {std::size_t{1}, std::size_t{7}, std::size_t{64}, std::size_t{1000}, data.size() + 1})
            BOOST_TEST(streamed(data, piece) == v.xxh3, "length " << v.len << " in pieces of " << piece);
    }
    Xxh3Stream s;
    s.update(buf.data(), 100);
    s.reset();
    s.update(buf.data(), 512);
    BOOST_TEST(s.digest() == 0x617E49599013CB6BULL);  // reset forgets the first 100 bytes
    BOOST_TEST(hex16(0x2D06800538D394C2ULL) == "2d06800538d394c2");
    BOOST_TEST(hex16(0x1ULL) == "0000000000000001");
}

BOOST_AUTO_TEST_CASE(fnv1a_matches_the_published_vectors) {
    // Fowler, Noll, Vo's FNV-1a 64 test vectors.
    auto fnv = [](const std::string& s) { return fnv1a_update(fnv1a_init, s.data(), s.size()); };
    BOOST_TEST(fnv("") == 0xcbf29ce484222325ULL);
    BOOST_TEST(fnv("a") == 0xaf63dc4c8601ec8cULL);
    BOOST_TEST(fnv("foobar") == 0x85944171f73967e8ULL);
}

BOOST_AUTO_TEST_CASE(data_facts_agree_with_xxhsum) {
    TempDir d("checksum");
    BOOST_TEST_REQUIRE(!d.path.empty());
    const std::string big = sanity_buffer((std::size_t{1} << 20) * 2 + 333);  // three 1 MiB read blocks
    std::vector<std::pair<std::string, std::string>> files = {
        {"empty", ""}, {"one", "x"}, {"lines", "a\n\nb\nc"}, {"s240", sanity_buffer(240)}, {"s241", sanity_buffer(241)},
        {"s2367", sanity_buffer(2367)}, {"big", big}};
    for (const auto& f : files) {
        const std::string path = d.file(f.first);
        alhazen_test::write_file(path, f.second);
        DataFacts facts;
        std::string err;
        BOOST_TEST_REQUIRE(compute_data_facts(path, "jsonl", 1, "xxh3_64", facts, err), err);
        BOOST_TEST(facts.checksum == xxhsum_h3(d, path), f.first);
        BOOST_TEST(facts.checksum == hex16(xxh3_64(f.second.data(), f.second.size())), f.first);
        BOOST_TEST(facts.bytes == f.second.size(), f.first);
    }
    // Non-empty lines, also across the 1 MiB blocks: "a\n\nb\nc" has 3.
    DataFacts facts;
    std::string err;
    BOOST_TEST_REQUIRE(compute_data_facts(d.file("lines"), "jsonl", 1, "xxh3_64", facts, err), err);
    BOOST_TEST(facts.records == 3u);
    std::string blocky((std::size_t{1} << 20) - 1, 'x');
    blocky += "\n\n" + std::string(std::size_t{1} << 20, 'y') + "\n";  // a '\n' at each block boundary
    alhazen_test::write_file(d.file("blocky"), blocky);
    BOOST_TEST_REQUIRE(compute_data_facts(d.file("blocky"), "jsonl", 1, "xxh3_64", facts, err), err);
    BOOST_TEST(facts.records == 2u);
}

BOOST_AUTO_TEST_CASE(generated_manifest_is_xxhsum_of_the_file) {
    TempDir d("checksum");
    BOOST_TEST_REQUIRE(!d.path.empty());
    const std::string data = d.file("g.jsonl");
    ProcessResult r = cli(d, {"generate", "--count", "5", "--families", "pole,generic_near", "--seed", "4",
                              "--no-progress", "--output", data});
    BOOST_TEST_REQUIRE(r.code == 0, r.err);
    const std::string manifest = alhazen_test::slurp_file(data + ".manifest.json");
    BOOST_TEST(has(manifest, "\"manifest_version\": 2,"), manifest);
    BOOST_TEST(has(manifest, "\"checksum\": {\"algorithm\": \"xxh3_64\", \"value\": \"" + xxhsum_h3(d, data) + "\"}"),
               manifest);
    r = cli(d, {"verify", "--check-manifest", data + ".manifest.json"});
    BOOST_TEST(r.code == 0, r.out << r.err);
    BOOST_TEST(has(r.out, "result: PASS"), r.out);
    BOOST_TEST(has(r.out, "algorithm xxh3_64"), r.out);
}

BOOST_AUTO_TEST_CASE(tampered_data_fails_naming_field_and_shard) {
    TempDir d("checksum");
    BOOST_TEST_REQUIRE(!d.path.empty());
    const std::string data = d.file("part-2.jsonl");
    ProcessResult r = cli(d, {"generate", "--count", "4", "--families", "pole", "--seed", "9", "--shard", "2/3",
                              "--no-progress", "--output", data});
    BOOST_TEST_REQUIRE(r.code == 0, r.err);
    std::string bytes = alhazen_test::slurp_file(data);
    BOOST_TEST_REQUIRE(bytes.size() > 40u);
    // One digit changed, the length and the line count unchanged: only the checksum can tell.
    const std::size_t at = bytes.find("0x1");
    BOOST_TEST_REQUIRE(at != std::string::npos);
    bytes[at + 2] = '2';
    alhazen_test::write_file(data, bytes);
    r = cli(d, {"verify", "--check-manifest", data + ".manifest.json"});
    BOOST_TEST(r.code == 1, r.out << r.err);
    BOOST_TEST(has(r.out, "(shard 2/3, records [1, 2))"), r.out);  // records [floor(4/3), floor(8/3))
    BOOST_TEST(has(r.out, "bytes     manifest"), r.out);
    BOOST_TEST(!has(r.out.substr(0, r.out.find("checksum")), "MISMATCH"), r.out);  // bytes, records ok
    BOOST_TEST(has(r.out.substr(r.out.find("checksum")), "MISMATCH"), r.out);
    BOOST_TEST(has(r.out, "result: FAIL (checksum of the data file differ from the manifest)"), r.out);
}

BOOST_AUTO_TEST_CASE(version_1_manifests_are_still_checked) {
    TempDir d("checksum");
    BOOST_TEST_REQUIRE(!d.path.empty());
    const std::string data = d.file("old.jsonl");
    ProcessResult r = cli(d, {"generate", "--count", "3", "--families", "pole", "--seed", "2", "--no-progress",
                              "--output", data});
    BOOST_TEST_REQUIRE(r.code == 0, r.err);
    const std::string bytes = alhazen_test::slurp_file(data);
    // FNV-1a 64 computed here from its definition (vectors checked above through the library's own
    // function; this loop is the test's own).
    std::uint64_t h = 14695981039346656037ULL;
    for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ULL;
    char hex[32];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
    // A version-1 manifest as the previous version wrote it: no manifest_version, fnv1a64.
    const std::string v2 = alhazen_test::slurp_file(data + ".manifest.json");
    std::string v1 = replaced(v2, "  \"manifest_version\": 2,\n", "");
    const std::size_t c = v1.find("\"checksum\": {");
    const std::size_t ce = v1.find('}', c);
    v1.replace(c, ce + 1 - c, std::string("\"checksum\": {\"algorithm\": \"fnv1a64\", \"value\": \"") + hex + "\"}");
    alhazen_test::write_file(d.file("old.manifest.json"), v1);
    r = cli(d, {"verify", "--check-manifest", d.file("old.manifest.json"), data});
    BOOST_TEST(r.code == 0, r.out << r.err);
    BOOST_TEST(has(r.out, "algorithm fnv1a64 (FNV-1a 64; manifest version 1)"), r.out);
    std::string changed = bytes;
    changed[changed.size() / 2] = changed[changed.size() / 2] == '1' ? '2' : '1';
    alhazen_test::write_file(d.file("changed.jsonl"), changed);
    r = cli(d, {"verify", "--check-manifest", d.file("old.manifest.json"), d.file("changed.jsonl")});
    BOOST_TEST(r.code == 1, r.out << r.err);
    BOOST_TEST(has(r.out, "result: FAIL (checksum"), r.out);

    // Version and algorithm that do not belong together, an unknown version: exit 2 naming the field.
    alhazen_test::write_file(d.file("mixed1.manifest.json"), replaced(v1, "fnv1a64", "xxh3_64"));
    r = cli(d, {"verify", "--check-manifest", d.file("mixed1.manifest.json"), data});
    BOOST_TEST(r.code == 2, r.out << r.err);
    BOOST_TEST(has(r.err, "field 'checksum.algorithm' is \"xxh3_64\", but manifest_version 1 uses \"fnv1a64\""), r.err);
    alhazen_test::write_file(d.file("mixed2.manifest.json"), replaced(v2, "xxh3_64", "fnv1a64"));
    r = cli(d, {"verify", "--check-manifest", d.file("mixed2.manifest.json"), data});
    BOOST_TEST(r.code == 2, r.out << r.err);
    BOOST_TEST(has(r.err, "field 'checksum.algorithm' is \"fnv1a64\", but manifest_version 2 uses \"xxh3_64\""), r.err);
    alhazen_test::write_file(d.file("v3.manifest.json"), replaced(v2, "\"manifest_version\": 2", "\"manifest_version\": 3"));
    r = cli(d, {"verify", "--check-manifest", d.file("v3.manifest.json"), data});
    BOOST_TEST(r.code == 2, r.out << r.err);
    BOOST_TEST(has(r.err, "unsupported manifest_version 3"), r.err);
}
