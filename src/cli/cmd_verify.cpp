// `alhazen verify`: the options and the wiring only (docs/datasets.md,
// "verify").  The run itself (the dataset streamed in batches, answers from
// --results, a --run program or --implementation) is
// datasets::run_session (verify_session.hpp); the manifest check is
// datasets::check_manifest (manifest.hpp); the reports are the Verifier's.
// Here: option checks, SIGPIPE ignored, SIGINT/SIGTERM/SIGHUP handlers while
// a --run program runs, exit statuses, the report outputs.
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
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "alhazen/types.hpp"
#include "cli/app.hpp"
#include "cli/command.hpp"
#include "datasets/manifest.hpp"
#include "datasets/verify_session.hpp"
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
    "the manifest) has the manifest's byte count, record count and checksum (XXH3-64, the\n"
    "value 'xxhsum -H3 DATA' prints; FNV-1a 64 in version 1 manifests); a whole-dataset\n"
    "manifest ('alhazen generate --combine-shards') also has every shard's byte range checked.\n";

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

// The implementation's name in the reports.
std::string implementation_name(const App& app, datasets::Builtin builtin, const std::string& run_cmd,
                                const std::string& results) {
    const char* builtin_name = builtin == datasets::Builtin::fast  ? "fast"
                             : builtin == datasets::Builtin::seed  ? "seed"
                             : builtin == datasets::Builtin::exact ? "exact"
                                                                   : "certified";
    return app.given("--implementation") ? std::string(builtin_name)
         : !run_cmd.empty()              ? "run: " + run_cmd
                                         : "results: " + results;
}

// The parsed command line of verify.
struct VerifyArgs {
    datasets::VerifySession s;  // dataset, --results, --run, --run-input, --timeout, --implementation, --threads
    std::string report_json, manifest, output = "-";
    bool quiet = false;
    datasets::VerifyOptions vopt;
};

// Declares verify's options and their consistency checks on `app`.
void declare_options(App& app, VerifyArgs& a) {
    a.s.timeout = default_timeout;
    app.positional("DATASET", a.s.dataset, "the certified dataset (with --check-manifest: DATA)");
    app.text("--results", "FILE", a.s.results, "the answers, one line per record (a file, a FIFO or '-')");
    app.text("--run", "CMD", a.s.run_cmd, "run CMD with /bin/sh; its stdout gives the answers");
    app.choice("--run-input", "F", a.s.run_hex, {{"decimal", false}, {"hex", true}},
               "the numbers --run's program reads: decimal (default: shortest round-trip\n"
               "decimals) or hex (C99 hex floats)");
    app.choice("--implementation", "IMPL", a.s.builtin,
               {{"fast", datasets::Builtin::fast}, {"seed", datasets::Builtin::seed},
                {"exact", datasets::Builtin::exact}, {"certified", datasets::Builtin::certified}},
               "a built-in implementation: fast (the library's double path), seed (the seed's\n"
               "method in double), exact or certified (self-check)");
    app.custom("--timeout", "SECONDS", "--run: kill the program's process group after SECONDS (default 600;\n0 = no limit); a timeout is a FAIL",
               real_option("--timeout", a.s.timeout));
    app.number("--max-ulps", "U", a.vopt.max_ulps, 0, std::numeric_limits<std::uint64_t>::max() - 1,
               "FAIL when a coordinate is more than U ulps off (default: no limit)");
    app.custom("--max-norm-ulps", "X", "FAIL when |N_answer - N| / R exceeds X units of 2^-53 (default: no limit)",
               real_option("--max-norm-ulps", a.vopt.max_norm_ulps));
    app.custom("--max-error", "E", "FAIL when |N_answer - N| exceeds E, in the input's units (default: no limit;\n"
               "decided exactly)",
               real_option("--max-error", a.vopt.max_error));
    app.custom("--max-error-m", "X", "the same threshold in metres (the GNSS and WGS84 families' unit): FAIL\n"
               "when |N_answer - N| > X m, decided exactly; the report's max_error is then\n"
               "labelled metres (an upper bound rounded up)",
               [&a, f = real_option("--max-error-m", a.vopt.max_error)](const std::string& v) {
                   a.vopt.max_error_in_metres = true;
                   return f(v);
               });
    app.number("--max-misclassified", "M", a.vopt.max_misclassified, 0, std::numeric_limits<std::uint64_t>::max() - 1,
               "FAIL when more than M answers are misclassified (default: no limit)");
    app.flag("--allow-missing", a.vopt.allow_missing, "records without an answer are no reason for FAIL");
    app.number("--worst", "K", a.vopt.worst, 0, 100000, "keep the K worst cases per family (default 10)");
    app.text("--report-json", "FILE", a.report_json, "also write the report as JSON (docs/datasets.md)");
    app.add_output(a.output, "the text report");
    app.add_threads(a.s.threads);
    app.flag("--quiet", a.quiet, "print only the summary: counts, result and every reason");
    app.text("--check-manifest", "FILE", a.manifest, "check a data file against its manifest (see above)");
    app.set_epilog(verify_epilog);
    app.check([&app, &a] {
        if (app.given("--max-error") && app.given("--max-error-m"))
            return std::string("give only one of --max-error and --max-error-m (the same threshold)");
        const datasets::VerifySession& s = a.s;
        const int sources = app.given("--results") + app.given("--run") + app.given("--implementation");
        if (!a.manifest.empty()) {
            if (sources) return std::string("--check-manifest takes no --results, --run or --implementation");
            return std::string();
        }
        if (s.dataset.empty()) return std::string("no dataset given");
        if (sources != 1) return std::string("give exactly one of --results, --run, --implementation");
        if (!s.run_cmd.empty() && s.dataset == "-") return std::string("--run needs the dataset in a file (it is read twice)");
        if (s.dataset == "-" && s.results == "-") return std::string("the dataset and --results cannot both be standard input");
        if (app.given("--run-input") && s.run_cmd.empty()) return std::string("--run-input needs --run");
        if (app.given("--timeout") && s.run_cmd.empty()) return std::string("--timeout needs --run");
        return std::string();
    });
}

