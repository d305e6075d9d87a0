// The dataset manifest (docs/datasets.md, "Manifest"): one JSON object
// describing a generated file — schema and tool version, format, seed,
// records per family, bits, path, shard and its global record range, counts
// per family (records and statuses), bytes and the XXH3-64 checksum of the
// data file (checksum.hpp; manifest version 2), and the certified path's
// counters.  Written with the formats
// component's JSON quoting; numbers that may exceed 2^53 are JSON integers
// (exact in the text; readers that map JSON numbers to doubles may round
// counts above 2^53, which no realistic run reaches).
// The checking side (manifest.hpp): parse_manifest validates the fields
// --check-manifest uses (manifest_version, schema, format, shard, bytes,
// records, checksum algorithm and value); version 1 manifests (FNV-1a 64,
// no manifest_version) are checked with their own algorithm; files are
// opened only after stat says what they are (a directory or a device is
// refused before any read); compute_data_facts reads the data file once in
// 1 MiB blocks (hash and newline count by memchr); check_manifest compares
// and writes the report.
#include "datasets/manifest.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "datasets/checksum.hpp"
#include "datasets/dataset_record.hpp"
#include "datasets/generate.hpp"
#include "datasets/json_read.hpp"
#include "formats/json_writer.hpp"

namespace alhazen::datasets {

namespace {

bool uint_text(const std::string& t, std::uint64_t& out) {
    // Every uint64 (up to 20 digits; the writer prints them exactly).
    if (t.empty() || t.size() > 20) return false;
    std::uint64_t v = 0;
    for (char c : t) {
        if (c < '0' || c > '9') return false;
        const auto d = static_cast<std::uint64_t>(c - '0');
        if (v > (UINT64_MAX - d) / 10) return false;  // beyond 2^64 - 1
        v = v * 10 + d;
    }
    out = v;
    return true;
}

bool uint_field(const JsonValue* v, std::uint64_t& out) {
    return v && v->kind == JsonValue::Kind::number && uint_text(v->text, out);
}

const char* file_kind(mode_t m) {
    if (S_ISDIR(m)) return "a directory";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISSOCK(m)) return "a socket";
    if (S_ISFIFO(m)) return "a FIFO";
    return "not a regular file";
}

bool hex16_text(const JsonValue* v) {
    bool hex = v && v->is_string() && v->text.size() == 16;
    for (std::size_t i = 0; hex && i < 16; ++i)
        hex = (v->text[i] >= '0' && v->text[i] <= '9') || (v->text[i] >= 'a' && v->text[i] <= 'f');
    return hex;
}

// A whole-dataset manifest's "shards" (manifest.hpp, parse_manifest): each
// item's fields, then the chain: k = 1..n in order, records from the
// manifest's first_index to its end_index, bytes from offset 0, sums equal to
// the manifest's bytes and records.
bool parse_shard_list(const JsonValue& shards, ManifestInfo& out, std::string& error) {
    if (!shards.is_array() || shards.items.empty()) return error = "field 'shards' is not a non-empty array", false;
    if (out.version != 2) return error = "field 'shards' needs manifest_version 2 (XXH3-64)", false;
    std::uint64_t next_first = out.first_index, next_offset = 0, records = 0;
    for (std::size_t i = 0; i < shards.items.size(); ++i) {
        const JsonValue& it = shards.items[i];
        const std::string where = "field 'shards' item " + std::to_string(i + 1);
        ShardEntry e;
        if (!it.is_object() || !uint_field(it.find("k"), e.k) || !uint_field(it.find("n"), e.n) ||
            !uint_field(it.find("first_index"), e.first_index) || !uint_field(it.find("end_index"), e.end_index) ||
            !uint_field(it.find("offset"), e.offset) || !uint_field(it.find("bytes"), e.bytes) ||
            !uint_field(it.find("records"), e.records))
            return error = where + ": 'k', 'n', 'first_index', 'end_index', 'offset', 'bytes' and 'records' must be integers",
                   false;
        const JsonValue* sum = it.find("checksum");
        const JsonValue* alg = sum && sum->is_object() ? sum->find("algorithm") : nullptr;
        if (!alg || !alg->is_string() || alg->text != "xxh3_64" || !hex16_text(sum->find("value")))
            return error = where + ": 'checksum' must be {\"algorithm\": \"xxh3_64\", \"value\": <16 lowercase hex digits>}",
                   false;
        e.checksum_value = sum->find("value")->text;
        if (const JsonValue* df = it.find("data_file"); df && df->is_string()) e.data_file = df->text;
        const std::string name = "shard " + std::to_string(e.k) + "/" + std::to_string(e.n);
        if (e.n != shards.items.size() || e.k != i + 1)
            return error = where + " is " + name + ", but the list has " + std::to_string(shards.items.size()) +
                           " items, so item " + std::to_string(i + 1) + " must be shard " + std::to_string(i + 1) + "/" +
                           std::to_string(shards.items.size()),
                   false;
        if (e.first_index != next_first || e.end_index < e.first_index)
            return error = where + " (" + name + ") starts at record " + std::to_string(e.first_index) + ", not at " +
                           std::to_string(next_first) + " where the previous range ended (a gap or an overlap)",
                   false;
        if (e.offset != next_offset)
            return error = where + " (" + name + ") starts at byte " + std::to_string(e.offset) + ", not at " +
                           std::to_string(next_offset) + " where the previous shard's bytes ended",
                   false;
        next_first = e.end_index;
        next_offset = e.offset + e.bytes;
        records += e.records;
        out.shards.push_back(e);
    }
    if (out.shard_n != 0 && next_first != out.end_index)
        return error = "field 'shards': the shards' records end at " + std::to_string(next_first) + ", the manifest's at " +
                       std::to_string(out.end_index),
               false;
    if (next_offset != out.bytes || records != out.records)
        return error = "field 'shards': the shards' bytes and records (" + std::to_string(next_offset) + ", " +
                       std::to_string(records) + ") do not add up to the manifest's (" + std::to_string(out.bytes) +
                       ", " + std::to_string(out.records) + ")",
               false;
    return true;
}

}  // namespace

