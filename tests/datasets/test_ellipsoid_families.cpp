// The ellipsoid families of the datasets (src/datasets/family_ellipsoid.cpp; docs/datasets.md,
// "Ellipsoid families"), checked by routes independent of the solver:
//  - determinism of the records and the family groups;
//  - the constructed classifications (wgs84_grazing: reflects; ellipsoid_tangent: grazing or
//    tangent outside [L, S]) against an exact classification written here in GMP rationals
//    (docs/ellipsoid.md §2: a, b, c, G under D = diag(1/A_i^2)), and against classify_ellipsoid;
//  - ellipsoid_tangent's grazing records: the touching point X* computed here from the record (the
//    vertex of t -> q(L + t (S - L)), verified exactly to lie on E with n(X*).(S - L) = 0) rounds
//    to the dataset's N bit for bit, reported exact;
//  - every reflecting record of a generated dataset: its enclosure box passes the MPFR interval
//    checks of support/ellipsoid_enclosure.hpp (N on E, the reflection law), and N lies in it;
//  - the command line: the manifest checks; verify --implementation certified and exact with
//    --max-ulps 0 PASS, fast PASS with --max-misclassified 0 (and --max-ulps 1 on the WGS84
//    families); answers with one coordinate moved by one ulp FAIL --max-ulps 0 with the count of
//    moved records, a flipped status FAILS --max-misclassified 0; --run with `alhazen solve`
//    reading the 12-field input lines PASSES --max-ulps 0; CSV output refused; bad schema-2 records
//    name the field.  Every file is in a mkdtemp directory.
#define BOOST_TEST_MODULE datasets_ellipsoid_families
#include <boost/test/unit_test.hpp>

#include <gmpxx.h>
#include <mpfr.h>

#include <cmath>
#include <cstring>
#include <sstream>

#include "alhazen/ellipsoid.hpp"
#include "datasets/dataset_record.hpp"
#include "datasets/families.hpp"
#include "hardening/process.hpp"
#include "support/ellipsoid_enclosure.hpp"
#include "support/random.hpp"

using namespace alhazen;
using namespace alhazen::datasets;

