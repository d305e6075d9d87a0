// `alhazen solve`: certified reflection points for a stream of records
// (docs/cli.md, "solve").
//
// The input runs through the record pipeline (cli/pipeline.hpp): chunks of
// whole lines parsed, solved (alhazen::solve, as solve_batch does per
// record) and formatted by the workers of the long-lived pool into their
// own buffers, written in input order: memory is bounded for any input
// size, and the output is the same bytes for any thread count.
// Degenerate cases: a malformed record, or one solve_batch could not answer
// (Result::error), becomes an error record naming the line and processing
// continues (exit code 1 at the end); a write error stops at once (exit 1);
// with --path fast a record whose inputs are not all binary64 values is an
// error record (the fast path takes doubles only); the single query of
// --S/--L has line 0; after an input read error a regular --output file is
// not published (exit 2).
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "cli/derived_fields.hpp"
#include "cli/ellipsoid_cli.hpp"
#include "cli/options.hpp"
#include "cli/pipeline.hpp"
#include "core/parallel.hpp"
#include "formats/record_reader.hpp"
#include "formats/json_writer.hpp"
#include "formats/csv_writer.hpp"
#include "paths/paths_internal.hpp"

namespace alhazen::cli {

namespace {

const char* const solve_text =
    "Usage: alhazen solve [FILE] [OPTIONS]\n"
    "       alhazen solve --S x,y,z --L x,y,z [--center x,y,z] [--radius r] [OPTIONS]\n"
    "       alhazen solve --S x,y,z --L-direction x,y,z [--center x,y,z] [--radius r] [OPTIONS]\n"
    "       alhazen solve --example [OPTIONS]\n"
    "\n"
    "Computes the certified point N where light from L reflects off the sphere to S,\n"
    "for every record of FILE (standard input when FILE is absent or '-').\n"
    "\n"
    "Input: one record per line, 'sx sy sz lx ly lz [cx cy cz r]', fields separated by\n"
    "blanks or commas; '#' comment lines, blank lines and a first line that is a CSV\n"
    "header (sx,sy,sz,lx,ly,lz[,cx,cy,cz,r]) are skipped.  Numbers are exact (unless\n"
    "--numbers double): decimals (0.1 is 1/10), C99 hex floats (0x1.8p+1), integers,\n"
    "rationals p/q.  Default sphere: centre (0,0,0), radius 1.\n";

const char* const solve_epilog =
    "Output (format version 1, docs/cli.md): one JSON object per record, in input order:\n"
    "  {\"line\":1,\"status\":\"reflects\",\"flags\":[],\"n\":[3 hex floats],\"n_decimal\":[...],\n"
    "   \"enclosure\":[[lo,hi],[lo,hi],[lo,hi]],\"exact\":false}\n"
    "A malformed record, or one the solver could not answer, gives\n"
    "  {\"line\":N,\"status\":\"error\",\"message\":\"...\"}.\n"
    "\n"
    "Exit status: 0 all records solved; 1 some record was an error, or a write error;\n"
    "2 usage or input error.\n";

// Parses, solves and formats one chunk (cli/pipeline.hpp).
class SolveBody : public ChunkBody {
public:
    SolveBody(const Options& opt, unsigned threads, bool derived, bool derived_enclosure, bool direction)
        : opt_(opt), derived_(derived), derived_enclosure_(derived_enclosure), direction_(direction), scratch_(threads) {}

