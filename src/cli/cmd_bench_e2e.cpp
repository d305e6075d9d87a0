// `alhazen bench --end-to-end [FILE]`: the whole program measured as a user
// runs it, against the in-process kernels of the same run (docs/paths.md,
// "End-to-end benchmark"; the targets are issue 9's).
//
// Method: every figure comes from the real CLI run as a child process
// (fork, then exec of /proc/self/exe, the binary running this benchmark):
// `alhazen solve FILE --path P --format F --threads T --output TMP/out.F`,
// output written to a regular file in a fresh temporary directory (never
// /dev/null: the atomic file writer, its fsync and rename are part of what a
// user pays).  wait4(2) gives the child's CPU time (user + system, all
// threads) and peak resident set (ru_maxrss); wall time is measured around
// fork and wait.  Per configuration the median of --reps runs is reported.
//   records/s        = records / wall seconds
//   CPU ns/record    = child CPU / records
//   CPU/kernel       = CPU ns/record / the kernel's ns/query (same path)
//   2T/1T            = wall(1 thread) / wall(2 threads)
// The kernel: the first min(records, 100000) records of the same input,
// parsed in this process, solved by solve_fast_batch_into (fast) and
// solve_batch_into (certified) on one thread into output vectors built before
// the timing and reused; CPU ns/query of this process, median of
// max(reps, 3) runs, measured after the children (below).
// Peak RSS caveat: Linux starts a child's ru_maxrss at the parent's
// resident size when it forks (kept across exec), so the children are run
// while this process is small and its size at the first fork is printed: a
// peak below it cannot be seen.
// Inputs: FILE, or else --count records of generic_mid (seed --seed) written
// as "sx sy sz lx ly lz" in C99 hex floats (write_hex_double).  The decimal
// comparison writes the same doubles as shortest round-trip decimals and
// runs both files under --numbers double.  Peak RSS is measured on
// generated hex inputs of 10^5 and --count records (and 10^7 with --large),
// certified, 2 threads, JSONL.
// Degenerate cases: a child that fails (exit status not 0, or killed) makes
// the benchmark fail with exit 1 naming the command; an unreadable FILE or
// unwritable temporary directory is exit 1; the temporary files are removed
// on every exit path that returns.
#include "cli/bench_e2e.hpp"
#include "core/resources.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "alhazen/alhazen.hpp"
#include "cli/app.hpp"
#include "core/number_text.hpp"
#include "core/parallel.hpp"
#include "datasets/families.hpp"
#include "formats/record_reader.hpp"

namespace alhazen::cli {

namespace {

const char* const e2e_text =
    "Usage: alhazen bench --end-to-end [FILE] [OPTIONS]\n"
    "\n"
    "Runs 'alhazen solve' as a child process on FILE (default: --count generated\n"
    "generic hex-float records), fast and certified, JSONL and CSV, 1 and 2 threads,\n"
    "output to files in a temporary directory; prints records/s, CPU ns/record, the\n"
    "in-process kernel's ns/query, decimal vs hex input, peak RSS and issue 9's targets.\n";

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

// A fresh directory under $TMPDIR (or /tmp), removed with its files.
class TempDir {
public:
    bool make(std::string& error) {
        const char* t = std::getenv("TMPDIR");
        std::string tmpl = std::string(t && *t ? t : "/tmp") + "/alhazen-bench-XXXXXX";
        std::vector<char> b(tmpl.begin(), tmpl.end());
        b.push_back('\0');
        if (!::mkdtemp(b.data())) {
            error = "cannot create a temporary directory from '" + tmpl + "': " + std::strerror(errno);
            return false;
        }
        dir_ = b.data();
        return true;
    }
    std::string file(const std::string& name) {
        files_.push_back(dir_ + "/" + name);
        return files_.back();
    }
    const std::string& dir() const { return dir_; }
    ~TempDir() {
        for (const auto& f : files_) ::unlink(f.c_str());
        if (!dir_.empty()) ::rmdir(dir_.c_str());
    }

private:
    std::string dir_;
    std::vector<std::string> files_;
};

// Writes `count` generic_mid records, hex floats or shortest decimals.
bool write_input(const std::string& path, std::uint64_t count, std::uint64_t seed, bool decimal, std::string& error) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) {
        error = "cannot write '" + path + "': " + std::strerror(errno);
        return false;
    }
    std::string buf;
    buf.reserve(1 << 20);
    char tmp[core::max_double_text];
    for (std::uint64_t i = 0; i < count; ++i) {
        const DoubleQuery q = datasets::make_case(datasets::Family::generic_mid, seed, i);
        const double v[6] = {q.s[0], q.s[1], q.s[2], q.l[0], q.l[1], q.l[2]};
        for (int k = 0; k < 6; ++k) {
            char* e = decimal ? core::write_shortest_decimal(tmp, v[k]) : core::write_hex_double(tmp, v[k]);
            buf.append(tmp, static_cast<std::size_t>(e - tmp));
            buf.push_back(k == 5 ? '\n' : ' ');
        }
        if (buf.size() > (1u << 20) - 256 || i + 1 == count) {
            if (std::fwrite(buf.data(), 1, buf.size(), f) != buf.size()) break;
            buf.clear();
        }
    }
    const bool ok = !std::ferror(f);
    if (std::fclose(f) != 0 || !ok) {
        error = "write error on '" + path + "': " + std::strerror(errno);
        return false;
    }
    return true;
}

