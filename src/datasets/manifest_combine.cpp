// One whole-dataset manifest from the manifests of the shards of one run
// (manifest.hpp, combine_shard_manifests; docs/datasets.md, "Shards").
//
// Why "the manifest lists both": XXH3's streaming states do not combine (the
// XXH3 of a concatenation is not a function of the parts' XXH3 values), so
// the whole file's XXH3 can only come from reading the whole: the combined
// manifest states it (what `xxhsum -H3 WHOLE` prints, and what an unsharded
// `generate` of the same options writes) and keeps every shard's XXH3 with
// its byte range, so that `verify --check-manifest` can say which shard of a
// damaged whole differs.
//
// Chaining (refused otherwise, naming the manifests): every manifest is a
// version 2 manifest (XXH3) of shard k of the same n; the run's parameters
// agree (schema, tool and output format versions, format, seed, count per
// family, bits, path, total records, the families' names in order); each
// k = 1..n appears once; sorted by k the record ranges start at 0, each
// where the previous ended, and the last ends at the total; a shard's
// records equal its range's length.  The data are read once: the whole file
// cut at the shards' byte counts (it must hold exactly their sum), or each
// shard's file next to its manifest; every shard's bytes, records and XXH3
// must match its manifest (else mismatch, naming the shard and file).
// Sums: records, errors, bytes, the per-family counts and the certified
// counters; a family's first_index is the smallest over the shards (a shard
// states the family's first index in its range, or where the family starts
// when none of it is in its range).  The result is laid out as
// manifest_json lays out an unsharded run's manifest, then "shards".
#include <algorithm>
#include <map>

#include "datasets/checksum.hpp"
#include "datasets/json_read.hpp"
#include "datasets/manifest.hpp"
#include "formats/json_writer.hpp"

