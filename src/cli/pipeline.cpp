// The record pipeline (pipeline.hpp for the contract; docs/threads.md, "The
// record pipeline").
//
// Ordering argument: chunks get consecutive sequence numbers when read;
// slot s % R holds chunk s; a chunk is written only when all chunks before
// it were written (write_seq increases by one) and it is processed; its
// bytes depend only on its own input (its first line number and the header
// line are fixed when it is read).  So the output is the concatenation of
// the chunks' outputs in input order whatever thread processed which chunk.
// Bounded memory: read_seq - write_seq <= R, so at most R chunks exist.
// Progress: the reading thread processes a chunk itself whenever it cannot
// read (ring full, end of input, or a read would block with output
// pending), so the pipeline finishes with any number of workers, one
// included.
#include "cli/pipeline.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <mutex>

#include "cli/app.hpp"
#include "core/parallel.hpp"

namespace alhazen::cli {

ByteSource::~ByteSource() {
    if (own_fd_ && fd_ >= 0) ::close(fd_);
}

bool ByteSource::open_file(const std::string& path, std::string& error) {
    if (path.empty()) {
        fd_ = 0;
        return true;
    }
    int fd;
    do fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    while (fd < 0 && errno == EINTR);
    if (fd < 0) {
        error = "cannot open '" + path + "': " + std::strerror(errno);
        return false;
    }
    fd_ = fd;
    own_fd_ = true;
    return true;
}

void ByteSource::open_text(const char* text) {
    text_ = text;
    text_left_ = std::strlen(text);
}

void ByteSource::open_single(const Query& q) {
    single_ = true;
    single_query_ = q;
}

std::size_t ByteSource::read(std::string& buf, std::size_t max) {
    if (text_) {
        const std::size_t n = text_left_ < max ? text_left_ : max;
        buf.append(text_, n);
        text_ += n;
        text_left_ -= n;
        return n;
    }
    if (fd_ < 0 || !error_.empty()) return 0;
    const std::size_t old = buf.size();
    buf.resize(old + max);
    ssize_t got;
    do got = ::read(fd_, &buf[old], max);
    while (got < 0 && errno == EINTR);
    if (got < 0) {
        error_ = std::strerror(errno);
        got = 0;
    }
    buf.resize(old + static_cast<std::size_t>(got));
    return static_cast<std::size_t>(got);
}

bool ByteSource::ready() const {
    if (fd_ < 0) return true;
    pollfd p{fd_, POLLIN, 0};
    int r;
    do r = ::poll(&p, 1, 0);
    while (r < 0 && errno == EINTR);
    return r != 0;  // readable, end of input, an error (read reports it), or not pollable
}

namespace {

// The number of '\n' in [p, p + n), on the reading thread (the pipeline's
// serial stage), so without a call per line: SSE2 compares sixteen bytes at
// a time and subtracts the 0xFF of each match from byte counters (at most
// 255 steps before they are summed by psadbw), elsewhere a byte loop.
std::uint64_t count_newlines(const char* p, std::size_t n) noexcept {
    std::uint64_t total = 0;
    std::size_t i = 0;
#if defined(__SSE2__) && defined(__x86_64__)
    const __m128i nl = _mm_set1_epi8('\n'), zero = _mm_setzero_si128();
    while (i + 16 <= n) {
        __m128i acc = zero;
        for (int k = 0; k < 255 && i + 16 <= n; ++k, i += 16)
            acc = _mm_sub_epi8(acc, _mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i)), nl));
        const __m128i sums = _mm_sad_epu8(acc, zero);
        total += static_cast<std::uint64_t>(_mm_cvtsi128_si64(sums)) +
                 static_cast<std::uint64_t>(_mm_extract_epi16(sums, 4));
    }
#endif
    for (; i < n; ++i) total += p[i] == '\n';
    return total;
}

