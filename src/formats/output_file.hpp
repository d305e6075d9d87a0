// OutputFile: the one way the tool writes a named output (docs/hardening.md,
// "Outputs").  What happens depends on what the name denotes when open() is
// called:
//   - "-": standard output (flushed, never closed, never fsynced);
//   - absent, or an existing regular file: written ATOMICALLY.  The bytes go
//     to a new temporary ".NAME.XXXXXX.tmp" in the target's directory
//     (mkstemps, O_EXCL: unique per writer), and commit() flushes, fsyncs,
//     renames it over NAME and fsyncs the directory.  Readers see the old
//     file or the complete new one, never a part.  Two concurrent writers
//     each have their own temporary: the last complete rename wins, and the
//     published file is always exactly one writer's complete output.  A new
//     file gets mode 0666 & ~umask, a replaced file keeps its mode;
//   - an existing character or block device, FIFO or socket: written
//     THROUGH, like the shell's `>` (opened O_WRONLY without O_CREAT or
//     O_TRUNC; a FIFO's open waits for a reader).  The node is never
//     replaced or removed;
//   - a symbolic link: the rules above applied to what it finally points to
//     (a regular file is replaced atomically in its own directory, found by
//     realpath; anything else is opened through the link, so /dev/stdout ->
//     /proc/self/fd/1 -> a pipe works); the link itself is never replaced.
//     A dangling link is refused (error naming the path);
//   - a directory (or a name whose directory does not exist): an error
//     naming the path.
// Every open/write/flush/fsync/close/rename error is reported: write()
// returns false from the first failure on, commit() returns false with a
// message naming the path and strerror.  The temporary is removed by abort(),
// by the destructor of an uncommitted file and by a failed commit().  While
// a temporary exists, SIGINT, SIGTERM and SIGHUP (when their disposition is
// the default) remove it before the process dies of the signal
// (async-signal-safe: unlink only).  Between the type check in open() and
// the rename a concurrent process with write access to the directory could
// swap the name; only such a process can, and then its node is what gets
// replaced (documented limitation).
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>

namespace alhazen::formats {

class OutputFile {
public:
    /// How the target is written (decided by open()).
    enum class Kind { closed, standard_output, atomic_replace, write_through };

    OutputFile();
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;
    OutputFile(OutputFile&& other) noexcept;
    OutputFile& operator=(OutputFile&& other) noexcept;
    /// Removes the temporary of an uncommitted file (like abort()).
    ~OutputFile();

    /// Returns true when `path` ("-" = standard output) is open for writing
    /// by the rules above; otherwise false with `error` naming the path and
    /// the reason.  An already open file is aborted first.
    bool open(const std::string& path, std::string& error);

    /// Returns true when all of `bytes` were handed to the stream; false
    /// once any write failed (the error is reported by commit()).
    bool write(std::string_view bytes);

    /// Returns true when every byte reached the target (flush, fsync and
    /// rename for a regular file, flush and close otherwise), guaranteed to
    /// report any earlier write error; otherwise false with `error` naming
    /// the path and strerror, and the temporary removed.
    bool commit(std::string& error);

    /// Drops the temporary (the target is left as it was); idempotent.
    void abort() noexcept;

    /// Returns the path given to open() (empty when never opened).
    const std::string& path() const noexcept { return path_; }

    /// Returns the temporary's path (empty unless kind() is atomic_replace).
    const std::string& temporary() const noexcept { return tmp_; }

    /// Returns how the target is written.
    Kind kind() const noexcept { return kind_; }

    /// Returns the underlying buffered stream (for writers that take a
    /// FILE*), guaranteed valid until commit()/abort(); its errors are
    /// detected by commit() (ferror).  Null when not open.
    std::FILE* stream() noexcept { return stream_; }

    /// Returns how many background fdatasync calls have completed (the
    /// early durability of a large atomic file; output_file.cpp).
    std::uint64_t background_syncs() const noexcept;

private:
    struct Syncer;
    void close_stream() noexcept;
    void record_error(int err) noexcept;
    void stop_syncer() noexcept;
    void announce_to_syncer() noexcept;

    std::string path_;     // as given
    std::string target_;   // resolved target (symlinks followed)
    std::string tmp_;      // temporary (atomic_replace)
    std::FILE* stream_ = nullptr;
    std::unique_ptr<char[]> buffer_;
    Kind kind_ = Kind::closed;
    int errno_ = 0;        // first write error
    int slot_ = -1;        // signal-cleanup slot of tmp_
    std::uint64_t written_ = 0;         // bytes handed to the stream
    std::uint64_t writeback_from_ = 0;  // where the next early write-back starts (output_file.cpp)
    std::unique_ptr<Syncer> syncer_;    // the background fdatasync thread (output_file.cpp)
    std::uint64_t background_syncs_ = 0;  // its count, kept when it stopped
    bool syncer_failed_ = false;          // it could not be started
};

/// An exclusive flock(2) on the directory holding a path's target (symlinks
/// resolved; nothing for "-"), held for the object's lifetime.  Writers that
/// publish several files together (generate: the data file, then its
/// manifest) commit them under this lock, so two concurrent runs with the
/// same output publish their pairs one after the other and the surviving
/// data file and manifest always come from the same run.  It creates no
/// file; a directory that cannot be locked leaves locked() false (the
/// files are still each written atomically).
class PublishLock {
public:
    explicit PublishLock(const std::string& path);
    ~PublishLock();
    PublishLock(const PublishLock&) = delete;
    PublishLock& operator=(const PublishLock&) = delete;
    /// Returns true when the lock is held.
    bool locked() const noexcept { return fd_ >= 0; }

private:
    int fd_ = -1;
};

/// Returns true when `text` was written to `path` by OutputFile's rules
/// (atomically for a regular file); otherwise false with `error` naming the
/// path and the reason.
bool write_output_file(const std::string& path, std::string_view text, std::string& error);

}  // namespace alhazen::formats