    void process(Chunk& c, unsigned worker) override {
        Scratch& s = scratch_[worker];
        const bool csv = opt_.format == Format::csv;
        const bool with_enclosure = opt_.path != Path::fast;
        for_each_record(c, opt_.numbers, s.record, [&](formats::Record& r) {
            if (r.ok && opt_.path == Path::fast) {
                if (const char* field = non_double_field(r.query)) {
                    r.ok = false;
                    r.error = "line " + std::to_string(r.line) + ": --path fast takes binary64 inputs only, and field " +
                              field + " of this record is not a binary64 value (--numbers double rounds it)";
                }
            }
            if (r.ok) {
                try {
                    if (direction_) {
                        // A light at infinity (--L-direction, --L-is-direction): the sphere is
                        // the ellipsoid R, R, R, solved exactly by the ellipsoid solver's own
                        // limit (docs/ellipsoid.md §8); every path, the same flags' meanings.
                        s.result = solve_ellipsoid(direction_query(r.query), opt_.path, opt_.solve);
                    } else if (opt_.path == Path::fast) {
                        // What solve(q, Path::fast) returns, without building and
                        // moving a whole Result per record: the record's inputs are
                        // binary64 (checked above), and s.result is only ever given
                        // a classification and n on this path (its other members
                        // keep their defaults).
                        const Query& q = r.query;
                        DoubleQuery d;
                        for (int k = 0; k < 3; ++k) {
                            d.s[k] = q.s[k].as_double();
                            d.l[k] = q.l[k].as_double();
                            d.center[k] = q.center[k].as_double();
                        }
                        d.radius = q.radius.as_double();
                        const FastResult f = solve_fast(d);
                        s.result.classification = f.classification;
                        s.result.n = f.n;
                    } else if (opt_.path == Path::certified) {
                        // solve(q, Path::certified) into the worker's Result, reusing it:
                        // no Result built, moved and destroyed per record.
                        paths::solve_certified_into(r.query, opt_.solve, &s.stats, true, s.result);
                    } else {
                        s.result = solve(r.query, opt_.path, opt_.solve, &s.stats);
                    }
                } catch (...) {
                    // This record's outcome only, as in solve_batch (docs/threads.md,
                    // "Batch outcomes"): an error record naming the line.
                    r.ok = false;
                    r.error = "line " + std::to_string(r.line) + ": " + parallel::failure_reason();
                }
            }
            if (!r.ok) {
                c.any_error = true;
                if (csv)
                    formats::append_error_csv_row(c.out, r.line, r.error, formats::result_csv_columns().size());
                else
                    formats::append_error_json(c.out, r.line, r.error);
                if (csv && derived_) append_derived_csv_cells(c.out, EllipsoidQuery{}, nullptr);
                if (csv && derived_enclosure_) append_derived_enclosure_csv_cells(c.out, std::nullopt);
            } else {
                std::optional<DerivedEnclosures> de;
                if (derived_enclosure_)
                    de = derived_enclosures_of(derived_query(r.query), direction_ ? nullptr : &r.query, s.result, opt_.path,
                                               opt_.solve.bits);
                if (csv) {
                    formats::append_result_csv_row(c.out, r.line, s.result, with_enclosure);
                    if (derived_) append_derived_csv_cells(c.out, derived_query(r.query), &s.result);
                    if (derived_enclosure_) append_derived_enclosure_csv_cells(c.out, de);
                } else {
                    formats::append_result_json(c.out, r.line, s.result, with_enclosure);
                    if (derived_) insert_derived_json(c.out, derived_query(r.query), s.result);
                    if (derived_enclosure_) insert_derived_enclosure_json(c.out, s.result, de);
                }
            }
            c.out.push_back('\n');
        });
    }

private:
    EllipsoidQuery derived_query(const Query& q) const {
        return direction_ ? direction_query(q) : sphere_as_ellipsoid(q);
    }
    struct alignas(64) Scratch {
        formats::Record record;
        Result result;
        CertifiedStats stats;
    };
    const Options& opt_;
    const bool derived_;  // --derived: the sphere is the ellipsoid R, R, R (cli/derived_fields.hpp)
    const bool derived_enclosure_;  // --derived-enclosure
    const bool direction_;  // --L-direction / --L-is-direction: q.l is the direction towards the light
    std::vector<Scratch> scratch_;
};

int run_solve(int argc, char** argv) {
    Options opt;
    App app("solve", solve_text);
    add_record_options(app, opt);
    app.number("--bits", "P", opt.solve.bits, 1, static_cast<std::uint64_t>(max_bits),
               "enclosure width <= 2^-P, 1 <= P <= 100000 (default 64)");
    app.choice("--path", "P", opt.path, {{"certified", Path::certified}, {"exact", Path::exact}, {"fast", Path::fast}},
               "certified (default), exact, or fast (double approximation,\n"
               "no enclosure; binary64 inputs only)");
    app.add_threads(opt.threads);
    app.flag("--algebraic", opt.solve.want_algebraic, "add the algebraic description of N");
    EllipsoidOption ellipsoid;
    add_ellipsoid_option(app, ellipsoid, opt, true);
    app.set_epilog(solve_epilog);
    ByteSource source;
    Output out(app);
    if (int rc = start_command(app, argc, argv, opt, source, out); rc >= 0) return rc;
    if (ellipsoid.given) return run_ellipsoid(app, opt, ellipsoid, out, false);
    opt.solve.want_enclosure = opt.path != Path::fast;
    const unsigned threads = parallel::resolve_threads(opt.threads, std::size_t(-1));
    SolveBody body(opt, threads, ellipsoid.derived, ellipsoid.derived_enclosure, ellipsoid.l_direction);
    std::vector<std::string> columns = formats::result_csv_columns();
    if (ellipsoid.derived) columns.insert(columns.end(), derived_csv_columns().begin(), derived_csv_columns().end());
    if (ellipsoid.derived_enclosure)
        columns.insert(columns.end(), derived_enclosure_csv_columns().begin(), derived_enclosure_csv_columns().end());
    const std::string head = opt.format == Format::csv ? formats::csv_header({"line"}, columns) + "\n" : std::string();
    bool any_error = false;
    std::string read_error;
    const bool write_ok = run_pipeline(source, opt.numbers, threads, body, out, head, any_error, read_error);
    return finish_command(app, read_error, out, write_ok, any_error);
}

const Registration reg{{"solve", "certified reflection point for each record (JSON Lines or CSV)", &run_solve}};

}  // namespace

}  // namespace alhazen::cli
