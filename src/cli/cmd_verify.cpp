// `alhazen verify`: compares an implementation's answers with a certified
// dataset (docs/datasets.md, "verify").  The answers come from a results
// file (--results), from a user's program run on the dataset's inputs
// (--run: its stdin gets one input line per record through a pipe, its
// stdout is read as a results stream through a pipe; no temporary files), or
// from a built-in implementation (--implementation).  Streams the dataset in
// batches; memory does not grow with its size (lines are bounded by
// datasets::line_limit).
// Verdict (docs/datasets.md, "Verdict and exit status"): FAIL (exit 1) for
// every reason Verifier::failure_reasons() gives, including the --run
// program's non-zero exit, signal or timeout; the summary (also under
// --quiet) gives the counts and every reason.
// Degenerate cases: a dataset that is a directory, a device or (with --run)
// a FIFO, that has no records, or has a line that is not a record: input
// error (exit 2, naming the line); dataset records without a certified
// answer are skipped and counted; SIGINT/SIGTERM/SIGHUP during --run kill
// the program's process group and exit 128+signal.
#include <signal.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "alhazen/types.hpp"
#include "cli/app.hpp"
#include "cli/command.hpp"
#include "datasets/manifest.hpp"
#include "datasets/verify_io.hpp"
#include "datasets/verify_run.hpp"
#include "formats/output_file.hpp"
#include "formats/json_writer.hpp"

