// One verify run (verify_session.hpp): opening the inputs, pass 1 of the
// dataset into a --run program's stdin, pass 2 in batches into the
// Verifier, the program's status.  Degenerate cases: see the header; an
// interrupt is looked at before every dataset record and after each phase.
#include "datasets/verify_session.hpp"

#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <vector>

#include "core/parallel.hpp"
#include "datasets/manifest.hpp"
#include "formats/json_writer.hpp"

namespace alhazen::datasets {

namespace {

// The answers of a run and what they come from (the --run program, a results file).
struct AnswerSource {
    std::ifstream df1;  // --run: pass 1 of the dataset
    std::unique_ptr<DatasetReader> reader1;
    std::uint64_t input_lines = 0;
    std::unique_ptr<ProgramRun> run;
    std::ifstream rf;
    std::unique_ptr<ResultsReader> answers_in;
};

std::istream* open_dataset(const std::string& dataset, std::ifstream& f) {
    if (dataset == "-") return &std::cin;
    f.open(dataset, std::ios::binary);
    return f ? &f : nullptr;
}

SessionEnd input_error(std::string e) { return SessionEnd{SessionEnd::Kind::input_error, std::move(e), 0}; }

// Opens the answers: starts the --run program (pass 1 feeds its stdin,
// chunk by chunk) or opens --results; nothing for a built-in.
SessionEnd open_answers(const VerifySession& s, AnswerSource& a) {
    if (!s.run_cmd.empty()) {
        std::istream* ds = open_dataset(s.dataset, a.df1);
        if (!ds) return input_error("cannot open dataset '" + s.dataset + "'");
        a.reader1 = std::make_unique<DatasetReader>(*ds);
        auto produce = [&a, hex = s.run_hex](std::string& chunk) {
            DatasetRecord rec;
            std::string line, err;
            bool ok = true;
            while (chunk.size() < (std::size_t{1} << 16) && a.reader1->next(rec, line, ok, err)) {
                if (!ok) break;  // pass 2 reports the line
                if (rec.error) continue;
                chunk += program_input_line(rec, hex);
                chunk += '\n';
                ++a.input_lines;
            }
            return !chunk.empty();
        };
        a.run = std::make_unique<ProgramRun>();
        std::string err;
        if (!a.run->start(s.run_cmd, produce, s.timeout, s.stop, err)) return input_error("--run: " + err);
        if (s.group) *s.group = a.run->group();
        ProgramRun* r = a.run.get();
        a.answers_in = std::make_unique<ResultsReader>([r](char* b, std::size_t n) { return r->read(b, n); });
    } else if (s.results == "-") {
        a.answers_in = std::make_unique<ResultsReader>(std::cin);
    } else if (!s.results.empty()) {
        a.rf.open(s.results, std::ios::binary);
        if (!a.rf) return input_error("cannot open results '" + s.results + "'");
        a.answers_in = std::make_unique<ResultsReader>(a.rf);
    }
    return SessionEnd{};
}

// Pass 2: the dataset in batches of batch_lines record lines.  The calling
// thread reads a batch's lines; the pool parses them and runs a built-in
// implementation (each worker writes only its own slots); then the calling
// thread takes the records in dataset order: the first bad line ends the
// run, a results stream is matched, and every record goes into the Verifier.
// With more than one thread the next batch is read beside (run_beside) while
// this one is processed; the reading touches only the other batch's slots
// and the reader (parse is const, and the CSV header is known once the first
// batch is read).  So the report does not depend on the thread count, and
// memory is bounded by two batches (lines are at most line_limit bytes).
constexpr std::size_t batch_lines = 4096;

struct LineBatch {
    std::vector<std::string> lines = std::vector<std::string>(batch_lines), errors = std::vector<std::string>(batch_lines);
    std::vector<std::uint64_t> line_no = std::vector<std::uint64_t>(batch_lines);
    std::vector<DatasetRecord> recs = std::vector<DatasetRecord>(batch_lines);
    std::vector<Answer> answers = std::vector<Answer>(batch_lines);
    std::vector<unsigned char> parsed = std::vector<unsigned char>(batch_lines);
    std::size_t n = 0;
    bool more = true, line_ok = true, interrupted = false;
    std::string line_error;

