// Tests of the record reader and the JSON Lines / CSV writers
// (src/formats/*.cpp, docs/cli.md).  Expected texts are written out by hand
// from the documented format; the CSV header and number-mode cases by hand;
// the infinity output is read back by python3's json/csv/float (an
// independent reader) in a mkdtemp directory.
#define BOOST_TEST_MODULE records
#include <boost/test/unit_test.hpp>

#include <stdio.h>
#include <stdlib.h>

#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "alhazen/alhazen.hpp"
#include "core/number_text.hpp"
#include "support/random.hpp"
#include "datasets/fast_format.hpp"
#include "formats/record_reader.hpp"
#include "formats/json_writer.hpp"
#include "formats/csv_writer.hpp"

using namespace alhazen;
using namespace alhazen::formats;

namespace {

std::vector<std::string> texts(const Point& p) { return {p[0].exact_text(), p[1].exact_text(), p[2].exact_text()}; }

Record only(const std::vector<Record>& rs) {
    BOOST_REQUIRE_EQUAL(rs.size(), 1u);
    return rs[0];
}

void expect_error(const std::string& input, const std::string& message) {
    const Record r = only(read_all_records(input));
    BOOST_TEST_INFO("input: " << input.substr(0, 60));
    BOOST_TEST(!r.ok);
    BOOST_TEST(r.error == message);
}

}  // namespace

BOOST_AUTO_TEST_CASE(six_and_ten_fields) {
    auto rs = read_all_records("2 0 0 0 2 0\n1 2 3 4 5 6 7 8 9 0.5\n");
    BOOST_REQUIRE_EQUAL(rs.size(), 2u);
    BOOST_TEST(rs[0].ok);
    BOOST_TEST(rs[0].line == 1u);
    BOOST_TEST(texts(rs[0].query.s) == (std::vector<std::string>{"2", "0", "0"}));
    BOOST_TEST(texts(rs[0].query.l) == (std::vector<std::string>{"0", "2", "0"}));
    BOOST_TEST(texts(rs[0].query.center) == (std::vector<std::string>{"0", "0", "0"}));
    BOOST_TEST(rs[0].query.radius.exact_text() == "1");
    BOOST_TEST(rs[1].ok);
    BOOST_TEST(rs[1].line == 2u);
    BOOST_TEST(texts(rs[1].query.s) == (std::vector<std::string>{"1", "2", "3"}));
    BOOST_TEST(texts(rs[1].query.l) == (std::vector<std::string>{"4", "5", "6"}));
    BOOST_TEST(texts(rs[1].query.center) == (std::vector<std::string>{"7", "8", "9"}));
    BOOST_TEST(rs[1].query.radius.exact_text() == "1/2");
}

BOOST_AUTO_TEST_CASE(separators) {
    for (const char* line : {"0.1,2,3,4,5,6", "0.1, 2, 3, 4, 5, 6", "0.1\t2\t3 4  5   6", "  0.1 ,2 , 3,4\t,\t5 6  ",
                             "0.1 2 3 4 5 6\r", "1/10,0x2,3,4,5,6"}) {
        const Record r = only(read_all_records(line));
        BOOST_TEST_INFO("line: " << line);
        BOOST_TEST(r.ok);
        BOOST_TEST(texts(r.query.s) == (std::vector<std::string>{"1/10", "2", "3"}));
        BOOST_TEST(texts(r.query.l) == (std::vector<std::string>{"4", "5", "6"}));
    }
}

BOOST_AUTO_TEST_CASE(comments_blank_lines_and_line_numbers) {
    auto rs = read_all_records("# header\n\n   \t\n  # indented comment 1 2 3\n1 2 3 4 5 6\n#\n2 2 3 4 5 6");
    BOOST_REQUIRE_EQUAL(rs.size(), 2u);
    BOOST_TEST(rs[0].line == 5u);
    BOOST_TEST(rs[1].line == 7u);  // last line without a newline is a record
    BOOST_TEST(rs[1].ok);
    BOOST_TEST(read_all_records("").empty());
    BOOST_TEST(read_all_records("\n\n# only comments\n").empty());
}