namespace alhazen::cli {

namespace {

constexpr double default_timeout = 600;  // seconds; docs/datasets.md

const char* const verify_text =
    "Usage: alhazen verify DATASET (--results FILE | --run CMD | --implementation IMPL) [OPTIONS]\n"
    "       alhazen verify --check-manifest FILE.manifest.json [DATA]\n"
    "\n"
    "Checks an implementation's answers against the certified dataset DATASET (written by\n"
    "'alhazen generate', JSON Lines or CSV; '-' is standard input except with --run).\n"
    "\n"
    "Answers, one line per record: '[INDEX] STATUS [NX NY NZ]' or JSONL\n"
    "{\"index\":G,\"status\":..,\"n\":[..]}; STATUS is reflects, shadowed, invalid or none;\n"
    "INDEX is the record's \"index\" (then answers must ascend); without it the k-th answer\n"
    "is the k-th record's.  Lines longer than 1 MiB are unparsable.\n"
    "--run CMD runs CMD once with /bin/sh in its own process group; its stdin gets one line\n"
    "per record 'sx sy sz lx ly lz cx cy cz r', its stdout must give one answer per line.\n"
    "\n"
    "With --check-manifest: checks that DATA (default: the manifest's data_file, next to\n"
    "the manifest) has the manifest's byte count, record count and FNV-1a 64 checksum.\n";

const char* const verify_epilog =
    "Verdict: FAIL when a record has no answer (unless --allow-missing), when an answer is\n"
    "extra (matches no record), duplicated, out of order or unparsable, when the --run\n"
    "program exits non-zero, is killed by a signal or exceeds --timeout, or when a\n"
    "threshold fails.  The summary (also with --quiet) gives answered/missing/extra counts\n"
    "and every reason.\n"
    "Exit status: 0 PASS; 1 FAIL (or a write error); 2 usage or input error;\n"
    "128+N interrupted by signal N (the --run program's process group is killed).\n";

volatile std::sig_atomic_t g_stop = 0;
volatile pid_t g_pgid = 0;

extern "C" void on_stop_signal(int sig) {
    g_stop = sig;
    datasets::ProgramRun::kill_group_async_safe(g_pgid);
}

// SIGINT, SIGTERM and SIGHUP handlers while the --run program runs (a signal
// ignored at entry stays ignored); restored by the destructor.
struct StopSignals {
    static constexpr int signals[3] = {SIGINT, SIGTERM, SIGHUP};
    struct sigaction old[3] {};
    bool installed[3] = {false, false, false};
    StopSignals() {
        for (int i = 0; i < 3; ++i) {
            struct sigaction cur {};
            if (::sigaction(signals[i], nullptr, &cur) != 0 || cur.sa_handler == SIG_IGN) continue;
            struct sigaction sa {};
            sa.sa_handler = on_stop_signal;
            sigemptyset(&sa.sa_mask);
            installed[i] = ::sigaction(signals[i], &sa, &old[i]) == 0;
        }
    }
    ~StopSignals() {
        for (int i = 0; i < 3; ++i)
            if (installed[i]) ::sigaction(signals[i], &old[i], nullptr);
    }
};

// A real option value >= 0 (finite).
std::function<std::string(const std::string&)> real_option(const std::string& name, double& target) {
    return [name, &target](const std::string& v) {
        char* end = nullptr;
        double x = std::strtod(v.c_str(), &end);
        if (v.empty() || end != v.c_str() + v.size() || !std::isfinite(x) || x < 0 || v[0] == '-' || v[0] == '+' ||
            v[0] == ' ')
            return name + " must be a non-negative number, got '" + v + "'";
        target = x;
        return std::string();
    };
}

// `verify --check-manifest M [DATA]` (datasets::check_manifest): the report
// on standard output; exit 0 on PASS, 1 on a mismatch, 2 when unusable.
int check_manifest(const App& app, const std::string& manifest, const std::string& data) {
    std::string report, err;
    const datasets::ManifestVerdict v = datasets::check_manifest(manifest, data, report, err);
    if (v == datasets::ManifestVerdict::unusable) return app.fail(err, exit_usage);
    if (!write_stdout(report)) return app.fail("cannot write to standard output");
    return v == datasets::ManifestVerdict::pass ? exit_ok : exit_failure;
}

std::string json_program(const std::string& cmd, const datasets::ProgramRun& run,
                         const datasets::ProgramRun::Outcome& o, std::uint64_t lines_total) {
    using End = datasets::ProgramRun::Outcome::End;
    const char* end = o.end == End::exited     ? "exited"
                    : o.end == End::signaled   ? "signaled"
                    : o.end == End::timed_out  ? "timed_out"
                    : o.end == End::interrupted ? "interrupted"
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

int run_verify(int argc, char** argv) {
    App app("verify", verify_text);
    std::string dataset, results, run_cmd, report_json, manifest, output = "-";
    datasets::Builtin builtin = datasets::Builtin::fast;
    bool run_hex = false, quiet = false;
    unsigned threads = 0;
    double timeout = default_timeout;
    NumberMode numbers = NumberMode::exact;
    datasets::VerifyOptions vopt;
    app.positional("DATASET", dataset, "the certified dataset (with --check-manifest: DATA)");
    app.text("--results", "FILE", results, "the answers, one line per record (a file, a FIFO or '-')");
    app.text("--run", "CMD", run_cmd, "run CMD with /bin/sh; its stdout gives the answers");
    app.choice("--run-input", "F", run_hex, {{"decimal", false}, {"hex", true}},
               "the numbers --run's program reads: decimal (default: shortest round-trip\n"
               "decimals) or hex (C99 hex floats)");
    app.choice("--implementation", "IMPL", builtin,
               {{"fast", datasets::Builtin::fast}, {"seed", datasets::Builtin::seed},
                {"exact", datasets::Builtin::exact}, {"certified", datasets::Builtin::certified}},
               "a built-in implementation: fast (the library's double path), seed (the seed's\n"
               "method in double), exact or certified (self-check)");
    app.custom("--timeout", "SECONDS", "--run: kill the program's process group after SECONDS (default 600;\n0 = no limit); a timeout is a FAIL",
               real_option("--timeout", timeout));
    app.number("--max-ulps", "U", vopt.max_ulps, 0, std::numeric_limits<std::uint64_t>::max() - 1,
               "FAIL when a coordinate is more than U ulps off (default: no limit)");
    app.custom("--max-norm-ulps", "X", "FAIL when |N_answer - N| / R exceeds X units of 2^-53 (default: no limit)",
               real_option("--max-norm-ulps", vopt.max_norm_ulps));
    app.custom("--max-error", "E", "FAIL when |N_answer - N| exceeds E, in the input's units (default: no limit)",
               real_option("--max-error", vopt.max_error));
    app.number("--max-misclassified", "M", vopt.max_misclassified, 0, std::numeric_limits<std::uint64_t>::max() - 1,
               "FAIL when more than M answers are misclassified (default: no limit)");
    app.flag("--allow-missing", vopt.allow_missing, "records without an answer are no reason for FAIL");
    app.number("--worst", "K", vopt.worst, 0, 100000, "keep the K worst cases per family (default 10)");
    app.text("--report-json", "FILE", report_json, "also write the report as JSON (docs/datasets.md)");
    app.add_output(output, "the text report");
    app.add_threads(threads);
    app.add_numbers(numbers);
    app.flag("--quiet", quiet, "print only the summary: counts, result and every reason");
    app.text("--check-manifest", "FILE", manifest, "check a data file against its manifest (see above)");
    app.set_epilog(verify_epilog);
    app.check([&] {
        const int sources = app.given("--results") + app.given("--run") + app.given("--implementation");
        if (!manifest.empty()) {
            if (sources) return std::string("--check-manifest takes no --results, --run or --implementation");
            return std::string();
        }
        if (dataset.empty()) return std::string("no dataset given");
        if (sources != 1) return std::string("give exactly one of --results, --run, --implementation");
        if (!run_cmd.empty() && dataset == "-") return std::string("--run needs the dataset in a file (it is read twice)");
        if (dataset == "-" && results == "-") return std::string("the dataset and --results cannot both be standard input");
        if (app.given("--run-input") && run_cmd.empty()) return std::string("--run-input needs --run");
        if (app.given("--timeout") && run_cmd.empty()) return std::string("--timeout needs --run");
        return std::string();
    });
    if (int rc = app.parse(argc, argv); rc >= 0) return rc;
    (void)numbers;  // answers are compared as binary64 in either mode (docs/datasets.md)
    if (!manifest.empty()) return check_manifest(app, manifest, dataset);
    if (app.given("--implementation") && builtin == datasets::Builtin::seed && !datasets::seed_method_available())
        return app.usage_error("the seed's method is not available in this build");

    // A write to a closed pipe (our stdout, the program's stdin) gives EPIPE, never SIGPIPE.
    ::signal(SIGPIPE, SIG_IGN);
    if (std::string p = datasets::input_file_problem(dataset, run_cmd.empty()); !p.empty())
        return app.fail("dataset: " + p + (run_cmd.empty() ? "" : " (--run reads the dataset twice)"), exit_usage);
    if (!results.empty())
        if (std::string p = datasets::input_file_problem(results, true); !p.empty()) return app.fail("results: " + p, exit_usage);

    auto open_dataset = [&](std::ifstream& f) -> std::istream* {
        if (dataset == "-") return &std::cin;
        f.open(dataset, std::ios::binary);
        return f ? &f : nullptr;
    };
    auto input_error = [&](const std::string& e) { return app.fail(e, exit_usage); };

    // --run: pass 1 of the dataset feeds the program's stdin, chunk by chunk.
    std::ifstream df1;
    std::unique_ptr<datasets::DatasetReader> reader1;
    std::uint64_t input_lines = 0;
    std::unique_ptr<StopSignals> stop_signals;
    std::unique_ptr<datasets::ProgramRun> run;
    std::ifstream rf;
    std::unique_ptr<datasets::ResultsReader> answers_in;
    if (!run_cmd.empty()) {
        std::istream* ds = open_dataset(df1);
        if (!ds) return input_error("cannot open dataset '" + dataset + "'");
        reader1 = std::make_unique<datasets::DatasetReader>(*ds);
        auto produce = [&reader1, &input_lines, run_hex](std::string& chunk) {
            datasets::DatasetRecord rec;
            std::string line, err;
            bool ok = true;
            while (chunk.size() < (std::size_t{1} << 16) && reader1->next(rec, line, ok, err)) {
                if (!ok) break;  // pass 2 reports the line
                if (rec.error) continue;
                chunk += datasets::program_input_line(rec.query, run_hex);
                chunk += '\n';
                ++input_lines;
            }
            return !chunk.empty();
        };
        g_stop = 0;
        stop_signals = std::make_unique<StopSignals>();
        run = std::make_unique<datasets::ProgramRun>();
        std::string err;
        if (!run->start(run_cmd, produce, timeout, &g_stop, err)) return app.fail("--run: " + err, exit_usage);
        g_pgid = run->group();
        datasets::ProgramRun* r = run.get();
        answers_in = std::make_unique<datasets::ResultsReader>([r](char* b, std::size_t n) { return r->read(b, n); });
    } else if (results == "-") {
        answers_in = std::make_unique<datasets::ResultsReader>(std::cin);
    } else if (!results.empty()) {
        rf.open(results, std::ios::binary);
        if (!rf) return input_error("cannot open results '" + results + "'");
        answers_in = std::make_unique<datasets::ResultsReader>(rf);
    }
    auto interrupted = [&]() {
        if (run) run->finish();
        g_pgid = 0;
        const int sig = g_stop;
        std::fprintf(stderr, "alhazen verify: interrupted by signal %d; the program's process group was killed\n", sig);
        return 128 + sig;
    };

    std::ifstream df;
    std::istream* ds = open_dataset(df);
    if (!ds) return input_error("cannot open dataset '" + dataset + "'");
    datasets::Verifier verifier(vopt);
    datasets::DatasetReader reader(*ds);
    std::vector<datasets::DatasetRecord> batch;
    std::vector<std::string> lines;
    std::vector<datasets::Answer> answers;
    std::uint64_t dataset_records = 0;
    bool more = true;
    while (more) {
        batch.clear();
        lines.clear();
        answers.clear();
        datasets::DatasetRecord rec;
        std::string line, err;
        bool ok = true;
        while (batch.size() < 4096 && (more = reader.next(rec, line, ok, err))) {
            if (!ok) return input_error(err);
            ++dataset_records;
            if (g_stop) return interrupted();
            if (rec.error) {
                verifier.add_dataset_error();
                if (answers_in) answers_in->skip_record(rec.key.index);
                continue;
            }
            if (answers_in) answers.push_back(answers_in->answer_for(rec.key.index));
            if (answers_in && !answers_in->dataset_order_error().empty())
                return input_error("dataset '" + dataset + "': " + answers_in->dataset_order_error());
            batch.push_back(rec);
            lines.push_back(reader.record_json(line));
        }
        if (!answers_in) datasets::builtin_answers(builtin, batch, answers, threads);
        for (std::size_t i = 0; i < batch.size(); ++i) verifier.add(batch[i], lines[i], answers[i]);
    }
    if (dataset_records == 0) return input_error("dataset '" + dataset + "' has no records");
    const char* builtin_name = builtin == datasets::Builtin::fast  ? "fast"
                             : builtin == datasets::Builtin::seed  ? "seed"
                             : builtin == datasets::Builtin::exact ? "exact"
                                                                   : "certified";
    std::string impl = app.given("--implementation") ? std::string(builtin_name)
                     : !run_cmd.empty()              ? "run: " + run_cmd
                                                     : "results: " + results;
    if (answers_in) verifier.set_match(answers_in->finish());
    if (g_stop) return interrupted();
    if (run) {
        datasets::ProgramRun::Outcome o = run->finish();
        g_pgid = 0;
        if (g_stop) return interrupted();
        stop_signals.reset();
        datasets::ExternalStatus ext;
        ext.text = "program: " + datasets::describe(o, timeout);
        if (run->stdin_closed_early())
            ext.text += "; it closed its input after " + std::to_string(run->input_lines_written()) + " of " +
                        std::to_string(input_lines) + " lines";
        using End = datasets::ProgramRun::Outcome::End;
        if (o.end != End::exited || o.code != 0) ext.failures.push_back("the program " + datasets::describe(o, timeout));
        ext.json = json_program(run_cmd, *run, o, input_lines);
        verifier.set_program(std::move(ext));
    }

    formats::OutputFile out;
    if (!app.open_output(out, output)) return exit_failure;
    out.write(quiet ? verifier.summary_text() : verifier.text_report(impl));
    if (!app.finish_output(out)) return exit_failure;
    if (!report_json.empty()) {
        formats::OutputFile rj;
        if (!app.open_output(rj, report_json)) return exit_failure;
        rj.write(verifier.json_report(impl));
        if (!app.finish_output(rj)) return exit_failure;
    }
    return verifier.passed() ? exit_ok : exit_failure;
}

const Registration reg{{"verify", "check an implementation's answers against a certified dataset", &run_verify}};

}  // namespace

}  // namespace alhazen::cli
