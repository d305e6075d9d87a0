// `alhazen generate`: writes a certified reference dataset
// (docs/datasets.md, "generate").  Option parsing, the output file protocol
// (formats::OutputFile: a regular FILE is written to a unique temporary and
// renamed only on success, then FILE.manifest.json the same way; a device,
// FIFO or symlink target is written through, never replaced) and the
// progress line; the work is datasets::generate.
// Degenerate cases: a bad option value is a usage error (exit 2) naming the
// option; a write error or a record the solver failed on gives exit 1 (the
// temporary file is removed on a write error).
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "cli/app.hpp"
#include "cli/command.hpp"
#include "datasets/generate.hpp"
#include "datasets/manifest.hpp"
#include "formats/output_file.hpp"

namespace alhazen::cli {

namespace {

constexpr std::uint64_t max_count = 1000000000000ULL;  // records per family

const char* const generate_text =
    "Usage: alhazen generate [OPTIONS]\n"
    "       alhazen generate --combine-shards SHARD.manifest.json... [--data WHOLE] [-o OUT]\n"
    "\n"
    "Writes a certified reference dataset: for each chosen family, --count records whose\n"
    "inputs are exact binary64 values and whose answers (status, flags, correctly\n"
    "rounded N, enclosures) come from the certified path.\n";

const char* const generate_epilog =
    "Record format: docs/datasets.md (schema version 1; 2 for the ellipsoid families, JSONL only).\n"
    "Exit status: 0 success; 1 a record failed or a write error; 2 usage error.\n";

// Reads "K/N" with 1 <= K <= N <= 2^32.
std::string parse_shard(const std::string& v, std::uint64_t& k, std::uint64_t& n) {
    const std::string reason = "--shard must be K/N with 1 <= K <= N <= 4294967296, got '" + v + "'";
    const auto slash = v.find('/');
    if (slash == std::string::npos) return reason;
    std::uint64_t a = 0, b = 0;
    if (!App::parse_unsigned("--shard", v.substr(0, slash), 1, 4294967296ULL, Radix::decimal, a).empty() ||
        !App::parse_unsigned("--shard", v.substr(slash + 1), 1, 4294967296ULL, Radix::decimal, b).empty() || a > b)
        return reason;
    k = a, n = b;
    return std::string();
}

std::string human(double v) {
    char buf[64];
    if (v >= 1e6) std::snprintf(buf, sizeof buf, "%.2fM", v / 1e6);
    else if (v >= 1e3) std::snprintf(buf, sizeof buf, "%.1fk", v / 1e3);
    else std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
}

const char* const combine_text =
    "Usage: alhazen generate --combine-shards SHARD.manifest.json... [--data WHOLE] [-o OUT]\n"
    "\n"
    "Writes one manifest for the whole dataset of a sharded run (the shard files\n"
    "concatenated in k order, 'cat shard_1 ... shard_N', which is byte for byte the\n"
    "unsharded output): the whole file's XXH3-64 (what 'xxhsum -H3 WHOLE' prints) and\n"
    "every shard's record range, byte range and XXH3.  The manifests may be given in any\n"
    "order; they must be shards 1..N of one run.  The data are read once: WHOLE, cut at\n"
    "the shards' byte counts, or else each shard's data file next to its manifest; every\n"
    "shard's bytes, records and XXH3 must match its manifest.  'alhazen verify\n"
    "--check-manifest OUT [WHOLE]' checks the whole and every shard's range.\n";

// `generate --combine-shards M...` (datasets::combine_shard_manifests): the
// manifest to --output; a mismatch report on stderr; exit 0 written, 1 a
// shard differs from its manifest or a write error, 2 usage or unusable.
int run_combine_shards(int argc, char** argv) {
    std::vector<std::string> manifests;
    std::string data, data_file, output = "-";
    bool combine = false;
    // The manifests are every argument that is neither an option nor an
    // option's value (App takes single positionals only); the rest is App's.
    std::vector<char*> rest{argv[0]};
    bool positional_only = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (positional_only || a == "-" || a.empty() || a[0] != '-') {
            manifests.push_back(a);
            continue;
        }
        if (a == "--") {
            positional_only = true;
            continue;
        }
        rest.push_back(argv[i]);
        if ((a == "--data" || a == "--data-file" || a == "-o" || a == "--output") && i + 1 < argc) rest.push_back(argv[++i]);
    }
    std::string listed;  // for the help text only: the manifests were collected above
    App app("generate", combine_text);
    app.positional("SHARD_MANIFEST...", listed, "the shards' manifests (any order)");
    app.flag("--combine-shards", combine, "this mode");
    app.text("--data", "WHOLE", data, "the concatenated data file (default: the shards' own files)");
    app.text("--data-file", "NAME", data_file,
             "the data_file the manifest names (default: WHOLE's name, else OUT's\n"
             "name without .manifest.json, else none)");
    app.add_output(output, "the whole manifest");
    app.set_epilog(
        "Exit status: 0 written; 1 a shard's data differ from its manifest (stderr names the\n"
        "shard), or a write error; 2 usage error, or manifests that cannot be read or are not\n"
        "the shards 1..N of one run (a gap, an overlap, a duplicate, other parameters).\n");
    if (int rc = app.parse(static_cast<int>(rest.size()), rest.data()); rc >= 0) return rc;
    if (manifests.empty()) return app.usage_error("give the shards' manifests");
    auto base = [](const std::string& p) { return p.rfind('/') == std::string::npos ? p : p.substr(p.rfind('/') + 1); };
    if (!app.given("--data-file")) {
        const std::string suffix = ".manifest.json";
        if (!data.empty())
            data_file = base(data);
        else if (output != "-" && output.size() > suffix.size() &&
                 output.compare(output.size() - suffix.size(), suffix.size(), suffix) == 0)
            data_file = base(output.substr(0, output.size() - suffix.size()));
    }
    std::string manifest, report, err;
    const datasets::CombineVerdict v = datasets::combine_shard_manifests(manifests, data, data_file, manifest, report, err);
    if (v == datasets::CombineVerdict::unusable) return app.fail(err, exit_usage);
    if (v == datasets::CombineVerdict::mismatch) {
        std::fputs(report.c_str(), stderr);
        return app.fail("not combined: a shard's data differ from its manifest");
    }
    Output out(app);
    if (!out.open(output)) return exit_failure;
    out.write(manifest);
    return out.finish() ? exit_ok : exit_failure;
}

int run_generate(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--") == 0) break;
        if (std::strcmp(argv[i], "--combine-shards") == 0) return run_combine_shards(argc, argv);
    }
    datasets::GenerateOptions opt;
    std::string output, manifest;
    bool list = false, progress_on = false, progress_off = false;
    App app("generate", generate_text);
    app.set_version_note("dataset schema version 1");
    app.number("--seed", "N", opt.seed, 0, UINT64_MAX,
               "seed, decimal (leading zeros are not octal: 010 is 10) or 0x hex;\n"
               "default 1; the output is a pure function of the options", Radix::hex_too);
    app.number("--count", "N", opt.count, 0, max_count,
               "records PER FAMILY (default 1000, at most 10^12); total = N x families");
    app.custom("--families", "LIST",
               "comma-separated families or groups (all = the sphere families,\n"
               "generic, gnss, extreme, near, exact, ellipsoid, wgs84); default all;\n"
               "see --list-families",
               [&opt](const std::string& v) {
                   std::string err;
                   return datasets::parse_family_list(v, opt.families, err) ? std::string() : err;
               });
    app.flag("--list-families", list, "print the families and exit");
    app.add_format(opt.format);
    app.text("-o,--output", "FILE", output,
             "write FILE (a regular file atomically: a unique temporary\n"
             "renamed on success; a device or FIFO written through) and\n"
             "FILE.manifest.json (a regular FILE only); default standard output ('-'),\n"
             "no manifest");
    app.text("--manifest", "FILE", manifest, "write the manifest to FILE (also with standard output)");
    app.custom("--shard", "K/N",
               "write only shard K of N (1 <= K <= N): the N shards\n"
               "concatenate byte for byte to the unsharded output",
               [&opt](const std::string& v) { return parse_shard(v, opt.shard_k, opt.shard_n); });
    app.number("--bits", "P", opt.solve.bits, 1, static_cast<std::uint64_t>(max_bits),
               "enclosure width <= 2^-P, 1 <= P <= 100000 (default 64)");
    app.choice("--path", "P", opt.path, {{"certified", Path::certified}, {"exact", Path::exact}},
               "certified (default) or exact (same answers, slower)");
    app.add_threads(opt.threads);
    app.flag("--progress", progress_on, "progress (rate, ETA) on stderr; automatic when stderr is a tty");
    app.flag("--no-progress", progress_off, "never show progress");
    app.check([&] {
        return progress_on && progress_off ? std::string("give only one of --progress and --no-progress") : std::string();
    });
    app.set_epilog(generate_epilog);
    if (int rc = app.parse(argc, argv); rc >= 0) return rc;
    if (list) {
        std::string text;
        char line[512];
        std::vector<datasets::Family> every = datasets::all_families();
        for (auto f : datasets::ellipsoid_families()) every.push_back(f);
        for (auto f : every) {
            std::snprintf(line, sizeof line, "%-22s %s%s\n", datasets::family_name(f), datasets::family_description(f),
                          datasets::family_is_constructed(f) ? " [exact construction]" : "");
            text += line;
        }
        if (!write_stdout(text)) return app.fail(std::string("write error on standard output: ") + std::strerror(errno));
        return 0;
    }
    const int progress = progress_on ? 1 : progress_off ? 0 : -1;  // -1 automatic
    if (output == "-") output.clear();
    const bool show = progress == 1 || (progress == -1 && isatty(fileno(stderr)));

