// One `alhazen verify` run (docs/datasets.md, "verify"): streams the dataset
// in batches of 4096 records into a Verifier, with the answers from one
// source: a results file or stream (--results), a user's program run on the
// dataset's inputs (--run: pass 1 of the dataset feeds its stdin through
// verify_run.hpp's ProgramRun, pass 2 is verified against its stdout), or a
// built-in implementation (--implementation).  Memory does not grow with the
// dataset (lines are bounded by line_limit).  The CLI (cli/cmd_verify.cpp)
// only parses the options, installs the signal handlers and writes the
// reports.
// Degenerate cases (each an input error naming the file or line): a dataset
// that is a directory, a device or (with --run) a FIFO, one that cannot be
// opened, has no records or has a line that is not a record; a dataset whose
// indices do not ascend with indexed answers; a --run command that cannot be
// started.  Dataset records without a certified answer are skipped and
// counted.  An interrupt (the caller's flag) finishes the program (its
// process group is killed) and ends the run.
#pragma once

#include <sys/types.h>

#include <csignal>
#include <string>

#include "datasets/verify.hpp"
#include "datasets/verify_io.hpp"
#include "datasets/verify_run.hpp"

namespace alhazen::datasets {

/// What one verify run reads.
struct VerifySession {
    std::string dataset;          ///< path or "-"
    std::string results;          ///< --results path or "-"; empty when not given
    std::string run_cmd;          ///< --run command; empty when not given
    bool run_hex = false;         ///< --run-input hex
    double timeout = 600;         ///< --timeout seconds (0 = none)
    Builtin builtin = Builtin::fast;  ///< used when results and run_cmd are empty
    unsigned threads = 0;         ///< for the built-in implementation
    const volatile std::sig_atomic_t* stop = nullptr;  ///< interrupt flag (the signal number), may be null
    volatile pid_t* group = nullptr;  ///< where the running program's process group is published, may be null
};

/// How a verify run ended.
struct SessionEnd {
    enum class Kind { done, input_error, interrupted };
    Kind kind = Kind::done;
    std::string error;  ///< input_error: the message
    int signal = 0;     ///< interrupted: the signal number
};

/// Returns how the run ended: done when every record and answer went into
/// `verifier` (with the match statistics and, for --run, the program's
/// status set), guaranteed to have finished and reaped any program it
/// started; input_error with the message; interrupted with the signal.
SessionEnd run_session(const VerifySession& s, Verifier& verifier);

/// Returns the "program" object of the JSON report for a --run of `cmd`:
/// command, end, exit_code or signal, seconds, timeout_seconds, input lines.
std::string program_json(const std::string& cmd, const ProgramRun& run, const ProgramRun::Outcome& o,
                         std::uint64_t lines_total);

}  // namespace alhazen::datasets
