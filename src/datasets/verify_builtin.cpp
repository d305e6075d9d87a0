// The implementations `verify --implementation` runs in process
// (docs/datasets.md, "verify"): the library's fast path, the seed's method
// in double (src/paths/seed_method.cpp: Ferrari's quartic solver and the
// seed's rule x > 0, y > 0; it answers "reflects" with its N, or "none"), and
// the exact and certified paths
// (which must reproduce the dataset exactly: a self-check).
// Answers are computed on the program's worker pool (core/parallel.hpp), each
// worker writing only its own slots, so the answers do not depend on the
// thread count.  Degenerate cases: no records gives no answers; a record
// whose implementation throws gets an "unparsable" answer naming the reason
// ("implementation failed: memory exhausted", ...), the others are unaffected.
// Answers carry no text (the Verifier makes it for the cases it keeps): a
// shortest-decimal text per record cost more than the fast path itself.
#include "alhazen/alhazen.hpp"
#include "core/parallel.hpp"
#include "datasets/verify_io.hpp"
#include "paths/paths_internal.hpp"

namespace alhazen::datasets {

namespace {

Answer from_status(Status s, const std::array<double, 3>& n) {
    Answer a;
    a.kind = s == Status::reflects ? Answer::Kind::reflects
           : s == Status::shadowed ? Answer::Kind::shadowed
                                   : Answer::Kind::invalid;
    a.n = n;
    return a;
}

Answer answer_of(Builtin impl, const DoubleQuery& q) {
    switch (impl) {
        case Builtin::fast: {
            FastResult f = solve_fast(q);
            return from_status(f.classification.status, f.n);
        }
        case Builtin::exact:
        case Builtin::certified: {
            SolveOptions opt;
            opt.want_enclosure = false;
            Result r = solve(to_query(q), impl == Builtin::exact ? Path::exact : Path::certified, opt);
            return from_status(r.classification.status, r.n);
        }
        case Builtin::seed: {
            // The seed's method has no classification: a selected root is "reflects",
            // none is "none" (no reflection, reason unsaid).
            paths::SeedResult sr = paths::solve_seed(q);
            Answer a;
            a.kind = sr.found ? Answer::Kind::reflects : Answer::Kind::none;
            a.n = sr.n;
            return a;
        }
    }
    return Answer{};
}

}  // namespace

Answer builtin_answer(Builtin impl, const DoubleQuery& q) {
    try {
        return answer_of(impl, q);
    } catch (...) {
        Answer a;
        a.kind = Answer::Kind::unparsable;
        a.text = "implementation failed: " + parallel::failure_reason();
        return a;
    }
}

void builtin_answers(Builtin impl, const std::vector<DatasetRecord>& records, std::vector<Answer>& answers,
                     unsigned threads) {
    answers.assign(records.size(), Answer{});
    parallel::parallel_for(records.size(), parallel::resolve_threads(threads, records.size()),
                           [&](std::size_t i, unsigned) { answers[i] = builtin_answer(impl, records[i].query); });
}

}  // namespace alhazen::datasets