namespace {

alhazen_test::TempDir& test_dir() {
    static alhazen_test::TempDir d("test_ellipsoid_families");
    return d;
}

alhazen_test::ProcessResult run_cli(std::vector<std::string> args) {
    args.insert(args.begin(), ALHAZEN_CLI_PATH);
    return alhazen_test::run_process(args, "", test_dir(), 300 * alhazen_test::timeout_scale());
}

bool has(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

mpq_class q_of(double v) { return mpq_class(v); }

// The exact quantities of docs/ellipsoid.md §2 for centre-relative s, l and d_i = 1/A_i^2.
struct Reduced {
    std::array<mpq_class, 3> s, l, d;
    mpq_class a, b, c, g;
};

Reduced reduce(const DoubleQuery& q, const Point& axes) {
    Reduced r;
    for (int i = 0; i < 3; ++i) {
        r.s[i] = q_of(q.s[i]) - q_of(q.center[i]);
        r.l[i] = q_of(q.l[i]) - q_of(q.center[i]);
        const mpq_class ax = alhazen_test::to_q(axes[i]);
        r.d[i] = 1 / (ax * ax);
        r.a += r.d[i] * r.s[i] * r.s[i];
        r.b += r.d[i] * r.s[i] * r.l[i];
        r.c += r.d[i] * r.l[i] * r.l[i];
    }
    r.g = (r.a - 1) * (r.c - 1) - (r.b - 1) * (r.b - 1);
    return r;
}

// Status and grazing by Corollaries E1, E2 (valid: c > 1, a >= 1; every axis > 0 here).
Status exact_status(const Reduced& r, bool& grazing) {
    grazing = false;
    if (r.c <= 1 || r.a < 1) return Status::invalid;
    if (r.b < r.a && r.b < r.c && r.g < 0) return Status::shadowed;
    grazing = r.b <= r.a && r.b < r.c && r.g == 0;
    return Status::reflects;
}

double round_q(const mpq_class& v) {
    mpfr_t x;
    mpfr_init2(x, 53);
    mpfr_set_q(x, v.get_mpq_t(), MPFR_RNDN);
    const double d = mpfr_get_d(x, MPFR_RNDN);
    mpfr_clear(x);
    return d;
}

std::vector<DatasetRecord> read_records(const std::string& path, std::vector<std::string>* lines = nullptr) {
    std::istringstream in(alhazen_test::slurp_file(path));
    std::vector<DatasetRecord> out;
    std::string line, err;
    while (std::getline(in, line)) {
        DatasetRecord r;
        BOOST_REQUIRE_MESSAGE(parse_record_jsonl(line, r, err), err << ": " << line.substr(0, 200));
        out.push_back(r);
        if (lines) lines->push_back(line);
    }
    return out;
}

// The dataset every CLI test uses: 24 records of each ellipsoid family.
const std::string& dataset() {
    static const std::string path = [] {
        const std::string p = test_dir().file("ell.jsonl");
        auto r = run_cli({"generate", "--families", "ellipsoid", "--count", "24", "--seed", "7", "--threads", "2",
                          "--output", p});
        BOOST_REQUIRE_MESSAGE(r.exited && r.code == 0, alhazen_test::describe(r) << r.err);
        return p;
    }();
    return path;
}

std::string hex(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%a", v);
    return b;
}

}  // namespace

BOOST_AUTO_TEST_CASE(groups_and_determinism) {
    std::vector<Family> v;
    std::string err;
    BOOST_TEST(parse_family_list("ellipsoid", v, err));
    BOOST_TEST(v == ellipsoid_families());
    BOOST_TEST(v.size() == ellipsoid_family_count);
    BOOST_TEST(parse_family_list("wgs84", v, err));
    BOOST_TEST(v.size() == 4u);
    BOOST_TEST(parse_family_list("all", v, err));
    BOOST_TEST(v.size() == family_count);  // "all" stays the sphere families
    for (Family f : v) BOOST_TEST(!is_ellipsoid_family(f));
    for (Family f : ellipsoid_families()) {
        BOOST_TEST(is_ellipsoid_family(f));
        for (std::uint64_t i = 0; i < 20; ++i) {
            const Case a = make_case_with_intent(f, 3, i), b = make_case_with_intent(f, 3, i);
            BOOST_TEST(a.ellipsoid);
            for (int k = 0; k < 3; ++k) {
                BOOST_TEST(std::memcmp(&a.query.s[k], &b.query.s[k], 8) == 0);
                BOOST_TEST(std::memcmp(&a.query.l[k], &b.query.l[k], 8) == 0);
                BOOST_TEST(a.axes[k].exact_text() == b.axes[k].exact_text());
            }
        }
    }
}

BOOST_AUTO_TEST_CASE(constructed_classifications) {
    // The WGS84 axes written here: a = 6378137, b = a (1 - f), 1/f = 298.257223563.
    const mpq_class a84(6378137), b84 = a84 * mpq_class(297257223563, 298257223563);
    int grazing_seen = 0, outside_seen = 0, wgs = 0;
    const auto n = static_cast<std::uint64_t>(alhazen_test::iterations(200));
    for (Family f : ellipsoid_families()) {
        for (std::uint64_t i = 0; i < n; ++i) {
            const Case c = make_case_with_intent(f, 11, i);
            if (f != Family::ellipsoid_tangent && f != Family::ellipsoid_offcenter) {
                ++wgs;
                BOOST_TEST((alhazen_test::to_q(c.axes[0]) == a84 && alhazen_test::to_q(c.axes[1]) == a84 &&
                            alhazen_test::to_q(c.axes[2]) == b84));
            }
            const Reduced r = reduce(c.query, c.axes);
            bool grazing = false;
            const Status st = exact_status(r, grazing);
            BOOST_TEST((st != Status::invalid), family_name(f) << " #" << i << " invalid");
            const Classification cl = classify_ellipsoid(to_ellipsoid_query(c.query, c.axes));
            BOOST_TEST((cl.status == st), family_name(f) << " #" << i);
            BOOST_TEST(cl.flags.has(Flag::grazing) == grazing);
            BOOST_TEST(family_is_constructed(f) == c.intent.known);
            if (!c.intent.known) continue;
            BOOST_TEST((c.intent.status == st), family_name(f) << " #" << i);
            const bool says_grazing = c.intent.flags.has(Flag::grazing);
            BOOST_TEST(says_grazing == grazing, family_name(f) << " #" << i);
            for (Flag fl : all_flags)
                if (c.intent.flag_mask & static_cast<std::uint16_t>(fl))
                    BOOST_TEST(cl.flags.has(fl) == c.intent.flags.has(fl), family_name(f) << " #" << i << " " << to_string(fl));
            if (f == Family::ellipsoid_tangent) (grazing ? grazing_seen : outside_seen)++;
        }
    }
    BOOST_TEST(grazing_seen > 0);
    BOOST_TEST(outside_seen > 0);
    BOOST_TEST(wgs == static_cast<int>(4 * n));
}

BOOST_AUTO_TEST_CASE(dataset_answers_checked_independently) {
    const auto recs = read_records(dataset());
    BOOST_REQUIRE(recs.size() == 6 * 24u);
    int reflecting = 0, tangent_exact = 0;
    for (const DatasetRecord& rec : recs) {
        BOOST_REQUIRE(rec.ellipsoid);
        BOOST_TEST(!rec.error);
        const Case c = make_case_with_intent(rec.key.family, 7, rec.key.family_index);
        for (int k = 0; k < 3; ++k) {  // the record holds the case's exact inputs
            BOOST_TEST(rec.query.s[k] == c.query.s[k]);
            BOOST_TEST(rec.query.l[k] == c.query.l[k]);
            BOOST_TEST(rec.axes[k].exact_text() == c.axes[k].exact_text());
        }
        const Reduced r = reduce(rec.query, rec.axes);
        bool grazing = false;
        BOOST_TEST((exact_status(r, grazing) == rec.classification.status), rec.key.index);
        BOOST_TEST(rec.classification.flags.has(Flag::grazing) == grazing);
        if (rec.classification.status != Status::reflects) continue;
        ++reflecting;
        BOOST_REQUIRE(rec.has_enclosure);
        Result res;
        for (int k = 0; k < 3; ++k) {
            res.enclosure[k] = rec.enclosure[k];
            const mpq_class lo = alhazen_test::qv(rec.enclosure[k].lo), hi = alhazen_test::qv(rec.enclosure[k].hi);
            // N is the rounding of a point of the box: RN is monotone, so RN(lo) <= N <= RN(hi).
            BOOST_TEST(round_q(lo) <= rec.n[k]);
            BOOST_TEST(rec.n[k] <= round_q(hi));
        }
        alhazen_test::check_enclosure(to_ellipsoid_query(rec.query, rec.axes), res, 64, !grazing);
        if (grazing) {
            // X* = L + t* (S - L), t* the vertex of q(l + t (s - l)); verified on E and tangent.
            const mpq_class t = (r.c - r.b) / (r.a - 2 * r.b + r.c);
            BOOST_TEST((t >= 0 && t <= 1));
            mpq_class qx = 0, nd = 0;
            std::array<mpq_class, 3> x;
            for (int k = 0; k < 3; ++k) {
                x[k] = r.l[k] + t * (r.s[k] - r.l[k]);
                qx += r.d[k] * x[k] * x[k];
                nd += r.d[k] * x[k] * (r.s[k] - r.l[k]);
            }
            BOOST_TEST(qx == 1);
            BOOST_TEST(nd == 0);
            for (int k = 0; k < 3; ++k)
                BOOST_TEST(rec.n[k] == round_q(x[k] + q_of(rec.query.center[k])), rec.key.index << " N_" << k);
            BOOST_TEST(rec.exact);
            ++tangent_exact;
        }
    }
    BOOST_TEST(reflecting > 100);
    BOOST_TEST(tangent_exact > 5);
    BOOST_TEST_MESSAGE("reflecting records checked: " << reflecting << ", exact tangent N: " << tangent_exact);
}

BOOST_AUTO_TEST_CASE(manifest_and_verify) {
    const std::string d = dataset();
    auto m = run_cli({"verify", "--check-manifest", d + ".manifest.json"});
    BOOST_TEST(m.code == 0, m.out << m.err);
    BOOST_TEST(has(alhazen_test::slurp_file(d + ".manifest.json"), "\"schema\": 2"));
    for (const char* impl : {"certified", "exact"}) {
        auto r = run_cli({"verify", d, "--implementation", impl, "--max-ulps", "0", "--max-misclassified", "0", "--quiet"});
        BOOST_TEST(r.code == 0, impl << ": " << r.out << r.err);
    }
    auto f = run_cli({"verify", d, "--implementation", "fast", "--max-misclassified", "0", "--quiet"});
    BOOST_TEST(f.code == 0, f.out << f.err);
    const std::string w = test_dir().file("wgs.jsonl");
    auto g = run_cli({"generate", "--families", "wgs84", "--count", "24", "--seed", "7", "--output", w});
    BOOST_REQUIRE(g.code == 0);
    auto fw = run_cli({"verify", w, "--implementation", "fast", "--max-ulps", "1", "--max-misclassified", "0", "--quiet"});
    BOOST_TEST(fw.code == 0, fw.out << fw.err);
    // The program reads the 12-field lines (hex floats, a non-double semi-axis as p/q) exactly.
    auto run = run_cli({"verify", d, "--run", std::string(ALHAZEN_CLI_PATH) + " solve --ellipsoid 1,1,1", "--run-input",
                        "hex", "--max-ulps", "0", "--max-misclassified", "0", "--quiet"});
    BOOST_TEST(run.code == 0, run.out << run.err);
    // The seed's method has no ellipsoid: every reflecting record is an unparsable answer.
    auto seed = run_cli({"verify", d, "--implementation", "seed", "--quiet"});
    BOOST_TEST(seed.code == 1);
    BOOST_TEST(has(seed.out, "unparsable"));
}

BOOST_AUTO_TEST_CASE(perturbed_answers_fail) {
    std::vector<std::string> lines;
    const auto recs = read_records(dataset(), &lines);
    std::string moved, flipped;
    int n_moved = 0;
    bool did_flip = false;
    for (const DatasetRecord& rec : recs) {
        const std::string idx = std::to_string(rec.key.index);
        if (rec.classification.status != Status::reflects) {
            flipped += idx + " " + to_string(rec.classification.status) + "\n";
            moved += idx + " " + to_string(rec.classification.status) + "\n";
            continue;
        }
        std::array<double, 3> n = rec.n;
        const bool move = rec.key.family_index % 3 == 0;
        if (move) n[1] = std::nextafter(n[1], INFINITY), ++n_moved;
        moved += idx + " reflects " + hex(n[0]) + " " + hex(n[1]) + " " + hex(n[2]) + "\n";
        if (!did_flip) {
            flipped += idx + " shadowed\n";
            did_flip = true;
        } else {
            flipped += idx + " reflects " + hex(rec.n[0]) + " " + hex(rec.n[1]) + " " + hex(rec.n[2]) + "\n";
        }
    }
    const std::string pm = test_dir().file("moved.txt"), pf = test_dir().file("flipped.txt");
    alhazen_test::write_file(pm, moved);
    alhazen_test::write_file(pf, flipped);
    BOOST_REQUIRE(n_moved > 5);
    auto r0 = run_cli({"verify", dataset(), "--results", pm, "--max-ulps", "0", "--quiet"});
    BOOST_TEST(r0.code == 1);
    BOOST_TEST(has(r0.out, std::to_string(n_moved) + " answers are more than --max-ulps 0 ulps off"), r0.out);
    auto r1 = run_cli({"verify", dataset(), "--results", pm, "--max-ulps", "1", "--quiet"});
    BOOST_TEST(r1.code == 0, r1.out);
    auto r2 = run_cli({"verify", dataset(), "--results", pf, "--max-misclassified", "0", "--quiet"});
    BOOST_TEST(r2.code == 1);
    BOOST_TEST(has(r2.out, "1 answer is misclassified"), r2.out);
}

BOOST_AUTO_TEST_CASE(formats_and_bad_records) {
    auto csv = run_cli({"generate", "--families", "wgs84_leo", "--count", "2", "--format", "csv"});
    BOOST_TEST(csv.code == 2);
    BOOST_TEST(has(csv.err, "wgs84_leo: the ellipsoid families are written in JSONL only"), csv.err);
    std::vector<std::string> lines;
    read_records(dataset(), &lines);
    const std::string good = lines.front();
    DatasetRecord rec;
    std::string err;
    BOOST_TEST(parse_record_jsonl(good, rec, err));
    auto bad = [&](const std::string& from, const std::string& to, const std::string& why) {
        std::string line = good;
        const auto at = line.find(from);
        BOOST_REQUIRE(at != std::string::npos);
        line.replace(at, from.size(), to);
        std::string e;
        BOOST_TEST(!parse_record_jsonl(line, rec, e), line.substr(0, 120));
        BOOST_TEST(has(e, why), e);
    };
    bad("\"axes\":[\"", "\"axes\":[\"zz", "field 'axes' item 1 'zz");
    bad("\"axes\":", "\"radius\":\"0x1p+0\",\"axes\":", "field 'radius' in a schema-2 (ellipsoid) record");
    bad("\"axes\":", "\"saxes\":", "field 'axes' missing");
    bad("\"schema\":2", "\"schema\":3", "unsupported schema version 3");
    // The schema against the family: a sphere-schema record naming an ellipsoid family (and the
    // converse, a sphere family in a schema-2 record) is rejected, naming the fields.
    bad("\"schema\":2", "\"schema\":1", "field 'family' '");
    bad("\"schema\":2", "\"schema\":1", "is an ellipsoid family, but field 'schema' is 1 (spheres)");
    {
        const auto fam = good.find("\"family\":\"");
        BOOST_REQUIRE(fam != std::string::npos);
        const auto end = good.find('"', fam + 10);
        std::string line = good;
        line.replace(fam, end + 1 - fam, "\"family\":\"gnss_leo\"");
        std::string e;
        BOOST_TEST(!parse_record_jsonl(line, rec, e));
        BOOST_TEST(has(e, "field 'family' 'gnss_leo' is a sphere family, but field 'schema' is 2 (ellipsoids)"), e);
    }
    // An undecided record (docs/ellipsoid.md §6: no certified N) reads as a reflecting record
    // whose status and flags are certified and whose N is not (verify checks the status).
    std::string und;
    for (const auto& l : lines)
        if (l.find("\"status\":\"reflects\",\"flags\":[]") != std::string::npos) und = l;
    BOOST_REQUIRE(!und.empty());
    const auto at = und.find("\"flags\":[]");
    und.replace(at, 10, "\"flags\":[\"undecided\"]");
    const auto n0 = und.find("\"n\":["), n1 = und.find("]", n0);
    und.replace(n0, n1 + 1 - n0, "\"n\":[\"NaN\",\"NaN\",\"NaN\"]");
    BOOST_TEST(parse_record_jsonl(und, rec, err), err);
    BOOST_TEST(!rec.error);
    BOOST_TEST(rec.undecided);
    BOOST_TEST(int(rec.classification.status) == int(Status::reflects));
    BOOST_TEST(std::isnan(rec.n[0]));
}

// verify never passes an undecided record unchecked (docs/datasets.md, "verify"): its status is
// compared with the answer's (a wrong status fails), its N is counted as not compared, and the
// verdict line says so.
BOOST_AUTO_TEST_CASE(verify_checks_undecided_records) {
    std::vector<std::string> lines;
    const auto recs = read_records(dataset(), &lines);
    std::size_t k = 0;
    while (k < lines.size() && lines[k].find("\"status\":\"reflects\",\"flags\":[]") == std::string::npos) ++k;
    BOOST_REQUIRE(k < lines.size());
    std::string und = lines[k];
    und.replace(und.find("\"flags\":[]"), 10, "\"flags\":[\"undecided\"]");
    const auto n0 = und.find("\"n\":["), n1 = und.find("]", n0);
    und.replace(n0, n1 + 1 - n0, "\"n\":[\"NaN\",\"NaN\",\"NaN\"]");
    std::string data, right, wrong;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        data += (i == k ? und : lines[i]) + "\n";
        const DatasetRecord& rec = recs[i];
        const std::string idx = std::to_string(rec.key.index);
        std::string a = idx + " " + to_string(rec.classification.status);
        if (rec.classification.status == Status::reflects)
            a += " " + hex(rec.n[0]) + " " + hex(rec.n[1]) + " " + hex(rec.n[2]);
        right += a + "\n";
        wrong += (i == k ? idx + " shadowed" : a) + "\n";
    }
    const std::string pd = test_dir().file("undecided.jsonl"), pr = test_dir().file("undecided_right.txt"),
                      pw = test_dir().file("undecided_wrong.txt");
    alhazen_test::write_file(pd, data);
    alhazen_test::write_file(pr, right);
    alhazen_test::write_file(pw, wrong);
    // A wrong status on the undecided record: caught (it used to be skipped: PASS).
    auto w = run_cli({"verify", pd, "--results", pw, "--max-misclassified", "0", "--quiet"});
    BOOST_TEST(w.code == 1, w.out);
    BOOST_TEST(has(w.out, "1 answer is misclassified"), w.out);
    // The right status: PASS, saying that N was not compared there.
    auto r = run_cli({"verify", pd, "--results", pr, "--quiet"});
    BOOST_TEST(r.code == 0, r.out);
    BOOST_TEST(has(r.out, "dataset records whose certified N is undecided (status checked, N not compared): 1"), r.out);
    BOOST_TEST(has(r.out, "result: PASS (N not compared on 1 record whose certified N is undecided"), r.out);
    BOOST_TEST(has(r.out, "answers: " + std::to_string(lines.size()) + " records"), r.out);
    // A built-in answers it too (its status checked), and the JSON report counts it.
    const std::string pj = test_dir().file("undecided_report.json");
    auto b = run_cli({"verify", pd, "--implementation", "fast", "--report-json", pj, "--quiet"});
    BOOST_TEST(b.code == 0, b.out);
    BOOST_TEST(has(alhazen_test::slurp_file(pj), "\"n_not_compared\":1}\n"));
}
