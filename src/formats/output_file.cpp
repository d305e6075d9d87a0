// OutputFile (output_file.hpp; docs/hardening.md, "Outputs"): atomic
// replacement of regular files, write-through for devices, FIFOs and
// sockets, symlinks resolved, directories refused, every error reported.
// Degenerate cases: an empty path is an error; "-" is standard output, and so
// is a name of one of our own descriptors (/dev/stdout, /dev/fd/N,
// /proc/self/fd/N, or a link to one: written through a duplicate); a
// dangling symlink is refused; a temporary name that does not fit the
// signal-cleanup table (more than max_slots at once, or a path longer than
// PATH_MAX) is still removed by abort()/the destructor, only not by a signal.
// Early write-back (Linux): a regular file is fsynced before it is renamed
// (commit), so a large output would wait at the end for all its pages to
// reach the disk (0.22 s for a 200 MB solve output here, a third of the
// run).  Every writeback_bytes handed over, write() asks the kernel to start
// writing back what is already in the page cache (sync_file_range with
// SYNC_FILE_RANGE_WRITE: asynchronous, no data or durability change; the
// final fsync still decides), so the disk works while the program computes.
// Background durability (Linux and elsewhere): starting write-back is not
// enough.  On this machine (a virtual disk) the final fsync of a 200 MB
// output still took 0.12-0.15 s with every range already written back
// (sync_file_range with WAIT_AFTER on all but the last 8 MiB: 0.13 s),
// while a 100-byte fsync takes 5-30 ms: the cost is the device's cache
// flush, which scales with the bytes written since the previous flush.  So
// once a file passes sync_bytes a helper thread (Syncer) calls fdatasync
// whenever sync_bytes more were handed over since its previous call began
// (one at a time; it only waits on the disk, its CPU is a few syscalls),
// and the final fsync in commit() has only the tail to flush (measured in
// a 450 MB/s writer of 200 MB: 0.12-0.14 s -> 0.01-0.03 s including the
// join).  Durability is unchanged: commit() still fsyncs the whole file
// after the helper stopped, and an error of a background fdatasync (which
// Linux reports once per open file, so the final fsync might not see it
// again) is kept and reported by commit() as a write error.  The helper
// blocks the asynchronous signals (the program's threads see them as
// before) and is joined before the descriptor is closed (commit, abort,
// destructor); if it cannot be started the file is written without it.
// Large pieces (direct_bytes or more, e.g. a pipeline chunk's output) are
// written to the descriptor after flushing the stream, not copied through
// its buffer (a memcpy of every output byte saved: ~385 instructions per
// certified JSONL record, callgrind).
#include "formats/output_file.hpp"

#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <thread>

namespace alhazen::formats {

namespace {

// ---- signal-safe cleanup of temporaries -----------------------------------
// A fixed table (no allocation in the handler): state 0 free, 1 being filled
// or emptied, 2 armed (the handler unlinks its path).
constexpr int max_slots = 64;
struct Slot {
    std::atomic<int> state{0};
    char path[PATH_MAX];
};
Slot slots[max_slots];

extern "C" void cleanup_on_signal(int sig) {
    for (auto& s : slots)
        if (s.state.load(std::memory_order_acquire) == 2) ::unlink(s.path);
    // SA_RESETHAND restored the default disposition: re-raise so the process
    // ends by the signal, as it would have without the handler.
    ::raise(sig);
}

void install_handlers() {
    static std::once_flag once;
    std::call_once(once, [] {
        for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
            struct sigaction old {};
            if (::sigaction(sig, nullptr, &old) != 0) continue;
            if ((old.sa_flags & SA_SIGINFO) || old.sa_handler != SIG_DFL) continue;  // keep the program's choice
            struct sigaction sa {};
            sa.sa_handler = cleanup_on_signal;
            sigemptyset(&sa.sa_mask);
            sa.sa_flags = SA_RESETHAND;
            ::sigaction(sig, &sa, nullptr);
        }
    });
}

int arm_slot(const std::string& path) noexcept {
    if (path.size() >= PATH_MAX) return -1;
    for (int i = 0; i < max_slots; ++i) {
        int expected = 0;
        if (slots[i].state.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
            std::memcpy(slots[i].path, path.c_str(), path.size() + 1);
            slots[i].state.store(2, std::memory_order_release);
            return i;
        }
    }
    return -1;
}

void disarm_slot(int& i) noexcept {
    if (i < 0) return;
    slots[i].state.store(1, std::memory_order_release);
    slots[i].path[0] = '\0';
    slots[i].state.store(0, std::memory_order_release);
    i = -1;
}

// ---- helpers ----------------------------------------------------------------
std::string quoted(const std::string& p) { return "'" + p + "'"; }

std::string describe(const std::string& what, const std::string& path, int err) {
    return what + " " + quoted(path) + ": " + std::strerror(err);
}

std::string dir_of(const std::string& p) {
    auto slash = p.rfind('/');
    if (slash == std::string::npos) return ".";
    if (slash == 0) return "/";
    return p.substr(0, slash);
}

std::string base_of(const std::string& p) {
    auto slash = p.rfind('/');
    return slash == std::string::npos ? p : p.substr(slash + 1);
}

mode_t current_umask() {
    // umask cannot be read without setting it; restored at once.
    mode_t m = ::umask(022);
    ::umask(m);
    return m;
}

constexpr std::size_t buffer_size = 1 << 20;
// A write() of at least this many bytes bypasses the stream's buffer.
constexpr std::size_t direct_bytes = 64 << 10;
// Bytes between two early write-back requests (file comment).
constexpr std::uint64_t writeback_bytes = std::uint64_t{8} << 20;

// Bytes handed over before the background syncer starts, and between two of
// its fdatasync calls (file comment).
constexpr std::uint64_t sync_bytes = std::uint64_t{8} << 20;

}  // namespace