struct Run {
    double wall_s = 0, cpu_s = 0;
    long rss_kb = 0;
};

// Runs `alhazen ARGS` (fork, exec /proc/self/exe); stdout and stderr to
// `log`.  False with `error` when it could not run or did not exit 0.
bool run_child(const std::vector<std::string>& args, const std::string& log, Run& r, std::string& error) {
    std::vector<char*> argv;
    std::string a0 = "alhazen";
    argv.push_back(a0.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::fflush(nullptr);
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = ::fork();
    if (pid < 0) {
        error = std::string("fork: ") + std::strerror(errno);
        return false;
    }
    if (pid == 0) {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
        if (fd >= 0) {
            ::dup2(fd, 1);
            ::dup2(fd, 2);
        }
        ::execv("/proc/self/exe", argv.data());
        ::_exit(127);
    }
    int st = 0;
    rusage ru{};
    pid_t w;
    do w = ::wait4(pid, &st, 0, &ru);
    while (w < 0 && errno == EINTR);
    const auto t1 = std::chrono::steady_clock::now();
    std::string cmd = "alhazen";
    for (const auto& a : args) cmd += " " + a;
    if (w < 0 || !WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        error = "'" + cmd + "' failed (" +
                (w < 0 ? std::string(std::strerror(errno))
                       : WIFEXITED(st) ? "exit " + std::to_string(WEXITSTATUS(st))
                                       : "signal " + std::to_string(WTERMSIG(st))) +
                "; its messages are in " + log + ")";
        return false;
    }
    r.wall_s = std::chrono::duration<double>(t1 - t0).count();
    r.cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
              1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
    r.rss_kb = ru.ru_maxrss;
    return true;
}

// The median run of `reps` (by wall time; CPU and RSS medians separately).
bool run_median(const std::vector<std::string>& args, const std::string& log, std::uint64_t reps, Run& out,
                std::string& error) {
    std::vector<double> wall, cpu, rss;
    for (std::uint64_t k = 0; k < reps; ++k) {
        Run r;
        if (!run_child(args, log, r, error)) return false;
        wall.push_back(r.wall_s);
        cpu.push_back(r.cpu_s);
        rss.push_back(static_cast<double>(r.rss_kb));
    }
    out.wall_s = median(wall);
    out.cpu_s = median(cpu);
    out.rss_kb = static_cast<long>(median(rss));
    return true;
}

// Counts the lines of `path` (its records, for a JSONL output).
std::uint64_t count_lines(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return 0;
    std::vector<char> b(1 << 20);
    std::uint64_t n = 0;
    std::size_t got;
    while ((got = std::fread(b.data(), 1, b.size(), f)) > 0) n += static_cast<std::uint64_t>(std::count(b.data(), b.data() + got, '\n'));
    std::fclose(f);
    return n;
}

// The first `max` binary64 records of `path`, for the kernels.
void read_sample(const std::string& path, std::size_t max, std::vector<Query>& qs, std::vector<DoubleQuery>& dq) {
    std::ifstream in(path, std::ios::binary);
    std::string line;
    formats::Record rec;
    std::uint64_t n = 0;
    bool header_allowed = true;
    while (qs.size() < max && std::getline(in, line)) {
        bool header = false;
        if (!formats::parse_record_line(line, ++n, NumberMode::exact, header_allowed, rec, header)) {
            if (header) header_allowed = false;
            continue;
        }
        header_allowed = false;
        if (!rec.ok) continue;
        const std::optional<DoubleQuery> d = to_double_query(rec.query);
        if (!d) continue;
        qs.push_back(rec.query);
        dq.push_back(*d);
    }
}

double process_cpu_ns() {
    timespec t{};
    ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return 1e9 * static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec);
}