bool parse_manifest(std::string_view text, ManifestInfo& out, std::string& error) {
    JsonValue m;
    if (!parse_json(text, m, error)) return error = "not JSON: " + error, false;
    if (!m.is_object()) return error = "not a JSON object", false;
    out = ManifestInfo{};
    if (const JsonValue* mv = m.find("manifest_version")) {
        if (!uint_field(mv, out.version)) return error = "field 'manifest_version' is not an integer", false;
        if (out.version != 1 && out.version != 2)
            return error = "unsupported manifest_version " + std::to_string(out.version) +
                           " (this version reads manifest versions 1 and 2)",
                   false;
    }
    if (!uint_field(m.find("schema"), out.schema)) return error = "field 'schema' missing or not an integer", false;
    if (out.schema != static_cast<std::uint64_t>(dataset_schema_version) &&
        out.schema != static_cast<std::uint64_t>(ellipsoid_schema_version))
        return error = "unsupported schema version " + std::to_string(out.schema) + " (this version reads schemas " +
                       std::to_string(dataset_schema_version) + " and " + std::to_string(ellipsoid_schema_version) + ")",
               false;
    // The families against the schema: schema 1 lists sphere families only; schema 2 (written
    // when any family is an ellipsoid's) at least one ellipsoid family.  A name this version
    // does not know is not checked here (the records name their families).
    if (const JsonValue* fams = m.find("families"); fams && fams->is_array()) {
        bool any_ellipsoid = false;
        for (std::size_t i = 0; i < fams->items.size(); ++i) {
            const JsonValue& item = fams->items[i];
            const JsonValue* name = item.is_object() ? item.find("name") : nullptr;
            Family f{};
            if (!name || !name->is_string() || !parse_family(name->text, f)) continue;
            any_ellipsoid = any_ellipsoid || is_ellipsoid_family(f);
            if (is_ellipsoid_family(f) && out.schema == static_cast<std::uint64_t>(dataset_schema_version))
                return error = "field 'families' item " + std::to_string(i + 1) + " '" + name->text +
                               "' is an ellipsoid family, but field 'schema' is " +
                               std::to_string(dataset_schema_version) + " (spheres); ellipsoid datasets have schema " +
                               std::to_string(ellipsoid_schema_version),
                       false;
        }
        if (!any_ellipsoid && !fams->items.empty() && out.schema == static_cast<std::uint64_t>(ellipsoid_schema_version))
            return error = "field 'schema' is " + std::to_string(ellipsoid_schema_version) +
                           " (ellipsoids), but field 'families' names no ellipsoid family",
                   false;
    }
    const JsonValue* fmt = m.find("format");
    if (!fmt || !fmt->is_string() || (fmt->text != "jsonl" && fmt->text != "csv"))
        return error = "field 'format' missing or not \"jsonl\" or \"csv\"", false;
    out.format = fmt->text;
    if (const JsonValue* df = m.find("data_file")) {
        if (!df->is_string()) return error = "field 'data_file' is not a string", false;
        out.data_file = df->text;
    }
    const JsonValue* shard = m.find("shard");
    if (!shard || !shard->is_object() || !uint_field(shard->find("k"), out.shard_k) || out.shard_k == 0)
        return error = "field 'shard.k' missing or not a positive integer", false;
    if (const JsonValue* n = shard->find("n")) {
        std::uint64_t first = 0, end = 0;
        if (!uint_field(n, out.shard_n) || out.shard_n < out.shard_k)
            return error = "field 'shard.n' is not an integer >= shard.k", false;
        if (!uint_field(shard->find("first_index"), first) || !uint_field(shard->find("end_index"), end) || end < first)
            return error = "field 'shard.first_index' or 'shard.end_index' missing or not an ascending integer pair", false;
        out.first_index = first;
        out.end_index = end;
    }
    if (!uint_field(m.find("bytes"), out.bytes)) return error = "field 'bytes' missing or not an integer", false;
    if (!uint_field(m.find("records"), out.records)) return error = "field 'records' missing or not an integer", false;
    const JsonValue* sum = m.find("checksum");
    if (!sum || !sum->is_object()) return error = "field 'checksum' missing or not an object", false;
    const JsonValue* alg = sum->find("algorithm");
    if (!alg || !alg->is_string()) return error = "field 'checksum.algorithm' missing or not a string", false;
    if (alg->text != "fnv1a64" && alg->text != "xxh3_64")
        return error = "unknown checksum algorithm " + formats::json_quote(alg->text) +
                       " in field 'checksum.algorithm' (this version knows \"xxh3_64\" and \"fnv1a64\")",
               false;
    const char* const wanted = out.version == 1 ? "fnv1a64" : "xxh3_64";
    if (alg->text != wanted)
        return error = "field 'checksum.algorithm' is " + formats::json_quote(alg->text) + ", but manifest_version " +
                       std::to_string(out.version) + " uses \"" + wanted + "\"" +
                       (out.version == 1 ? " (no 'manifest_version' field means version 1)" : ""),
               false;
    out.checksum_algorithm = alg->text;
    const JsonValue* val = sum->find("value");
    bool hex = val && val->is_string() && val->text.size() == 16;
    for (std::size_t i = 0; hex && i < 16; ++i)
        hex = (val->text[i] >= '0' && val->text[i] <= '9') || (val->text[i] >= 'a' && val->text[i] <= 'f');
    if (!hex) return error = "field 'checksum.value' missing or not 16 lowercase hex digits", false;
    out.checksum_value = val->text;
    if (const JsonValue* shards = m.find("shards")) return parse_shard_list(*shards, out, error);
    return true;
}

