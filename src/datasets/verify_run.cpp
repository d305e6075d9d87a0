// Running a user's program for `verify --run` (verify_run.hpp): posix_spawn
// of /bin/sh -c CMD with POSIX_SPAWN_SETPGROUP (its own process group),
// default signal dispositions and an empty mask; non-blocking pipes served
// by a poll loop in read().
// Degenerate cases: EINTR (retried), EAGAIN (poll), EPIPE on stdin (the
// program stopped reading: the input ends), a program that exits while
// input is pending, a group already gone when it is killed (ESRCH ignored),
// waitpid interrupted by a signal (retried), a deadline that passes while
// waiting for the exit (kill, then a blocking reap).
#include "datasets/verify_run.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <thread>
#include <vector>

extern char** environ;

namespace alhazen::datasets {

namespace {

constexpr int slice_ms = 100;  // the longest wait without looking at the deadline and the flag

// Moves a pipe end off the standard descriptors 0..2 (when verify itself
// started with one of them closed), keeping O_CLOEXEC.
bool lift(int& fd) {
    if (fd > 2) return true;
    int moved = ::fcntl(fd, F_DUPFD_CLOEXEC, 3);
    ::close(fd);
    fd = moved;
    return fd >= 0;
}

bool set_nonblocking(int fd) {
    int fl = ::fcntl(fd, F_GETFL);
    return fl >= 0 && ::fcntl(fd, F_SETFL, fl | O_NONBLOCK) == 0;
}

}  // namespace

void ProgramRun::kill_group_async_safe(pid_t pgid) noexcept {
    if (pgid > 0) ::kill(-pgid, SIGKILL);
}

ProgramRun::~ProgramRun() {
    if (pid_ > 0 && !reaped_) {
        kill_group();
        finish();
    }
    close_fd(in_fd_);
    close_fd(out_fd_);
    if (pipe_saved_) ::sigaction(SIGPIPE, &old_pipe_, nullptr);
    if (chld_saved_) ::sigaction(SIGCHLD, &old_chld_, nullptr);
}

void ProgramRun::close_fd(int& fd) noexcept {
    if (fd >= 0) ::close(fd);
    fd = -1;
}

void ProgramRun::kill_group() noexcept { kill_group_async_safe(pgid_); }

bool ProgramRun::past_deadline() const {
    if (timeout_ <= 0) return false;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count() >= timeout_;
}

bool ProgramRun::start(const std::string& command, Input input, double timeout_seconds,
                       const volatile std::sig_atomic_t* stop, std::string& error) {
    input_ = std::move(input);
    timeout_ = timeout_seconds;
    stop_ = stop;
    struct sigaction ign {};
    ign.sa_handler = SIG_IGN;
    sigemptyset(&ign.sa_mask);
    if (!pipe_saved_ && ::sigaction(SIGPIPE, &ign, &old_pipe_) == 0) pipe_saved_ = true;
    // SIGCHLD ignored (inherited from whatever started verify) would make the
    // kernel reap the program itself and its exit status unreadable: default
    // disposition while the run exists.
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    if (!chld_saved_ && ::sigaction(SIGCHLD, &dfl, &old_chld_) == 0) chld_saved_ = true;

    int in_pipe[2], out_pipe[2];
    if (::pipe2(in_pipe, O_CLOEXEC) != 0) return error = std::string("cannot create a pipe: ") + std::strerror(errno), false;
    if (::pipe2(out_pipe, O_CLOEXEC) != 0) {
        error = std::string("cannot create a pipe: ") + std::strerror(errno);
        ::close(in_pipe[0]);
        ::close(in_pipe[1]);
        return false;
    }
    if (!lift(in_pipe[0]) || !lift(in_pipe[1]) || !lift(out_pipe[0]) || !lift(out_pipe[1])) {
        error = std::string("cannot place the pipes: ") + std::strerror(errno);
        for (int fd : {in_pipe[0], in_pipe[1], out_pipe[0], out_pipe[1]})
            if (fd >= 0) ::close(fd);
        return false;
    }
    posix_spawn_file_actions_t fa;
    posix_spawnattr_t attr;
    posix_spawn_file_actions_init(&fa);
    posix_spawnattr_init(&attr);
    posix_spawn_file_actions_adddup2(&fa, in_pipe[0], 0);
    posix_spawn_file_actions_adddup2(&fa, out_pipe[1], 1);
    sigset_t none, all_default;
    sigemptyset(&none);
    sigemptyset(&all_default);
    for (int s : {SIGPIPE, SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGCHLD, SIGALRM, SIGUSR1, SIGUSR2}) sigaddset(&all_default, s);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setsigdefault(&attr, &all_default);
    posix_spawnattr_setpgroup(&attr, 0);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    std::vector<char> cmd(command.begin(), command.end());
    cmd.push_back('\0');
    char sh[] = "/bin/sh", dash_c[] = "-c";
    char* argv[] = {sh, dash_c, cmd.data(), nullptr};
    pid_t pid = 0;
    int rc = ::posix_spawn(&pid, "/bin/sh", &fa, &attr, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&attr);
    ::close(in_pipe[0]);
    ::close(out_pipe[1]);
    if (rc != 0) {
        ::close(in_pipe[1]);
        ::close(out_pipe[0]);
        error = std::string("cannot start /bin/sh: ") + std::strerror(rc);
        return false;
    }
    t0_ = std::chrono::steady_clock::now();
    pid_ = pid;
    pgid_ = pid;
    in_fd_ = in_pipe[1];
    out_fd_ = out_pipe[0];
    set_nonblocking(in_fd_);
    set_nonblocking(out_fd_);
    return true;
}

bool ProgramRun::feed() {
    while (in_fd_ >= 0) {
        if (pending_pos_ == pending_.size()) {
            pending_.clear();
            pending_pos_ = 0;
            if (input_done_ || !input_ || !input_(pending_)) {
                input_done_ = true;
                close_fd(in_fd_);  // the program sees the end of its input
                return false;
            }
            continue;
        }
        const std::size_t want = std::min<std::size_t>(pending_.size() - pending_pos_, 1 << 16);
        ssize_t w = ::write(in_fd_, pending_.data() + pending_pos_, want);
        if (w > 0) {
            lines_written_ += static_cast<std::uint64_t>(
                std::count(pending_.begin() + static_cast<std::ptrdiff_t>(pending_pos_),
                           pending_.begin() + static_cast<std::ptrdiff_t>(pending_pos_) + w, '\n'));
            pending_pos_ += static_cast<std::size_t>(w);
            continue;
        }
        if (w < 0 && errno == EINTR) continue;
        if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return true;
        // EPIPE (the program closed its stdin) or another error: the input ends here.
        stdin_closed_early_ = true;
        input_done_ = true;
        close_fd(in_fd_);
        return false;
    }
    return false;
}

long ProgramRun::read(char* buf, std::size_t n) {
    while (out_fd_ >= 0) {
        if (stop_ && *stop_) {
            interrupted_ = true;
            kill_group();
            return 0;
        }
        if (past_deadline()) {
            timed_out_ = true;
            kill_group();
            return 0;
        }
        ssize_t r = ::read(out_fd_, buf, n);
        if (r > 0) return static_cast<long>(r);
        if (r == 0) {
            close_fd(out_fd_);
            return 0;
        }
        if (errno == EINTR) continue;
        if (errno != EAGAIN && errno != EWOULDBLOCK) {
            close_fd(out_fd_);
            return -1;  // a read error, not the end of the output (the run fails)
        }
        const bool writing = in_fd_ >= 0 && feed();
        pollfd p[2];
        nfds_t np = 0;
        p[np++] = pollfd{out_fd_, POLLIN, 0};
        if (writing && in_fd_ >= 0) p[np++] = pollfd{in_fd_, POLLOUT, 0};
        int wait = slice_ms;
        if (timeout_ > 0) {
            double left = timeout_ - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
            const double left_ms = std::max(0.0, left * 1000 + 1);  // in double: no overflow
            wait = left_ms < wait ? static_cast<int>(left_ms) : wait;
        }
        const int events = ::poll(p, np, wait);  // EINTR: loop (the flag is looked at first)
        if (events == 0 && !leader_done_) {
            // The shell has exited but something it left in its group keeps
            // stdout open: the program is over; end the leftovers.
            int status = 0;
            if (::waitpid(pid_, &status, WNOHANG) == pid_) {
                leader_done_ = true;
                leader_status_ = status;
                kill_group();
            }
        }
    }
    return 0;
}

ProgramRun::Outcome ProgramRun::finish() {
    if (pid_ <= 0 || reaped_) return outcome_;
    close_fd(in_fd_);
    close_fd(out_fd_);
    int status = leader_status_;
    bool have_status = leader_done_;
    for (; !leader_done_;) {
        pid_t w = ::waitpid(pid_, &status, WNOHANG);
        if (w == pid_) {
            have_status = true;
            break;
        }
        if (w < 0 && errno != EINTR) break;  // the status is lost: reported as unknown (fails)
        if (stop_ && *stop_) interrupted_ = true;
        if (!interrupted_ && !timed_out_ && past_deadline()) timed_out_ = true;
        if (interrupted_ || timed_out_) {
            kill_group();
            pid_t k;
            while ((k = ::waitpid(pid_, &status, 0)) < 0 && errno == EINTR) {
            }
            have_status = k == pid_;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    reaped_ = true;
    outcome_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    kill_group();  // whatever the program left running in its group
    if (interrupted_) {
        outcome_.end = Outcome::End::interrupted;
    } else if (timed_out_) {
        outcome_.end = Outcome::End::timed_out;
    } else if (!have_status) {
        outcome_.end = Outcome::End::unknown;
    } else if (WIFEXITED(status)) {
        outcome_.end = Outcome::End::exited;
        outcome_.code = WEXITSTATUS(status);
    } else if (WIFSIGNALED(status)) {
        outcome_.end = Outcome::End::signaled;
        outcome_.signal = WTERMSIG(status);
    }
    pgid_ = 0;
    return outcome_;
}

std::string describe(const ProgramRun::Outcome& o, double timeout_seconds) {
    using End = ProgramRun::Outcome::End;
    switch (o.end) {
        case End::not_started: return "did not start";
        case End::unknown: return "ended, but its exit status could not be read (waitpid failed)";
        case End::interrupted: return "was killed (verify was interrupted)";
        case End::timed_out: {
            char buf[64];
            std::snprintf(buf, sizeof buf, "%g", timeout_seconds);
            return std::string("exceeded --timeout ") + buf + " s and was killed (its whole process group)";
        }
        case End::signaled: {
            const char* name = ::strsignal(o.signal);
            return "was killed by signal " + std::to_string(o.signal) + " (" + (name ? name : "?") + ")";
        }
        case End::exited: {
            std::string s = "exited with status " + std::to_string(o.code);
            if (o.code == 127) s += " (the shell's 'command not found')";
            if (o.code == 126) s += " (the shell's 'not executable')";
            if (o.code > 128 && o.code < 128 + 65) {
                const char* name = ::strsignal(o.code - 128);
                s += " (as a shell reports a child killed by signal " + std::to_string(o.code - 128) + ", " +
                     (name ? name : "?") + ")";
            }
            return s;
        }
    }
    return "?";
}

}  // namespace alhazen::datasets