bool bom_prefix(const std::string& s) {
    static const char bom[3] = {'\xEF', '\xBB', '\xBF'};
    for (std::size_t i = 0; i < s.size() && i < 3; ++i)
        if (s[i] != bom[i]) return false;
    return true;
}

// The reading thread's state: what is carried between chunks.
class Reader {
public:
    Reader(ByteSource& src, NumberMode mode) : src_(src), mode_(mode) {}

    // Fills `c` with the next chunk; false at the end of the input.
    bool fill(Chunk& c) {
        c.has_record = false;
        c.out.clear();
        c.any_error = false;
        c.header_line = 0;
        if (src_.single()) {
            if (single_done_) return false;
            single_done_ = true;
            c.has_record = true;
            c.record.line = 0;
            c.record.ok = true;
            c.record.error.clear();
            c.record.query = src_.single_query();
            return true;
        }
        c.in.clear();
        c.in.swap(carry_);
        for (;;) {
            if (!bom_checked_) {
                if (c.in.size() >= 3 || eof_ || !bom_prefix(c.in)) {
                    bom_checked_ = true;
                    if (c.in.size() >= 3 && bom_prefix(c.in)) c.in.erase(0, 3);
                }
            }
            if (bom_checked_) {
                const std::size_t nl = c.in.rfind('\n');
                if (nl != std::string::npos) {
                    carry_.assign(c.in, nl + 1, std::string::npos);
                    c.in.resize(nl + 1);
                    return finish_lines(c, false);
                }
                if (eof_) {
                    if (c.in.empty()) return false;
                    return finish_lines(c, true);  // a last line without '\n'
                }
                if (c.in.size() >= long_line_bytes) {
                    if (long_line(c)) return true;
                    c.in.clear();
                    c.in.swap(carry_);
                    continue;
                }
            }
            if (src_.read(c.in, chunk_bytes) == 0) eof_ = true;
        }
    }

    std::uint64_t lines() const noexcept { return next_line_ - 1; }

private:
    bool finish_lines(Chunk& c, bool unterminated) {
        c.first_line = next_line_;
        const std::uint64_t n = (unterminated ? 1 : 0) + count_newlines(c.in.data(), c.in.size());
        if (!header_decided_) decide_header(c);
        c.header_line = header_line_;
        next_line_ += n;
        return true;
    }

    // Looks at the lines of `c` until the first that is neither blank nor a
    // comment: a header there is the one header skipped.
    void decide_header(const Chunk& c) {
        const char* p = c.in.data();
        const char* const end = p + c.in.size();
        std::uint64_t line = c.first_line;
        while (p < end && !header_decided_) {
            const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(end - p));
            const char* e = nl ? static_cast<const char*>(nl) : end;
            bool header = false;
            const bool got = formats::parse_record_line(std::string_view(p, static_cast<std::size_t>(e - p)), line,
                                                        mode_, true, scratch_, header);
            if (header) header_line_ = line;
            if (got || header) header_decided_ = true;
            ++line;
            p = nl ? e + 1 : end;
        }
    }

    // A line of long_line_bytes or more without '\n' yet (c.in holds its
    // start): read to its end in bounded memory; true when it is a record
    // (then c holds it), false when it was skipped (carry_ holds what
    // follows it).
    bool long_line(Chunk& c) {
        formats::LongLine ll;
        bool ended = ll.feed(c.in.data(), c.in.size());
        while (!ended) {
            piece_.clear();
            if (src_.read(piece_, chunk_bytes) == 0) {
                eof_ = true;
                break;
            }
            ended = ll.feed(piece_.data(), piece_.size());
            if (ended) carry_.assign(piece_, ll.consumed(), std::string::npos);
        }
        bool header = false;
        const std::uint64_t line = next_line_++;
        const bool got = ll.finish(line, mode_, !header_decided_, c.record, header);
        if (got || header) header_decided_ = true;
        c.in.clear();
        c.first_line = line;
        c.has_record = got;
        return got;
    }

    ByteSource& src_;
    NumberMode mode_;
    std::string carry_, piece_;
    bool eof_ = false, bom_checked_ = false, single_done_ = false;
    bool header_decided_ = false;
    std::uint64_t header_line_ = 0, next_line_ = 1;
    formats::Record scratch_;
};

