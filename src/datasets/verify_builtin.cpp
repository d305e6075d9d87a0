// The implementations `verify --implementation` runs in process
// (docs/datasets.md, "verify"): the library's fast path, the seed's method
// in double (src/paths/seed_method.cpp: Ferrari's quartic solver and the
// seed's rule x > 0, y > 0; it answers "reflects" with its N, or "none"), and
// the exact and certified paths
// (which must reproduce the dataset exactly: a self-check); on an ellipsoid record
// (schema 2) the ellipsoid solver's fast, exact and certified paths, and no answer from the
// seed's method, which solves spheres only.
// Answers are computed on the program's worker pool (core/parallel.hpp), each
// worker writing only its own slots, so the answers do not depend on the
// thread count.  Degenerate cases: no records gives no answers; a record
// whose implementation throws gets an "unparsable" answer naming the reason
// ("implementation failed: memory exhausted", ...), the others are unaffected.
// Answers carry no text (the Verifier makes it for the cases it keeps): a
// shortest-decimal text per record cost more than the fast path itself.
#include "alhazen/alhazen.hpp"
#include "alhazen/ellipsoid.hpp"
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

// The fast, exact or certified path of a solver: `fast` and `solve` are the sphere's or the
// ellipsoid's (solve_fast / solve, solve_ellipsoid_fast / solve_ellipsoid) for the query q.
template <class Q, class Fast, class Solve>
Answer library_answer(Builtin impl, const Q& q, Fast&& fast, Solve&& solve_on) {
    if (impl == Builtin::fast) {
        FastResult f = fast(q);
        return from_status(f.classification.status, f.n);
    }
    SolveOptions opt;
    opt.want_enclosure = false;
    Result r = solve_on(q, impl == Builtin::exact ? Path::exact : Path::certified, opt);
    return from_status(r.classification.status, r.n);
}

// An ellipsoid record (schema 2): the ellipsoid solver's paths; the seed's method solves
// spheres only, so it has no answer there (unparsable, naming the reason).
Answer ellipsoid_answer_of(Builtin impl, const DatasetRecord& rec) {
    if (impl == Builtin::seed) {
        Answer a;
        a.kind = Answer::Kind::unparsable;
        a.text = "implementation failed: the seed's method solves spheres only (an ellipsoid record)";
        return a;
    }
    return library_answer(
        impl, to_ellipsoid_query(rec.query, rec.axes), [](const EllipsoidQuery& q) { return solve_ellipsoid_fast(q); },
        [](const EllipsoidQuery& q, Path p, const SolveOptions& o) { return solve_ellipsoid(q, p, o); });
}

Answer answer_of(Builtin impl, const DoubleQuery& q) {
    switch (impl) {
        case Builtin::fast:
        case Builtin::exact:
        case Builtin::certified:
            return library_answer(
                impl, q, [](const DoubleQuery& d) { return solve_fast(d); },
                [](const DoubleQuery& d, Path p, const SolveOptions& o) { return solve(to_query(d), p, o); });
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

Answer builtin_answer(Builtin impl, const DatasetRecord& rec) {
    try {
        return rec.ellipsoid ? ellipsoid_answer_of(impl, rec) : answer_of(impl, rec.query);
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
                           [&](std::size_t i, unsigned) { answers[i] = builtin_answer(impl, records[i]); });
}

}  // namespace alhazen::datasets