std::string input_file_problem(const std::string& path, bool allow_stream) {
    if (path == "-") return allow_stream ? "" : "standard input cannot be used here (a file is needed)";
    struct stat st;
    if (::stat(path.c_str(), &st) != 0) return "cannot open '" + path + "': " + std::strerror(errno);
    if (S_ISREG(st.st_mode)) return "";
    if (S_ISFIFO(st.st_mode) && allow_stream) return "";
    return "'" + path + "' is " + file_kind(st.st_mode) + ", not a " + (allow_stream ? "file or FIFO" : "regular file");
}

namespace {

// Reads `fd` to its end in 1 MiB chunks (EINTR retried), giving each to
// sink(data, n) until it returns false; returns "" or the reason a read failed.
template <class Sink>
std::string read_chunks(int fd, Sink sink) {
    std::vector<char> buf(std::size_t{1} << 20);
    for (;;) {
        ssize_t r = ::read(fd, buf.data(), buf.size());
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) return std::strerror(errno);
        if (r == 0 || !sink(buf.data(), static_cast<std::size_t>(r))) return "";
    }
}

}  // namespace

bool read_small_file(const std::string& path, std::size_t limit, std::string& out, std::string& error) {
    if (std::string p = input_file_problem(path, false); !p.empty()) return error = p, false;
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return error = "cannot open '" + path + "': " + std::strerror(errno), false;
    struct stat st;
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        ::close(fd);
        return error = "'" + path + "' is not a regular file", false;
    }
    if (static_cast<std::uint64_t>(st.st_size) > limit) {
        ::close(fd);
        return error = "'" + path + "' is larger than " + std::to_string(limit) + " bytes", false;
    }
    out.clear();
    bool too_large = false;
    const std::string read_error = read_chunks(fd, [&](const char* data, std::size_t got) {
        if (out.size() + got > limit) {
            too_large = true;
            return false;
        }
        out.append(data, got);
        return true;
    });
    ::close(fd);
    if (!read_error.empty()) return error = "cannot read '" + path + "': " + read_error, false;
    if (too_large) return error = "'" + path + "' is larger than " + std::to_string(limit) + " bytes", false;
    return true;
}

