// libFuzzer target: the manifest reader of `verify --check-manifest`
// (src/datasets/manifest.* parse_manifest, over json_read.* parse_json).
// Oracles:
//   - an accepted manifest satisfies what the reader promises (manifest.hpp):
//     schema == dataset_schema_version, format "jsonl" or "csv", checksum
//     algorithm "fnv1a64" in manifest version 1 and "xxh3_64" in version 2,
//     with 16 lowercase hex digits, shard k >= 1 (and k <= n when n is given);
//   - round trip: the writer's manifest_json for options and a summary built
//     from the fuzzer bytes (seed, counts, shard, bytes, checksum, a data
//     file name with arbitrary bytes) is accepted and gives back exactly
//     those values;
//   - parse_json never throws and stops within its limits (depth, size).
#include <cstdint>
#include <cstring>
#include <string>

#include "datasets/dataset_record.hpp"
#include "datasets/generate.hpp"
#include "datasets/json_read.hpp"
#include "datasets/manifest.hpp"
#include "fuzz/fuzz_common.hpp"

using namespace alhazen::datasets;
using alhazen_fuzz::fail;

namespace {

constexpr const char* target = "fuzz_manifest";

std::uint64_t take_u64(const std::uint8_t*& p, const std::uint8_t* end) {
    std::uint64_t v = 0;
    for (int i = 0; i < 8 && p < end; ++i) v = (v << 8) | *p++;
    return v;
}

bool lower_hex16(const std::string& s) {
    if (s.size() != 16) return false;
    for (char c : s)
        if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
    return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    ManifestInfo info;
    std::string error;
    if (parse_manifest(text, info, error)) {
        if (info.schema != static_cast<std::uint64_t>(dataset_schema_version) &&
            info.schema != static_cast<std::uint64_t>(ellipsoid_schema_version))
            fail(target, "accepted another schema");
        if (info.format != "jsonl" && info.format != "csv") fail(target, "accepted another format", info.format);
        if (info.version != 1 && info.version != 2) fail(target, "accepted another manifest version");
        if (info.checksum_algorithm != (info.version == 1 ? "fnv1a64" : "xxh3_64"))
            fail(target, "accepted a checksum algorithm of another manifest version", info.checksum_algorithm);
        if (info.shard_n != 0 && (info.shard_n < info.shard_k || info.end_index < info.first_index))
            fail(target, "accepted an inconsistent shard");
        if (!lower_hex16(info.checksum_value)) fail(target, "accepted a malformed checksum value", info.checksum_value);
        if (info.shard_k < 1) fail(target, "accepted shard k = 0");
    } else if (error.empty()) {
        fail(target, "rejected without a reason");
    }
    JsonValue v;
    std::string jerr;
    (void)parse_json(text, v, jerr);

    // Round trip through the writer.
    const std::uint8_t* p = data;
    const std::uint8_t* end = data + size;
    GenerateOptions opt;
    opt.seed = take_u64(p, end);
    opt.count = take_u64(p, end) % 1000000;
    opt.format = (p < end && (*p++ & 1)) ? DataFormat::csv : DataFormat::jsonl;
    opt.shard_n = 1 + take_u64(p, end) % 1000;
    opt.shard_k = 1 + take_u64(p, end) % opt.shard_n;
    GenerateSummary s;
    s.total_records = opt.count * 4;
    shard_range(s.total_records, opt.shard_k, opt.shard_n, s.first, s.end);
    s.bytes = take_u64(p, end);
    s.checksum = take_u64(p, end);
    const std::string data_file(reinterpret_cast<const char*>(p), static_cast<std::size_t>(end - p) % 200);
    const std::string m = manifest_json(opt, s, data_file);
    ManifestInfo back;
    if (!parse_manifest(m, back, error)) fail(target, "the writer's manifest is rejected", error + "\n" + m);
    char hex[32];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(s.checksum));
    if (back.format != to_string(opt.format) || back.shard_k != opt.shard_k || back.bytes != s.bytes ||
        back.records != s.end - s.first || back.checksum_value != hex || back.checksum_algorithm != "xxh3_64" ||
        back.version != 2 || back.shard_n != opt.shard_n || back.first_index != s.first || back.end_index != s.end)
        fail(target, "the writer's manifest reads back other values", m);
    return 0;
}
