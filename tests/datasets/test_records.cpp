// Dataset record writing and reading (src/datasets/dataset_record.*,
// fast_format.*, json_read.*): the fast writers' bytes (JSONL and CSV) equal
// the formats component's writer's, the hex form equals glibc's printf("%a") on random
// bit patterns and edge values, records read back to the same bits, and the
// JSON reader accepts and rejects what RFC 8259 says.
#define BOOST_TEST_MODULE datasets_records
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstring>
#include <random>

#include "datasets/dataset_record.hpp"
#include "datasets/fast_format.hpp"
#include "datasets/json_read.hpp"
#include "formats/json_writer.hpp"
#include "support/random.hpp"

using namespace alhazen;
using namespace alhazen::datasets;

namespace {

double from_bits(std::uint64_t b) {
    double d;
    std::memcpy(&d, &b, sizeof d);
    return d;
}

std::string printf_a(double d) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%a", d);
    return buf;
}

std::string fast_hex(double d) {
    char buf[64];
    char* e = write_hex_double(buf, d);
    return std::string(buf, e);
}

Result sample_result(std::mt19937_64& rng, Status st) {
    Result r;
    r.classification.status = st;
    r.classification.flags.bits = static_cast<std::uint16_t>(rng() & 0x3FF);
    if (st == Status::reflects) {
        for (int i = 0; i < 3; ++i) {
            r.n[i] = std::ldexp(static_cast<double>(rng() >> 11), -53 - static_cast<int>(rng() % 8)) * ((rng() & 1) ? -1 : 1);
            r.enclosure[i].lo = fast_hex(r.n[i]);
            r.enclosure[i].hi = (rng() & 1) ? fast_hex(std::nextafter(r.n[i], 1.0)) : std::string("12345/67");
        }
        r.n_exact = (rng() & 1) != 0;
    }
    return r;
}

