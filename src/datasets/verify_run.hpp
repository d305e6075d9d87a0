// Running a user's program for `verify --run CMD` (docs/datasets.md,
// "--run"): CMD runs with /bin/sh -c in its own process group; its standard
// input and output are pipes that verify serves from ONE thread with a poll
// loop (no helper thread, no temporary file): while verify waits for output
// it writes pending input, so a program that reads everything before it
// answers, one that answers line by line, one that never reads and one that
// closes its input early all work without deadlock.  Its standard error is
// verify's.
//
// Guarantees:
//   - SIGPIPE is ignored while a ProgramRun exists (a program that closes its
//     input early gives EPIPE, which ends the input: stdin_closed_early());
//   - SIGCHLD has its default disposition while a ProgramRun exists (an
//     inherited SIG_IGN would let the kernel reap the program and lose its
//     exit status); a status that still cannot be read is End::unknown, which
//     fails the verification like any ending other than exit status 0;
//     the program itself starts with the default dispositions and an empty
//     signal mask;
//   - a deadline (timeout seconds after start; 0 = none): when it passes, the
//     whole process group gets SIGKILL and the program is reaped;
//   - an interrupt flag (set by the caller's SIGINT/SIGTERM handler) stops
//     every wait within 100 ms; kill_group_async_safe() may be called from
//     that handler;
//   - when the program (the shell) has ended, whatever it left in its
//     process group is killed (SIGKILL), also while verify still reads its
//     output (a background child holding stdout open does not make verify
//     wait for the deadline); the destructor kills and reaps a program still
//     running;
//   - the pipes never land on descriptors 0..2, even when verify started
//     with one of them closed.
// Degenerate cases: a command that cannot be started (posix_spawn fails:
// start() returns false), a command not found (the shell exits 127), output
// without a final newline, a program that keeps its stdout open after
// exiting through a background child (killed once the shell has exited).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <functional>
#include <string>

namespace alhazen::datasets {

/// One run of a user's program.
class ProgramRun {
public:
    /// Produces the next chunk of the program's input in `chunk` (any size);
    /// returns false at the end of the input.
    using Input = std::function<bool(std::string& chunk)>;

    /// How the program ended.
    struct Outcome {
        enum class End { not_started, exited, signaled, timed_out, interrupted, unknown };
        End end = End::not_started;
        int code = -1;       ///< exit status (exited)
        int signal = 0;      ///< terminating signal (signaled)
        double seconds = 0;  ///< wall time from start to reaping
    };

    ProgramRun() = default;
    ProgramRun(const ProgramRun&) = delete;
    ProgramRun& operator=(const ProgramRun&) = delete;
    /// Kills (SIGKILL to the group) and reaps a program still running; restores SIGPIPE and SIGCHLD.
    ~ProgramRun();

    /// Returns true when `command` runs under /bin/sh -c in a new process
    /// group with `input` to feed its stdin; false with `error` when the
    /// pipes or the process cannot be created.  `stop` (may be null) is the
    /// interrupt flag.
    bool start(const std::string& command, Input input, double timeout_seconds, const volatile std::sig_atomic_t* stop,
               std::string& error);

    /// Returns up to n bytes of the program's stdout (feeding its stdin
    /// meanwhile); 0 at the end of its output, at the deadline (the group is
    /// then killed) or when interrupted.  Never blocks longer than 100 ms
    /// without looking at the deadline and the flag.
    long read(char* buf, std::size_t n);

    /// Returns how the program ended: closes its stdin and stdout, waits for
    /// it until the deadline (then kills the group), reaps it and kills what
    /// is left in its group.  Idempotent.
    Outcome finish();

    /// Returns the process group id (0 before start and after finish).
    pid_t group() const noexcept { return pgid_; }
    /// Returns the number of input lines (newlines) the program accepted.
    std::uint64_t input_lines_written() const noexcept { return lines_written_; }
    /// Returns true when the program closed its stdin before all input was written.
    bool stdin_closed_early() const noexcept { return stdin_closed_early_; }
    /// Returns true when the deadline passed (the group was killed).
    bool timed_out() const noexcept { return timed_out_; }
    double timeout_seconds() const noexcept { return timeout_; }

    /// Sends SIGKILL to process group `pgid` (> 0); async-signal-safe.
    static void kill_group_async_safe(pid_t pgid) noexcept;

private:
    bool feed();                 // writes pending input while the pipe takes it; false when stdin is done
    bool past_deadline() const;
    void kill_group() noexcept;
    void close_fd(int& fd) noexcept;

    Input input_;
    int in_fd_ = -1, out_fd_ = -1;
    pid_t pid_ = 0, pgid_ = 0;
    std::string pending_;
    std::size_t pending_pos_ = 0;
    bool input_done_ = false, stdin_closed_early_ = false, timed_out_ = false, interrupted_ = false, reaped_ = false;
    bool leader_done_ = false;   // the shell was reaped in read()
    int leader_status_ = 0;
    std::uint64_t lines_written_ = 0;
    double timeout_ = 0;
    std::chrono::steady_clock::time_point t0_;
    const volatile std::sig_atomic_t* stop_ = nullptr;
    struct sigaction old_pipe_ {};
    bool pipe_saved_ = false;
    struct sigaction old_chld_ {};
    bool chld_saved_ = false;
    Outcome outcome_;
};

/// Returns the one-line description of an outcome ("exited with status 0",
/// "killed by signal 11 (Segmentation fault)", ...).
std::string describe(const ProgramRun::Outcome& o, double timeout_seconds);

}  // namespace alhazen::datasets
