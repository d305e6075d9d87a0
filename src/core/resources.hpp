// alhazen core — the per-record resource budget and GMP/MPFR allocation
// functions that throw instead of aborting (docs/numeric.md, "Resource
// limits").
//
// Allocation functions.  GMP's default allocation functions print a message
// and abort() when malloc fails; MPFR allocates through GMP's functions.  The
// library replaces them (mp_set_memory_functions) once per process, from a
// static initialiser of this translation unit and again, idempotently, from
// install_allocators() at every exact entry point (RecordBudget's
// constructor), so that a failed allocation throws std::bad_alloc, which
// solve_batch turns into that record's Result::error.  The replacement
// functions call malloc/realloc/free, so blocks allocated before they were
// installed (or by a program's own GMP objects) are freed correctly.
// Caveat: an application that uses GMP itself shares these functions (GMP
// has one set per process).  The library installs them only over GMP's
// defaults: if the application installed its own first (e.g. an extension
// module's host library), they are kept and the library has neither the
// budget nor the bad_alloc behaviour; one that installs its own later
// replaces the library's the same way (blocks stay compatible only if its
// functions use malloc).  GMP documents no recovery from an allocation
// failure: the exception unwinds through GMP's C frames (Debian builds them
// with unwind tables; tests/hardening/test_resources.cpp checks it), GMP's
// temporary blocks of the failed operation are not freed (a bounded leak, at
// most the record's memory budget), and every GMP object is left valid (an
// object's pointer is replaced only after a successful reallocation).
//
// Budget.  While a RecordBudget is alive on a thread, every GMP/MPFR
// allocation made by that thread is counted: the bytes live at once and the
// bytes allocated in total (a deterministic measure of work: every result of
// a large operation is allocated).  An allocation that would take the live
// bytes past record_memory_limit or the total past record_work_limit throws
// ResourceLimitError (a std::runtime_error naming the limit) instead: the
// record fails with that message, never with an abort or a wrong answer.
// Both measures depend only on the record and the GMP/MPFR versions, not on
// the thread count or the machine's speed.  Nested budgets (an entry point
// calling another) share the outermost one.  Degenerate cases: allocations
// outside any budget are never limited (only std::bad_alloc on a real
// failure); frees of blocks allocated before the budget started never make
// the live count negative.
// Internal header.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>

namespace alhazen::core {

/// Bytes of GMP/MPFR memory one record may hold at once.  The environment
/// variable ALHAZEN_RECORD_MEMORY_MIB (an integer 1..512, read once when
/// the allocation functions are installed, i.e. at program start) lowers
/// it; other values are ignored.
inline constexpr std::size_t record_memory_limit = std::size_t{512} << 20;
/// Bytes of GMP/MPFR memory one record may allocate in total (work bound).
inline constexpr std::uint64_t record_work_limit = std::uint64_t{8} << 30;

/// Thrown when one record exceeds record_memory_limit or record_work_limit.
class ResourceLimitError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Returns this process's resident size in kB (VmRSS of /proc/self/status), 0 when unknown.
long self_rss_kb();

/// Installs the throwing GMP allocation functions (idempotent, thread-safe).
/// Guaranteed installed before any exact computation of the library.
void install_allocators() noexcept;

/// What the current (or last finished) budget of this thread counted.
struct ResourceUsage {
    std::size_t peak_live_bytes = 0;  ///< most GMP/MPFR bytes live at once
    std::uint64_t total_bytes = 0;    ///< GMP/MPFR bytes allocated in total
};

/// Returns the usage counted by this thread's outermost budget, the one
/// running now or else the last one that finished (zeros before the first).
ResourceUsage last_record_usage() noexcept;

/// RAII scope of one record's budget on this thread (see the file comment).
/// On destruction after an exception it restores MPFR's exponent range and
/// flags (an MPFR function interrupted by the exception may have left them
/// extended) and frees MPFR's per-thread caches.
class RecordBudget {
public:
    RecordBudget();
    ~RecordBudget();
    RecordBudget(const RecordBudget&) = delete;
    RecordBudget& operator=(const RecordBudget&) = delete;

private:
    bool outer_;
    long emin_, emax_;
    int uncaught_;
};

/// Test hook: runs with the given limits instead of the defaults while the
/// returned scope lives on this thread (0 = the default).  For tests only.
class BudgetLimitsForTest {
public:
    BudgetLimitsForTest(std::size_t memory, std::uint64_t work);
    ~BudgetLimitsForTest();

private:
    std::size_t old_memory_;
    std::uint64_t old_work_;
};

}  // namespace alhazen::core