    formats::OutputFile outfile;
    {
        std::string err;
        if (!outfile.open(output.empty() ? std::string("-") : output, err)) {
            std::fprintf(stderr, "alhazen generate: %s\n", err.c_str());
            return 1;
        }
    }
    // The default manifest FILE.manifest.json only beside a regular file: a
    // device, FIFO or pipe output (e.g. /dev/null) gets none unless --manifest.
    if (!output.empty() && manifest.empty() && outfile.kind() == formats::OutputFile::Kind::atomic_replace)
        manifest = output + ".manifest.json";
    std::FILE* out = outfile.stream();
    auto t0 = std::chrono::steady_clock::now();
    auto last = t0;
    datasets::ProgressFn report;
    if (show)
        report = [&](std::uint64_t done, std::uint64_t total) {
            auto now = std::chrono::steady_clock::now();
            if (done < total && now - last < std::chrono::milliseconds(250)) return;
            last = now;
            double el = std::chrono::duration<double>(now - t0).count();
            double rate = el > 0 ? static_cast<double>(done) / el : 0;
            double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0;
            std::fprintf(stderr, "\rgenerate: %llu/%llu records (%.1f%%)  %s rec/s  ETA %.0fs   ",
                         static_cast<unsigned long long>(done), static_cast<unsigned long long>(total),
                         total ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0,
                         human(rate).c_str(), eta);
            if (done == total) std::fputc('\n', stderr);
        };
    datasets::GenerateSummary s;
    try {
        s = datasets::generate(opt, out, report);
    } catch (const std::exception& e) {
        outfile.abort();
        return app.usage_error(e.what());
    }
    {
        std::string err;
        // A failed fwrite sets the stream's error flag, which commit reports
        // with strerror; a write_failed without it is reported here.
        // The data file and its manifest are published under one lock on
        // the data file's directory: concurrent runs with the same --output
        // publish whole pairs, so the surviving pair is one run's.
        formats::PublishLock publishing(output.empty() ? manifest : output);
        bool ok;
        if (s.write_failed && !std::ferror(out)) {
            outfile.abort();
            err = "write error on " + (output.empty() ? std::string("standard output") : "'" + output + "'");
            ok = false;
        } else {
            ok = outfile.commit(err);
        }
        if (!ok) {
            std::fprintf(stderr, "alhazen generate: %s\n", err.c_str());
            return 1;
        }
        if (!manifest.empty() && !formats::write_output_file(manifest, datasets::manifest_json(opt, s, output), err)) {
            std::fprintf(stderr, "alhazen generate: cannot write the manifest: %s\n", err.c_str());
            return 1;
        }
    }
    if (show)
        std::fprintf(stderr, "generate: %llu records, %llu bytes in %.2fs; CPU: cases+solver %.2fs, formatting %.2fs; %llu exact fallbacks\n",
                     static_cast<unsigned long long>(s.end - s.first), static_cast<unsigned long long>(s.bytes), s.seconds,
                     s.solve_seconds, s.format_seconds, static_cast<unsigned long long>(s.stats.solve_fallbacks));
    if (s.errors) {
        std::fprintf(stderr, "alhazen generate: %llu records could not be solved (status \"error\" in the output)\n",
                     static_cast<unsigned long long>(s.errors));
        return 1;
    }
    return 0;
}

const Registration reg{{"generate", "write a certified reference dataset (families, shards, manifest)", &run_generate}};

}  // namespace

}  // namespace alhazen::cli
