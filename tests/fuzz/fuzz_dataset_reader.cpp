// libFuzzer target: the dataset reader of `verify` and `plot --dataset`
// (src/datasets/verify_io.* DatasetReader over LineReader, and
// dataset_record.* parse_record_jsonl / CsvRecordParser, formats::split_csv_line,
// parse_double_text, json_read.*).  Degenerate inputs are the point:
// arbitrary bytes, huge lines, NUL, CSV with and without a header.
// Oracles (none uses the reader's own answer as its expectation):
//   - reading in fuzzer-chosen chunks gives exactly what reading the whole
//     buffer at once gives (records, errors, lines, line numbers);
//   - every returned line is at most line_limit bytes, line numbers ascend;
//   - an accepted JSONL record written back by append_record_jsonl /
//     append_error_record_jsonl (with its semi-axes when it is a schema-2
//     ellipsoid record) parses to the same key, query (bitwise), semi-axes
//     (exact text), status, flags, undecided and N (bitwise): the reader and
//     the writer agree;
//   - a value parse_double_text accepts is finite, and its "%a" and
//     "%.17g" spellings read back to the same double (bitwise).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "datasets/dataset_record.hpp"
#include "datasets/verify_io.hpp"
#include "fuzz/fuzz_common.hpp"

using namespace alhazen;
using namespace alhazen::datasets;
using alhazen_fuzz::fail;

namespace {

constexpr const char* target = "fuzz_dataset_reader";

struct Item {
    bool ok;
    std::string error, line;
    std::uint64_t line_no;
    DatasetRecord rec;
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same_record(const DatasetRecord& a, const DatasetRecord& b) {
    if (a.key.index != b.key.index || a.key.family != b.key.family || a.key.family_index != b.key.family_index)
        return false;
    for (int i = 0; i < 3; ++i)
        if (!same_bits(a.query.s[i], b.query.s[i]) || !same_bits(a.query.l[i], b.query.l[i]) ||
            !same_bits(a.query.center[i], b.query.center[i]))
            return false;
    if (!same_bits(a.query.radius, b.query.radius) || a.error != b.error || a.ellipsoid != b.ellipsoid ||
        a.undecided != b.undecided)
        return false;
    if (a.ellipsoid)
        for (int i = 0; i < 3; ++i)
            if (a.axes[i].exact_text() != b.axes[i].exact_text()) return false;
    if (a.error) return true;
    if (a.classification.status != b.classification.status || a.classification.flags != b.classification.flags)
        return false;
    if (a.classification.status == Status::reflects)
        for (int i = 0; i < 3; ++i)
            if (!same_bits(a.n[i], b.n[i])) return false;
    return true;
}

std::vector<Item> read_all(std::string_view text, const std::vector<std::size_t>& sizes) {
    alhazen_fuzz::ChunkedSource src{text, sizes};
    DatasetReader reader([&src](char* b, std::size_t n) { return src(b, n); });
    std::vector<Item> items;
    Item it;
    std::uint64_t prev = 0;
    while (items.size() < 100000 && reader.next(it.rec, it.line, it.ok, it.error)) {
        it.line_no = reader.line_number();
        if (it.line_no <= prev && !items.empty()) fail(target, "line numbers do not ascend");
        prev = it.line_no;
        if (it.line.size() > line_limit) fail(target, "a line longer than line_limit was returned");
        items.push_back(it);
        it = Item{};
    }
    return items;
}

void check_double_text(std::string_view t) {
    if (t.size() > 64) t = t.substr(0, 64);
    const std::string s(t);
    double got = 0;
    if (!parse_double_text(s, got)) return;
    if (!std::isfinite(got)) fail(target, "parse_double_text accepted a non-finite value", s);
    // What the writers print (C99 hex, and 17 significant digits) reads back
    // to the same double: independent of how the text was spelled.
    char buf[64];
    for (const char* fmt : {"%a", "%.17g"}) {
        std::snprintf(buf, sizeof buf, fmt, got);
        double back = 0;
        if (!parse_double_text(buf, back) || !same_bits(back, got))
            fail(target, "a printed double does not read back", s + " -> " + buf);
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::size_t> sizes;
    std::string_view text;
    alhazen_fuzz::split_input(data, size, sizes, text);
    const std::vector<Item> whole = read_all(text, {});
    const std::vector<Item> chunked = read_all(text, sizes);
    if (whole.size() != chunked.size()) fail(target, "chunked reading gives a different number of items");
    for (std::size_t i = 0; i < whole.size(); ++i) {
        const Item &a = whole[i], &b = chunked[i];
        if (a.ok != b.ok || a.error != b.error || a.line != b.line || a.line_no != b.line_no ||
            (a.ok && !same_record(a.rec, b.rec)))
            fail(target, "chunked reading differs", "at item " + std::to_string(i));
    }
    for (const Item& it : whole) {
        if (!it.ok || it.line.empty() || it.line[0] != '{') continue;
        // Round trip through the writer.
        // (A schema-2 record is written back with its semi-axes: schema 2 again.)
        std::string out;
        const Point* axes = it.rec.ellipsoid ? &it.rec.axes : nullptr;
        if (it.rec.error) {
            append_error_record_jsonl(out, it.rec.key, it.rec.query, it.rec.message, axes);
        } else {
            Result r;
            r.classification = it.rec.classification;
            r.n = it.rec.n;
            r.enclosure = it.rec.enclosure;
            r.n_exact = it.rec.exact;
            append_record_jsonl(out, it.rec.key, it.rec.query, r, axes);
        }
        if (out.empty() || out.back() != '\n') fail(target, "the writer did not end the record with a newline");
        out.pop_back();
        DatasetRecord back;
        std::string err;
        if (!parse_record_jsonl(out, back, err)) fail(target, "a written record does not parse", err + ": " + out);
        if (!same_record(it.rec, back)) fail(target, "a written record parses to a different record", out);
    }
    // Numbers: the text split at separators.
    std::size_t p = 0;
    for (int k = 0; k < 16 && p < text.size(); ++k) {
        std::size_t e = text.find_first_of(",\n\" :[]{}", p);
        if (e == std::string_view::npos) e = text.size();
        check_double_text(text.substr(p, e - p));
        p = e + 1;
    }
    return 0;
}