    void read(DatasetReader& reader, const std::function<bool()>& stopped) {
        n = 0;
        more = line_ok = true;
        interrupted = false;
        while (n < batch_lines && (more = reader.next_line(lines[n], line_no[n], line_ok, line_error))) {
            if (!line_ok) break;
            if (stopped()) {
                interrupted = true;
                break;
            }
            ++n;
        }
    }
};

SessionEnd verify_records(const VerifySession& s, AnswerSource& a, Verifier& verifier,
                          const std::function<bool()>& stopped) {
    std::ifstream df;
    std::istream* ds = open_dataset(s.dataset, df);
    if (!ds) return input_error("cannot open dataset '" + s.dataset + "'");
    DatasetReader reader(*ds);
    const bool builtin = !a.answers_in;
    const unsigned threads = parallel::resolve_threads(s.threads, batch_lines);
    std::uint64_t dataset_records = 0;
    LineBatch batches[2];
    int cur = 0;
    batches[cur].read(reader, stopped);
    for (;;) {
        LineBatch& b = batches[cur];
        if (b.interrupted) return SessionEnd{SessionEnd::Kind::interrupted, "", 0};
        const bool next = b.more && b.line_ok;
        SessionEnd end;
        bool ended = false;
        auto process = [&] {
            parallel::parallel_for(b.n, parallel::resolve_threads(threads, b.n), [&](std::size_t k, unsigned) {
                b.parsed[k] = reader.parse(b.lines[k], b.line_no[k], b.recs[k], b.errors[k], false);
                if (builtin && b.parsed[k] && !b.recs[k].error) b.answers[k] = builtin_answer(s.builtin, b.recs[k]);
            });
            for (std::size_t k = 0; k < b.n; ++k) {
                if (!b.parsed[k]) return end = input_error(b.errors[k]), ended = true, void();
                ++dataset_records;
                const DatasetRecord& rec = b.recs[k];
                if (rec.error) {
                    verifier.add_dataset_error();
                    if (a.answers_in) a.answers_in->skip_record(rec.key.index);
                    continue;
                }
                if (a.answers_in) {
                    b.answers[k] = a.answers_in->answer_for(rec.key.index);
                    if (!a.answers_in->dataset_order_error().empty())
                        return end = input_error("dataset '" + s.dataset + "': " + a.answers_in->dataset_order_error()),
                               ended = true, void();
                }
                if (reader.csv())
                    verifier.add(rec, reader.record_json(b.lines[k]), b.answers[k]);
                else
                    verifier.add(rec, b.lines[k], b.answers[k]);
            }
        };
        LineBatch& other = batches[1 - cur];
        if (next && threads > 1)
            parallel::run_beside([&] { other.read(reader, stopped); }, process);
        else {
            process();
            if (next && !ended) other.read(reader, stopped);
        }
        if (ended) return end;
        if (!b.line_ok) return input_error(b.line_error);
        if (!next) break;
        cur = 1 - cur;
    }
    if (dataset_records == 0) return input_error("dataset '" + s.dataset + "' has no records");
    return SessionEnd{};
}

}  // namespace

SessionEnd run_session(const VerifySession& s, Verifier& verifier) {
    if (std::string p = input_file_problem(s.dataset, s.run_cmd.empty()); !p.empty())
        return input_error("dataset: " + p + (s.run_cmd.empty() ? "" : " (--run reads the dataset twice)"));
    if (!s.results.empty())
        if (std::string p = input_file_problem(s.results, true); !p.empty()) return input_error("results: " + p);
    AnswerSource a;
    auto stopped = [&s] { return s.stop && *s.stop != 0; };
    // An interrupt: the program (if any) is finished, its group killed.
    auto interrupted = [&] {
        if (a.run) a.run->finish();
        if (s.group) *s.group = 0;
        return SessionEnd{SessionEnd::Kind::interrupted, "", s.stop ? static_cast<int>(*s.stop) : 0};
    };
    if (SessionEnd e = open_answers(s, a); e.kind != SessionEnd::Kind::done) return e;
    if (SessionEnd e = verify_records(s, a, verifier, stopped); e.kind != SessionEnd::Kind::done)
        return e.kind == SessionEnd::Kind::interrupted ? interrupted() : e;
    if (a.answers_in) verifier.set_match(a.answers_in->finish());
    if (stopped()) return interrupted();
    if (a.run) {
        ProgramRun::Outcome o = a.run->finish();
        if (s.group) *s.group = 0;
        if (stopped()) return interrupted();
        ExternalStatus ext;
        ext.text = "program: " + describe(o, s.timeout);
        if (a.run->stdin_closed_early())
            ext.text += "; it closed its input after " + std::to_string(a.run->input_lines_written()) + " of " +
                        std::to_string(a.input_lines) + " lines";
        using End = ProgramRun::Outcome::End;
        if (o.end != End::exited || o.code != 0) ext.failures.push_back("the program " + describe(o, s.timeout));
        ext.json = program_json(s.run_cmd, *a.run, o, a.input_lines);
        verifier.set_program(std::move(ext));
    }
    return SessionEnd{};
}

std::string program_json(const std::string& cmd, const ProgramRun& run, const ProgramRun::Outcome& o,
                         std::uint64_t lines_total) {
    using End = ProgramRun::Outcome::End;
    const char* end = o.end == End::exited     ? "exited"
                    : o.end == End::signaled   ? "signaled"
                    : o.end == End::timed_out  ? "timed_out"
                    : o.end == End::interrupted ? "interrupted"
                    : o.end == End::unknown    ? "unknown"
                                               : "not_started";
    std::string j = "{\"command\":" + formats::json_quote(cmd) + ",\"end\":\"" + end + "\"";
    if (o.end == End::exited) j += ",\"exit_code\":" + std::to_string(o.code);
    if (o.end == End::signaled) j += ",\"signal\":" + std::to_string(o.signal);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f", o.seconds);
    j += std::string(",\"seconds\":") + buf;
    if (run.timeout_seconds() > 0)
        j += ",\"timeout_seconds\":" + formats::shortest_decimal(run.timeout_seconds());
    else
        j += ",\"timeout_seconds\":\"inf\"";
    j += ",\"input_lines\":" + std::to_string(lines_total) + ",\"input_lines_written\":" +
         std::to_string(run.input_lines_written()) + ",\"stdin_closed_early\":" +
         (run.stdin_closed_early() ? "true" : "false") + "}";
    return j;
}

}  // namespace alhazen::datasets