// The background fdatasync helper of a large atomic file (file comment).
// State under `m`: `handed` (bytes handed to the descriptor, announced by
// write()), `started` (the value of `handed` when the last fdatasync
// began), `stop`.  It syncs when handed - started >= sync_bytes; the first
// error ends it and stays in `error`.
struct OutputFile::Syncer {
    explicit Syncer(int f) : fd(f) {}
    int fd;
    std::mutex m;
    std::condition_variable cv;
    std::uint64_t handed = 0, started = 0;
    bool stop = false;
    std::atomic<int> error{0};
    std::atomic<std::uint64_t> syncs{0};
    std::thread thread;

    void run() {
        std::unique_lock<std::mutex> lock(m);
        for (;;) {
            cv.wait(lock, [&] { return stop || handed - started >= sync_bytes; });
            if (stop) return;
            started = handed;
            lock.unlock();
            const int rc = ::fdatasync(fd);
            const int e = errno;
            lock.lock();
            if (rc != 0) {
                error.store(e ? e : EIO);
                return;
            }
            syncs.fetch_add(1, std::memory_order_relaxed);
        }
    }
};

namespace {

// Returns a stream on `fd` (just opened or duplicated; -1 when that failed,
// errno set), or nullptr with `error` naming `path` (fd is then closed).
std::FILE* write_through_stream(int fd, const std::string& path, std::string& error) {
    if (fd < 0) {
        error = describe("cannot open", path, errno);
        return nullptr;
    }
    std::FILE* f = ::fdopen(fd, "wb");
    if (!f) {
        error = describe("cannot open", path, errno);
        ::close(fd);
    }
    return f;
}

// Returns N when `path`, or a link on the way from it, names this process's
// own descriptor N (/dev/stdout, /dev/stderr, /dev/fd/N, /proc/self/fd/N,
// /proc/PID/fd/N); else -1.  Writing to such a name must continue the open
// file description (its offset, its O_APPEND), as "-" does: resolving it to a
// regular file and renaming over it would replace the file that standard
// output was redirected to.
int descriptor_named(std::string path) {
    const std::string self = "/proc/" + std::to_string(::getpid()) + "/fd/";
    for (int hop = 0; hop < 40; ++hop) {
        if (path == "/dev/stdout") return 1;
        if (path == "/dev/stderr") return 2;
        if (path == "/dev/stdin") return 0;
        for (const std::string& prefix : {std::string("/dev/fd/"), std::string("/proc/self/fd/"), self}) {
            if (path.size() > prefix.size() && path.compare(0, prefix.size(), prefix) == 0) {
                const std::string digits = path.substr(prefix.size());
                if (digits.size() <= 9 && digits.find_first_not_of("0123456789") == std::string::npos)
                    return std::atoi(digits.c_str());
            }
        }
        char buf[PATH_MAX];
        const ssize_t n = ::readlink(path.c_str(), buf, sizeof buf - 1);
        if (n <= 0) return -1;  // not a link (or unreadable): no descriptor name on the way
        std::string next(buf, static_cast<std::size_t>(n));
        if (next.empty()) return -1;
        if (next[0] != '/') next = dir_of(path) + "/" + next;
        path = next;
    }
    return -1;
}

}  // namespace

