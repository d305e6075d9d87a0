// Bounded memory of the record pipeline (docs/threads.md, "The record
// pipeline"; src/cli/pipeline.hpp): `alhazen solve` reading a stream through
// a pipe keeps a peak resident set that does not grow with the input.
//
// Method: the tool runs as a child (fork, execv) with standard input and
// output connected to pipes; this process writes N records (1,000 distinct
// generic_mid records in hex floats, cycled) and drains the output in
// threads, and reads the child's peak RSS from wait4's rusage (ru_maxrss).
// The same command on N and 10 N records: the peak for 10 N must be within
// 10% + 1 MiB of the peak for N (the pipeline holds at most 2 T + 2 chunks
// of 128 KiB whatever N; the 1 MiB absorbs page-granular allocator noise).
// The output must have one line per record (everything was answered).
// Linux starts a child's ru_maxrss at the parent's resident size at fork;
// this process stays far smaller than the tool (it is checked: a peak equal
// to our own size would prove nothing).
// Cheap by design: fast path 10^5 vs 10^6 records, certified 10^4 vs 10^5,
// two threads (about 2 s of CPU in Release); under the sanitizer script
// (ALHAZEN_TEST_TIMEOUT_SCALE > 1) the counts are divided by 10.
#define BOOST_TEST_MODULE bounded_memory
#include <boost/test/unit_test.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "core/number_text.hpp"
#include "core/resources.hpp"
#include "datasets/families.hpp"
#include "hardening/process.hpp"

namespace {

struct Peak {
    bool ok = false;
    long rss_kb = 0;
    std::uint64_t lines = 0;
};

std::string record_block() {
    std::string s;
    char t[alhazen::core::max_double_text];
    for (std::uint64_t i = 0; i < 1000; ++i) {
        const alhazen::DoubleQuery q = alhazen::datasets::make_case(alhazen::datasets::Family::generic_mid, 1, i);
        const double v[6] = {q.s[0], q.s[1], q.s[2], q.l[0], q.l[1], q.l[2]};
        for (int k = 0; k < 6; ++k) {
            s.append(t, static_cast<std::size_t>(alhazen::core::write_hex_double(t, v[k]) - t));
            s.push_back(k == 5 ? '\n' : ' ');
        }
    }
    return s;
}

// Runs `alhazen solve - ARGS` on `records` records through pipes.
Peak run_stream(const std::vector<std::string>& args, std::uint64_t records, const std::string& block) {
    int in[2], out[2];
    Peak r;
    if (::pipe(in) != 0 || ::pipe(out) != 0) return r;
    std::vector<std::string> argv_s{ALHAZEN_CLI_PATH, "solve"};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& s : argv_s) argv.push_back(s.data());
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) return r;
    if (pid == 0) {
        ::dup2(in[0], 0);
        ::dup2(out[1], 1);
        ::close(in[0]), ::close(in[1]), ::close(out[0]), ::close(out[1]);
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    ::close(in[0]);
    ::close(out[1]);
    std::thread writer([&] {
        const std::uint64_t blocks = records / 1000;
        for (std::uint64_t b = 0; b < blocks; ++b) {
            std::size_t off = 0;
            while (off < block.size()) {
                const ssize_t w = ::write(in[1], block.data() + off, block.size() - off);
                if (w < 0 && errno == EINTR) continue;
                if (w <= 0) {
                    b = blocks;
                    break;
                }
                off += static_cast<std::size_t>(w);
            }
        }
        ::close(in[1]);
    });
    std::vector<char> buf(1 << 16);
    for (;;) {
        const ssize_t n = ::read(out[0], buf.data(), buf.size());
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        for (ssize_t i = 0; i < n; ++i) r.lines += buf[static_cast<std::size_t>(i)] == '\n';
    }
    ::close(out[0]);
    writer.join();
    int st = 0;
    rusage ru{};
    pid_t w;
    do w = ::wait4(pid, &st, 0, &ru);
    while (w < 0 && errno == EINTR);
    r.ok = w == pid && WIFEXITED(st) && WEXITSTATUS(st) == 0;
    r.rss_kb = ru.ru_maxrss;
    return r;
}

void check_bounded(const std::vector<std::string>& args, std::uint64_t n) {
    const std::string block = record_block();
    ::signal(SIGPIPE, SIG_IGN);  // a child that died must fail the test, not kill it
    const long self = alhazen::core::self_rss_kb();
    const Peak small = run_stream(args, n, block);
    const Peak big = run_stream(args, 10 * n, block);
    BOOST_TEST_REQUIRE(small.ok);
    BOOST_TEST_REQUIRE(big.ok);
    BOOST_TEST(small.lines == n);
    BOOST_TEST(big.lines == 10 * n);
    BOOST_TEST_MESSAGE("peak RSS " << n << " records: " << small.rss_kb << " kB; " << 10 * n
                                   << " records: " << big.rss_kb << " kB (this process: " << self << " kB)");
    BOOST_TEST(small.rss_kb > self);  // the child's own peak was measured, not ours
    BOOST_TEST(static_cast<double>(big.rss_kb) <= 1.10 * static_cast<double>(small.rss_kb) + 1024.0);
}

std::uint64_t scaled(std::uint64_t n) { return alhazen_test::timeout_scale() > 1 ? n / 10 : n; }

}  // namespace

BOOST_AUTO_TEST_CASE(fast_path_peak_rss_independent_of_input_size) {
    check_bounded({"--path", "fast", "--threads", "2"}, scaled(100000));
}

BOOST_AUTO_TEST_CASE(certified_path_peak_rss_independent_of_input_size) {
    check_bounded({"--threads", "2"}, scaled(10000));
}