DoubleQuery sample_query(std::mt19937_64& rng, bool unit) {
    DoubleQuery q;
    for (int i = 0; i < 3; ++i) {
        q.s[i] = from_bits(rng() & 0x7FEFFFFFFFFFFFFFULL) * ((rng() & 1) ? -1.0 : 1.0);
        q.l[i] = std::ldexp(static_cast<double>(rng() >> 11), -40);
        if (!unit) q.center[i] = (rng() & 1) ? -0.0 : std::ldexp(static_cast<double>(rng() >> 30), -3);
    }
    if (!unit) q.radius = from_bits((rng() & 0x000FFFFFFFFFFFFFULL) | 0x3FF0000000000000ULL);
    return q;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

BOOST_AUTO_TEST_CASE(hex_form_matches_printf) {
    const double edges[] = {0.0, -0.0, 1.0, -1.0, 0.5, 3.0, 0x1p-1022, 0x1p-1074, -0x1p-1074, 0x0.fffffffffffffp-1022,
                            0x1.fffffffffffffp+1023, 0x1.8p+1, 1e-310, 0.1, 2.0 / 3.0};
    for (double d : edges) BOOST_TEST(fast_hex(d) == printf_a(d));
    std::mt19937_64 rng(alhazen_test::test_seed("hex_form", 1));
    const long n = alhazen_test::iterations(200000);
    for (long i = 0; i < n; ++i) {
        std::uint64_t b = rng();
        if (i % 4 == 1) b &= 0x800FFFFFFFFFFFFFULL;                  // subnormal (or zero)
        if (i % 4 == 2) b &= ~(std::uint64_t{0xFFFFFFFF} << (rng() % 52));  // trailing zero digits
        double d = from_bits(b);
        if (!std::isfinite(d)) continue;
        BOOST_TEST_REQUIRE(fast_hex(d) == printf_a(d), "bits " << b);
        char buf[64];
        char* e = write_shortest_decimal(buf, d);
        BOOST_TEST_REQUIRE(std::string(buf, e) == formats::shortest_decimal(d));
    }
}

BOOST_AUTO_TEST_CASE(fast_writer_equals_formats_writer) {
    std::mt19937_64 rng(alhazen_test::test_seed("fast_writer", 2));
    const long n = alhazen_test::iterations(5000);
    for (long i = 0; i < n; ++i) {
        Status st = static_cast<Status>(i % 3);
        Result r = sample_result(rng, st);
        DoubleQuery q = sample_query(rng, i % 5 == 0);
        RecordKey key{rng() >> 1, all_families()[static_cast<std::size_t>(i) % family_count], rng() >> 3};
        std::string a, b;
        append_record_jsonl(a, key, q, r);
        append_record_jsonl_fast(b, key, q, r);
        BOOST_TEST_REQUIRE(a == b);
        std::string c = "x", e = "x";  // appended after existing text
        append_record_csv(c, key, q, r);
        append_record_csv_fast(e, key, q, r);
        BOOST_TEST_REQUIRE(c == e);
    }
    // Enclosure text that needs escaping falls back to the formats writer.
    Result r = sample_result(rng, Status::reflects);
    r.enclosure[1].hi = "we\"ird\\";
    std::string a, b = "prefix";
    append_record_jsonl(a, RecordKey{}, DoubleQuery{}, r);
    append_record_jsonl_fast(b, RecordKey{}, DoubleQuery{}, r);
    BOOST_TEST(b == "prefix" + a);
    BOOST_TEST(a.find("we\\\"ird\\\\") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(jsonl_and_csv_round_trip) {
    std::mt19937_64 rng(alhazen_test::test_seed("round_trip", 3));
    for (int i = 0; i < 2000; ++i) {
        Status st = static_cast<Status>(i % 3);
        Result r = sample_result(rng, st);
        DoubleQuery q = sample_query(rng, i % 4 == 0);
        RecordKey key{static_cast<std::uint64_t>(i) * 977, all_families()[static_cast<std::size_t>(i) % family_count], 5};
        for (int csv = 0; csv < 2; ++csv) {
            std::string line, err;
            DatasetRecord rec;
            bool ok;
            if (csv) {
                append_record_csv(line, key, q, r);
                std::string header;
                append_csv_header(header);
                CsvRecordParser p;
                BOOST_TEST_REQUIRE(p.header(header.substr(0, header.size() - 1), err), err);
                ok = p.parse(line.substr(0, line.size() - 1), rec, err);
            } else {
                append_record_jsonl_fast(line, key, q, r);
                ok = parse_record_jsonl(line.substr(0, line.size() - 1), rec, err);
            }
            BOOST_TEST_REQUIRE(ok, err << " in " << line);
            BOOST_TEST(rec.key.index == key.index);
            BOOST_TEST((rec.key.family == key.family));
            BOOST_TEST(rec.key.family_index == key.family_index);
            for (int k = 0; k < 3; ++k) {
                BOOST_TEST(same_bits(rec.query.s[k], q.s[k]));
                BOOST_TEST(same_bits(rec.query.l[k], q.l[k]));
                BOOST_TEST(rec.query.center[k] == q.center[k]);  // -0 may come back as omitted (+0) for the unit sphere
            }
            BOOST_TEST(rec.query.radius == q.radius);
            BOOST_TEST((rec.classification.status == st));
            BOOST_TEST(rec.classification.flags.bits == r.classification.flags.bits);
            if (st == Status::reflects)
                for (int k = 0; k < 3; ++k) BOOST_TEST(same_bits(rec.n[k], r.n[k]));
            if (!csv && st == Status::reflects) {
                BOOST_TEST(rec.has_enclosure);
                BOOST_TEST(rec.enclosure[2].hi == r.enclosure[2].hi);
                BOOST_TEST(rec.exact == r.n_exact);
            }
        }
    }
    // An error record reads back as one.
    std::string line, err;
    append_error_record_jsonl(line, RecordKey{7, Family::pole, 7}, DoubleQuery{}, "solver failed: \"x\"");
    DatasetRecord rec;
    BOOST_TEST(parse_record_jsonl(line, rec, err));
    BOOST_TEST(rec.error);
    BOOST_TEST(rec.message == "solver failed: \"x\"");
}

BOOST_AUTO_TEST_CASE(record_reader_rejects_bad_records) {
    DatasetRecord rec;
    std::string err;
    BOOST_TEST(!parse_record_jsonl("{\"schema\":3}", rec, err));  // 2 is the ellipsoid records' schema
    BOOST_TEST(err.find("schema") != std::string::npos);
    BOOST_TEST(!parse_record_jsonl("{\"schema\":1,\"index\":0,\"family\":\"nope\",\"family_index\":0}", rec, err));
    BOOST_TEST(err.find("family") != std::string::npos);
    BOOST_TEST(!parse_record_jsonl(
        "{\"schema\":1,\"index\":0,\"family\":\"pole\",\"family_index\":0,\"s\":[\"1\",\"2\"],\"l\":[]}", rec, err));
    BOOST_TEST(err.find("'s'") != std::string::npos);
    BOOST_TEST(!parse_record_jsonl("not json", rec, err));
}

BOOST_AUTO_TEST_CASE(json_reader) {
    JsonValue v;
    std::string err;
    BOOST_TEST(parse_json(R"( {"a":[1,-2.5e+3,"x\"\\\/\n\u00e9\ud83d\ude00"],"b":{"c":true,"d":null},"e":false} )", v, err));
    BOOST_TEST(v.is_object());
    const JsonValue* a = v.find("a");
    BOOST_TEST_REQUIRE(a);
    BOOST_TEST(a->items.size() == 3u);
    BOOST_TEST(a->items[1].text == "-2.5e+3");
    BOOST_TEST(a->items[2].text == "x\"\\/\n\xC3\xA9\xF0\x9F\x98\x80");
    BOOST_TEST(v.find("b")->find("c")->boolean);
    BOOST_TEST((v.find("b")->find("d")->kind == JsonValue::Kind::null));
    for (const char* bad : {"", "{", "[1,]", "{\"a\" 1}", "01", "1.", "\"\\ud800\"", "\"\\x\"", "[1] 2", "tru",
                            "\"a\nb\"", "{\"a\":1,}"})
        BOOST_TEST(!parse_json(bad, v, err), "accepted: " << bad);
    std::string deep(200, '[');
    BOOST_TEST(!parse_json(deep, v, err));
    BOOST_TEST(err.find("deep") != std::string::npos);
}

namespace {

// The trees of parse_json and JsonFlat are the same (kind, boolean, text, keys, children).
bool same_tree(const JsonValue& d, JsonFlat::Ref f, std::string& where) {
    if (d.kind != f.kind() || d.boolean != f.boolean()) return where += ": kind", false;
    if ((d.kind == JsonValue::Kind::string || d.kind == JsonValue::Kind::number) && d.text != f.text())
        return where += ": text", false;
    if (d.kind == JsonValue::Kind::array) {
        if (d.items.size() != f.size()) return where += ": size", false;
        for (std::size_t i = 0; i < d.items.size(); ++i)
            if (!same_tree(d.items[i], f.item(i), where += "[" + std::to_string(i) + "]")) return false;
    }
    if (d.kind == JsonValue::Kind::object) {
        if (d.members.size() != f.size()) return where += ": size", false;
        for (std::size_t i = 0; i < d.members.size(); ++i) {
            JsonFlat::Ref m = f.find(d.members[i].first);
            // find gives the first member of that name, as JsonValue::find does.
            if (!m || !same_tree(*d.find(d.members[i].first), m, where += "." + d.members[i].first)) return false;
        }
    }
    return true;
}

}  // namespace

BOOST_AUTO_TEST_CASE(flat_reader_accepts_only_what_parse_json_accepts_with_the_same_tree) {
    // Real records of every status and a few hand-made texts, then every one-character
    // deletion and replacement of them: whenever the flat reader accepts, parse_json accepts
    // the same text and builds the same tree; texts without escapes that parse_json accepts,
    // the flat reader accepts too (it declines only escapes).
    std::mt19937_64 rng(alhazen_test::test_seed("flat_reader", 4));
    std::vector<std::string> texts = {R"( {"a":[1,-2.5e+3,"x"],"b":{"c":true,"d":null},"e":false,"a":0} )", "[]", "{}",
                                      "0", "-0.5E-7", R"("s")", R"([[[]],{"":""}])", R"({"k":"a\"b"})"};
    for (int i = 0; i < 12; ++i) {
        Result r = sample_result(rng, static_cast<Status>(i % 3));
        std::string line;
        append_record_jsonl_fast(line, RecordKey{static_cast<std::uint64_t>(i), Family::pole, 3},
                                 sample_query(rng, i % 2 == 0), r);
        line.pop_back();
        texts.push_back(line);
    }
    const std::string alphabet = "{}[]\",:\\ -+.eE01truefalsn\t\x01";
    JsonFlat flat;
    JsonValue dom;
    std::string err;
    long flat_accepted = 0, checked = 0;
    auto check = [&](const std::string& t) {
        ++checked;
        const bool f = flat.parse(t);
        const bool d = parse_json(t, dom, err);
        if (f) {
            ++flat_accepted;
            BOOST_TEST_REQUIRE(d, "flat accepted what parse_json rejects: " << t);
            std::string where = "root";
            BOOST_TEST_REQUIRE(same_tree(dom, flat.root(), where), where << " differs in " << t);
        } else if (d) {
            BOOST_TEST_REQUIRE(t.find('\\') != std::string::npos, "flat declined a text without escapes: " << t);
        }
    };
    for (const std::string& t : texts) {
        check(t);
        for (std::size_t p = 0; p < t.size(); p += (t.size() > 200 ? 7 : 1)) {
            check(t.substr(0, p) + t.substr(p + 1));
            std::string u = t;
            u[p] = alphabet[rng() % alphabet.size()];
            check(u);
        }
    }
    BOOST_TEST_MESSAGE(checked << " texts, " << flat_accepted << " accepted by the flat reader");
    BOOST_TEST(flat_accepted > checked / 20);
    std::string deep(200, '[');
    BOOST_TEST(!flat.parse(deep + std::string(200, ']')));
    // A record is read the same with and without its enclosure kept (only the texts differ).
    Result r = sample_result(rng, Status::reflects);
    std::string line;
    append_record_jsonl_fast(line, RecordKey{9, Family::pole, 9}, sample_query(rng, false), r);
    DatasetRecord with, without;
    BOOST_TEST_REQUIRE(parse_record_jsonl(line, with, err, true), err);
    BOOST_TEST_REQUIRE(parse_record_jsonl(line, without, err, false), err);
    BOOST_TEST(with.has_enclosure);
    BOOST_TEST(without.has_enclosure);
    BOOST_TEST(with.enclosure[0].lo == r.enclosure[0].lo);
    BOOST_TEST(without.enclosure[0].lo.text().empty());
    for (int k = 0; k < 3; ++k) BOOST_TEST(same_bits(with.n[k], without.n[k]));
}