OutputFile::OutputFile(OutputFile&& o) noexcept
    : path_(std::move(o.path_)), target_(std::move(o.target_)), tmp_(std::move(o.tmp_)), stream_(o.stream_),
      buffer_(std::move(o.buffer_)), kind_(o.kind_), errno_(o.errno_), slot_(o.slot_), written_(o.written_),
      writeback_from_(o.writeback_from_), syncer_(std::move(o.syncer_)), background_syncs_(o.background_syncs_),
      syncer_failed_(o.syncer_failed_) {
    o.stream_ = nullptr;
    o.kind_ = Kind::closed;
    o.slot_ = -1;
    o.tmp_.clear();
}

OutputFile& OutputFile::operator=(OutputFile&& o) noexcept {
    if (this != &o) {
        abort();
        path_ = std::move(o.path_);
        target_ = std::move(o.target_);
        tmp_ = std::move(o.tmp_);
        stream_ = o.stream_;
        buffer_ = std::move(o.buffer_);
        kind_ = o.kind_;
        errno_ = o.errno_;
        slot_ = o.slot_;
        written_ = o.written_;
        writeback_from_ = o.writeback_from_;
        syncer_ = std::move(o.syncer_);
        background_syncs_ = o.background_syncs_;
        syncer_failed_ = o.syncer_failed_;
        o.stream_ = nullptr;
        o.kind_ = Kind::closed;
        o.slot_ = -1;
        o.tmp_.clear();
    }
    return *this;
}

OutputFile::OutputFile() = default;

OutputFile::~OutputFile() { abort(); }

void OutputFile::record_error(int err) noexcept {
    if (errno_ == 0) errno_ = err ? err : EIO;
}

void OutputFile::stop_syncer() noexcept {
    if (!syncer_) return;
    {
        std::lock_guard<std::mutex> lock(syncer_->m);
        syncer_->stop = true;
    }
    syncer_->cv.notify_one();
    syncer_->thread.join();
    if (const int e = syncer_->error.load()) record_error(e);
    background_syncs_ = syncer_->syncs.load();
    syncer_.reset();
}

std::uint64_t OutputFile::background_syncs() const noexcept {
    return syncer_ ? syncer_->syncs.load() : background_syncs_;
}

void OutputFile::close_stream() noexcept {
    stop_syncer();  // before the descriptor it syncs is closed
    if (stream_ && stream_ != stdout) std::fclose(stream_);
    stream_ = nullptr;
}

void OutputFile::abort() noexcept {
    close_stream();
    if (!tmp_.empty()) {
        ::unlink(tmp_.c_str());
        tmp_.clear();
    }
    disarm_slot(slot_);
    kind_ = Kind::closed;
}