namespace {

// Non-blank lines of a stream fed in pieces (compute_data_facts): a '\n'
// ends one when a character precedes it on its line.
struct LineCount {
    std::uint64_t lines = 0;
    bool line_has_text = false;  // the current line (since the last '\n') has a character
    void feed(const char* p, std::size_t n) noexcept {
        const char* const e = p + n;
        while (p < e) {
            const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(e - p)));
            if (!nl) {
                line_has_text = true;
                break;
            }
            lines += (nl > p || line_has_text) ? 1 : 0;
            line_has_text = false;
            p = nl + 1;
        }
    }
    std::uint64_t total() const noexcept { return lines + (line_has_text ? 1 : 0); }
};

// The facts of consecutive byte ranges of a stream (ranges chain from 0:
// parse_shard_list); bytes past the last range belong to none.
class RangeFacts {
public:
    RangeFacts(const std::vector<ShardEntry>& r, const std::string& format) : r_(r), csv_(format == "csv") {}
    void feed(const char* p, std::size_t n) {
        while (i_ < r_.size()) {
            const std::uint64_t end = r_[i_].offset + r_[i_].bytes;
            const std::size_t take = static_cast<std::size_t>(std::min<std::uint64_t>(n, end - at_));
            if (take) {
                h_.update(p, take);
                lc_.feed(p, take);
                at_ += take;
                p += take;
                n -= take;
            }
            if (at_ < end) return;  // the piece ended inside range i_
            finish();
        }
    }
    // Closes the ranges the stream did not complete.
    std::vector<DataFacts> done() {
        while (i_ < r_.size()) finish();
        return std::move(out_);
    }

private:
    void finish() {
        DataFacts f;
        f.bytes = at_ > r_[i_].offset ? at_ - r_[i_].offset : 0;
        f.records = lc_.total();
        if (csv_ && r_[i_].k == 1 && f.records > 0) --f.records;  // the header row
        f.checksum = hex16(h_.digest());
        out_.push_back(std::move(f));
        h_.reset();
        lc_ = LineCount{};
        if (at_ < r_[i_].offset + r_[i_].bytes && i_ + 1 < r_.size()) at_ = r_[i_ + 1].offset;  // nothing more comes
        ++i_;
    }
    const std::vector<ShardEntry>& r_;
    bool csv_;
    std::size_t i_ = 0;
    std::uint64_t at_ = 0;
    Xxh3Stream h_;
    LineCount lc_;
    std::vector<DataFacts> out_;
};

}  // namespace

