// No output lost (issue 5, item 4; docs/hardening.md, "Interrupted runs and
// closed pipes"):
//   - `alhazen generate --output F` writes a unique temporary .F.XXXXXX.tmp
//     (formats::OutputFile) and renames it to F only on success: a run
//     killed by SIGINT, SIGTERM or SIGKILL while writing must leave no file
//     under the name F (and an F that existed before must be left byte for
//     byte as it was); SIGINT and SIGTERM also remove the temporary (only
//     SIGKILL, which cannot be handled, leaves it); a run that completes
//     leaves F and F.manifest.json and no temporary;
//   - output to a pipe whose reader has gone (`alhazen solve ... | head -1`)
//     ends cleanly: with the default SIGPIPE disposition the tool is ended by
//     SIGPIPE or exits with code 1; with SIGPIPE ignored (EPIPE returned by
//     write) it exits with code 1 and says so on stderr.  Never a crash
//     (SIGSEGV, SIGABRT), never a hang.
#define BOOST_TEST_MODULE hardening_interrupt
#include <boost/test/unit_test.hpp>

#include <signal.h>
#include <dirent.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "hardening/process.hpp"

using namespace alhazen_test;

namespace {

long file_size(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 ? static_cast<long>(st.st_size) : -1;
}

// Returns the path of a temporary of `out` (.BASE.XXXXXX.tmp in its
// directory), or "" when there is none.
std::string find_temporary(const std::string& out) {
    const auto slash = out.rfind('/');
    const std::string dir = out.substr(0, slash), prefix = "." + out.substr(slash + 1) + ".";
    std::string found;
    if (DIR* d = ::opendir(dir.c_str())) {
        while (dirent* e = ::readdir(d)) {
            const std::string n = e->d_name;
            if (n.size() > prefix.size() + 4 && n.compare(0, prefix.size(), prefix) == 0 &&
                n.compare(n.size() - 4, 4, ".tmp") == 0)
                found = dir + "/" + n;
        }
        ::closedir(d);
    }
    return found;
}

// A generate run long enough to be interrupted while writing.
std::vector<std::string> long_generate(const std::string& out) {
    return {ALHAZEN_CLI_PATH, "generate", "--count", "100000000", "--families", "generic", "--threads", "1",
            "--no-progress", "--output", out};
}

// Starts a long generate into `out`, waits until it has written part of
// its temporary, sends `sig`, and returns how it ended.
ProcessResult interrupt_generate(const TempDir& dir, const std::string& out, int sig, bool& started) {
    ProcessResult r;
    pid_t pid = spawn(long_generate(out), "", dir.file("gen.stdout"), dir.file("gen.stderr"));
    BOOST_REQUIRE(pid > 0);
    const auto t0 = std::chrono::steady_clock::now();
    started = false;
    while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(static_cast<long>(30 * timeout_scale()))) {
        const std::string tmp = find_temporary(out);
        if (!tmp.empty() && file_size(tmp) > 0) {
            started = true;
            break;
        }
        int status;
        if (::waitpid(pid, &status, WNOHANG) == pid) break;  // ended early (reported below)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // mid-write
    ::kill(pid, sig);
    wait_with_deadline(pid, 30, r);
    r.err = slurp_file(dir.file("gen.stderr"));
    return r;
}

// Runs argv with stdout into a pipe, reads one line, closes the read end,
// and waits for the process.
ProcessResult closed_pipe(const std::vector<std::string>& argv, const std::string& in, const TempDir& dir,
                          bool ignore_sigpipe, std::string& first_line) {
    int fds[2];
    BOOST_REQUIRE(::pipe(fds) == 0);
    const std::string err = dir.file("pipe.stderr");
    pid_t pid = ::fork();
    BOOST_REQUIRE(pid >= 0);
    if (pid == 0) {
        ::close(fds[0]);
        ::dup2(fds[1], 1);
        ::close(fds[1]);
        int i = ::open(in.c_str(), O_RDONLY), e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (i < 0 || e < 0) ::_exit(127);
        ::dup2(i, 0);
        ::dup2(e, 2);
        ::signal(SIGPIPE, ignore_sigpipe ? SIG_IGN : SIG_DFL);
        std::vector<char*> args;
        for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        ::execv(args[0], args.data());
        ::_exit(127);
    }
    ::close(fds[1]);
    first_line.clear();
    char c;
    while (::read(fds[0], &c, 1) == 1 && c != '\n') first_line.push_back(c);
    ::close(fds[0]);  // the reader goes away, like `head -1`
    ProcessResult r;
    wait_with_deadline(pid, 60, r);
    r.err = slurp_file(err);
    return r;
}

}  // namespace

