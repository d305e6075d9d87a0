// The CLI convention matrix (docs/cli.md, "Options common to every
// command"; src/cli/app.hpp): for EVERY command, -h, --help, --version,
// `alhazen help CMD`, an unknown option, a repeated single-valued option, a
// value given to a flag, --threads -1 / 0 / abc, --output into a temporary
// directory, and write errors (a closed pipe, a full device made with mknod
// inside the temporary directory) — plus how option numbers are read.
//
// Expected values are written out by hand from the documented contract: the
// one error line "alhazen CMD: <reason> (see 'alhazen CMD --help')" with
// exit 2, help on stdout with exit 0, write errors with exit 1.  Nothing is
// written outside the test's temporary directory.
#define BOOST_TEST_MODULE cli_options
#include <boost/test/unit_test.hpp>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "alhazen/alhazen.hpp"

namespace {

using Args = std::vector<std::string>;

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

bool starts_with(const std::string& s, const std::string& p) { return s.compare(0, p.size(), p) == 0; }
bool contains(const std::string& s, const std::string& p) { return s.find(p) != std::string::npos; }

struct TempDir {
    std::string path;
    TempDir() {
        char tmpl[] = "/tmp/alhazen_cli_options_XXXXXX";
        const char* p = mkdtemp(tmpl);
        BOOST_REQUIRE(p != nullptr);
        path = p;
        std::ofstream(path + "/empty_input", std::ios::binary);
    }
    ~TempDir() { std::system(("rm -rf '" + path + "'").c_str()); }
};

struct Run {
    bool exited = false;
    int code = -1;
    std::string out, err;
};

std::string show(const Args& a) {
    std::string s;
    for (const auto& x : a) s += (s.empty() ? "" : " ") + x;
    return s;
}

// How the child's standard output is connected.
enum class Stdout { file, closed_pipe, path };

// Runs `alhazen ARGS` with stdin from an empty file of `dir`, stderr to a
// file; stdout to a file (captured), to a pipe whose reader is already
// closed, or to `stdout_path` (a node inside `dir`).  Killed after 120 s.
Run run(const TempDir& dir, const Args& args, Stdout mode = Stdout::file, const std::string& stdout_path = "") {
    static int counter = 0;
    const std::string tag = dir.path + "/run" + std::to_string(++counter);
    const std::string out_path = tag + ".out", err_path = tag + ".err";
    int pipe_fds[2] = {-1, -1};
    if (mode == Stdout::closed_pipe) {
        BOOST_REQUIRE(::pipe(pipe_fds) == 0);
        ::close(pipe_fds[0]);  // no reader: a write gives EPIPE (or SIGPIPE)
    }
    std::vector<std::string> argv_s{ALHAZEN_CLI_PATH};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& s : argv_s) argv.push_back(s.data());
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    BOOST_REQUIRE(pid >= 0);
    if (pid == 0) {
        ::signal(SIGPIPE, SIG_DFL);  // as a shell starts it: the tool must handle EPIPE itself
        int in = ::open((dir.path + "/empty_input").c_str(), O_RDONLY);
        int out = mode == Stdout::closed_pipe ? pipe_fds[1]
                  : mode == Stdout::path      ? ::open(stdout_path.c_str(), O_WRONLY)
                                              : ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (in < 0 || out < 0 || err < 0) ::_exit(127);
        ::dup2(in, 0), ::dup2(out, 1), ::dup2(err, 2);
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    if (pipe_fds[1] >= 0) ::close(pipe_fds[1]);
    int status = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (::waitpid(pid, &status, WNOHANG) == 0) {
        if (std::chrono::steady_clock::now() > deadline) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            BOOST_ERROR("timed out: alhazen " << show(args));
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    Run r;
    r.exited = WIFEXITED(status);
    r.code = r.exited ? WEXITSTATUS(status) : -1;
    if (mode == Stdout::file) r.out = slurp(out_path);
    r.err = slurp(err_path);
    return r;
}

// The one usage-error line of CMD.
std::string usage_line(const std::string& cmd, const std::string& reason) {
    return "alhazen " + cmd + ": " + reason + " (see 'alhazen " + cmd + " --help')\n";
}

// One command of the matrix: a cheap valid invocation (after the command
// name), a single-valued option to repeat with a valid value, and whether
// the command computes (--threads) and writes (--output).
struct CommandCase {
    std::string name;
    Args valid;
    Args repeat;  // e.g. {"--count", "1"}
    bool threads = true;
    bool deterministic = true;  // the output is a pure function of the options
};

// Builds the cases; verify needs a dataset, generated into `dir` first.
std::vector<CommandCase> commands(const TempDir& dir) {
    const std::string dataset = dir.path + "/ds.jsonl";
    Run g = run(dir, {"generate", "--count", "2", "--families", "generic_near", "--output", dataset});
    BOOST_REQUIRE_MESSAGE(g.exited && g.code == 0, "generate for verify: " << g.err);
    return {
        {"solve", {"--S", "2,0,0", "--L", "0,2,0"}, {"--bits", "64"}},
        {"classify", {"--S", "2,0,0", "--L", "0,2,0"}, {"--S", "2,0,0"}},
        {"generate", {"--count", "2", "--families", "generic_near", "--no-progress"}, {"--count", "2"}},
        {"plot", {"query", "--S", "2,0,0", "--L", "0,2,0"}, {"--L", "0,2,0"}},
        {"bench", {"--count", "2", "--exact-count", "1", "--reps", "1", "--families", "generic_near"}, {"--reps", "1"},
         true, false},
        {"verify", {dataset, "--implementation", "exact"}, {"--implementation", "exact"}},
    };
}

// Counts the names ending in ".tmp" in `path`.
int temporaries(const std::string& path) {
    int n = 0;
    if (DIR* d = ::opendir(path.c_str())) {
        while (const dirent* e = ::readdir(d)) {
            const std::string name = e->d_name;
            if (name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0) ++n;
        }
        ::closedir(d);
    }
    return n;
}

Args cat(Args a, const Args& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

Args with_cmd(const CommandCase& c, const Args& extra) { return cat(cat({c.name}, c.valid), extra); }

}  // namespace

BOOST_AUTO_TEST_CASE(every_command_help_and_version) {
    TempDir dir;
    const std::string version_prefix = std::string("alhazen ") + alhazen::version();
    for (const CommandCase& c : commands(dir)) {
        BOOST_TEST_CONTEXT("command " << c.name) {
            const Run dash_h = run(dir, {c.name, "-h"});
            const Run help = run(dir, {c.name, "--help"});
            const Run help_cmd = run(dir, {"help", c.name});
            // help wins over everything else on the line, even an error
            const Run help_late = run(dir, {c.name, "--no-such-option", "--help"});
            for (const Run* r : {&dash_h, &help, &help_cmd, &help_late}) {
                BOOST_TEST(r->code == 0);
                BOOST_TEST(r->err.empty());
                BOOST_TEST(starts_with(r->out, "Usage: alhazen " + c.name));
                BOOST_TEST(contains(r->out, "\n  -h, --help "));
                BOOST_TEST(contains(r->out, "\n  --version "));
            }
            BOOST_TEST(dash_h.out == help.out);
            BOOST_TEST(help_cmd.out == help.out);
            if (c.threads) BOOST_TEST(contains(help.out, "\n  --threads N "));
            BOOST_TEST((contains(help.out, "\n  --output FILE ") || contains(help.out, "\n  -o, --output FILE ")));
            const Run v = run(dir, {c.name, "--version"});
            BOOST_TEST(v.code == 0);
            BOOST_TEST(starts_with(v.out, version_prefix + " ("));
            BOOST_TEST(v.err.empty());
        }
    }
    // The top level.
    const Run top = run(dir, {"--help"});
    BOOST_TEST(top.code == 0);
    BOOST_TEST(starts_with(top.out, version_prefix + ": certified point of reflection"));
    for (const char* cmd : {"bench", "classify", "generate", "plot", "solve", "verify"})
        BOOST_TEST(contains(top.out, std::string("\n  ") + cmd + " "));
    BOOST_TEST(run(dir, {"help"}).out == top.out);
    BOOST_TEST(run(dir, {"-h"}).out == top.out);
    BOOST_TEST(run(dir, {"--version"}).out == version_prefix + "\n");
    const Run bad = run(dir, {"help", "nosuch"});
    BOOST_TEST(bad.code == 2);
    BOOST_TEST(bad.err == "alhazen: unknown command 'nosuch' (see 'alhazen --help')\n");
    const Run bad_opt = run(dir, {"--frobnicate"});
    BOOST_TEST(bad_opt.code == 2);
    BOOST_TEST(bad_opt.err == "alhazen: unknown option '--frobnicate' (see 'alhazen --help')\n");
}

BOOST_AUTO_TEST_CASE(every_command_usage_errors) {
    TempDir dir;
    for (const CommandCase& c : commands(dir)) {
        BOOST_TEST_CONTEXT("command " << c.name) {
            struct Expect {
                Args args;
                std::string line;  // the whole of stderr
            };
            const std::string opt = c.repeat[0];
            std::vector<Expect> cases = {
                {with_cmd(c, {"--no-such-option"}), usage_line(c.name, "unknown option '--no-such-option'")},
                {with_cmd(c, {"--no-such-option=3"}), usage_line(c.name, "unknown option '--no-such-option'")},
                {with_cmd(c, {"-Z"}), usage_line(c.name, "unknown option '-Z'")},
                {with_cmd(c, cat(c.repeat, c.repeat)),
                 usage_line(c.name, "option " + opt + " given more than once (it takes one value)")},
                {with_cmd(c, {opt}), usage_line(c.name, "option " + opt + " needs a value")},
                {with_cmd(c, {"--output"}), usage_line(c.name, "option --output needs a value")},
                {with_cmd(c, {"--output", dir.path + "/a", "--output", dir.path + "/b"}),
                 usage_line(c.name, "option --output given more than once (it takes one value)")},
            };
            if (c.threads) {
                const std::string range = "--threads must be an integer from 0 to 4294967295, got ";
                cases.push_back({with_cmd(c, {"--threads", "-1"}), usage_line(c.name, range + "'-1'")});
                cases.push_back({with_cmd(c, {"--threads=-1"}), usage_line(c.name, range + "'-1'")});
                cases.push_back({with_cmd(c, {"--threads", "abc"}), usage_line(c.name, range + "'abc'")});
                cases.push_back({with_cmd(c, {"--threads", "1.5"}), usage_line(c.name, range + "'1.5'")});
                cases.push_back({with_cmd(c, {"--threads", "4294967296"}), usage_line(c.name, range + "'4294967296'")});
                cases.push_back({with_cmd(c, {"--threads", "1", "--threads", "1"}),
                                 usage_line(c.name, "option --threads given more than once (it takes one value)")});
            }
            for (const Expect& e : cases) {
                const Run r = run(dir, e.args);
                BOOST_TEST_INFO("alhazen " << show(e.args));
                BOOST_TEST(r.code == 2);
                BOOST_TEST(r.err == e.line);
                BOOST_TEST(r.out.empty());
            }
        }
    }
}

BOOST_AUTO_TEST_CASE(every_command_threads_zero_and_output_file) {
    TempDir dir;
    for (const CommandCase& c : commands(dir)) {
        BOOST_TEST_CONTEXT("command " << c.name) {
            const Run plain = run(dir, with_cmd(c, {}));
            BOOST_TEST(plain.code == 0);
            BOOST_TEST(!plain.out.empty());
            if (c.threads) {
                const Run zero = run(dir, with_cmd(c, {"--threads", "0"}));
                BOOST_TEST(zero.code == 0);
                if (c.deterministic) BOOST_TEST(zero.out == plain.out);
                // Above the documented cap (256): capped, not an error.
                const Run many = run(dir, with_cmd(c, {"--threads", "100000"}));
                BOOST_TEST(many.code == 0);
                if (c.deterministic) BOOST_TEST(many.out == plain.out);
            }
            const std::string target = dir.path + "/" + c.name + ".out";
            const Run file = run(dir, with_cmd(c, {"--output", target}));
            BOOST_TEST(file.code == 0);
            BOOST_TEST(file.out.empty());
            const std::string written = slurp(target);
            BOOST_TEST(!written.empty());
            if (c.deterministic) BOOST_TEST(written == plain.out);
            // Replacing an existing file works the same, and "-" is standard output.
            const Run again = run(dir, with_cmd(c, {"--output=" + target}));
            BOOST_TEST(again.code == 0);
            if (c.deterministic) BOOST_TEST(slurp(target) == plain.out);
            const Run dash = run(dir, with_cmd(c, {"--output", "-"}));
            BOOST_TEST(dash.code == 0);
            if (c.deterministic) BOOST_TEST(dash.out == plain.out);
            // No temporary is left beside the target.
            BOOST_TEST(temporaries(dir.path) == 0);
            // A directory as --output is an error naming it (exit 1), nothing written.
            const Run d = run(dir, with_cmd(c, {"--output", dir.path}));
            BOOST_TEST(d.code == 1);
            BOOST_TEST(starts_with(d.err, "alhazen " + c.name + ": "));
            BOOST_TEST(contains(d.err, dir.path));
        }
    }
}

BOOST_AUTO_TEST_CASE(every_command_reports_write_errors) {
    TempDir dir;
    const std::string full = dir.path + "/full";
    // A "full" device: /dev/full's numbers (1, 7), as a node inside our
    // temporary directory (needs root, as in CI).
    const bool have_full = ::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0;
    if (!have_full) BOOST_TEST_MESSAGE("mknod failed (not root?): the full-device cases are skipped");
    std::vector<CommandCase> cases = commands(dir);
    cases.push_back({"solve", {"--help"}, {}, false});  // printing help is writing too
    for (const CommandCase& c : cases) {
        BOOST_TEST_CONTEXT("alhazen " << show(with_cmd(c, {}))) {
            const Run pipe = run(dir, with_cmd(c, {}), Stdout::closed_pipe);
            BOOST_TEST(pipe.exited);  // not killed by SIGPIPE
            BOOST_TEST(pipe.code == 1);
            BOOST_TEST(starts_with(pipe.err, "alhazen " + c.name + ": "));
            BOOST_TEST(contains(pipe.err, "standard output"));
            if (!have_full) continue;
            const Run dev = run(dir, with_cmd(c, {}), Stdout::path, full);
            BOOST_TEST(dev.code == 1);
            BOOST_TEST(contains(dev.err, "standard output"));
            if (c.valid.size() && c.valid[0] == "--help") continue;
            const Run out = run(dir, with_cmd(c, {"--output", full}));
            BOOST_TEST(out.code == 1);
            BOOST_TEST(contains(out.err, "write error on '" + full + "'"));
            // The device node is written through, never replaced.
            struct stat st {};
            BOOST_TEST(::lstat(full.c_str(), &st) == 0);
            BOOST_TEST(S_ISCHR(st.st_mode));
        }
    }
}

BOOST_AUTO_TEST_CASE(option_numbers_read_as_documented) {
    TempDir dir;
    const Args gen = {"generate", "--families", "generic_near", "--count", "2", "--no-progress"};
    const std::string seed10 = run(dir, cat(gen, {"--seed", "10"})).out;
    const std::string seed16 = run(dir, cat(gen, {"--seed", "16"})).out;
    const std::string seed8 = run(dir, cat(gen, {"--seed", "8"})).out;
    BOOST_TEST(!seed10.empty());
    BOOST_TEST(seed10 != seed8);
    BOOST_TEST(seed10 != seed16);
    // Leading zeros are decimal, never octal: 010 is 10 (the help says so).
    BOOST_TEST(run(dir, cat(gen, {"--seed", "010"})).out == seed10);
    BOOST_TEST(run(dir, cat(gen, {"--seed", "0x10"})).out == seed16);
    BOOST_TEST(run(dir, cat(gen, {"--seed", "0X10"})).out == seed16);
    // An exponent is read exactly when the value is an integer: 1e1 = 10, 0.2e2 = 20.
    BOOST_TEST(run(dir, cat(gen, {"--seed", "1e1"})).out == seed10);
    const std::string count2 = run(dir, {"generate", "--families", "generic_near", "--count", "2", "--no-progress"}).out;
    BOOST_TEST(run(dir, {"generate", "--families", "generic_near", "--count", "0.2e1", "--no-progress"}).out == count2);
    // The number of records of --count 1e1 is 10 exactly (one line each, JSONL).
    const std::string ten = run(dir, {"generate", "--families", "generic_near", "--count", "1e1", "--no-progress"}).out;
    BOOST_TEST(std::count(ten.begin(), ten.end(), '\n') == 10);
    struct Bad {
        Args args;
        std::string reason;
    };
    const std::string seed_range = "--seed must be an integer from 0 to 18446744073709551615 (decimal or 0x hex), got ";
    for (const Bad& b : std::vector<Bad>{
             {{"generate", "--seed", "-1"}, seed_range + "'-1'"},
             {{"generate", "--seed", "18446744073709551616"}, seed_range + "'18446744073709551616'"},
             {{"generate", "--seed", "0x"}, seed_range + "'0x'"},
             {{"generate", "--seed", "+1"}, seed_range + "'+1'"},
             {{"generate", "--seed", " 1"}, seed_range + "' 1'"},
             {{"generate", "--count", "1.5"}, "--count must be an integer from 0 to 1000000000000, got '1.5'"},
             {{"generate", "--count", "1e-3"}, "--count must be an integer from 0 to 1000000000000, got '1e-3'"},
             {{"generate", "--count", "0x10"}, "--count must be an integer from 0 to 1000000000000, got '0x10'"},
             {{"generate", "--shard", "0/2"}, "--shard must be K/N with 1 <= K <= N <= 4294967296, got '0/2'"},
             {{"generate", "--shard", "3/2"}, "--shard must be K/N with 1 <= K <= N <= 4294967296, got '3/2'"},
             {{"bench", "--seed", "-1"}, seed_range + "'-1'"},
             {{"bench", "--count", "100001"}, "--count must be an integer from 1 to 100000, got '100001'"},
             {{"bench", "--count", "1e3x"}, "--count must be an integer from 1 to 100000, got '1e3x'"},
             {{"bench", "--reps", "0"}, "--reps must be an integer from 1 to 1000, got '0'"},
             {{"plot", "query", "--dataset", "x", "--index", "-1"},
              "--index must be an integer from 0 to 18446744073709551615, got '-1'"},
             {{"plot", "map", "--L", "3,0,0", "--cell", "65"}, "--cell must be an integer from 1 to 64, got '65'"},
             {{"plot", "map", "--L", "3,0,0", "--grid", "-1x5"},
              "--grid must be NXxNY with 1 <= NX, NY <= 4000, got '-1x5'"},
             {{"solve", "--bits", "010x"}, "--bits must be an integer from 1 to 100000, got '010x'"},
             {{"solve", "--bits", "-64"}, "--bits must be an integer from 1 to 100000, got '-64'"},
         }) {
        const Run r = run(dir, b.args);
        BOOST_TEST_INFO("alhazen " << show(b.args));
        BOOST_TEST(r.code == 2);
        BOOST_TEST(r.err == usage_line(b.args[0], b.reason));
    }
    // bench --count 1e3 is read as 1000: the run gets as far as the next
    // option's error (a --count error would come first).
    const Run thousand = run(dir, {"bench", "--count", "1e3", "--families", "nosuch"});
    BOOST_TEST(thousand.code == 2);
    BOOST_TEST(contains(thousand.err, "unknown family 'nosuch'"));
    // One "(see ...)" only, also when the reason names another help.
    BOOST_TEST(thousand.err.find("(see") == thousand.err.rfind("(see"));
}

BOOST_AUTO_TEST_CASE(single_query_and_record_options) {
    TempDir dir;
    for (const char* cmd : {"solve", "classify"}) {
        BOOST_TEST_CONTEXT("command " << cmd) {
            const Args base = {cmd, "--S", "2,0,0", "--L", "0,2,0"};
            for (const Args& extra : std::vector<Args>{{"--S", "2,0,0"},
                                                       {"--L", "0,2,0"},
                                                       {"--center", "0,0,0", "--center", "0,0,0"},
                                                       {"--radius", "1", "--radius", "1"},
                                                       {"--format", "csv", "--format", "csv"},
                                                       {"--numbers", "exact", "--numbers", "exact"}}) {
                const Run r = run(dir, cat(base, extra));
                BOOST_TEST_INFO("alhazen " << show(cat(base, extra)));
                BOOST_TEST(r.code == 2);
                BOOST_TEST(r.err == usage_line(cmd, "option " + extra[0] + " given more than once (it takes one value)"));
            }
            const Run flag_value = run(dir, {cmd, "--example=yes"});
            BOOST_TEST(flag_value.code == 2);
            BOOST_TEST(flag_value.err == usage_line(cmd, "option --example takes no value"));
            const Run fmt = run(dir, cat(base, {"--format", "xml"}));
            BOOST_TEST(fmt.code == 2);
            BOOST_TEST(fmt.err == usage_line(cmd, "--format must be jsonl or csv, got 'xml'"));
            const Run num = run(dir, cat(base, {"--numbers", "float"}));
            BOOST_TEST(num.code == 2);
            BOOST_TEST(num.err == usage_line(cmd, "--numbers must be exact or double, got 'float'"));
            const Run two_files = run(dir, {cmd, "a", "b"});
            BOOST_TEST(two_files.code == 2);
            BOOST_TEST(two_files.err == usage_line(cmd, "unexpected argument 'b'"));
            // --threads: the same bytes for 1 and 2 threads on the example.
            const Run t1 = run(dir, {cmd, "--example", "--threads", "1"});
            const Run t2 = run(dir, {cmd, "--example", "--threads", "2"});
            BOOST_TEST(t1.code == 0);
            BOOST_TEST(t1.out == t2.out);
            BOOST_TEST(!t1.out.empty());
        }
    }
    // --numbers double: 0.1 becomes its nearest binary64, which the fast
    // path takes; with exact numbers it is the rational 1/10, which the fast
    // path refuses (an error record naming field sx, exit 1).
    const Args q = {"solve", "--S", "0.1,2,0", "--L", "0,2,0", "--path", "fast"};
    const Run exact = run(dir, q);
    BOOST_TEST(exact.code == 1);
    BOOST_TEST(contains(exact.out, "\"status\":\"error\""));
    BOOST_TEST(contains(exact.out, "field sx"));
    const Run dbl = run(dir, cat(q, {"--numbers", "double"}));
    BOOST_TEST(dbl.code == 0);
    BOOST_TEST(contains(dbl.out, "{\"line\":0,\"status\":\"reflects\""));
    // ... and 0.1 in double mode is the same problem as its hex spelling.
    const Run hex = run(dir, {"solve", "--S", "0x1.999999999999ap-4,2,0", "--L", "0,2,0"});
    BOOST_TEST(run(dir, {"solve", "--S", "0.1,2,0", "--L", "0,2,0", "--numbers", "double"}).out == hex.out);
}

// verify has no --numbers (answers are compared as binary64 whatever the
// mode, so the option could change nothing): it is an unknown option there.
BOOST_AUTO_TEST_CASE(verify_has_no_numbers_option) {
    TempDir dir;
    const Run r = run(dir, {"verify", "ref.jsonl", "--implementation", "fast", "--numbers", "double"});
    BOOST_TEST(r.code == 2);
    BOOST_TEST(r.err == usage_line("verify", "unknown option '--numbers'"));
}

// bench --end-to-end (docs/paths.md, "End-to-end benchmark") on a tiny
// generated input: every run of the report happened (8 configurations of
// the main table, each on the 1000 records asked for), the figures are
// positive, its temporary files are removed, and its own usage errors
// follow the convention.  (Only the shape is tested: the figures are timings.)
BOOST_AUTO_TEST_CASE(bench_end_to_end_report) {
    TempDir dir;
    const std::string tmp = dir.path + "/tmp";
    BOOST_REQUIRE(::mkdir(tmp.c_str(), 0700) == 0);
    ::setenv("TMPDIR", tmp.c_str(), 1);  // the children inherit it
    const Run r = run(dir, {"bench", "--end-to-end", "--count", "1000", "--format", "json"});
    ::unsetenv("TMPDIR");
    BOOST_TEST_REQUIRE(r.code == 0, r.err);
    BOOST_TEST(r.err.empty());
    std::istringstream lines(r.out);
    std::string line;
    int runs = 0, kernel = 0, dec = 0, rss = 0;
    while (std::getline(lines, line)) {
        if (starts_with(line, "{\"kind\": \"run\"")) {
            ++runs;
            BOOST_TEST(contains(line, "\"records\": 1000,"));
            BOOST_TEST(!contains(line, "\"records_per_s\": 0,"));
        }
        kernel += starts_with(line, "{\"kind\": \"kernel\", \"records\": 1000,");
        dec += starts_with(line, "{\"kind\": \"decimal_vs_hex\", \"records\": 1000,");
        rss += starts_with(line, "{\"kind\": \"peak_rss\", \"records\": [100, 1000]");
    }
    BOOST_TEST(runs == 8);
    BOOST_TEST(kernel == 1);
    BOOST_TEST(dec == 1);
    BOOST_TEST(rss == 1);
    DIR* d = ::opendir(tmp.c_str());
    BOOST_REQUIRE(d != nullptr);
    int entries = 0;
    while (const dirent* e = ::readdir(d)) entries += std::strcmp(e->d_name, ".") != 0 && std::strcmp(e->d_name, "..") != 0;
    ::closedir(d);
    BOOST_TEST(entries == 0);
    const Run few = run(dir, {"bench", "--end-to-end", "--count", "999"});
    BOOST_TEST(few.code == 2);
    BOOST_TEST(few.err == usage_line("bench", "--count must be an integer from 1000 to 100000000, got '999'"));
    const Run text = run(dir, {"bench", "--end-to-end", dir.path + "/no_such_file"});
    BOOST_TEST(text.code == 1);
    BOOST_TEST(contains(text.err, "no_such_file"));
}
