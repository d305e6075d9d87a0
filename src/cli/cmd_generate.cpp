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

#include "cli/command.hpp"
#include "datasets/generate.hpp"
#include "formats/output_file.hpp"

namespace alhazen::cli {

namespace {

const char* const generate_help =
    "Usage: alhazen generate [OPTIONS]\n"
    "\n"
    "Writes a certified reference dataset: for each chosen family, --count records whose\n"
    "inputs are exact binary64 values and whose answers (status, flags, correctly\n"
    "rounded N, enclosures) come from the certified path.\n"
    "\n"
    "Options:\n"
    "  --seed N           seed (decimal or 0x hex; default 1); the output is a pure\n"
    "                     function of the options\n"
    "  --count N          records PER FAMILY (default 1000); total = N x families\n"
    "  --families LIST    comma-separated families or groups (all, generic, gnss, extreme,\n"
    "                     near, exact); default all; see --list-families\n"
    "  --list-families    print the families and exit\n"
    "  --format F         jsonl (default) or csv\n"
    "  --output FILE      write FILE (a regular file atomically: a unique temporary\n"
    "                     renamed on success; a device or FIFO written through) and\n"
    "                     FILE.manifest.json; default standard output, no manifest\n"
    "  --manifest FILE    write the manifest to FILE (also with standard output)\n"
    "  --shard K/N        write only shard K of N (1 <= K <= N): the N shards\n"
    "                     concatenate byte for byte to the unsharded output\n"
    "  --bits P           enclosure width <= 2^-P (default 64)\n"
    "  --path P           certified (default) or exact (same answers, slower)\n"
    "  --threads N        worker threads, 0 = all cores (default); output is independent\n"
    "  --progress         progress (rate, ETA) on stderr; automatic when stderr is a tty\n"
    "  --no-progress      never show progress\n"
    "  --help             this text\n"
    "\n"
    "Record format: docs/datasets.md (schema version 1).\n"
    "Exit status: 0 success; 1 a record failed or a write error; 2 usage error.\n";

int usage(const std::string& msg) {
    std::fprintf(stderr, "alhazen generate: %s (see 'alhazen generate --help')\n", msg.c_str());
    return 2;
}

bool parse_u64(const char* t, std::uint64_t& out) {
    if (!t || !*t || *t == '-') return false;
    char* end = nullptr;
    errno = 0;
    unsigned long long v = std::strtoull(t, &end, 0);
    if (errno || *end) return false;
    out = v;
    return true;
}

std::string human(double v) {
    char buf[64];
    if (v >= 1e6) std::snprintf(buf, sizeof buf, "%.2fM", v / 1e6);
    else if (v >= 1e3) std::snprintf(buf, sizeof buf, "%.1fk", v / 1e3);
    else std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
}

int run_generate(int argc, char** argv) {
    datasets::GenerateOptions opt;
    std::string output, manifest;
    int progress = -1;  // -1 automatic
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        std::string val;
        bool has_val = false;
        if (auto eq = a.find('='); a.rfind("--", 0) == 0 && eq != std::string::npos) {
            val = a.substr(eq + 1), a = a.substr(0, eq), has_val = true;
        }
        auto need = [&](std::string& v) {
            if (has_val) return v = val, true;
            if (i + 1 >= argc) return false;
            v = argv[++i];
            return true;
        };
        std::string v;
        if (a == "--help" || a == "-h") {
            std::fputs(generate_help, stdout);
            return 0;
        } else if (a == "--list-families") {
            for (auto f : datasets::all_families())
                std::printf("%-22s %s%s\n", datasets::family_name(f), datasets::family_description(f),
                            datasets::family_is_constructed(f) ? " [exact construction]" : "");
            return 0;
        } else if (a == "--progress") {
            progress = 1;
        } else if (a == "--no-progress") {
            progress = 0;
        } else if (a == "--seed" || a == "--count" || a == "--threads" || a == "--bits") {
            std::uint64_t n = 0;
            if (!need(v) || !parse_u64(v.c_str(), n)) return usage(a + " needs a non-negative integer");
            if (a == "--seed") opt.seed = n;
            if (a == "--count") opt.count = n;
            if (a == "--threads") {
                if (n > 1024) return usage("--threads must be at most 1024");
                opt.threads = static_cast<unsigned>(n);
            }
            if (a == "--bits") {
                if (n < 1 || n > static_cast<std::uint64_t>(max_bits)) return usage("--bits must be in [1, 100000]");
                opt.solve.bits = static_cast<int>(n);
            }
        } else if (a == "--families") {
            std::string err;
            if (!need(v)) return usage("--families needs a list");
            if (!datasets::parse_family_list(v, opt.families, err)) return usage(err);
        } else if (a == "--format") {
            if (!need(v) || (v != "jsonl" && v != "csv")) return usage("--format must be jsonl or csv");
            opt.format = v == "csv" ? datasets::DataFormat::csv : datasets::DataFormat::jsonl;
        } else if (a == "--path") {
            if (!need(v) || (v != "certified" && v != "exact")) return usage("--path must be certified or exact");
            opt.path = v == "exact" ? Path::exact : Path::certified;
        } else if (a == "--output" || a == "-o") {
            if (!need(output) || output.empty()) return usage("--output needs a file name");
        } else if (a == "--manifest") {
            if (!need(manifest) || manifest.empty()) return usage("--manifest needs a file name");
        } else if (a == "--shard") {
            std::uint64_t k = 0, n = 0;
            auto slash = need(v) ? v.find('/') : std::string::npos;
            if (slash == std::string::npos || !parse_u64(v.substr(0, slash).c_str(), k) ||
                !parse_u64(v.substr(slash + 1).c_str(), n) || k < 1 || k > n)
                return usage("--shard must be K/N with 1 <= K <= N");
            opt.shard_k = k, opt.shard_n = n;
        } else {
            return usage("unknown option '" + a + "'");
        }
    }
    if (!output.empty() && manifest.empty()) manifest = output + ".manifest.json";
    const bool show = progress == 1 || (progress == -1 && isatty(fileno(stderr)));

    formats::OutputFile outfile;
    {
        std::string err;
        if (!outfile.open(output.empty() ? std::string("-") : output, err)) {
            std::fprintf(stderr, "alhazen generate: %s\n", err.c_str());
            return 1;
        }
    }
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
        return usage(e.what());
    }
    {
        std::string err;
        // A failed fwrite sets the stream's error flag, which commit reports
        // with strerror; a write_failed without it is reported here.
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