// CPU ns of this process per item while fn runs (CPU, like the children's
// figures, so that other load on the machine does not inflate it).
template <class Fn>
double cpu_ns_per(std::size_t n, Fn fn) {
    const double t0 = process_cpu_ns();
    fn();
    return (process_cpu_ns() - t0) / static_cast<double>(n ? n : 1);
}

std::string loadavg() {
    std::ifstream f("/proc/loadavg");
    std::string a, b, c;
    f >> a >> b >> c;
    return a.empty() ? "unknown" : a + " " + b + " " + c;
}

enum class E2eFormat { text, json };

struct Row {
    const char* path;
    const char* fmt;
    unsigned threads;
    Run run;
};

}  // namespace

int run_bench_end_to_end(int argc, char** argv) {
    std::uint64_t count = 1000000, seed = 1, reps = 1;
    std::string file, output = "-";
    bool end_to_end = false, large = false;
    E2eFormat fmt = E2eFormat::text;
    App app("bench", e2e_text);
    app.positional("FILE", file, "input records (default: --count generated generic_mid hex-float records)");
    app.flag("--end-to-end", end_to_end, "this mode (the whole program as child processes)");
    app.number("--count", "N", count, 1000, 100000000, "generated records, 1000..10^8 (default 10^6)");
    app.number("--seed", "S", seed, 0, UINT64_MAX, "seed of the generated records (default 1)", Radix::hex_too);
    app.number("--reps", "R", reps, 1, 100, "runs per configuration; medians are reported (default 1)");
    app.flag("--large", large, "also measure peak RSS on 10^7 records (writes a ~1.2 GB input)");
    app.choice("--format", "F", fmt, {{"text", E2eFormat::text}, {"json", E2eFormat::json}},
               "text (default: tables and targets) or json (one object per line)");
    app.add_output(output, "the report");
    app.set_epilog("Exit status: 0 measured and written; 1 a child run failed or a write error; 2 usage error.\n");
    if (int rc = app.parse(argc, argv); rc >= 0) return rc;
    if (file == "-") return app.usage_error("FILE must be a file (the input is read several times)");
    if (!file.empty() && ::access(file.c_str(), R_OK) != 0)
        return app.fail("cannot read '" + file + "': " + std::strerror(errno));
    Output out(app);
    if (!out.open(output)) return exit_failure;
    bool write_ok = true;
    auto emit = [&](const std::string& t) { write_ok = write_ok && out.write(t); };
    const bool text = fmt == E2eFormat::text;
    TempDir tmp;
    std::string err;
    if (!tmp.make(err)) return app.fail(err);
    const std::string load0 = loadavg();
    // Inputs.
    const std::string hex = tmp.file("in_hex.txt"), dec = tmp.file("in_dec.txt"), small = tmp.file("in_1e5.txt");
    const std::uint64_t small_n = count > 100000 ? 100000 : count / 10;
    if (!write_input(hex, count, seed, false, err) || !write_input(dec, count, seed, true, err) ||
        !write_input(small, small_n, seed, false, err))
        return app.fail(err);
    const std::string input = file.empty() ? hex : file;
    const std::string log = tmp.file("child.log");
    const std::string out_jsonl = tmp.file("out.jsonl"), out_csv = tmp.file("out.csv");
    // The main table.
    const long parent_rss = core::self_rss_kb();
    std::vector<Row> rows;
    std::uint64_t records = 0;
    for (const char* path : {"fast", "certified"})
        for (const char* f : {"jsonl", "csv"})
            for (unsigned t : {1u, 2u}) {
                Row row{path, f, t, {}};
                const std::string& o = std::strcmp(f, "csv") == 0 ? out_csv : out_jsonl;
                if (!run_median({"solve", input, "--path", path, "--format", f, "--threads", std::to_string(t),
                                 "--output", o},
                                log, reps, row.run, err))
                    return app.fail(err);
                if (records == 0) records = count_lines(o);
                ::unlink(o.c_str());
                rows.push_back(row);
            }
    if (records == 0) return app.fail("the input '" + input + "' holds no records");
    const double nrec = static_cast<double>(records);
    // Decimal vs hex under --numbers double, and RSS by input size.
    Run dfh, dfd, dch, dcd, rss_small, rss_mid, rss_large;
    auto dbl = [&](const char* path, const std::string& in, Run& r) {
        return run_median({"solve", in, "--path", path, "--numbers", "double", "--threads", "2", "--output", out_jsonl},
                          log, reps, r, err);
    };
    if (!dbl("fast", hex, dfh) || !dbl("fast", dec, dfd) || !dbl("certified", hex, dch) || !dbl("certified", dec, dcd))
        return app.fail(err);
    auto rss = [&](const std::string& in, Run& r) {
        return run_median({"solve", in, "--threads", "2", "--output", out_jsonl}, log, 1, r, err);
    };
    if (!rss(small, rss_small) || !rss(hex, rss_mid)) return app.fail(err);
    ::unlink(dec.c_str());
    std::uint64_t large_n = 0;
    if (large) {
        large_n = 10000000;
        const std::string big = tmp.file("in_1e7.txt");
        if (!write_input(big, large_n, seed, false, err) || !rss(big, rss_large)) return app.fail(err);
        ::unlink(big.c_str());
    }
    ::unlink(out_jsonl.c_str());
    // The kernels, in process (after the children: a child's ru_maxrss starts at
    // this process's resident size when it forks, so this process stays small).
    std::vector<Query> qs;
    std::vector<DoubleQuery> dq;
    read_sample(input, 100000, qs, dq);
    std::vector<double> kf, kc;
    volatile double sink = 0;
    // Output vectors built before the timing and reused (solve_*_batch_into): the kernel
    // figure is the solving, not the first touch of a fresh 416-byte-per-query vector
    // (docs/paths.md, "Batches"), which the pipeline never pays (its Results are reused).
    std::vector<FastResult> fout(dq.size());
    std::vector<Result> cres(qs.size());
    for (std::uint64_t r = 0; r < std::max<std::uint64_t>(reps, 3); ++r) {
        kf.push_back(cpu_ns_per(dq.size(), [&] {
            solve_fast_batch_into(dq, fout, 1);
            sink = sink + (fout.empty() ? 0.0 : fout.back().n[0]);
        }));
        kc.push_back(cpu_ns_per(qs.size(), [&] {
            solve_batch_into(qs, cres, Path::certified, {}, 1);
            sink = sink + (cres.empty() ? 0.0 : cres.back().n[0]);
        }));
    }
    const double kernel_fast = dq.empty() ? 0 : median(kf), kernel_cert = qs.empty() ? 0 : median(kc);
    // Figures.
    auto find = [&](const char* path, const char* f, unsigned t) -> const Run& {
        for (const Row& r : rows)
            if (!std::strcmp(r.path, path) && !std::strcmp(r.fmt, f) && r.threads == t) return r.run;
        return rows.front().run;
    };
    auto rate = [&](const Run& r) { return nrec / r.wall_s; };
    auto cpu_ns = [&](const Run& r) { return 1e9 * r.cpu_s / nrec; };
    auto kernel_of = [&](const char* path) { return std::strcmp(path, "fast") == 0 ? kernel_fast : kernel_cert; };
    const double n_dec = static_cast<double>(count);
    const double dec_fast = dfd.cpu_s / dfh.cpu_s, dec_cert = dcd.cpu_s / dch.cpu_s;
    long rss_lo = std::min(rss_small.rss_kb, rss_mid.rss_kb), rss_hi = std::max(rss_small.rss_kb, rss_mid.rss_kb);
    if (large) {
        rss_lo = std::min(rss_lo, rss_large.rss_kb);
        rss_hi = std::max(rss_hi, rss_large.rss_kb);
    }
    const double rss_ratio = rss_lo > 0 ? static_cast<double>(rss_hi) / static_cast<double>(rss_lo) : 0.0;
    const Run &f1 = find("fast", "jsonl", 1), &f2 = find("fast", "jsonl", 2);
    const Run &c1 = find("certified", "jsonl", 1), &c2 = find("certified", "jsonl", 2);
    auto verdict = [](bool met) { return met ? "met" : "MISSED"; };
    const std::string load1 = loadavg();
    if (text) {
        emit(format("alhazen bench --end-to-end: %s, %llu records%s; output to files in %s; medians of %llu run(s)\n",
                    file.empty() ? "generated input" : file.c_str(), static_cast<unsigned long long>(records),
                    file.empty() ? format(" of generic_mid hex floats, seed %llu", static_cast<unsigned long long>(seed)).c_str()
                                 : "",
                    tmp.dir().c_str(), static_cast<unsigned long long>(reps)));
        emit(format("cores %u; load average before %s, after %s; this process %.1f MB at the first fork "
                    "(a child's peak RSS below it would show as it)\n",
                    parallel::hardware_threads(), load0.c_str(), load1.c_str(), static_cast<double>(parent_rss) / 1024.0));
        emit(format("kernel (in process, 1 thread, first %zu records, CPU, reused output): fast (solve_fast_batch_into) %.1f ns/query, "
                    "certified (solve_batch_into) %.1f ns/query\n\n",
                    qs.size(), kernel_fast, kernel_cert));
        emit(format("%-10s %-6s %7s %9s %11s %12s %10s %9s %6s\n", "path", "format", "threads", "wall s", "records/s",
                    "CPU ns/rec", "CPU/kernel", "RSS MB", "2T/1T"));
        for (const Row& r : rows) {
            const std::string sp = r.threads == 2 ? format("%.2f", find(r.path, r.fmt, 1).wall_s / r.run.wall_s) : "-";
            emit(format("%-10s %-6s %7u %9.3f %11.0f %12.0f %10.2f %9.1f %6s\n", r.path, r.fmt, r.threads, r.run.wall_s,
                        rate(r.run), cpu_ns(r.run), cpu_ns(r.run) / kernel_of(r.path),
                        static_cast<double>(r.run.rss_kb) / 1024.0, sp.c_str()));
        }
        emit(format("\ndecimal vs hex input (--numbers double, 2 threads, JSONL, %llu generated records, CPU ns/record):\n",
                    static_cast<unsigned long long>(count)));
        emit(format("  fast       hex %.0f  decimal %.0f  ratio %.2f\n", 1e9 * dfh.cpu_s / n_dec, 1e9 * dfd.cpu_s / n_dec,
                    dec_fast));
        emit(format("  certified  hex %.0f  decimal %.0f  ratio %.2f\n", 1e9 * dch.cpu_s / n_dec, 1e9 * dcd.cpu_s / n_dec,
                    dec_cert));
        emit(format("peak RSS (certified, 2 threads, JSONL, generated hex input): %llu records %.1f MB, %llu records %.1f MB",
                    static_cast<unsigned long long>(small_n), static_cast<double>(rss_small.rss_kb) / 1024.0,
                    static_cast<unsigned long long>(count), static_cast<double>(rss_mid.rss_kb) / 1024.0));
        if (large)
            emit(format(", %llu records %.1f MB", static_cast<unsigned long long>(large_n),
                        static_cast<double>(rss_large.rss_kb) / 1024.0));
        emit("\n\ntargets (issue 9, this run):\n");
        emit(format("  fast, 2 threads, JSONL to a file       %.2f M records/s (target >= 2)      %s\n", rate(f2) / 1e6,
                    verdict(rate(f2) >= 2e6)));
        emit(format("  certified, 2 threads, JSONL to a file  %.2f M records/s (target >= 1)      %s\n", rate(c2) / 1e6,
                    verdict(rate(c2) >= 1e6)));
        const double rf = cpu_ns(f2) / kernel_fast, rc = cpu_ns(c2) / kernel_cert;
        emit(format("  CPU/record / kernel, 2 threads, JSONL  fast %.2f, certified %.2f (target <= 1.5) %s\n", rf, rc,
                    verdict(rf <= 1.5 && rc <= 1.5)));
        const double sf = f1.wall_s / f2.wall_s, sc = c1.wall_s / c2.wall_s;
        emit(format("  2 threads / 1 thread, JSONL            fast %.2f, certified %.2f (target >= 1.8) %s\n", sf, sc,
                    verdict(sf >= 1.8 && sc >= 1.8)));
        emit(format("  decimal / hex, --numbers double        fast %.2f, certified %.2f (target <= 1.3) %s\n", dec_fast,
                    dec_cert, verdict(dec_fast <= 1.3 && dec_cert <= 1.3)));
        emit(format("  peak RSS, largest / smallest input     %.3f (target <= 1.10; %s)          %s\n", rss_ratio,
                    large ? "10^5, 10^6, 10^7" : "10^5 vs --count; 10^7 with --large", verdict(rss_ratio <= 1.10)));
    } else {
        emit(format("{\"kind\": \"kernel\", \"records\": %zu, \"fast_ns\": %.1f, \"certified_ns\": %.1f, "
                    "\"load_before\": \"%s\", \"load_after\": \"%s\"}\n",
                    qs.size(), kernel_fast, kernel_cert, load0.c_str(), load1.c_str()));
        for (const Row& r : rows)
            emit(format("{\"kind\": \"run\", \"path\": \"%s\", \"format\": \"%s\", \"threads\": %u, \"records\": %llu, "
                        "\"wall_s\": %.4f, \"records_per_s\": %.0f, \"cpu_ns_per_record\": %.1f, \"cpu_over_kernel\": "
                        "%.3f, \"peak_rss_kb\": %ld}\n",
                        r.path, r.fmt, r.threads, static_cast<unsigned long long>(records), r.run.wall_s, rate(r.run),
                        cpu_ns(r.run), cpu_ns(r.run) / kernel_of(r.path), r.run.rss_kb));
        emit(format("{\"kind\": \"decimal_vs_hex\", \"records\": %llu, \"fast_hex_cpu_ns\": %.1f, \"fast_decimal_cpu_ns\": "
                    "%.1f, \"certified_hex_cpu_ns\": %.1f, \"certified_decimal_cpu_ns\": %.1f}\n",
                    static_cast<unsigned long long>(count), 1e9 * dfh.cpu_s / n_dec, 1e9 * dfd.cpu_s / n_dec,
                    1e9 * dch.cpu_s / n_dec, 1e9 * dcd.cpu_s / n_dec));
        emit(format("{\"kind\": \"peak_rss\", \"records\": [%llu, %llu%s], \"peak_rss_kb\": [%ld, %ld%s]}\n",
                    static_cast<unsigned long long>(small_n), static_cast<unsigned long long>(count),
                    large ? ", 10000000" : "", rss_small.rss_kb, rss_mid.rss_kb,
                    large ? format(", %ld", rss_large.rss_kb).c_str() : ""));
    }
    if (!out.finish() || !write_ok) return exit_failure;
    return exit_ok;
}

}  // namespace alhazen::cli
