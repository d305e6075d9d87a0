// alhazen core — throwing GMP allocation functions and the per-record
// budget (see resources.hpp for the contract, the caveats and the degenerate
// cases).
#include "core/resources.hpp"

#include <gmp.h>
#include <mpfr.h>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <mutex>
#include <new>
#include <string>

namespace alhazen::core {

namespace {

struct Account {
    int depth = 0;                  // nesting of RecordBudget scopes
    std::int64_t live = 0;          // bytes live, counted since the outer scope began
    std::int64_t peak = 0;
    std::uint64_t total = 0;
    std::size_t memory_limit = 0;   // 0: record_memory_limit
    std::uint64_t work_limit = 0;   // 0: record_work_limit
    ResourceUsage last;
};

thread_local Account acct;

// ALHAZEN_RECORD_MEMORY_MIB, read once at installation (0: not set).
std::size_t env_memory_limit = 0;

std::string mib(std::uint64_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

// Counts n more bytes (n > 0) for the running budget, or throws.
void charge(std::size_t n) {
    Account& a = acct;
    if (a.depth == 0) return;
    const std::uint64_t mem = a.memory_limit ? a.memory_limit : env_memory_limit ? env_memory_limit : record_memory_limit;
    const std::uint64_t work = a.work_limit ? a.work_limit : record_work_limit;
    if (static_cast<std::uint64_t>(std::max<std::int64_t>(a.live, 0)) + n > mem)
        throw ResourceLimitError("resource limit: the record needs more than " + mib(mem) +
                                 " of exact-arithmetic memory (docs/numeric.md, \"Resource limits\")");
    if (a.total + n > work)
        throw ResourceLimitError("resource limit: the record needs more than " + mib(work) +
                                 " of exact-arithmetic work (bytes allocated; docs/numeric.md, \"Resource limits\")");
    a.total += n;
}

void note_live(std::int64_t delta) {
    Account& a = acct;
    if (a.depth == 0) return;
    a.live += delta;
    if (a.live > a.peak) a.peak = a.live;
}

void* gmp_alloc(std::size_t n) {
    charge(n);
    void* p = std::malloc(n);
    if (!p) throw std::bad_alloc();
    note_live(static_cast<std::int64_t>(n));
    return p;
}

void* gmp_realloc(void* old, std::size_t old_size, std::size_t n) {
    if (n > old_size) charge(n - old_size);
    void* p = std::realloc(old, n);
    if (!p && n != 0) throw std::bad_alloc();  // `old` is still valid and still owned by the caller
    note_live(static_cast<std::int64_t>(n) - static_cast<std::int64_t>(old_size));
    return p;
}

void gmp_free(void* p, std::size_t n) {
    std::free(p);
    note_live(-static_cast<std::int64_t>(n));
}

std::once_flag installed;

}  // namespace

}  // namespace alhazen::core

// GMP's default functions (exported by libgmp; weak: null if a GMP build
// does not export them, then the check below is skipped).
extern "C" {
__attribute__((weak)) void* __gmp_default_allocate(std::size_t);
__attribute__((weak)) void* __gmp_default_reallocate(void*, std::size_t, std::size_t);
__attribute__((weak)) void __gmp_default_free(void*, std::size_t);
}

namespace alhazen::core {

namespace {

// True when the current GMP functions are GMP's defaults (or that cannot be
// told): an application's own functions are never replaced.
bool defaults_installed() {
    void* (*a)(std::size_t) = nullptr;
    void* (*r)(void*, std::size_t, std::size_t) = nullptr;
    void (*f)(void*, std::size_t) = nullptr;
    mp_get_memory_functions(&a, &r, &f);
    if (!__gmp_default_allocate || !__gmp_default_reallocate || !__gmp_default_free) return true;
    return a == __gmp_default_allocate && r == __gmp_default_reallocate && f == __gmp_default_free;
}

void do_install() {
    if (const char* e = std::getenv("ALHAZEN_RECORD_MEMORY_MIB")) {
        char* end = nullptr;
        const unsigned long v = std::strtoul(e, &end, 10);
        if (end != e && *end == '\0' && v >= 1 && v <= (record_memory_limit >> 20)) env_memory_limit = std::size_t{v} << 20;
    }
    // MPFR keeps a pool of mpz_t allocated with the functions current at the
    // time; free it first (mpfr_mp_memory_cleanup, as MPFR's manual asks).
    if (!defaults_installed()) return;  // the application's own functions stay (no budget then)
    mpfr_mp_memory_cleanup();
    mp_set_memory_functions(gmp_alloc, gmp_realloc, gmp_free);
}

// Installs at start-up, before main (and before any GMP use of the library).
const bool installed_at_startup = (install_allocators(), true);

}  // namespace

void install_allocators() noexcept { std::call_once(installed, do_install); }

ResourceUsage last_record_usage() noexcept {
    const Account& a = acct;
    if (a.depth > 0)
        return ResourceUsage{static_cast<std::size_t>(std::max<std::int64_t>(a.peak, 0)), a.total};
    return a.last;
}

RecordBudget::RecordBudget()
    : outer_(acct.depth == 0),
      emin_(mpfr_get_emin()),
      emax_(mpfr_get_emax()),
      uncaught_(std::uncaught_exceptions()) {
    (void)installed_at_startup;
    install_allocators();
    if (outer_) {
        acct.live = 0;
        acct.peak = 0;
        acct.total = 0;
    }
    ++acct.depth;
}

RecordBudget::~RecordBudget() {
    --acct.depth;
    if (outer_) acct.last = ResourceUsage{static_cast<std::size_t>(std::max<std::int64_t>(acct.peak, 0)), acct.total};
    if (std::uncaught_exceptions() > uncaught_) {
        // An exception may have left an MPFR function half-way: restore the
        // exponent range it extends on entry, clear the flags, and drop the
        // per-thread caches and pools it may have left inconsistent.
        mpfr_set_emin(emin_);
        mpfr_set_emax(emax_);
        mpfr_clear_flags();
        if (outer_) {
            mpfr_free_cache2(MPFR_FREE_LOCAL_CACHE);
            mpfr_free_pool();
        }
    }
}

BudgetLimitsForTest::BudgetLimitsForTest(std::size_t memory, std::uint64_t work)
    : old_memory_(acct.memory_limit), old_work_(acct.work_limit) {
    acct.memory_limit = memory;
    acct.work_limit = work;
}

BudgetLimitsForTest::~BudgetLimitsForTest() {
    acct.memory_limit = old_memory_;
    acct.work_limit = old_work_;
}

long self_rss_kb() {
    std::ifstream f("/proc/self/status");
    std::string key;
    long v = 0;
    while (f >> key) {
        if (key == "VmRSS:") {
            f >> v;
            return v;
        }
        f.ignore(1 << 20, '\n');
    }
    return 0;
}

}  // namespace alhazen::core
