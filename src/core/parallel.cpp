// The worker pool's thread starts (parallel.hpp; docs/threads.md): the only
// translation unit of src/ that constructs a std::thread.
//
// A thread that cannot start — std::thread throws std::system_error when
// pthread_create fails (EAGAIN under RLIMIT_NPROC or RLIMIT_AS, no memory
// for the stack) and std::bad_alloc when its state cannot be allocated —
// ends the starting loop.  Started threads wait at a gate until the loop is
// over; after a failed start the process is at a resource limit (under
// RLIMIT_AS the stacks have just used up the address space), so the gate
// lets the younger half of the started threads go without work, and they
// are joined (their stacks returned) before any work begins: the work keeps
// room for its own memory.  The others, and the caller as worker 0, do all
// the work.  The test hook makes a start fail by throwing the same
// std::system_error at the same place, so a test exercises the production
// fallback.  Degenerate cases: workers <= 1 starts nothing; when even the
// vector of thread handles cannot be allocated, no thread is started.
#include "core/parallel.hpp"

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <new>
#include <system_error>
#include <thread>
#include <vector>

namespace alhazen::parallel {

namespace {

std::atomic<unsigned> start_limit{~0u};

// Where started threads wait until the starting loop is over; workers with
// an id >= keep return without running.
class Gate {
public:
    // Returns true when worker w should run, once the gate is open.
    bool wait(unsigned w) {
        std::unique_lock<std::mutex> lock(m_);
        cv_.wait(lock, [this] { return open_; });
        return w < keep_;
    }
    void open(unsigned keep) {
        {
            std::lock_guard<std::mutex> lock(m_);
            keep_ = keep;
            open_ = true;
        }
        cv_.notify_all();
    }

private:
    std::mutex m_;
    std::condition_variable cv_;
    bool open_ = false;
    unsigned keep_ = 0;
};

// Starts one thread running fn(ctx, w) behind `gate` into `pool`, or returns
// false when it cannot start (a real failure, or the test hook's limit of
// `started` threads).
bool start_one(std::vector<std::thread>& pool, unsigned started, Gate& gate, void (*fn)(void*, unsigned), void* ctx,
               unsigned w) noexcept {
    try {
        if (started >= start_limit.load(std::memory_order_relaxed))
            throw std::system_error(std::make_error_code(std::errc::resource_unavailable_try_again),
                                    "thread start refused by the test hook");
        pool.emplace_back([&gate, fn, ctx, w] {
            if (gate.wait(w)) fn(ctx, w);
        });
        return true;
    } catch (const std::system_error&) {
        return false;
    } catch (const std::bad_alloc&) {
        return false;
    }
}

// Starts up to `extra` threads running fn(ctx, 1..extra), lets them run once
// the starting is over (only the older half after a failed start) and runs
// fn(ctx, 0) in the caller, after storing in *running (when given) the
// number of workers that run fn; returns that number.
unsigned run_gated(unsigned extra, void (*fn)(void*, unsigned), void* ctx, unsigned* running = nullptr) noexcept {
    Gate gate;
    std::vector<std::thread> pool;
    try {
        pool.reserve(extra);
    } catch (const std::bad_alloc&) {
        extra = 0;
    }
    bool failed = false;
    for (unsigned k = 0; k < extra && !failed; ++k) failed = !start_one(pool, k, gate, fn, ctx, k + 1);
    const unsigned started = static_cast<unsigned>(pool.size());
    const unsigned keep = failed ? started - started / 2 : started;  // threads that will run
    gate.open(keep + 1);  // worker ids 1..keep run
    for (unsigned k = keep; k < started; ++k) pool[k].join();  // the released ones first
    if (running) *running = keep + 1;
    fn(ctx, 0);
    for (unsigned k = 0; k < keep; ++k) pool[k].join();
    return keep + 1;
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
    if (workers <= 1) {
        fn(ctx, 0);
        return 1;
    }
    return run_gated(workers - 1, fn, ctx);
}

void run_beside(void (*fn)(void*), void (*fg)(void*), void* ctx) noexcept {
    struct Task {
        void (*fn)(void*);
        void (*fg)(void*);
        void* ctx;
        unsigned running;
    } task{fn, fg, ctx, 0};
    // Worker 1 (the new thread) runs fn; worker 0 (the caller) runs fg, and
    // fn first when the thread does not run.
    auto both = [](void* p, unsigned w) {
        Task& t = *static_cast<Task*>(p);
        if (w == 1) {
            t.fn(t.ctx);
            return;
        }
        if (t.running < 2) t.fn(t.ctx);
        t.fg(t.ctx);
    };
    run_gated(1, both, &task, &task.running);
}

}  // namespace detail

}  // namespace alhazen::parallel