bool OutputFile::open(const std::string& path, std::string& error) {
    abort();
    path_ = path;
    target_.clear();
    errno_ = 0;
    written_ = writeback_from_ = background_syncs_ = 0;
    syncer_failed_ = false;
    if (path.empty()) {
        error = "empty output file name";
        return false;
    }
    if (path == "-") {
        kind_ = Kind::standard_output;
        stream_ = stdout;
        return true;
    }
    if (const int named_fd = descriptor_named(path); named_fd >= 0) {
        // One of our own descriptors: write through a duplicate of it.
        stream_ = write_through_stream(::fcntl(named_fd, F_DUPFD_CLOEXEC, 3), path, error);
        if (!stream_) return false;
        target_ = path;
        kind_ = Kind::write_through;
        return true;
    }
    std::string target = path;
    struct stat st {};
    bool exists = ::lstat(path.c_str(), &st) == 0;
    if (!exists && errno != ENOENT) {
        error = describe("cannot open", path, errno);
        return false;
    }
    if (exists && S_ISLNK(st.st_mode)) {
        // What the link finally denotes (stat follows every link, also the
        // kernel's /proc/self/fd/N "magic" links behind /dev/stdout).
        if (::stat(path.c_str(), &st) != 0) {
            int e = errno;
            error = e == ENOENT ? "cannot open " + quoted(path) + ": a symbolic link whose target does not exist"
                                : describe("cannot open", path, e);
            return false;
        }
        if (S_ISREG(st.st_mode)) {
            // A regular file is replaced in ITS directory: the real path is needed.
            char* real = ::realpath(path.c_str(), nullptr);
            if (!real) {
                error = describe("cannot resolve the symbolic link", path, errno);
                return false;
            }
            target = real;
            std::free(real);
        }
        // Otherwise (device, FIFO, pipe, socket, directory) the link itself is
        // opened below: open() follows it, including magic links to a pipe
        // that have no path of their own.
    }
    target_ = target;
    if (exists && S_ISDIR(st.st_mode)) {
        error = "cannot write " + quoted(path) + ": it is a directory";
        return false;
    }
    if (exists && !S_ISREG(st.st_mode)) {
        // Device, FIFO or socket: write through, never create or truncate.
        stream_ = write_through_stream(::open(target.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY), path, error);
        if (!stream_) return false;
        kind_ = Kind::write_through;
    } else {
        // Absent or regular: a unique temporary beside the target.
        std::string tmpl = dir_of(target) + "/." + base_of(target) + ".XXXXXX.tmp";
        std::string buf = tmpl;
        install_handlers();
        // Block the cleanup signals while the name is created and armed so a
        // signal cannot strand it between mkstemps and arm_slot.
        sigset_t block, old;
        sigemptyset(&block);
        sigaddset(&block, SIGINT);
        sigaddset(&block, SIGTERM);
        sigaddset(&block, SIGHUP);
        pthread_sigmask(SIG_BLOCK, &block, &old);
        int fd = ::mkostemps(buf.data(), 4, O_CLOEXEC);
        int e = errno;
        if (fd >= 0) {
            tmp_ = buf;
            slot_ = arm_slot(tmp_);
        }
        pthread_sigmask(SIG_SETMASK, &old, nullptr);
        if (fd < 0) {
            struct stat dst {};
            if (::stat(dir_of(target).c_str(), &dst) != 0 || !S_ISDIR(dst.st_mode))
                error = "cannot write " + quoted(path) + ": its directory " + quoted(dir_of(target)) +
                        " does not exist";
            else
                error = describe("cannot create a temporary file for", path, e);
            return false;
        }
        mode_t mode = exists ? (st.st_mode & 07777) : (0666 & ~current_umask());
        if (::fchmod(fd, mode) != 0) {
            error = describe("cannot set the mode of the temporary file for", path, errno);
            ::close(fd);
            abort();
            return false;
        }
        stream_ = ::fdopen(fd, "wb");
        if (!stream_) {
            error = describe("cannot open", path, errno);
            ::close(fd);
            abort();
            return false;
        }
        kind_ = Kind::atomic_replace;
    }
    buffer_.reset(new char[buffer_size]);
    std::setvbuf(stream_, buffer_.get(), _IOFBF, buffer_size);
    return true;
}

bool OutputFile::write(std::string_view bytes) {
    if (!stream_ || errno_) return false;
    if (bytes.empty()) return true;
    errno = 0;
    if (bytes.size() >= direct_bytes) {
        // A large piece (a pipeline chunk's output) goes to the descriptor
        // directly after what the stream holds, instead of being copied into
        // its buffer first: the same bytes in the same order.
        if (std::fflush(stream_) != 0) {
            record_error(errno);
            return false;
        }
        const int fd = fileno(stream_);
        const char* p = bytes.data();
        std::size_t left = bytes.size();
        while (left) {
            const ssize_t w = ::write(fd, p, left);
            if (w < 0) {
                if (errno == EINTR) continue;
                record_error(errno);
                return false;
            }
            p += w;
            left -= static_cast<std::size_t>(w);
        }
    } else if (std::fwrite(bytes.data(), 1, bytes.size(), stream_) != bytes.size()) {
        record_error(errno);
        return false;
    }
    written_ += bytes.size();
#ifdef __linux__
    if (kind_ == Kind::atomic_replace && written_ - writeback_from_ >= writeback_bytes) {
        // From the last start to the end of the file (nbytes 0); bytes still
        // in the stream's buffer are covered by the next call or the fsync.
        (void)::sync_file_range(fileno(stream_), static_cast<off_t>(writeback_from_), 0, SYNC_FILE_RANGE_WRITE);
        writeback_from_ = (written_ - (written_ < buffer_size ? written_ : buffer_size)) & ~std::uint64_t{4095};
    }
#endif
    if (kind_ == Kind::atomic_replace && written_ >= sync_bytes) announce_to_syncer();
    return true;
}