namespace alhazen::datasets {

namespace {

bool uint_of(const JsonValue* v, std::uint64_t& out) {
    if (!v || v->kind != JsonValue::Kind::number || v->text.empty() || v->text.size() > 20) return false;
    std::uint64_t r = 0;
    for (char c : v->text) {
        if (c < '0' || c > '9') return false;
        const auto d = static_cast<std::uint64_t>(c - '0');
        if (r > (UINT64_MAX - d) / 10) return false;
        r = r * 10 + d;
    }
    out = r;
    return true;
}

// The number text, string text or "" of a member (for comparing runs).
std::string scalar_text(const JsonValue& m, const char* key) {
    const JsonValue* v = m.find(key);
    if (!v) return std::string();
    if (v->kind == JsonValue::Kind::string) return formats::json_quote(v->text);
    return v->text;
}

struct FamilyCount {
    std::string name;
    std::uint64_t records = 0, first_index = UINT64_MAX, reflects = 0, shadowed = 0, invalid = 0, errors = 0;
};

struct Shard {
    std::string manifest;  // path
    ManifestInfo info;
    JsonValue json;
    std::string data;      // its data file (next to its manifest)
};

std::string name_of(const ManifestInfo& m) { return "shard " + std::to_string(m.shard_k) + "/" + std::to_string(m.shard_n); }

std::string dir_prefix(const std::string& path) {
    return path.find('/') == std::string::npos ? std::string() : path.substr(0, path.rfind('/') + 1);
}

std::string base_name(const std::string& path) {
    return path.rfind('/') == std::string::npos ? path : path.substr(path.rfind('/') + 1);
}

}  // namespace

CombineVerdict combine_shard_manifests(const std::vector<std::string>& manifests, const std::string& whole,
                                       const std::string& data_file, std::string& manifest_out, std::string& report,
                                       std::string& error) {
    using formats::json_quote;
    if (manifests.empty()) return error = "no shard manifest given", CombineVerdict::unusable;
    std::vector<Shard> shards(manifests.size());
    for (std::size_t i = 0; i < manifests.size(); ++i) {
        Shard& s = shards[i];
        s.manifest = manifests[i];
        std::string text, err;
        if (!read_small_file(s.manifest, manifest_size_limit, text, err))
            return error = "manifest: " + err, CombineVerdict::unusable;
        if (!parse_manifest(text, s.info, err)) return error = "manifest '" + s.manifest + "': " + err, CombineVerdict::unusable;
        if (!parse_json(text, s.json, err)) return error = "manifest '" + s.manifest + "': " + err, CombineVerdict::unusable;
        if (s.info.version != 2)
            return error = "manifest '" + s.manifest + "' is version " + std::to_string(s.info.version) +
                           " (FNV-1a 64); combining needs version 2 manifests (XXH3-64): regenerate the shard",
                   CombineVerdict::unusable;
        if (!s.info.shards.empty())
            return error = "manifest '" + s.manifest + "' is already a whole-dataset manifest (it lists shards)",
                   CombineVerdict::unusable;
        if (s.info.shard_n == 0)
            return error = "manifest '" + s.manifest + "' states no 'shard.n'", CombineVerdict::unusable;
        const std::string& df = s.info.data_file;
        if (whole.empty() && df.empty())
            return error = "manifest '" + s.manifest + "' names no data file; give the concatenation with --data",
                   CombineVerdict::unusable;
        s.data = dir_prefix(s.manifest) + base_name(df);
    }
    // The same run: parameters of the first manifest against every other's.
    const Shard& first = shards.front();
    auto family_names = [](const JsonValue& m) {
        std::string names;
        if (const JsonValue* f = m.find("families"); f && f->is_array())
            for (const JsonValue& it : f->items)
                if (const JsonValue* n = it.is_object() ? it.find("name") : nullptr) names += n->text + ",";
        return names;
    };
    for (const Shard& s : shards) {
        for (const char* key : {"schema", "tool", "tool_version", "output_format_version", "format", "seed",
                                "count_per_family", "bits", "path", "total_records"}) {
            if (scalar_text(s.json, key) != scalar_text(first.json, key))
                return error = "manifests '" + first.manifest + "' and '" + s.manifest + "' are not shards of one run: '" +
                               key + "' is " + scalar_text(first.json, key) + " and " + scalar_text(s.json, key),
                       CombineVerdict::unusable;
        }
        if (s.info.shard_n != first.info.shard_n)
            return error = "manifests '" + first.manifest + "' and '" + s.manifest + "' split the run differently: " +
                           name_of(first.info) + " and " + name_of(s.info),
                   CombineVerdict::unusable;
        if (family_names(s.json) != family_names(first.json))
            return error = "manifests '" + first.manifest + "' and '" + s.manifest +
                           "' are not shards of one run: their 'families' differ",
                   CombineVerdict::unusable;
    }
    std::uint64_t total = 0;
    if (!uint_of(first.json.find("total_records"), total))
        return error = "manifest '" + first.manifest + "': field 'total_records' missing or not an integer",
               CombineVerdict::unusable;
    // Every k once, in order; the ranges chain.
    std::sort(shards.begin(), shards.end(), [](const Shard& a, const Shard& b) { return a.info.shard_k < b.info.shard_k; });
    const std::uint64_t n = first.info.shard_n;
    for (std::size_t i = 0; i + 1 < shards.size(); ++i)
        if (shards[i].info.shard_k == shards[i + 1].info.shard_k)
            return error = name_of(shards[i].info) + " is given twice: '" + shards[i].manifest + "' and '" +
                           shards[i + 1].manifest + "'",
                   CombineVerdict::unusable;
    for (std::uint64_t k = 1, i = 0; k <= n; ++k) {
        if (i < shards.size() && shards[i].info.shard_k == k) {
            ++i;
            continue;
        }
        return error = "shard " + std::to_string(k) + "/" + std::to_string(n) + " is missing (its records [" +
                       std::to_string((k - 1) * total / n) + ", " + std::to_string(k * total / n) + ") are in no manifest given)",
               CombineVerdict::unusable;
    }
    std::uint64_t next = 0;
    for (const Shard& s : shards) {
        const ManifestInfo& m = s.info;
        if (m.first_index != next)
            return error = name_of(m) + " ('" + s.manifest + "') covers records [" + std::to_string(m.first_index) + ", " +
                           std::to_string(m.end_index) + "), but the previous shard ended at " + std::to_string(next) +
                           (m.first_index > next ? " (a gap)" : " (an overlap)"),
                   CombineVerdict::unusable;
        if (m.records != m.end_index - m.first_index)
            return error = name_of(m) + " ('" + s.manifest + "') states " + std::to_string(m.records) +
                           " records for the range [" + std::to_string(m.first_index) + ", " + std::to_string(m.end_index) + ")",
                   CombineVerdict::unusable;
        next = m.end_index;
    }
    if (next != total)
        return error = "the shards end at record " + std::to_string(next) + ", the run has " + std::to_string(total),
               CombineVerdict::unusable;
    // The byte ranges of the shards in the whole.
    std::vector<ShardEntry> ranges;
    std::uint64_t offset = 0;
    for (const Shard& s : shards) {
        ShardEntry e;
        e.k = s.info.shard_k;
        e.n = s.info.shard_n;
        e.first_index = s.info.first_index;
        e.end_index = s.info.end_index;
        e.offset = offset;
        e.bytes = s.info.bytes;
        e.records = s.info.records;
        e.data_file = s.info.data_file;
        e.checksum_value = s.info.checksum_value;
        offset += e.bytes;
        ranges.push_back(e);
    }
    const std::uint64_t total_bytes = offset;
    // Read the data once: the whole (cut at the ranges) or the shard files in order.
    std::vector<DataFacts> got;
    std::string whole_sum;
    std::string err;
    if (!whole.empty()) {
        DataFacts f;
        if (!compute_data_facts(whole, first.info.format, 1, "xxh3_64", f, err, &ranges))
            return error = err, CombineVerdict::unusable;
        got = f.ranges;
        whole_sum = f.checksum;
        if (f.bytes != total_bytes) {
            report = "data      " + whole + ": " + std::to_string(f.bytes) + " bytes, the shards' manifests add up to " +
                     std::to_string(total_bytes) + "\n";
            for (std::size_t i = 0; i < ranges.size(); ++i)
                if (got[i].bytes != ranges[i].bytes || got[i].checksum != ranges[i].checksum_value) {
                    report += "first differing: shard " + std::to_string(ranges[i].k) + "/" + std::to_string(n) +
                              " (bytes [" + std::to_string(ranges[i].offset) + ", " +
                              std::to_string(ranges[i].offset + ranges[i].bytes) + "))\n";
                    break;
                }
            report += "result: FAIL (the data file is not the concatenation of the shards)\n";
            return CombineVerdict::mismatch;
        }
    } else {
        // One pass over the shard files in k order: each hashed alone and into the whole.
        Xxh3Stream all;
        for (const Shard& s : shards) {
            DataFacts f;
            if (!compute_data_facts(s.data, s.info.format, s.info.shard_k, "xxh3_64", f, err, nullptr, &all))
                return error = err, CombineVerdict::unusable;
            got.push_back(f);
        }
        whole_sum = hex16(all.digest());
    }
    report.clear();
    std::string bad;
    for (std::size_t i = 0; i < ranges.size(); ++i) {
        const ShardEntry& e = ranges[i];
        const DataFacts& f = got[i];
        const bool same = f.bytes == e.bytes && f.records == e.records && f.checksum == e.checksum_value;
        const std::string where = "shard " + std::to_string(e.k) + "/" + std::to_string(e.n) + " (" +
                                  (whole.empty() ? "'" + shards[i].data + "'" : "bytes [" + std::to_string(e.offset) + ", " +
                                                                                std::to_string(e.offset + e.bytes) + ") of '" +
                                                                                whole + "'") +
                                  ", records [" + std::to_string(e.first_index) + ", " + std::to_string(e.end_index) + "))";
        report += where + ": bytes " + std::to_string(f.bytes) + ", records " + std::to_string(f.records) + ", checksum " +
                  f.checksum + (same ? "  ok\n" : "  MISMATCH (its manifest '" + shards[i].manifest + "': bytes " +
                                                      std::to_string(e.bytes) + ", records " + std::to_string(e.records) +
                                                      ", checksum " + e.checksum_value + ")\n");
        if (!same) bad += (bad.empty() ? "" : "; ") + where;
    }
    if (!bad.empty()) {
        report += "result: FAIL (differing from its manifest: " + bad + ")\n";
        return CombineVerdict::mismatch;
    }
    report += "whole: " + std::to_string(total_bytes) + " bytes, " + std::to_string(total) + " records, xxh3_64 " +
              whole_sum + "\nresult: PASS\n";
    // The sums.
    std::uint64_t errors = 0;
    std::vector<FamilyCount> fams;
    std::vector<std::pair<std::string, std::uint64_t>> stats;
    for (const Shard& s : shards) {
        std::uint64_t e = 0;
        if (uint_of(s.json.find("errors"), e)) errors += e;
        if (const JsonValue* f = s.json.find("families"); f && f->is_array())
            for (std::size_t i = 0; i < f->items.size(); ++i) {
                const JsonValue& it = f->items[i];
                if (fams.size() <= i) fams.emplace_back();
                FamilyCount& c = fams[i];
                if (const JsonValue* nm = it.find("name")) c.name = nm->text;
                std::uint64_t v = 0;
                if (uint_of(it.find("records"), v)) c.records += v;
                if (uint_of(it.find("first_index"), v)) c.first_index = std::min(c.first_index, v);
                if (uint_of(it.find("reflects"), v)) c.reflects += v;
                if (uint_of(it.find("shadowed"), v)) c.shadowed += v;
                if (uint_of(it.find("invalid"), v)) c.invalid += v;
                if (uint_of(it.find("errors"), v)) c.errors += v;
            }
        if (const JsonValue* cs = s.json.find("certified_stats"); cs && cs->is_object())
            for (const auto& [key, val] : cs->members) {
                std::uint64_t v = 0;
                if (!uint_of(&val, v)) continue;
                const auto& name = key;  // a structured binding cannot be captured in C++17 (clang)
                auto at = std::find_if(stats.begin(), stats.end(), [&](const auto& p) { return p.first == name; });
                if (at == stats.end())
                    stats.emplace_back(key, v);
                else
                    at->second += v;
            }
    }
    auto u = [](std::uint64_t v) { return std::to_string(v); };
    auto raw = [&](const char* key) { return scalar_text(first.json, key); };
    std::string j = "{\n";
    j += "  \"manifest_version\": 2,\n";
    j += "  \"schema\": " + raw("schema") + ",\n";
    j += "  \"tool\": " + raw("tool") + ",\n";
    j += "  \"tool_version\": " + raw("tool_version") + ",\n";
    j += "  \"output_format_version\": " + raw("output_format_version") + ",\n";
    j += "  \"format\": " + json_quote(first.info.format) + ",\n";
    j += "  \"data_file\": " + json_quote(data_file) + ",\n";
    j += "  \"seed\": " + raw("seed") + ",\n";
    j += "  \"count_per_family\": " + raw("count_per_family") + ",\n";
    j += "  \"bits\": " + raw("bits") + ",\n";
    j += "  \"path\": " + raw("path") + ",\n";
    j += "  \"total_records\": " + u(total) + ",\n";
    j += "  \"shard\": {\"k\": 1, \"n\": 1, \"first_index\": 0, \"end_index\": " + u(total) + "},\n";
    j += "  \"records\": " + u(total) + ",\n";
    j += "  \"errors\": " + u(errors) + ",\n";
    j += "  \"families\": [\n";
    for (std::size_t i = 0; i < fams.size(); ++i) {
        const FamilyCount& f = fams[i];
        j += "    {\"name\": " + json_quote(f.name) + ", \"records\": " + u(f.records) + ", \"first_index\": " +
             u(f.first_index == UINT64_MAX ? 0 : f.first_index) + ", \"reflects\": " + u(f.reflects) +
             ", \"shadowed\": " + u(f.shadowed) + ", \"invalid\": " + u(f.invalid) + ", \"errors\": " + u(f.errors) + "}" +
             (i + 1 < fams.size() ? ",\n" : "\n");
    }
    j += "  ],\n";
    j += "  \"bytes\": " + u(total_bytes) + ",\n";
    j += "  \"checksum\": {\"algorithm\": \"xxh3_64\", \"value\": \"" + whole_sum + "\"},\n";
    j += "  \"certified_stats\": {";
    for (std::size_t i = 0; i < stats.size(); ++i)
        j += (i ? ", " : "") + json_quote(stats[i].first) + ": " + u(stats[i].second);
    j += "},\n";
    j += "  \"shards\": [\n";
    for (std::size_t i = 0; i < ranges.size(); ++i) {
        const ShardEntry& e = ranges[i];
        j += "    {\"k\": " + u(e.k) + ", \"n\": " + u(e.n) + ", \"first_index\": " + u(e.first_index) +
             ", \"end_index\": " + u(e.end_index) + ", \"data_file\": " + json_quote(e.data_file) + ", \"offset\": " +
             u(e.offset) + ", \"bytes\": " + u(e.bytes) + ", \"records\": " + u(e.records) +
             ", \"checksum\": {\"algorithm\": \"xxh3_64\", \"value\": \"" + e.checksum_value + "\"}}" +
             (i + 1 < ranges.size() ? ",\n" : "\n");
    }
    j += "  ]\n}\n";
    manifest_out = std::move(j);
    return CombineVerdict::written;
}

}  // namespace alhazen::datasets