BOOST_AUTO_TEST_CASE(crlf_and_bom) {
    auto rs = read_all_records("\xEF\xBB\xBF# comment\r\n1 2 3 4 5 6\r\n\r\n2,2,3,4,5,6\r\n");
    BOOST_REQUIRE_EQUAL(rs.size(), 2u);
    BOOST_TEST(rs[0].ok);
    BOOST_TEST(rs[0].line == 2u);
    BOOST_TEST(rs[1].ok);
    BOOST_TEST(rs[1].line == 4u);
    BOOST_TEST(rs[1].query.l[2].exact_text() == "6");
    // A BOM directly before data on line 1.
    BOOST_TEST(only(read_all_records("\xEF\xBB\xBF" "1 2 3 4 5 6")).ok);
    // A BOM is only skipped at the start of the input.
    auto two = read_all_records("1 2 3 4 5 6\n\xEF\xBB\xBF" "1 2 3 4 5 6\n");
    BOOST_REQUIRE_EQUAL(two.size(), 2u);
    BOOST_TEST(two[0].ok);
    BOOST_TEST(two[1].error == "line 2: field 1 (sx) '\\xef\\xbb\\xbf1': not a number");
    // A partial BOM is ordinary bytes.
    BOOST_TEST(only(read_all_records("\xEF\xBB")).error == "line 1: expected 6 or 10 fields (sx sy sz lx ly lz [cx cy cz r]), got 1");
}

BOOST_AUTO_TEST_CASE(error_messages) {
    expect_error("1 2 3 4 5 6 7\n", "line 1: expected 6 or 10 fields (sx sy sz lx ly lz [cx cy cz r]), got 7");
    expect_error("\n\n1 2 3 4 5\n", "line 3: expected 6 or 10 fields (sx sy sz lx ly lz [cx cy cz r]), got 5");
    expect_error("1 2 3 4 5 6 7 8 9 10 11 12 13\n", "line 1: expected 6 or 10 fields (sx sy sz lx ly lz [cx cy cz r]), got 13");
    expect_error("1 2 3 abc 5 6\n", "line 1: field 4 (lx) 'abc': not a number");
    expect_error("1 2 3 4 5 6 7 8 9 1/0\n", "line 1: field 10 (r) '1/0': division by zero");
    expect_error("1 2 3 4 5 nan\n", "line 1: field 6 (lz) 'nan': NaN is not a finite number");
    expect_error("1 2 3 4 5 1.5x\n", "line 1: field 6 (lz) '1.5x': unexpected 'x' at position 4");
    expect_error("1,,3,4,5,6\n", "line 1: field 2 (sy) '': empty field");
    expect_error(",2,3,4,5,6\n", "line 1: field 1 (sx) '': empty field");
    expect_error("1,2,3,4,5,\n", "line 1: field 6 (lz) '': empty field");
    expect_error("1 2 3 4 5 , \n", "line 1: field 6 (lz) '': empty field");
    expect_error("1 2 3 4 5 6 # trailing comment\n", "line 1: expected 6 or 10 fields (sx sy sz lx ly lz [cx cy cz r]), got 9");
    expect_error(std::string("1 2 3\0 4 5 6\n", 13), "line 1: NUL byte at column 6");
    expect_error(std::string("# comment \0\n", 12), "line 1: NUL byte at column 11");
    expect_error("1 2 3 4 5 \x01\n", "line 1: field 6 (lz) '\\x01': not a number");
    // A long field is quoted shortened.
    expect_error("1 2 3 4 5 " + std::string(50, '9') + "x\n",
                 "line 1: field 6 (lz) '" + std::string(32, '9') + "...': unexpected 'x' at position 51");
}

BOOST_AUTO_TEST_CASE(errors_do_not_stop_reading) {
    auto rs = read_all_records("1 2 3 4 5 6\nbad\n1 2 3 4 5 6\n");
    BOOST_REQUIRE_EQUAL(rs.size(), 3u);
    BOOST_TEST(rs[0].ok);
    BOOST_TEST(!rs[1].ok);
    BOOST_TEST(rs[1].error == "line 2: expected 6 or 10 fields (sx sy sz lx ly lz [cx cy cz r]), got 1");
    BOOST_TEST(rs[2].ok);
    BOOST_TEST(rs[2].line == 3u);
}