bool compute_data_facts(const std::string& path, const std::string& format, std::uint64_t shard_k,
                        const std::string& algorithm, DataFacts& out, std::string& error,
                        const std::vector<ShardEntry>* ranges, Xxh3Stream* also) {
    if (std::string p = input_file_problem(path, true); !p.empty() || path == "-")
        return error = p.empty() ? std::string("the data file must be named") : p, false;
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return error = "cannot open data file '" + path + "': " + std::strerror(errno), false;
    (void)::posix_fadvise(fd, 0, 0, POSIX_FADV_SEQUENTIAL);
    const bool fnv = algorithm == "fnv1a64";
    Xxh3Stream xxh;
    std::uint64_t h = fnv1a_init, n = 0;
    LineCount lc;
    static const std::vector<ShardEntry> no_ranges;
    RangeFacts rf(ranges ? *ranges : no_ranges, format);
    const std::string read_error = read_chunks(fd, [&](const char* data, std::size_t got) {
        if (fnv)
            h = fnv1a_update(h, data, got);
        else
            xxh.update(data, got);
        n += got;
        lc.feed(data, got);
        if (ranges) rf.feed(data, got);
        if (also) also->update(data, got);
        return true;
    });
    if (!read_error.empty()) {
        ::close(fd);
        return error = "cannot read data file '" + path + "': " + read_error, false;
    }
    ::close(fd);
    std::uint64_t lines = lc.total();
    if (format == "csv" && shard_k == 1 && lines > 0) --lines;  // the header row
    out.bytes = n;
    out.records = lines;
    out.checksum = hex16(fnv ? h : xxh.digest());
    out.ranges = rf.done();
    return true;
}

std::string manifest_json(const GenerateOptions& opt, const GenerateSummary& s, const std::string& data_file) {
    using formats::json_quote;
    auto u = [](std::uint64_t v) { return std::to_string(v); };
    std::string j = "{\n";
    j += "  \"manifest_version\": " + std::to_string(manifest_version) + ",\n";
    // Schema 2 when any record is an ellipsoid record (docs/datasets.md, "Record format").
    bool ellipsoids = false;
    for (Family f : opt.families) ellipsoids = ellipsoids || is_ellipsoid_family(f);
    j += "  \"schema\": " + std::to_string(ellipsoids ? ellipsoid_schema_version : dataset_schema_version) + ",\n";
    j += "  \"tool\": \"alhazen\",\n";
    j += "  \"tool_version\": " + json_quote(version()) + ",\n";
    j += "  \"output_format_version\": " + std::to_string(formats::output_format_version) + ",\n";
    j += "  \"format\": " + json_quote(to_string(opt.format)) + ",\n";
    j += "  \"data_file\": " + json_quote(data_file) + ",\n";
    j += "  \"seed\": " + u(opt.seed) + ",\n";
    j += "  \"count_per_family\": " + u(opt.count) + ",\n";
    j += "  \"bits\": " + std::to_string(opt.solve.bits) + ",\n";
    j += std::string("  \"path\": ") + (opt.path == Path::exact ? "\"exact\"" : "\"certified\"") + ",\n";
    j += "  \"total_records\": " + u(s.total_records) + ",\n";
    j += "  \"shard\": {\"k\": " + u(opt.shard_k) + ", \"n\": " + u(opt.shard_n) + ", \"first_index\": " + u(s.first) +
         ", \"end_index\": " + u(s.end) + "},\n";
    j += "  \"records\": " + u(s.end - s.first) + ",\n";
    j += "  \"errors\": " + u(s.errors) + ",\n";
    j += "  \"families\": [\n";
    for (std::size_t i = 0; i < s.families.size(); ++i) {
        const FamilyCounts& f = s.families[i];
        j += "    {\"name\": " + json_quote(family_name(f.family)) + ", \"records\": " + u(f.records) +
             ", \"first_index\": " + u(f.first_index) + ", \"reflects\": " + u(f.reflects) +
             ", \"shadowed\": " + u(f.shadowed) + ", \"invalid\": " + u(f.invalid) + ", \"errors\": " + u(f.errors) +
             "}" + (i + 1 < s.families.size() ? ",\n" : "\n");
    }
    j += "  ],\n";
    j += "  \"bytes\": " + u(s.bytes) + ",\n";
    j += "  \"checksum\": {\"algorithm\": \"xxh3_64\", \"value\": \"" + hex16(s.checksum) + "\"},\n";
    j += "  \"certified_stats\": {\"queries\": " + u(s.stats.queries) +
         ", \"classify_fallbacks\": " + u(s.stats.classify_fallbacks) +
         ", \"solve_fallbacks\": " + u(s.stats.solve_fallbacks) +
         ", \"non_double_inputs\": " + u(s.stats.non_double_inputs) + "}\n";
    j += "}\n";
    return j;
}