void OutputFile::announce_to_syncer() noexcept {
    if (!syncer_) {
        if (syncer_failed_) return;
        // The helper is started with the asynchronous signals blocked, so it
        // inherits that mask and they keep going to the program's threads.
        sigset_t block, old;
        sigfillset(&block);
        for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGTRAP, SIGABRT}) sigdelset(&block, sig);
        pthread_sigmask(SIG_BLOCK, &block, &old);
        try {
            auto s = std::make_unique<Syncer>(fileno(stream_));
            Syncer* raw = s.get();
            s->thread = std::thread([raw] { raw->run(); });
            syncer_ = std::move(s);
        } catch (...) {
            syncer_failed_ = true;  // no helper: the final fsync does all the work
        }
        pthread_sigmask(SIG_SETMASK, &old, nullptr);
        if (!syncer_) return;
    }
    bool wake;
    {
        std::lock_guard<std::mutex> lock(syncer_->m);
        syncer_->handed = written_;
        wake = written_ - syncer_->started >= sync_bytes;
    }
    if (wake) syncer_->cv.notify_one();
}

bool OutputFile::commit(std::string& error) {
    const std::string name = kind_ == Kind::standard_output ? std::string("standard output") : quoted(path_);
    if (!stream_) {
        error = "cannot write " + (path_.empty() ? std::string("an output that was never opened") : name) +
                ": not open";
        return false;
    }
    auto fail = [&](int e) {
        error = "write error on " + name + ": " + std::strerror(e ? e : EIO);
        if (kind_ == Kind::standard_output) {
            stream_ = nullptr;
            kind_ = Kind::closed;
        } else {
            abort();
        }
        return false;
    };
    errno = 0;
    if (std::fflush(stream_) != 0) record_error(errno);
    if (std::ferror(stream_)) record_error(errno);
    if (errno_) return fail(errno_);
    if (kind_ == Kind::standard_output) {
        stream_ = nullptr;
        kind_ = Kind::closed;
        return true;
    }
    stop_syncer();  // its error, if any, is now in errno_
    if (errno_) return fail(errno_);
    if (kind_ == Kind::atomic_replace && ::fsync(fileno(stream_)) != 0) return fail(errno);
    std::FILE* f = stream_;
    stream_ = nullptr;
    if (std::fclose(f) != 0) return fail(errno);
    if (kind_ == Kind::atomic_replace) {
        if (::rename(tmp_.c_str(), target_.c_str()) != 0) return fail(errno);
        tmp_.clear();
        disarm_slot(slot_);
        int dfd = ::open(dir_of(target_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (dfd >= 0) {
            // The rename is done; a directory that cannot be fsynced (some
            // file systems return EINVAL) does not undo it.
            int rc = ::fsync(dfd);
            int e = errno;
            ::close(dfd);
            if (rc != 0 && e != EINVAL && e != EROFS) {
                kind_ = Kind::closed;
                error = "cannot sync the directory of " + name + ": " + std::strerror(e);
                return false;
            }
        }
    }
    kind_ = Kind::closed;
    return true;
}

PublishLock::PublishLock(const std::string& path) {
    if (path.empty() || path == "-") return;
    std::string target = path;
    if (char* real = ::realpath(path.c_str(), nullptr)) {
        target = real;
        std::free(real);
    }
    int fd = ::open(dir_of(target).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    int rc;
    do rc = ::flock(fd, LOCK_EX);
    while (rc != 0 && errno == EINTR);
    if (rc != 0) {
        ::close(fd);
        return;
    }
    fd_ = fd;
}

PublishLock::~PublishLock() {
    if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

bool write_output_file(const std::string& path, std::string_view text, std::string& error) {
    OutputFile f;
    if (!f.open(path, error)) return false;
    f.write(text);
    return f.commit(error);
}

}  // namespace alhazen::formats