BOOST_AUTO_TEST_CASE(long_lines_and_fields) {
    // A 10 MiB line of blanks between valid fields is one valid record.
    std::string pad(10u << 20, ' ');
    auto rs = read_all_records("1" + pad + "2 3 4 5 6\n7 8 9 10 11 12\n");
    BOOST_REQUIRE_EQUAL(rs.size(), 2u);
    BOOST_TEST(rs[0].ok);
    BOOST_TEST(rs[1].ok);
    BOOST_TEST(rs[1].line == 2u);
    // A field of max_number_chars digits is accepted; one more is "too long".
    std::string longest = std::string(max_number_chars - 1, '0') + "3";  // small value, longest field
    BOOST_TEST(only(read_all_records("1 2 3 4 5 " + longest)).ok);
    const Record r = only(read_all_records("1 2 3 4 5 " + longest + "3333"));
    BOOST_TEST(!r.ok);
    BOOST_TEST(r.error.find("line 1: field 6 (lz) '") == 0u);
    BOOST_TEST(r.error.find("number too long") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(reader_streams) {
    std::istringstream in("1 2 3 4 5 6\n#c\nx\n");
    RecordReader reader(in);
    Record r;
    BOOST_TEST(reader.next(r));
    BOOST_TEST(r.ok);
    BOOST_TEST(reader.next(r));
    BOOST_TEST(!r.ok);
    BOOST_TEST(r.line == 3u);
    BOOST_TEST(!reader.next(r));
    BOOST_TEST(reader.lines_read() == 3u);
}

BOOST_AUTO_TEST_CASE(record_from_fields_direct) {
    Record r = record_from_fields({"1", "2", "3", "4", "5", "6"}, 9);
    BOOST_TEST(r.ok);
    BOOST_TEST(r.line == 9u);
    Record e = record_from_fields({"1", "2"}, 4);
    BOOST_TEST(e.error == "line 4: expected 6 or 10 fields (sx sy sz lx ly lz [cx cy cz r]), got 2");
}

// ---------------------------------------------------------------- writers

BOOST_AUTO_TEST_CASE(number_text) {
    BOOST_TEST(hex_double(std::sqrt(0.5)) == "0x1.6a09e667f3bcdp-1");
    BOOST_TEST(hex_double(0.0) == "0x0p+0");
    BOOST_TEST(hex_double(-0.0) == "-0x0p+0");
    BOOST_TEST(hex_double(3.0) == "0x1.8p+1");
    BOOST_TEST(hex_double(0x1p-1074) == "0x0.0000000000001p-1022");
    BOOST_TEST(shortest_decimal(0.1) == "0.1");
    BOOST_TEST(shortest_decimal(std::sqrt(0.5)) == "0.7071067811865476");
    BOOST_TEST(shortest_decimal(0.0) == "0");
    BOOST_TEST(shortest_decimal(-0.0) == "-0");
    BOOST_TEST(shortest_decimal(1e22) == "1e+22");
    BOOST_TEST(shortest_decimal(0x1p-1074) == "5e-324");
}

// write_shortest_decimal (Dragonbox digits, libstdc++'s layout) against
// std::to_chars, an independent implementation (libstdc++'s Ryu): random bit
// patterns (every exponent, subnormals), random integers and short decimals
// (the fixed/scientific boundary, E in [0, 5], values past 2^53), each side
// of every power of ten, and hand-picked values of each layout.
BOOST_AUTO_TEST_CASE(shortest_decimal_matches_to_chars) {
    char a[64], b[64];
    long checked = 0;
    auto check = [&](double d) {
        if (!std::isfinite(d)) return;
        const std::string mine(a, core::write_shortest_decimal(a, d));
        const std::string ref(b, std::to_chars(b, b + sizeof b, d).ptr);
        ++checked;
        if (mine != ref) BOOST_TEST(mine == ref, "d = " << hex_double(d));
    };
    for (double d : {0.0, -0.0, 1.0, -1.0, 0.5, 1e5, 1e4, 123456.0, 1234567.0, 1e-4, 1e-5, 1.5e-4, 1.5e-5,
                     0.001234, 1e21, 1e22, 1e23, 9007199254740992.0, 9007199254740993.0, 123456789012345680.0,
                     12300000000000001048576.0, 1.7976931348623157e308, 2.2250738585072014e-308, 0x1p-1074,
                     0x1.fffffffffffffp+1023, 5e-324, 4.9406564584124654e-324, 0.1, 0.2, 0.3, 2.0 / 3.0})
        check(d), check(-d);
    std::mt19937_64 rng(alhazen_test::test_seed("shortest_decimal_matches_to_chars", 20261215));
    const long n = alhazen_test::iterations(400000);
    for (long i = 0; i < n; ++i) {
        const std::uint64_t bits = rng();
        double d;
        std::memcpy(&d, &bits, sizeof d);
        check(d);
        check(static_cast<double>(rng() >> (rng() % 64)));                         // integers of every size
        check(static_cast<double>(rng() % 100000000) * std::pow(10.0, static_cast<int>(rng() % 30) - 15));
        check(std::nextafter(std::pow(10.0, static_cast<int>(rng() % 600) - 300), (rng() & 1) ? 0.0 : HUGE_VAL));
    }
    for (int e = -325; e <= 308; ++e) {
        const double t = std::pow(10.0, e);
        check(t), check(std::nextafter(t, 0.0)), check(std::nextafter(t, HUGE_VAL));
    }
    BOOST_TEST(checked > 3 * n);  // random bit patterns include a few non-finite values
}

BOOST_AUTO_TEST_CASE(json_escaping) {
    BOOST_TEST(json_quote("a\"b\\c\n\t\x01") == "\"a\\\"b\\\\c\\n\\t\\u0001\"");
    BOOST_TEST(json_quote("caf\xc3\xa9") == "\"caf\xc3\xa9\"");          // valid UTF-8 kept
    BOOST_TEST(json_quote("x\xff" "y") == "\"x\xEF\xBF\xBDy\"");         // invalid byte -> U+FFFD
    BOOST_TEST(json_quote("\xc3") == "\"\xEF\xBF\xBD\"");                 // truncated sequence
    BOOST_TEST(json_quote("\xed\xa0\x80") == "\"\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD\"");  // surrogate
    JsonObject o;
    o.add_uint("a", 1).add_int("b", -2).add_bool("c", true).add_string("d", "x").add_string_array("e", {"p", "q"});
    BOOST_TEST(o.str() == "{\"a\":1,\"b\":-2,\"c\":true,\"d\":\"x\",\"e\":[\"p\",\"q\"]}");
    BOOST_TEST(JsonObject().str() == "{}");
    BOOST_TEST(error_json(7, "line 7: bad") == "{\"line\":7,\"status\":\"error\",\"message\":\"line 7: bad\"}");
}

namespace {

Result reflecting_result() {
    Result r;
    r.classification.status = Status::reflects;
    r.classification.flags.set(Flag::grazing);
    r.classification.flags.set(Flag::receiver_on_sphere);
    r.n = {0.6, 0.8, 0.0};
    r.enclosure = {Enclosure{"3/5", "3/5"}, Enclosure{"4/5", "4/5"}, Enclosure{"0", "0"}};
    r.n_exact = true;
    return r;
}

}  // namespace

BOOST_AUTO_TEST_CASE(result_json_fields_in_order) {
    Result r = reflecting_result();
    BOOST_TEST(result_json(3, r, true) ==
               "{\"line\":3,\"status\":\"reflects\",\"flags\":[\"receiver_on_sphere\",\"grazing\"],"
               "\"n\":[\"0x1.3333333333333p-1\",\"0x1.999999999999ap-1\",\"0x0p+0\"],"
               "\"n_decimal\":[\"0.6\",\"0.8\",\"0\"],"
               "\"enclosure\":[[\"3/5\",\"3/5\"],[\"4/5\",\"4/5\"],[\"0\",\"0\"]],\"exact\":true}");
    BOOST_TEST(result_json(3, r, false) ==
               "{\"line\":3,\"status\":\"reflects\",\"flags\":[\"receiver_on_sphere\",\"grazing\"],"
               "\"n\":[\"0x1.3333333333333p-1\",\"0x1.999999999999ap-1\",\"0x0p+0\"],"
               "\"n_decimal\":[\"0.6\",\"0.8\",\"0\"]}");
    r.has_algebraic = true;
    r.algebraic = AlgebraicDescription{"quartic_factor", {"-1", "0", "2"}, "0x1p-1", "1", "x from eq. (7)"};
    BOOST_TEST(result_json(3, r, true).find(",\"exact\":true,\"algebraic\":{\"kind\":\"quartic_factor\","
                                            "\"factor\":[\"-1\",\"0\",\"2\"],\"interval\":[\"0x1p-1\",\"1\"],"
                                            "\"x\":\"x from eq. (7)\"}}") != std::string::npos);
    Result s;
    s.classification.status = Status::shadowed;
    s.classification.flags.set(Flag::antiparallel);
    s.n = {1.0, 2.0, 3.0};  // ignored: not reflects
    BOOST_TEST(result_json(12, s, true) == "{\"line\":12,\"status\":\"shadowed\",\"flags\":[\"antiparallel\"]}");
    BOOST_TEST(classification_json(4, s.classification) ==
               "{\"line\":4,\"status\":\"shadowed\",\"flags\":[\"antiparallel\"]}");
}

BOOST_AUTO_TEST_CASE(csv_rows) {
    BOOST_TEST(csv_cell("plain") == "plain");
    BOOST_TEST(csv_cell("a,b") == "\"a,b\"");
    BOOST_TEST(csv_cell("say \"hi\"") == "\"say \"\"hi\"\"\"");
    BOOST_TEST(csv_cell("two\nlines") == "\"two\nlines\"");
    BOOST_TEST(csv_header({"line"}, result_csv_columns()) ==
               "line,status,flags,n_x,n_y,n_z,n_decimal_x,n_decimal_y,n_decimal_z,enclosure_x_lo,enclosure_x_hi,"
               "enclosure_y_lo,enclosure_y_hi,enclosure_z_lo,enclosure_z_hi,exact,algebraic_kind,algebraic_factor,"
               "algebraic_lo,algebraic_hi,algebraic_x,message");
    const std::size_t cols = result_csv_columns().size();
    CsvRow a;
    append_result_cells(a, reflecting_result(), true);
    BOOST_TEST(a.size() == cols);
    BOOST_TEST(a.str() ==
               "reflects,receiver_on_sphere|grazing,0x1.3333333333333p-1,0x1.999999999999ap-1,0x0p+0,0.6,0.8,0,"
               "3/5,3/5,4/5,4/5,0,0,true,,,,,,");
    CsvRow b;
    append_result_cells(b, reflecting_result(), false);
    BOOST_TEST(b.size() == cols);
    Result s;
    s.classification.status = Status::invalid;
    s.classification.flags.set(Flag::bad_radius);
    CsvRow c;
    append_result_cells(c, s, true);
    BOOST_TEST(c.size() == cols);
    BOOST_TEST(c.str() == "invalid,bad_radius" + std::string(cols - 2, ','));
    CsvRow e;
    e.add("5");
    append_error_cells(e, "line 5: field 1 (sx) 'a,b': not a number", cols);
    BOOST_TEST(e.size() == cols + 1);
    BOOST_TEST(e.str() == "5,error" + std::string(cols - 1, ',') + "\"line 5: field 1 (sx) 'a,b': not a number\"");
    CsvRow k;
    append_classification_cells(k, s.classification);
    BOOST_TEST(k.size() == classification_csv_columns().size());
    BOOST_TEST(k.str() == "invalid,bad_radius,");
}

// ------------------------------------------------------------ CSV header

BOOST_AUTO_TEST_CASE(csv_header_first_line_is_skipped) {
    for (const char* header : {"sx,sy,sz,lx,ly,lz", "SX, SY, SZ, LX, LY, LZ", "s_x,s_y,s_z,l_x,l_y,l_z",
                               "S.x S.y S.z L.x L.y L.z", "\"sx\",\"sy\",\"sz\",\"lx\",\"ly\",\"lz\"",
                               "sx,sy,sz,lx,ly,lz,cx,cy,cz,r", "s_x,s_y,s_z,l_x,l_y,l_z,c_x,c_y,c_z,radius",
                               "  Sx\tsY , sz,lx,ly,lz,CX,cy,cz,R\r"}) {
        BOOST_TEST_INFO("header: " << header);
        auto rs = read_all_records(std::string(header) + "\n2,0,0,0,2,0\n");
        BOOST_REQUIRE_EQUAL(rs.size(), 1u);
        BOOST_TEST(rs[0].ok);
        BOOST_TEST(rs[0].line == 2u);  // line numbers still count the header
        BOOST_TEST(texts(rs[0].query.s) == (std::vector<std::string>{"2", "0", "0"}));
    }
    // After a BOM and comments / blank lines, still the first record line.
    auto rs = read_all_records("\xEF\xBB\xBF# made by a script\n\nsx,sy,sz,lx,ly,lz\n2 0 0 0 2 0\n");
    BOOST_REQUIRE_EQUAL(rs.size(), 1u);
    BOOST_TEST(rs[0].ok);
    BOOST_TEST(rs[0].line == 4u);
    // A header alone is no record.
    BOOST_TEST(read_all_records("sx,sy,sz,lx,ly,lz\n").empty());
    // Directly after a BOM, with CRLF line ends, and as the last line without a newline.
    auto bom = read_all_records("\xEF\xBB\xBFsx,sy,sz,lx,ly,lz\r\n2 0 0 0 2 0\r\n");
    BOOST_REQUIRE_EQUAL(bom.size(), 1u);
    BOOST_TEST(bom[0].ok);
    BOOST_TEST(bom[0].line == 2u);
    BOOST_TEST(read_all_records("sx sy sz lx ly lz").empty());
}

BOOST_AUTO_TEST_CASE(csv_header_elsewhere_is_an_error_record) {
    const std::string later = "line 2: a CSV header line (sx,sy,sz,...) is accepted only as the first line, before any record";
    auto rs = read_all_records("2 0 0 0 2 0\nsx,sy,sz,lx,ly,lz\n2 0 0 0 2 0\n");
    BOOST_REQUIRE_EQUAL(rs.size(), 3u);
    BOOST_TEST(rs[0].ok);
    BOOST_TEST(!rs[1].ok);
    BOOST_TEST(rs[1].error == later);
    BOOST_TEST(rs[2].ok);
    // A second header after the first.
    auto two = read_all_records("sx,sy,sz,lx,ly,lz\nsx,sy,sz,lx,ly,lz\n");
    BOOST_REQUIRE_EQUAL(two.size(), 1u);
    BOOST_TEST(two[0].error == later);
    // After an error record (the first line was not a header).
    auto err = read_all_records("x\nsx,sy,sz,lx,ly,lz\n");
    BOOST_REQUIRE_EQUAL(err.size(), 2u);
    BOOST_TEST(err[1].error == later);
    // Not headers: wrong order, a wrong name, 9 names, a name with extra letters.
    expect_error("sy,sx,sz,lx,ly,lz\n", "line 1: field 1 (sx) 'sy': not a number");
    expect_error("sx,sy,sz,lx,ly,foo\n", "line 1: field 1 (sx) 'sx': not a number");
    expect_error("sx,sy,sz,lx,ly,lz,cx,cy,cz\n", "line 1: expected 6 or 10 fields (sx sy sz lx ly lz [cx cy cz r]), got 9");
    expect_error("sxx,sy,sz,lx,ly,lz\n", "line 1: field 1 (sx) 'sxx': not a number");
    expect_error("s__x,sy,sz,lx,ly,lz\n", "line 1: field 1 (sx) 's__x': not a number");
    BOOST_TEST(is_header_fields({"sx", "sy", "sz", "lx", "ly", "lz"}, 6));
    BOOST_TEST(!is_header_fields({"sx", "sy", "sz", "lx", "ly", "lz"}, 5));
    BOOST_TEST(!is_header_fields({"sx", "sy", "sz", "lx", "ly", "lz", "cx", "cy", "cz", "rr"}, 10));
}

// ----------------------------------------------------------- number modes

BOOST_AUTO_TEST_CASE(reader_number_mode) {
    const std::string line = "1.2299020657879887 0.1 -3 1/3 0x1.8p+1 2.5\n";
    const Record e = only(read_all_records(line));
    BOOST_TEST_REQUIRE(e.ok);
    BOOST_TEST(!e.query.s[0].is_double());  // the exact decimal rational
    BOOST_TEST(!e.query.s[1].is_double());
    const Record d = only(read_all_records(line, NumberMode::binary64));
    BOOST_TEST_REQUIRE(d.ok);
    BOOST_TEST(is_double_query(d.query));
    BOOST_TEST(d.query.s[0].as_double() == 1.2299020657879887);
    BOOST_TEST(d.query.s[1].as_double() == 0.1);
    BOOST_TEST(d.query.s[2].as_double() == -3.0);
    BOOST_TEST(d.query.l[0].as_double() == 0x1.5555555555555p-2);  // 1/3 rounded to nearest
    BOOST_TEST(d.query.l[1].as_double() == 3.0);
    // The reader's mode is settable between records.
    std::istringstream in(line + line);
    RecordReader reader(in);
    BOOST_TEST((reader.number_mode() == NumberMode::exact));
    Record r;
    BOOST_TEST(reader.next(r));
    BOOST_TEST(!is_double_query(r.query));
    reader.set_number_mode(NumberMode::binary64);
    BOOST_TEST(reader.next(r));
    BOOST_TEST(is_double_query(r.query));
    // Overflow names the line, the field and the reason.
    const Record o = only(read_all_records("1 2 3 4 5 6 7 8 9 1e309\n", NumberMode::binary64));
    BOOST_TEST(!o.ok);
    BOOST_TEST(o.error.find("line 1: field 10 (r) '1e309': the value overflows binary64") == 0u);
    // In exact mode 1e309 is a valid (huge) radius.
    BOOST_TEST(only(read_all_records("1 2 3 4 5 6 7 8 9 1e309\n")).ok);
    // Syntax errors are the same in both modes.
    expect_error("1 2 3 4 5 1.5x\n", "line 1: field 6 (lz) '1.5x': unexpected 'x' at position 4");
    BOOST_TEST(only(read_all_records("1 2 3 4 5 1.5x\n", NumberMode::binary64)).error ==
               "line 1: field 6 (lz) '1.5x': unexpected 'x' at position 4");
    BOOST_TEST(record_from_fields({"0.1", "2", "3", "4", "5", "6"}, 1, NumberMode::binary64).query.s[0].is_double());
}

// ---------------------------------------------------------------- infinities

BOOST_AUTO_TEST_CASE(infinity_text) {
    BOOST_TEST(hex_double(HUGE_VAL) == "Infinity");
    BOOST_TEST(hex_double(-HUGE_VAL) == "-Infinity");
    BOOST_TEST(shortest_decimal(HUGE_VAL) == "Infinity");
    BOOST_TEST(shortest_decimal(-HUGE_VAL) == "-Infinity");
    BOOST_TEST(hex_double(DBL_MAX) == "0x1.fffffffffffffp+1023");  // finite extremes unchanged
    BOOST_TEST(shortest_decimal(-DBL_MAX) == "-1.7976931348623157e+308");
    Result r;
    r.classification.status = Status::reflects;
    r.n = {HUGE_VAL, -HUGE_VAL, 1.5};
    BOOST_TEST(result_json(1, r, false) ==
               "{\"line\":1,\"status\":\"reflects\",\"flags\":[],\"n\":[\"Infinity\",\"-Infinity\",\"0x1.8p+0\"],"
               "\"n_decimal\":[\"Infinity\",\"-Infinity\",\"1.5\"]}");
    CsvRow row;
    append_result_cells(row, r, false);
    BOOST_TEST(row.str().find("reflects,,Infinity,-Infinity,0x1.8p+0,Infinity,-Infinity,1.5,") == 0u);
    // The allocation-free dataset writer writes the same texts (it wrote +inf as "0x1p+1024").
    for (double v : {HUGE_VAL, -HUGE_VAL, static_cast<double>(NAN), DBL_MAX, -0x1p-1074}) {
        char buf[40];
        const std::string h(buf, datasets::write_hex_double(buf, v));
        const std::string d(buf, datasets::write_shortest_decimal(buf, v));
        BOOST_TEST_INFO("value " << v);
        BOOST_TEST(h == hex_double(v));
        BOOST_TEST(d == shortest_decimal(v));
    }
    BOOST_TEST(hex_double(NAN) == "NaN");
}

namespace {

// A query whose reflection point lies beyond the binary64 range (by hand).
// A visible N has N_x - C_x <= max(S_x - C_x, L_x - C_x) (in the plane of
// S-C and L-C, a direction of larger x than both would be hidden from one
// of them), so binary64 inputs never give an infinite N; exact-mode inputs
// beyond DBL_MAX do: C = 0, R = 10^350, S = (2 10^350, 0, 0), L = (0, 2
// 10^350, 0) reflect at N = R (sqrt(2)/2, sqrt(2)/2, 0) ~ 7.07e349, so N_x
// and N_y round to +infinity and N_z = 0 exactly; `sign` = -1 mirrors S and
// L through C (N_x = N_y = -infinity).
Query overflowing_query(double sign) {
    auto num = [](const std::string& t) {
        NumberParse p = parse_number(t);
        BOOST_REQUIRE(p.ok);
        return p.value;
    };
    const std::string m = sign < 0 ? "-" : "";
    Query q;
    q.s = {num(m + "2e350"), Number(0.0), Number(0.0)};
    q.l = {Number(0.0), num(m + "2e350"), Number(0.0)};
    q.center = {Number(0.0), Number(0.0), Number(0.0)};
    q.radius = num("1e350");
    return q;
}

bool python3_available() { return std::system("python3 -c 1 >/dev/null 2>&1") == 0; }

std::string run_capture(const std::string& cmd) {
    std::string out;
    if (FILE* f = ::popen(cmd.c_str(), "r")) {
        char buf[512];
        std::size_t n;
        while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
        ::pclose(f);
    }
    return out;
}

}  // namespace

BOOST_AUTO_TEST_CASE(overflowing_n_is_written_as_infinity_and_reads_back) {
    for (double sign : {1.0, -1.0}) {
        const Query q = overflowing_query(sign);
        const Result e = solve_exact(q);
        BOOST_TEST_REQUIRE(static_cast<int>(e.classification.status) == static_cast<int>(Status::reflects));
        BOOST_TEST(std::isinf(e.n[0]));
        BOOST_TEST(std::isinf(e.n[1]));
        BOOST_TEST(std::signbit(e.n[0]) == (sign < 0));
        BOOST_TEST(e.n[2] == 0.0);
        BOOST_TEST(!e.n_exact);
        // The enclosure keeps finite exact bounds: exact numbers that overflow binary64.
        for (const std::string& t : {e.enclosure[0].lo.text(), e.enclosure[0].hi.text()}) {
            BOOST_TEST_INFO("endpoint " << t);
            BOOST_TEST(parse_number(t).ok);
            BOOST_TEST(parse_number(t, NumberMode::binary64).error.find("the value overflows binary64") == 0u);
        }
        BOOST_TEST(e.enclosure[2].lo == "0");
        // The certified path agrees (non-binary64 inputs: the exact path).
        const Result c = solve_certified(q);
        BOOST_TEST(std::memcmp(c.n.data(), e.n.data(), sizeof e.n) == 0);
        BOOST_TEST(c.enclosure[0].lo == e.enclosure[0].lo);
        const std::string json = result_json(1, e, true);
        BOOST_TEST(json.find(sign > 0 ? "\"n\":[\"Infinity\"," : "\"n\":[\"-Infinity\",") != std::string::npos);
        BOOST_TEST(json.find(sign > 0 ? "\"n_decimal\":[\"Infinity\"," : "\"n_decimal\":[\"-Infinity\",") !=
                   std::string::npos);
    }
    // Python reads the JSON Lines and CSV output back as +-inf (json, csv,
    // float(), float.fromhex()); pandas when installed.
    if (!python3_available()) {
        BOOST_TEST_MESSAGE("python3 not found: the read-back check is skipped");
        return;
    }
    char tmpl[] = "/tmp/alhazen_inf_XXXXXX";
    BOOST_TEST_REQUIRE(::mkdtemp(tmpl) != nullptr);
    const std::string dir = tmpl;
    {
        std::ofstream j(dir + "/out.jsonl"), c(dir + "/out.csv");
        c << csv_header({"line"}, result_csv_columns()) << "\n";
        for (double sign : {1.0, -1.0}) {
            const Result e = solve_exact(overflowing_query(sign));
            j << result_json(sign > 0 ? 1 : 2, e, true) << "\n";
            CsvRow row;
            row.add(sign > 0 ? "1" : "2");
            append_result_cells(row, e, true);
            c << row.str() << "\n";
        }
    }
    {
        std::ofstream py(dir + "/read.py");
        py << "import csv, json, math, sys\n"
              "d = sys.argv[1]\n"
              "for line in open(d + '/out.jsonl'):\n"
              "    o = json.loads(line)\n"
              "    print('json', o['line'], float.fromhex(o['n'][0]), float(o['n_decimal'][0]),\n"
              "          math.isfinite(float.fromhex(o['n'][2])))\n"
              "for row in csv.DictReader(open(d + '/out.csv', newline='')):\n"
              "    print('csv', row['line'], float.fromhex(row['n_x']), float(row['n_decimal_x']))\n"
              "try:\n"
              "    import pandas\n"
              "except ImportError:\n"
              "    print('pandas missing')\n"
              "else:\n"
              "    t = pandas.read_csv(d + '/out.csv')\n"
              "    print('pandas', list(t['n_decimal_x']))\n";
    }
    const std::string out = run_capture("python3 '" + dir + "/read.py' '" + dir + "' 2>&1");
    std::system(("rm -rf '" + dir + "'").c_str());
    BOOST_TEST_MESSAGE("python3 output:\n" << out);
    BOOST_TEST(out.find("json 1 inf inf True\n") != std::string::npos);
    BOOST_TEST(out.find("json 2 -inf -inf True\n") != std::string::npos);
    BOOST_TEST(out.find("csv 1 inf inf\n") != std::string::npos);
    BOOST_TEST(out.find("csv 2 -inf -inf\n") != std::string::npos);
    BOOST_TEST((out.find("pandas missing") != std::string::npos || out.find("pandas [inf, -inf]") != std::string::npos));
}
