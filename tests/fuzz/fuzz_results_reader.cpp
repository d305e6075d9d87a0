// libFuzzer target: the results/answers reader of `verify` (src/datasets/
// verify_io.* parse_answer_line, ResultsReader over LineReader).  Arbitrary
// bytes as a results stream, matched against a fuzzer-chosen ascending run
// of dataset record indices.
// Oracles:
//   - reading in fuzzer-chosen chunks gives exactly the answers and
//     statistics of reading the whole buffer at once;
//   - counting: at most one matched answer per record asked for, matched <=
//     answer lines, matched + duplicates + extra + ignored == lines (the
//     documented accounting), too_long <= lines; every answer for record k is the
//     record's (kind missing or from a line at most the stream's line count);
//   - parse_answer_line never throws, and a blank line (spaces, tabs) or a
//     comment ('#' first) is never an answer.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "datasets/verify_io.hpp"
#include "fuzz/fuzz_common.hpp"

using namespace alhazen::datasets;
using alhazen_fuzz::fail;

namespace {

constexpr const char* target = "fuzz_results_reader";

struct Run {
    std::vector<Answer> answers;
    MatchStats stats;
    std::string order_error;
};

Run run(std::string_view text, const std::vector<std::size_t>& sizes, const std::vector<std::uint64_t>& records) {
    alhazen_fuzz::ChunkedSource src{text, sizes};
    ResultsReader reader([&src](char* b, std::size_t n) { return src(b, n); });
    Run r;
    for (std::uint64_t idx : records) r.answers.push_back(reader.answer_for(idx));
    r.stats = reader.finish();
    r.order_error = reader.dataset_order_error();
    return r;
}

bool same_answer(const Answer& a, const Answer& b) {
    if (a.kind != b.kind || a.text != b.text || a.line != b.line) return false;
    for (int i = 0; i < 3; ++i)
        if (!(a.n[i] == b.n[i] || (std::isnan(a.n[i]) && std::isnan(b.n[i])))) return false;
    return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::size_t> sizes;
    std::string_view text;
    alhazen_fuzz::split_input(data, size, sizes, text);
    // Records asked for: 0..n-1 with gaps taken from the chunk sizes.
    std::vector<std::uint64_t> records;
    std::uint64_t idx = 0;
    const std::size_t n = 1 + (sizes.empty() ? 4 : sizes[0] % 40);
    for (std::size_t k = 0; k < n; ++k) {
        records.push_back(idx);
        idx += 1 + (sizes.size() > 1 && k % 3 == 0 ? sizes[1] % 3 : 0);
    }
    const Run a = run(text, {}, records), b = run(text, sizes, records);
    if (a.answers.size() != b.answers.size()) fail(target, "answer counts differ");
    for (std::size_t i = 0; i < a.answers.size(); ++i)
        if (!same_answer(a.answers[i], b.answers[i])) fail(target, "chunked reading gives another answer", std::to_string(i));
    const MatchStats &s = a.stats, &t = b.stats;
    if (s.lines != t.lines || s.matched != t.matched || s.duplicates != t.duplicates || s.extra != t.extra ||
        s.out_of_order != t.out_of_order || s.too_long != t.too_long || s.read_error != t.read_error ||
        a.order_error != b.order_error)
        fail(target, "chunked reading gives other statistics");
    if (s.matched > records.size()) fail(target, "more matched answers than records");
    // verify_io.hpp: every answer line is exactly one of matched, duplicate,
    // extra or ignored.
    if (s.matched + s.duplicates + s.extra + s.ignored != s.lines)
        fail(target, "answer lines not accounted for exactly once",
             std::to_string(s.matched) + "+" + std::to_string(s.duplicates) + "+" + std::to_string(s.extra) + "+" +
                 std::to_string(s.ignored) + " != " + std::to_string(s.lines));
    if (s.matched > s.lines) fail(target, "more matched answers than answer lines");
    if (s.too_long > s.lines + 1) fail(target, "more too-long lines than lines");
    std::uint64_t newlines = 0;
    for (char c : text) newlines += c == '\n';
    std::uint64_t present = 0;
    for (const Answer& x : a.answers) {
        if (x.kind == Answer::Kind::missing) continue;
        ++present;
        if (x.line == 0 || x.line > newlines + 1) fail(target, "an answer from a line that does not exist");
    }
    if (present > s.lines + s.too_long) fail(target, "more answers than lines");
    // Line by line, the single-line parser.
    std::size_t p = 0;
    for (int k = 0; k < 64 && p <= text.size(); ++k) {
        std::size_t e = text.find('\n', p);
        if (e == std::string_view::npos) e = text.size();
        std::string line(text.substr(p, std::min<std::size_t>(e - p, 4096)));
        Answer ans;
        bool has_index = false;
        std::uint64_t index = 0;
        const bool is_answer = parse_answer_line(line, ans, has_index, index);
        // verify_io.hpp: false for a blank line or a comment.
        const std::size_t first = line.find_first_not_of(" \t");
        if (is_answer && (first == std::string::npos || line[first] == '#'))
            fail(target, "a blank or comment line was taken as an answer", line);
        p = e + 1;
    }
    return 0;
}
