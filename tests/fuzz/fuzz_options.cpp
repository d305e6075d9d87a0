// libFuzzer target: the option parser of every command (src/cli/app.*, the
// CLI11-based framework; compiled into this target from src/cli/app.cpp).
// The fuzzer bytes, split at NUL bytes, are the arguments after the command
// name; the App declares a representative set (numbers with ranges and hex,
// a flag, text, a choice, --threads, --output, a custom three-number value, a
// positional).  stdout and stderr are captured in memory files during parse
// (a crash inside parse still ends the run and libFuzzer still writes the
// reproducer; only its message goes to the memory file).
// Oracles (the documented rules of app.hpp, restated independently):
//   - parse returns -1 (run), 0 (help/version), 1 or 2, nothing else;
//   - 2: exactly one line on stderr, "alhazen fuzz: <reason> (see 'alhazen
//     fuzz --help')", nothing on stdout;
//   - 0: -h, --help or --version occurs before any "--", the text went to
//     stdout, nothing on stderr; and whenever one occurs, the result is 0;
//   - -1: nothing printed; every number inside its declared range; a
//     `--count V` or `--count=V` with V plain decimal digits (at most 12, the
//     only --count) set count to V's value (a restatement of the integer
//     rule, not the parser's code).
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "cli/app.hpp"
#include "fuzz/fuzz_common.hpp"

using namespace alhazen::cli;
using alhazen_fuzz::fail;

namespace {

constexpr const char* target = "fuzz_options";

enum class Fmt { jsonl, csv };

struct Capture {
    int out_fd = -1, err_fd = -1, saved_out = -1, saved_err = -1;
    Capture() {
        out_fd = ::memfd_create("fuzz_stdout", 0);
        err_fd = ::memfd_create("fuzz_stderr", 0);
        saved_out = ::dup(1);
        saved_err = ::dup(2);
    }
    void begin() {
        std::fflush(stdout);
        std::fflush(stderr);
        for (int fd : {out_fd, err_fd}) {
            ::ftruncate(fd, 0);
            ::lseek(fd, 0, SEEK_SET);
        }
        ::dup2(out_fd, 1);
        ::dup2(err_fd, 2);
    }
    void end(std::string& out, std::string& err) {
        std::fflush(stdout);
        std::fflush(stderr);
        ::dup2(saved_out, 1);
        ::dup2(saved_err, 2);
        out = slurp(out_fd);
        err = slurp(err_fd);
    }
    static std::string slurp(int fd) {
        std::string s;
        ::lseek(fd, 0, SEEK_SET);
        char buf[4096];
        ssize_t n;
        while ((n = ::read(fd, buf, sizeof buf)) > 0) s.append(buf, static_cast<std::size_t>(n));
        return s;
    }
};

bool all_digits(const std::string& s) {
    if (s.empty()) return false;
    for (char c : s)
        if (c < '0' || c > '9') return false;
    return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static Capture cap;
    if (size > 4096) return 0;
    std::vector<std::string> args = {"fuzz"};
    std::string cur;
    for (std::size_t i = 0; i < size; ++i) {
        if (data[i] == 0) {
            args.push_back(cur);
            cur.clear();
        } else {
            cur.push_back(static_cast<char>(data[i]));
        }
    }
    if (size) args.push_back(cur);
    if (args.size() > 64) return 0;
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);

    App app("fuzz", "Usage: alhazen fuzz [OPTIONS] [FILE]\n");
    std::uint64_t count = 7, seed = 1;
    int bits = 64;
    bool progress = false;
    std::string families, output = "-", file, s_text;
    Fmt fmt = Fmt::jsonl;
    unsigned threads = 0;
    app.number("--count", "N", count, 1, 1000000000000ULL, "records");
    app.number("--seed", "N", seed, 0, UINT64_MAX, "seed", Radix::hex_too);
    app.number("--bits", "P", bits, 1, 100000, "bits");
    app.flag("--progress", progress, "progress");
    app.text("--families", "LIST", families, "families");
    app.add_format(fmt);
    app.add_threads(threads);
    app.add_output(output);
    app.custom("--S", "x,y,z", "a point", [&s_text](const std::string& v) {
        s_text = v;
        int commas = 0;
        for (char c : v) commas += c == ',';
        return commas == 2 ? std::string() : "--S must be three numbers x,y,z, got '" + v + "'";
    });
    app.positional("FILE", file, "input");

    std::string out, err;
    cap.begin();
    const int rc = app.parse(static_cast<int>(args.size()), argv.data());
    cap.end(out, err);

    bool help_before_dashdash = false;
    for (std::size_t i = 1; i < args.size(); ++i) {
        if (args[i] == "--") break;
        if (args[i] == "-h" || args[i] == "--help" || args[i] == "--version") help_before_dashdash = true;
    }
    if (rc != -1 && rc != 0 && rc != 1 && rc != 2) fail(target, "parse returned", std::to_string(rc));
    if (help_before_dashdash && rc != 0 && rc != 1) fail(target, "--help/--version did not win");
    if (rc == 0) {
        if (!help_before_dashdash) fail(target, "exit 0 without --help/--version");
        if (out.empty() || !err.empty()) fail(target, "help/version not (only) on stdout", err);
    }
    if (rc == 2) {
        const std::string head = "alhazen fuzz: ", tail = " (see 'alhazen fuzz --help')\n";
        if (!out.empty()) fail(target, "a usage error wrote on stdout", out);
        if (err.size() < head.size() + tail.size() || err.compare(0, head.size(), head) != 0 ||
            err.compare(err.size() - tail.size(), tail.size(), tail) != 0)
            fail(target, "a usage error is not one line 'alhazen fuzz: ... (see ...)'", err);
        if (err.find('\n') != err.size() - 1) fail(target, "a usage error spans several lines", err);
    }
    if (rc == -1) {
        if (!out.empty() || !err.empty()) fail(target, "a successful parse printed something", out + err);
        if (count < 1 || count > 1000000000000ULL) fail(target, "--count outside its range");
        if (bits < 1 || bits > 100000) fail(target, "--bits outside its range");
        // The plain-decimal restatement for --count.
        int given = 0;
        std::string value;
        for (std::size_t i = 1; i < args.size(); ++i) {
            if (args[i] == "--") break;
            if (args[i] == "--count" && i + 1 < args.size()) ++given, value = args[i + 1], ++i;
            else if (args[i].rfind("--count=", 0) == 0) ++given, value = args[i].substr(8);
        }
        if (given == 1 && all_digits(value) && value.size() <= 12) {
            const std::uint64_t v = std::stoull(value);
            if (v >= 1 && count != v) fail(target, "--count was read as another value", value);
        }
    }
    return 0;
}
