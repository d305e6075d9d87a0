// `alhazen classify`: the exact status and flags of each record, with no
// root isolation (docs/cli.md, "classify").
//
// Same input, options and error records as `solve`; the records run
// through the record pipeline (cli/pipeline.hpp: chunks parsed, classified
// and formatted by the pool's workers, written in input order, so the
// output is the same for any thread count).  Exit code 1 when any record was an error (malformed, or its
// classification failed, e.g. memory exhausted) or on a write error (which
// stops at once).
#include <cstdio>
#include <string>
#include <vector>

#include "alhazen/ellipsoid.hpp"
#include "cli/command.hpp"
#include "cli/ellipsoid_cli.hpp"
#include "cli/options.hpp"
#include "cli/pipeline.hpp"
#include "core/parallel.hpp"
#include "formats/record_reader.hpp"
#include "formats/json_writer.hpp"
#include "formats/csv_writer.hpp"

namespace alhazen::cli {

namespace {

const char* const classify_text =
    "Usage: alhazen classify [FILE] [OPTIONS]\n"
    "       alhazen classify --S x,y,z --L x,y,z [--center x,y,z] [--radius r] [OPTIONS]\n"
    "       alhazen classify --S x,y,z --L-direction x,y,z [--center x,y,z] [--radius r] [OPTIONS]\n"
    "       alhazen classify --example [OPTIONS]\n"
    "\n"
    "Prints the exact classification (status and flags) of every record of FILE\n"
    "(standard input when FILE is absent or '-'), without computing N.\n"
    "Input: as for 'alhazen solve' (see 'alhazen solve --help' and docs/cli.md).\n";

const char* const classify_epilog =
    "Output (format version 1, docs/cli.md): {\"line\":N,\"status\":\"...\",\"flags\":[...]} per record;\n"
    "a malformed record, or one that could not be classified, gives\n"
    "{\"line\":N,\"status\":\"error\",\"message\":\"...\"}.\n"
    "Statuses: reflects, shadowed, invalid.  Flags: light_not_outside, receiver_inside,\n"
    "bad_radius, receiver_on_sphere, receiver_at_light, parallel, antiparallel, grazing,\n"
    "pole, multiple_root (docs/classification.md).\n"
    "\n"
    "Exit status: 0 all records classified; 1 some record was an error, or a write error;\n"
    "2 usage or input error.\n";

// Parses, classifies and formats one chunk (cli/pipeline.hpp).
class ClassifyBody : public ChunkBody {
public:
    ClassifyBody(const Options& opt, unsigned threads, bool direction)
        : opt_(opt), direction_(direction), scratch_(threads) {}

    void process(Chunk& c, unsigned worker) override {
        formats::Record& rec = scratch_[worker].record;
        const bool csv = opt_.format == Format::csv;
        for_each_record(c, opt_.numbers, rec, [&](formats::Record& r) {
            Classification cl;
            if (r.ok) {
                try {
                    // A light at infinity: the ellipsoid R, R, R's exact classifier
                    // (docs/ellipsoid.md §8, Corollary E3).
                    cl = direction_ ? classify_ellipsoid(direction_query(r.query)) : classify(r.query);
                } catch (...) {
                    r.ok = false;
                    r.error = "line " + std::to_string(r.line) + ": " + parallel::failure_reason();
                }
            }
            if (!r.ok) {
                c.any_error = true;
                if (csv)
                    formats::append_error_csv_row(c.out, r.line, r.error, formats::classification_csv_columns().size());
                else
                    formats::append_error_json(c.out, r.line, r.error);
            } else if (csv) {
                formats::append_classification_csv_row(c.out, r.line, cl);
            } else {
                formats::append_classification_json(c.out, r.line, cl);
            }
            c.out.push_back('\n');
        });
    }

private:
    struct alignas(64) Scratch {
        formats::Record record;
    };
    const Options& opt_;
    const bool direction_;  // --L-direction / --L-is-direction
    std::vector<Scratch> scratch_;
};

int run_classify(int argc, char** argv) {
    Options opt;
    App app("classify", classify_text);
    add_record_options(app, opt);
    app.add_threads(opt.threads);
    EllipsoidOption ellipsoid;
    add_ellipsoid_option(app, ellipsoid, opt, false);
    app.set_epilog(classify_epilog);
    ByteSource source;
    Output out(app);
    if (int rc = start_command(app, argc, argv, opt, source, out); rc >= 0) return rc;
    if (ellipsoid.given) return run_ellipsoid(app, opt, ellipsoid, out, true);
    const unsigned threads = parallel::resolve_threads(opt.threads, std::size_t(-1));
    ClassifyBody body(opt, threads, ellipsoid.l_direction);
    const std::string head = opt.format == Format::csv
                                 ? formats::csv_header({"line"}, formats::classification_csv_columns()) + "\n"
                                 : std::string();
    bool any_error = false;
    std::string read_error;
    const bool write_ok = run_pipeline(source, opt.numbers, threads, body, out, head, any_error, read_error);
    return finish_command(app, read_error, out, write_ok, any_error);
}

const Registration reg{{"classify", "exact status and flags of each record, without computing N", &run_classify}};

}  // namespace

}  // namespace alhazen::cli
