// The ellipsoid mode of solve and classify (see ellipsoid_cli.hpp).
// Records: one per line, fields separated by blanks or single commas, '#'
// comment lines and blank lines skipped, a first line whose first field is
// "sx" (a header) skipped; 6 or 12 fields, each read exactly (or as the
// nearest binary64 with --numbers double); anything else is an error record
// naming the line, the field and the reason, and processing continues.
// Records are solved in batches of 1024 on the worker pool, each result
// written to its slot: the output is the same for any thread count.
#include "cli/ellipsoid_cli.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "alhazen/ellipsoid.hpp"
#include "cli/derived_fields.hpp"
#include "core/parallel.hpp"
#include "formats/csv_writer.hpp"
#include "formats/json_writer.hpp"

namespace alhazen::cli {

namespace {

struct ERecord {
    std::uint64_t line = 0;
    bool ok = false;
    EllipsoidQuery q;
    std::string error;
    Result result;
    std::optional<DerivedEnclosures> derived_enclosure;  // --derived-enclosure
};

// "x,y,z" -> three exact numbers; `what` names the option in messages.
bool parse3(const std::string& what, const std::string& v, NumberMode mode, Point& out, std::string& error) {
    std::vector<std::string> parts;
    std::string cur;
    for (char ch : v) {
        if (ch == ',') {
            parts.push_back(cur);
            cur.clear();
        } else {
            cur.push_back(ch);
        }
    }
    parts.push_back(cur);
    if (parts.size() != 3) {
        error = what + " must be x,y,z (three numbers), got '" + v + "'";
        return false;
    }
    for (int i = 0; i < 3; ++i) {
        NumberParse np = parse_number(parts[static_cast<std::size_t>(i)], mode);
        if (!np.ok) {
            error = what + " component " + std::to_string(i + 1) + " '" + parts[static_cast<std::size_t>(i)] + "': " +
                    np.error;
            return false;
        }
        out[static_cast<std::size_t>(i)] = np.value;
    }
    return true;
}

bool parse_axes(const std::string& v, NumberMode mode, Point& axes, std::string& error) {
    if (v == "wgs84" || v == "grs80") return ellipsoid_datum(v, axes);
    if (std::count(v.begin(), v.end(), ',') != 2) {
        error = "--ellipsoid must be A,B,C (three semi-axes), wgs84 or grs80, got '" + v + "'";
        return false;
    }
    return parse3("--ellipsoid", v, mode, axes, error);
}

// Splits a line into fields; false and a reason for an empty field ("1,,2").
bool split_fields(const std::string& line, std::vector<std::string>& out, std::string& error) {
    out.clear();
    std::size_t i = 0, n = line.size();
    auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
    while (i < n && blank(line[i])) ++i;
    if (i < n && line[i] == ',') {
        error = "empty field 1";
        return false;
    }
    while (i < n) {
        std::size_t j = i;
        while (j < n && !blank(line[j]) && line[j] != ',') ++j;
        out.push_back(line.substr(i, j - i));
        int commas = 0;
        while (j < n && (blank(line[j]) || line[j] == ',')) commas += line[j++] == ',';
        if (commas > 1 || (commas == 1 && j == n)) {
            error = "empty field " + std::to_string(out.size() + 1);
            return false;
        }
        i = j;
    }
    return true;
}

ERecord make_record(const std::vector<std::string>& f, std::uint64_t line, const Options& opt,
                    const EllipsoidOption& e) {
    ERecord r;
    r.line = line;
    const std::string where = "line " + std::to_string(line) + ": ";
    if (f.size() != 6 && f.size() != 12) {
        r.error = where + "expected 6 or 12 fields (sx sy sz lx ly lz [cx cy cz a b c]) with --ellipsoid, got " +
                  std::to_string(f.size());
        return r;
    }
    r.q.center = opt.single_query.center;
    r.q.axes = e.axes;
    r.q.l_is_direction = e.l_direction;
    for (std::size_t k = 0; k < f.size(); ++k) {
        NumberParse np = parse_number(f[k], opt.numbers);
        if (!np.ok) {
            r.error = where + "field " + std::to_string(k + 1) + " (" + ellipsoid_field_names[k] + ") '" + f[k] +
                      "': " + np.error;
            return r;
        }
        Point& target = k < 3 ? r.q.s : k < 6 ? r.q.l : k < 9 ? r.q.center : r.q.axes;
        target[k % 3] = np.value;
    }
    r.ok = true;
    return r;
}

}  // namespace

EllipsoidQuery direction_query(const Query& q) {
    EllipsoidQuery e;
    e.s = q.s, e.l = q.l, e.center = q.center;
    e.axes = {q.radius, q.radius, q.radius};
    e.l_is_direction = true;
    return e;
}

bool parse_ellipsoid_axes(const std::string& v, NumberMode mode, Point& axes, std::string& error) {
    return parse_axes(v, mode, axes, error);
}

void add_ellipsoid_option(App& app, EllipsoidOption& e, Options& opt, bool with_derived) {
    if (with_derived)
        app.flag("--derived", e.derived, std::string("add the derived quantities (elevation angle, excess delay, unit\n") +
                                              "normal, reflected direction, lat/lon/h on a body of revolution) to\n" +
                                              "each reflecting record: JSON \"derived\", or CSV columns after the\n" +
                                              "result's (docs/ellipsoid.md); sphere or --ellipsoid");
    if (with_derived)
        app.flag("--derived-enclosure", e.derived_enclosure,
                 std::string("add certified enclosures of the derived quantities (width <= 2^-bits)\n") +
                     "and their correctly rounded values: JSON \"derived_enclosure\", or CSV\n" +
                     "columns <quantity>_lo,_hi,_cr after the others; --path certified or exact");
    app.custom("--ellipsoid", "A,B,C", std::string("solve on the ellipsoid of semi-axes A, B, C along x, y, z\n") +
                   "(centred at --center), or a datum: wgs84, grs80 (docs/ellipsoid.md);\n" +
                   "records may then have 12 fields: sx sy sz lx ly lz cx cy cz a b c",
               [&e, &opt](const std::string& v) {
                   std::string error;
                   if (!parse_axes(v, opt.numbers, e.axes, error)) return error;
                   e.given = true;
                   return std::string();
               });
    app.custom("--L-direction", "x,y,z", "instead of --L: the direction towards a light at infinity (the\nsun); sphere or --ellipsoid",
               [&e, &opt](const std::string& v) {
                   std::string error;
                   if (!parse3("--L-direction", v, opt.numbers, opt.single_query.l, error)) return error;
                   e.l_direction = true;
                   return std::string();
               });
    app.flag("--L-is-direction", e.l_direction, "the records' lx ly lz are directions towards a light at\ninfinity (sphere or --ellipsoid records)");
    app.check([&opt, &e] {
        if (e.derived_enclosure && opt.path == Path::fast)
            return std::string("--derived-enclosure needs N's enclosure: --path certified or exact, not fast");
        return std::string();
    });
    app.check([&app, &opt, &e] {
        if (app.given("--L-direction") && app.given("--L")) return std::string("--L and --L-direction exclude each other");
        if (e.l_direction && opt.example)
            return std::string("--L-is-direction does not apply to --example (its lights are points)");
        if (e.l_direction && opt.solve.want_algebraic)
            return std::string("--algebraic is not available with a light at infinity");
        if (!app.given("--ellipsoid")) return std::string();
        if (app.given("--radius")) return std::string("--radius and --ellipsoid exclude each other");
        if (opt.example) return std::string("--example has no ellipsoid records (give FILE or --S/--L)");
        if (opt.solve.want_algebraic) return std::string("--algebraic is not available with --ellipsoid");
        return std::string();
    });
}

int run_ellipsoid(const App& app, const Options& opt, const EllipsoidOption& e, Output& out, bool classify_only) {
    const bool csv = opt.format == Format::csv;
    const bool with_enclosure = !classify_only && opt.path != Path::fast;
    SolveOptions so = opt.solve;
    so.want_enclosure = with_enclosure;
    const std::vector<std::string> cols =
        classify_only ? formats::classification_csv_columns() : formats::result_csv_columns();
    std::vector<std::string> head = cols;
    if (e.derived) head.insert(head.end(), derived_csv_columns().begin(), derived_csv_columns().end());
    if (e.derived_enclosure)
        head.insert(head.end(), derived_enclosure_csv_columns().begin(), derived_enclosure_csv_columns().end());
    bool any_error = false;
    bool write_ok = !csv || out.write(formats::csv_header({"line"}, head) + "\n");
    std::ifstream file;
    std::istream* in = &std::cin;
    if (!opt.single && !opt.file.empty() && opt.file != "-") {
        file.open(opt.file);
        if (!file) return app.fail("cannot open '" + opt.file + "'", exit_usage);
        in = &file;
    }
    std::vector<ERecord> batch;
    std::uint64_t lineno = 0;
    bool header_allowed = true, done = false;
    std::string line;
    std::vector<std::string> fields;
    while (write_ok && !done) {
        batch.clear();
        if (opt.single) {
            ERecord r;
            r.ok = true;
            r.q.s = opt.single_query.s;
            r.q.l = opt.single_query.l;
            r.q.center = opt.single_query.center;
            r.q.axes = e.axes;
            r.q.l_is_direction = e.l_direction;
            batch.push_back(r);
            done = true;
        } else {
            while (batch.size() < 1024 && std::getline(*in, line)) {
                ++lineno;
                std::string error;
                if (!split_fields(line, fields, error)) {
                    ERecord r;
                    r.line = lineno;
                    r.error = "line " + std::to_string(lineno) + ": " + error;
                    batch.push_back(r);
                    header_allowed = false;
                    continue;
                }
                if (fields.empty() || fields[0][0] == '#') continue;
                if (header_allowed && (fields[0] == "sx" || fields[0] == "SX" || fields[0] == "\"sx\"")) {
                    header_allowed = false;
                    continue;
                }
                header_allowed = false;
                batch.push_back(make_record(fields, lineno, opt, e));
            }
            if (batch.empty()) break;
        }
        parallel::parallel_for(batch.size(), parallel::resolve_threads(opt.threads, batch.size()),
                                     [&](std::size_t i, unsigned) {
                                         ERecord& r = batch[i];
                                         if (!r.ok) return;
                                         try {
                                             if (classify_only)
                                                 r.result.classification = classify_ellipsoid(r.q);
                                             else
                                                 r.result = solve_ellipsoid(r.q, opt.path, so);
                                             if (!classify_only && e.derived_enclosure)
                                                 r.derived_enclosure =
                                                     derived_enclosures_of(r.q, nullptr, r.result, opt.path, so.bits);
                                         } catch (const std::exception& ex) {
                                             r.ok = false;
                                             r.error = "line " + std::to_string(r.line) + ": " + ex.what();
                                         } catch (...) {
                                             r.ok = false;
                                             r.error = "line " + std::to_string(r.line) + ": " +
                                                       parallel::failure_reason();
                                         }
                                     });
        std::string text;
        for (const ERecord& r : batch) {
            if (!r.ok) {
                any_error = true;
                text += csv ? formats::error_csv_row(r.line, r.error, cols.size()) : formats::error_json(r.line, r.error);
                if (csv && e.derived) append_derived_csv_cells(text, r.q, nullptr);
                if (csv && e.derived_enclosure) append_derived_enclosure_csv_cells(text, std::nullopt);
            } else if (classify_only) {
                text += csv ? formats::classification_csv_row(r.line, r.result.classification)
                            : formats::classification_json(r.line, r.result.classification);
            } else if (csv) {
                text += formats::result_csv_row(r.line, r.result, with_enclosure);
                if (e.derived) append_derived_csv_cells(text, r.q, &r.result);
                if (e.derived_enclosure) append_derived_enclosure_csv_cells(text, r.derived_enclosure);
            } else {
                std::string j = formats::result_json(r.line, r.result, with_enclosure);
                if (e.derived) insert_derived_json(j, r.q, r.result);
                if (e.derived_enclosure) insert_derived_enclosure_json(j, r.result, r.derived_enclosure);
                text += j;
            }
            text.push_back('\n');
        }
        write_ok = out.write(text);
    }
    if (!opt.single && in->bad() && write_ok) {
        out.abort();
        return app.fail("read error on the input", exit_usage);
    }
    if (!out.finish()) return exit_failure;
    return any_error ? exit_record_errors : exit_ok;
}

}  // namespace alhazen::cli
