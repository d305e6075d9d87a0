// The worker pool's thread starts (parallel.hpp; docs/threads.md): the only
// translation unit of src/ that constructs a std::thread.
//
// A thread that cannot start — std::thread throws std::system_error when
// pthread_create fails (EAGAIN under RLIMIT_NPROC or RLIMIT_AS, no memory
// for the stack) and std::bad_alloc when its state cannot be allocated —
// ends the starting loop: the workers that did start, and the caller as
// worker 0, do all the work.  The test hook makes a start fail by throwing
// the same std::system_error at the same place, so a test exercises the
// production fallback.  Degenerate cases: workers <= 1 starts nothing;
// when even the vector of thread handles cannot be allocated, no thread is
// started.
#include "core/parallel.hpp"

#include <atomic>
#include <new>
#include <system_error>
#include <thread>
#include <vector>

namespace alhazen::parallel {

namespace {

std::atomic<unsigned> start_limit{~0u};

// Starts one thread running fn(ctx, w) into `pool`, or returns false when it
// cannot start (a real failure, or the test hook's limit of `started`).
bool start_one(std::vector<std::thread>& pool, unsigned started, void (*fn)(void*, unsigned), void* ctx,
               unsigned w) noexcept {
    try {
        if (started >= start_limit.load(std::memory_order_relaxed))
            throw std::system_error(std::make_error_code(std::errc::resource_unavailable_try_again),
                                    "thread start refused by the test hook");
        pool.emplace_back(fn, ctx, w);
        return true;
    } catch (const std::system_error&) {
        return false;
    } catch (const std::bad_alloc&) {
        return false;
    }
}

}  // namespace

unsigned hardware_threads() noexcept {
    unsigned h = std::thread::hardware_concurrency();
    return h == 0 ? 1u : h;
}

unsigned resolve_threads(unsigned requested, std::size_t work_items) noexcept {
    unsigned t = requested == 0 ? hardware_threads() : requested;
    if (t > max_threads) t = max_threads;
    if (work_items < static_cast<std::size_t>(t)) t = static_cast<unsigned>(work_items);
    return t == 0 ? 1u : t;
}

std::string failure_reason() {
    try {
        throw;
    } catch (const std::bad_alloc&) {
        return "memory exhausted";
    } catch (const std::exception& e) {
        return e.what();
    } catch (...) {
        return "internal error";
    }
}

namespace detail {

void set_thread_start_limit(unsigned extra_threads) noexcept {
    start_limit.store(extra_threads, std::memory_order_relaxed);
}

unsigned thread_start_limit() noexcept { return start_limit.load(std::memory_order_relaxed); }

unsigned run_workers(unsigned workers, void (*fn)(void*, unsigned), void* ctx) noexcept {
    std::vector<std::thread> pool;
    if (workers > 1) {
        try {
            pool.reserve(workers - 1);
        } catch (const std::bad_alloc&) {
            workers = 1;
        }
    }
    for (unsigned w = 1; w < workers; ++w)
        if (!start_one(pool, w - 1, fn, ctx, w)) break;
    fn(ctx, 0);
    for (auto& t : pool) t.join();
    return static_cast<unsigned>(pool.size()) + 1;
}

void run_beside(void (*fn)(void*), void (*fg)(void*), void* ctx) noexcept {
    struct Task {
        void (*fn)(void*);
        void* ctx;
    } task{fn, ctx};
    auto trampoline = [](void* p, unsigned) {
        Task& t = *static_cast<Task*>(p);
        t.fn(t.ctx);
    };
    std::vector<std::thread> pool;
    bool started = false;
    try {
        pool.reserve(1);
        started = start_one(pool, 0, trampoline, &task, 1);
    } catch (const std::bad_alloc&) {
        started = false;
    }
    if (!started) fn(ctx);
    fg(ctx);
    for (auto& t : pool) t.join();
}

}  // namespace detail

}  // namespace alhazen::parallel