BOOST_AUTO_TEST_CASE(completed_generate_renames_and_leaves_no_tmp) {
    TempDir dir("interrupt");
    const std::string out = dir.file("data.jsonl");
    ProcessResult r = run_process({ALHAZEN_CLI_PATH, "generate", "--count", "3", "--families", "generic",
                                   "--no-progress", "--output", out},
                                  "", dir, 120);
    BOOST_TEST(r.exited);
    BOOST_TEST(r.code == 0, describe(r) << " " << r.err);
    BOOST_TEST(file_size(out) > 0);
    BOOST_TEST(find_temporary(out).empty(), "temporary left: " << find_temporary(out));
    BOOST_TEST(file_exists(out + ".manifest.json"));
}

BOOST_AUTO_TEST_CASE(interrupted_generate_leaves_no_truncated_file) {
    for (int sig : {SIGINT, SIGTERM, SIGKILL}) {
        BOOST_TEST_CONTEXT("signal " << sig << " (" << ::strsignal(sig) << ")") {
            TempDir dir("interrupt");
            const std::string out = dir.file("data.jsonl");
            bool started = false;
            ProcessResult r = interrupt_generate(dir, out, sig, started);
            BOOST_TEST(started, "generate did not start writing a temporary of " << out << ": " << describe(r) << " " << r.err);
            BOOST_TEST(!r.timed_out, "generate did not stop after the signal");
            // Either ended by the signal, or it handled it and exited non-zero.
            BOOST_TEST((r.signaled ? r.signal == sig : (r.exited && r.code != 0)), describe(r));
            BOOST_TEST(!file_exists(out), "a file exists under the final name after " << describe(r));
            BOOST_TEST(!file_exists(out + ".manifest.json"));
            if (sig != SIGKILL)
                BOOST_TEST(find_temporary(out).empty(), "the temporary was left behind: " << find_temporary(out));
            BOOST_TEST_MESSAGE("signal " << sig << ": " << describe(r) << "; temporary "
                                         << (find_temporary(out).empty() ? "removed" : "left behind"));
        }
    }
}

BOOST_AUTO_TEST_CASE(interrupted_generate_keeps_the_previous_file) {
    TempDir dir("interrupt");
    const std::string out = dir.file("data.jsonl");
    const std::string previous = "previous complete dataset\n";
    write_file(out, previous);
    bool started = false;
    ProcessResult r = interrupt_generate(dir, out, SIGKILL, started);
    BOOST_TEST(started);
    BOOST_TEST(r.signaled);
    BOOST_TEST(slurp_file(out) == previous, "the previous F was replaced or truncated");
}

BOOST_AUTO_TEST_CASE(output_to_a_closed_pipe_ends_cleanly) {
    TempDir dir("pipe");
    const std::string in = dir.file("in.txt");
    std::string text;
    for (int i = 0; i < 40000; ++i) text += (i % 2 ? "2 0 0 0 2 0\n" : "0.4 2.2 0 2 1 0\n");
    write_file(in, text);
    const std::vector<std::vector<std::string>> commands = {
        {ALHAZEN_CLI_PATH, "solve"},
        {ALHAZEN_CLI_PATH, "solve", "--format", "csv"},
        {ALHAZEN_CLI_PATH, "classify"},
        {ALHAZEN_CLI_PATH, "generate", "--count", "100000000", "--families", "generic", "--no-progress"},
    };
    for (const auto& argv : commands) {
        for (bool ignore : {false, true}) {
            BOOST_TEST_CONTEXT(argv[1] << (argv.size() > 2 ? " " + argv[2] : "") << ", SIGPIPE "
                                       << (ignore ? "ignored" : "default")) {
                std::string first;
                ProcessResult r = closed_pipe(argv, in, dir, ignore, first);
                BOOST_TEST(!first.empty(), "no output before the pipe closed");
                BOOST_TEST(!r.timed_out, "the tool kept running after its reader left");
                if (ignore) {
                    BOOST_TEST((r.exited && r.code == 1), "with SIGPIPE ignored: " << describe(r));
                    BOOST_TEST(r.err.find("write error") != std::string::npos, "stderr: " << r.err);
                } else {
                    BOOST_TEST(((r.signaled && r.signal == SIGPIPE) || (r.exited && r.code == 1)), describe(r));
                }
                BOOST_TEST(!(r.signaled && (r.signal == SIGSEGV || r.signal == SIGABRT || r.signal == SIGBUS)));
            }
        }
    }
}