struct Slot {
    Chunk c;
    bool done = false;
};

struct Shared {
    std::mutex m;
    std::condition_variable work_cv, done_cv;
    std::vector<Slot> ring;
    std::uint64_t read_seq = 0, proc_seq = 0, write_seq = 0;
    bool finished = false;  // no chunk will be added
    bool stop = false;      // a write error: drop the rest
    ChunkBody* body = nullptr;
};

void helper(Shared& sh, unsigned w) {
    std::unique_lock<std::mutex> lock(sh.m);
    for (;;) {
        if (sh.stop) return;
        if (sh.proc_seq < sh.read_seq) {
            Slot& s = sh.ring[sh.proc_seq++ % sh.ring.size()];
            lock.unlock();
            try {
                sh.body->process(s.c, w);
            } catch (...) {
                lock.lock();
                sh.stop = sh.finished = true;
                sh.done_cv.notify_all();
                sh.work_cv.notify_all();
                throw;
            }
            lock.lock();
            s.done = true;
            sh.done_cv.notify_one();
            continue;
        }
        if (sh.finished) return;
        sh.work_cv.wait(lock);
    }
}

}  // namespace

bool run_pipeline(ByteSource& src, NumberMode mode, unsigned threads, ChunkBody& body, Output& out,
                  const std::string& head, bool& any_error, std::string& read_error) {
    if (threads < 1) threads = 1;
    Shared sh;
    sh.body = &body;
    sh.ring.resize(ring_slots(threads));
    const std::size_t R = sh.ring.size();
    Reader reader(src, mode);
    bool write_ok = head.empty() || out.write(head);
    if (!write_ok) return false;
    bool eof = false;
    auto main_role = [&] {
        std::unique_lock<std::mutex> lock(sh.m);
        for (;;) {
            while (sh.write_seq < sh.read_seq && sh.ring[sh.write_seq % R].done) {
                Chunk& c = sh.ring[sh.write_seq % R].c;
                lock.unlock();
                const bool ok = c.out.empty() || out.write(c.out);
                if (c.any_error) any_error = true;
                lock.lock();
                if (!ok) {
                    write_ok = false;
                    sh.stop = sh.finished = true;
                    sh.work_cv.notify_all();
                    return;
                }
                ++sh.write_seq;
            }
            if (sh.stop) return;  // a worker's body threw
            if (eof && sh.write_seq == sh.read_seq) {
                sh.finished = true;
                sh.work_cv.notify_all();
                return;
            }
            bool can_read = !eof && sh.read_seq - sh.write_seq < R;
            if (can_read && sh.read_seq > sh.write_seq && !src.ready()) can_read = false;  // answer first
            if (can_read) {
                Slot& s = sh.ring[sh.read_seq % R];
                lock.unlock();
                const bool got = reader.fill(s.c);
                lock.lock();
                if (!got) {
                    eof = true;
                    continue;
                }
                s.done = false;
                ++sh.read_seq;
                sh.work_cv.notify_one();
                continue;
            }
            if (sh.proc_seq < sh.read_seq) {
                Slot& s = sh.ring[sh.proc_seq++ % R];
                lock.unlock();
                try {
                    body.process(s.c, 0);
                } catch (...) {
                    lock.lock();
                    sh.stop = sh.finished = true;
                    sh.work_cv.notify_all();
                    throw;
                }
                lock.lock();
                s.done = true;
                continue;
            }
            sh.done_cv.wait(lock);
        }
    };
    parallel::run_team(threads, [&](unsigned w) {
        if (w == 0)
            main_role();
        else
            helper(sh, w);
    });
    if (!src.error().empty()) read_error = "read error after line " + std::to_string(reader.lines()) + ": " + src.error();
    return write_ok;
}

}  // namespace alhazen::cli