int run_verify(int argc, char** argv) {
    VerifyArgs a;
    App app("verify", verify_text);
    declare_options(app, a);
    if (int rc = app.parse(argc, argv); rc >= 0) return rc;
    if (!a.manifest.empty()) return check_manifest(app, a.manifest, a.s.dataset);

    // A write to a closed pipe (our stdout, the program's stdin) gives EPIPE, never SIGPIPE.
    ::signal(SIGPIPE, SIG_IGN);
    datasets::VerifySession& session = a.s;
    session.stop = &g_stop;
    session.group = &g_pgid;
    std::unique_ptr<StopSignals> stop_signals;
    if (!session.run_cmd.empty()) {
        g_stop = 0;
        stop_signals = std::make_unique<StopSignals>();
    }
    datasets::Verifier verifier(a.vopt);
    const datasets::SessionEnd end = datasets::run_session(session, verifier);
    if (end.kind == datasets::SessionEnd::Kind::input_error) return app.fail(end.error, exit_usage);
    if (end.kind == datasets::SessionEnd::Kind::interrupted) {
        std::fprintf(stderr, "alhazen verify: interrupted by signal %d; the program's process group was killed\n",
                     end.signal);
        return 128 + end.signal;
    }
    stop_signals.reset();
    const std::string impl = implementation_name(app, session.builtin, session.run_cmd, session.results);

    formats::OutputFile out;
    if (!app.open_output(out, a.output)) return exit_failure;
    out.write(a.quiet ? verifier.summary_text() : verifier.text_report(impl));
    if (!app.finish_output(out)) return exit_failure;
    if (!a.report_json.empty()) {
        formats::OutputFile rj;
        if (!app.open_output(rj, a.report_json)) return exit_failure;
        rj.write(verifier.json_report(impl));
        if (!app.finish_output(rj)) return exit_failure;
    }
    return verifier.passed() ? exit_ok : exit_failure;
}

const Registration reg{{"verify", "check an implementation's answers against a certified dataset", &run_verify}};

}  // namespace

}  // namespace alhazen::cli
