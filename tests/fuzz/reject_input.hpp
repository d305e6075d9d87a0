// Keeping an execution out of libFuzzer's corpus (docs/hardening.md, "Fuzzing"): what returning
// -1 from LLVMFuzzerTestOneInput does in libFuzzer 15 and later ("the input is not added to the
// corpus, even if it has new coverage"), for clang 14's libFuzzer, which ignores the value.
#pragma once

namespace alhazen_fuzz {

/// Clears the coverage counters of the running execution (the inline 8-bit counters of every
/// instrumented translation unit, section __sancov_cntrs), so that libFuzzer, which reads them
/// after LLVMFuzzerTestOneInput returns, finds no feature and keeps nothing; the input was still
/// executed and checked.  Call it last, just before returning.  Not to be combined with
/// -use_value_profile=1, whose features live elsewhere.  Defined in reject_input.cpp, which
/// is compiled without coverage instrumentation: a translation unit that names the section's
/// bounds and is itself instrumented loses its counters' registration (clang 14).
void reject_input() noexcept;

}  // namespace alhazen_fuzz