ManifestVerdict check_manifest(const std::string& manifest, std::string data, std::string& report, std::string& error) {
    std::string text, err;
    if (!read_small_file(manifest, manifest_size_limit, text, err)) return error = "manifest: " + err, ManifestVerdict::unusable;
    ManifestInfo m;
    if (!parse_manifest(text, m, err)) return error = "manifest '" + manifest + "': " + err, ManifestVerdict::unusable;
    if (data.empty()) {
        if (m.data_file.empty()) return error = "the manifest names no data file; give DATA", ManifestVerdict::unusable;
        // The data file sits next to its manifest: the manifest's directory + data_file's base name.
        const std::string& df = m.data_file;
        std::string base = df.rfind('/') == std::string::npos ? df : df.substr(df.rfind('/') + 1);
        data = (manifest.find('/') == std::string::npos ? "" : manifest.substr(0, manifest.rfind('/') + 1)) + base;
    }
    DataFacts facts;
    if (!compute_data_facts(data, m.format, m.shard_k, m.checksum_algorithm, facts, err,
                            m.shards.empty() ? nullptr : &m.shards))
        return error = err, ManifestVerdict::unusable;
    report.clear();
    report += "data      " + data + " (shard " + std::to_string(m.shard_k);
    if (m.shard_n != 0)
        report += "/" + std::to_string(m.shard_n) + ", records [" + std::to_string(m.first_index) + ", " +
                  std::to_string(m.end_index) + ")";
    report += ")\n";
    std::string differ;
    auto check = [&](const char* what, const std::string& want, const std::string& got) {
        bool same = want == got;
        char buf[256];
        std::snprintf(buf, sizeof buf, "%-9s manifest %-20s file %-20s %s\n", what, want.c_str(), got.c_str(),
                      same ? "ok" : "MISMATCH");
        report += buf;
        if (!same) differ += std::string(differ.empty() ? "" : ", ") + what;
    };
    check("bytes", std::to_string(m.bytes), std::to_string(facts.bytes));
    check("records", std::to_string(m.records), std::to_string(facts.records));
    check("checksum", m.checksum_value, facts.checksum);
    // A whole-dataset manifest: every shard's byte range on its own line.
    std::string bad_shards;
    for (std::size_t i = 0; i < m.shards.size() && i < facts.ranges.size(); ++i) {
        const ShardEntry& e = m.shards[i];
        const DataFacts& f = facts.ranges[i];
        const bool same = f.bytes == e.bytes && f.records == e.records && f.checksum == e.checksum_value;
        const std::string where = "shard " + std::to_string(e.k) + "/" + std::to_string(e.n) + ": bytes [" +
                                  std::to_string(e.offset) + ", " + std::to_string(e.offset + e.bytes) + "), records [" +
                                  std::to_string(e.first_index) + ", " + std::to_string(e.end_index) + ")";
        report += where + ", checksum manifest " + e.checksum_value + " file " + f.checksum;
        if (f.bytes != e.bytes) report += ", bytes in the file " + std::to_string(f.bytes);
        if (f.records != e.records)
            report += ", records manifest " + std::to_string(e.records) + " file " + std::to_string(f.records);
        report += same ? "  ok\n" : "  MISMATCH\n";
        if (!same) bad_shards += (bad_shards.empty() ? "" : "; ") + where;
    }
    report += m.version == 1 ? "algorithm fnv1a64 (FNV-1a 64; manifest version 1)\n"
                             : "algorithm xxh3_64 (XXH3-64, the value `xxhsum -H3 DATA` prints; manifest version 2)\n";
    if (differ.empty() && bad_shards.empty()) {
        report += "result: PASS\n";
        return ManifestVerdict::pass;
    }
    report += "result: FAIL (";
    if (!differ.empty()) report += differ + " of the data file differ from the manifest";
    if (!bad_shards.empty()) report += std::string(differ.empty() ? "" : "; ") + "differing " + bad_shards;
    report += ")\n";
    return ManifestVerdict::mismatch;
}

}  // namespace alhazen::datasets
