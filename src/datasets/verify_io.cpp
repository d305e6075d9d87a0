// Inputs of `verify`: see verify_io.hpp for the line limit, the results
// format and the matching rules.
// Degenerate cases: CRLF line ends, blank and '#' lines, NUL bytes (a line
// of NULs is just an unreadable line), a last line without '\n', a line
// longer than the limit (skipped in bounded memory, reported), a reflects
// answer without three numbers (unparsable), answers for indices absent
// from the dataset (extra), out-of-order and duplicated indices (counted),
// a dataset whose indices do not ascend (an input error with indexed
// answers), dataset lines that are not records (reported with their line
// number).
#include "datasets/verify_io.hpp"

#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>

#include "alhazen/alhazen.hpp"
#include "datasets/fast_format.hpp"
#include "datasets/json_read.hpp"
#include "formats/csv_reader.hpp"
#include "formats/json_writer.hpp"

namespace alhazen::datasets {

namespace {

// Returns true with the value of answer coordinate `t`: what strtod reads
// whole, but read by the one number parser (parse_double_text: finite hex
// and decimal numbers, -0 kept); the words inf, infinity, nan and nan(...)
// in any case with an optional sign, and a number beyond the binary64
// range (+-infinity, as strtod), are kept as answers with infinite error.
bool answer_coordinate(const std::string& t, double& out) {
    if (t.empty() || t.size() > 1000) return false;
    if (parse_double_text(t, out)) return true;
    std::string_view u = t;
    const bool neg = u[0] == '-';
    if (u[0] == '+' || u[0] == '-') u.remove_prefix(1);
    std::string w(u);
    for (char& c : w) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const double inf = neg ? -HUGE_VAL : HUGE_VAL;
    if (w == "inf" || w == "infinity") return out = inf, true;
    bool nan_word = w == "nan";
    if (!nan_word && w.size() >= 5 && w.compare(0, 4, "nan(") == 0 && w.back() == ')') {
        nan_word = true;
        for (std::size_t i = 4; i + 1 < w.size(); ++i)
            nan_word = nan_word && (std::isalnum(static_cast<unsigned char>(w[i])) || w[i] == '_');
    }
    if (nan_word) return out = std::copysign(std::numeric_limits<double>::quiet_NaN(), neg ? -1.0 : 1.0), true;
    const NumberParse p = parse_number(u, NumberMode::binary64);
    if (!p.ok && p.error.find("overflows") != std::string::npos) return out = inf, true;
    return false;
}

bool status_word(const std::string& w, Answer::Kind& k) {
    if (w == "reflects") return k = Answer::Kind::reflects, true;
    if (w == "shadowed") return k = Answer::Kind::shadowed, true;
    if (w == "invalid") return k = Answer::Kind::invalid, true;
    if (w == "none" || w == "no_reflection") return k = Answer::Kind::none, true;
    return false;
}

bool all_digits(const std::string& s) {
    if (s.empty() || s.size() > 19) return false;  // < 10^19 < 2^64: no overflow
    for (char c : s)
        if (c < '0' || c > '9') return false;
    return true;
}

void strip(std::string& s) {
    while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
}

// Two answers say the same thing (same status; same bits of N when reflecting, -0 == +0, NaN == NaN).
bool same_answer(const Answer& a, const Answer& b) {
    if (a.kind != b.kind) return false;
    if (a.kind == Answer::Kind::unparsable) return a.text == b.text;
    if (a.kind != Answer::Kind::reflects) return true;
    for (int i = 0; i < 3; ++i) {
        if (std::isnan(a.n[i]) && std::isnan(b.n[i])) continue;
        if (!(a.n[i] == b.n[i])) return false;
    }
    return true;
}

}  // namespace

LineReader::Status LineReader::next(std::string& line) {
    line.clear();
    if (done_) return Status::end;
    bool too_long = false, any = false;
    for (;;) {
        if (pos_ == end_) {
            long got = fill_(buf_.data(), buf_.size());
            if (got < 0) {
                done_ = true;
                return Status::error;
            }
            if (got == 0) {
                done_ = true;
                if (!any) return Status::end;
                ++line_no_;
                return too_long ? Status::too_long : Status::line;
            }
            pos_ = 0;
            end_ = static_cast<std::size_t>(got);
        }
        any = true;
        const char* start = buf_.data() + pos_;
        const void* nl = std::memchr(start, '\n', end_ - pos_);
        const std::size_t take = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - start) : end_ - pos_;
        if (!too_long) {
            if (line.size() + take > limit_) {
                too_long = true;
                line.append(start, std::min<std::size_t>(take, limit_ - line.size()));
                line.resize(std::min<std::size_t>(line.size(), 64));
                line.shrink_to_fit();
            } else {
                line.append(start, take);
            }
        }
        pos_ += take;
        if (nl) {
            ++pos_;
            ++line_no_;
            return too_long ? Status::too_long : Status::line;
        }
    }
}

LineReader::Fill istream_fill(std::istream& in) {
    return [&in](char* buf, std::size_t n) -> long {
        if (in.bad()) return -1;
        in.read(buf, static_cast<std::streamsize>(n));
        long got = static_cast<long>(in.gcount());
        if (got == 0 && in.bad()) return -1;
        return got;
    };
}

bool DatasetReader::next(DatasetRecord& rec, std::string& line, bool& ok, std::string& error) {
    std::uint64_t line_no = 0;
    if (!next_line(line, line_no, ok, error)) return false;
    if (ok) ok = parse(line, line_no, rec, error);
    return true;
}

bool DatasetReader::next_line(std::string& line, std::uint64_t& line_no, bool& ok, std::string& error) {
    ok = true;
    for (;;) {
        LineReader::Status s = lines_.next(line);
        if (s == LineReader::Status::end) return false;
        line_no = lines_.line_number() + (s == LineReader::Status::error);
        if (s == LineReader::Status::error) {
            ok = false;
            error = "dataset line " + std::to_string(line_no) + ": read error";
            return true;
        }
        if (s == LineReader::Status::too_long) {
            ok = false;
            error = "dataset line " + std::to_string(line_no) + ": longer than the line limit of " +
                    std::to_string(line_limit) + " bytes (not a dataset record)";
            return true;
        }
        strip(line);
        if (line.empty()) continue;
        if (!started_) {
            started_ = true;
            if (line.rfind("schema,", 0) == 0) {
                csv_ = true;
                formats::split_csv_line(line, header_);
                if (!csv_parser_.header(line, error)) {
                    error = "dataset line " + std::to_string(line_no) + ": " + error;
                    ok = false;
                    return true;
                }
                continue;
            }
        }
        return true;
    }
}

bool DatasetReader::parse(const std::string& line, std::uint64_t line_no, DatasetRecord& rec, std::string& error,
                          bool want_enclosure) const {
    std::string why;
    const bool ok = csv_ ? csv_parser_.parse(line, rec, why) : parse_record_jsonl(line, rec, why, want_enclosure);
    if (!ok) error = "dataset line " + std::to_string(line_no) + ": " + why;
    return ok;
}

std::string DatasetReader::record_json(const std::string& line) const {
    if (!csv_) return line;  // a JSON object: parse_record_jsonl accepted it
    std::vector<std::string> cells;
    formats::split_csv_line(line, cells);
    std::string o = "{";
    for (std::size_t i = 0; i < cells.size() && i < header_.size(); ++i) {
        if (cells[i].empty()) continue;
        if (o.size() > 1) o += ',';
        o += formats::json_quote(header_[i]) + ":" + formats::json_quote(cells[i]);
    }
    return o + "}";
}

bool parse_answer_line(const std::string& raw, Answer& out, bool& has_index, std::uint64_t& index) {
    std::string line = raw;
    strip(line);
    std::size_t b = line.find_first_not_of(" \t");
    if (b == std::string::npos || line[b] == '#') return false;
    line = line.substr(b);
    out = Answer{};
    out.text = line;
    has_index = false;
    out.kind = Answer::Kind::unparsable;
    if (line[0] == '{') {
        JsonValue o;
        std::string err;
        if (!parse_json(line, o, err) || !o.is_object()) return true;
        if (const JsonValue* ix = o.find("index"); ix && ix->kind == JsonValue::Kind::number && all_digits(ix->text)) {
            has_index = true;
            index = std::stoull(ix->text);
        }
        if (const JsonValue* ln = o.find("line"); ln && ln->kind == JsonValue::Kind::number && all_digits(ln->text)) {
            out.has_seq = true;
            out.seq = std::stoull(ln->text);
        }
        const JsonValue* st = o.find("status");
        Answer::Kind k;
        if (!st || !st->is_string() || !status_word(st->text, k)) return true;
        if (k == Answer::Kind::reflects) {
            const JsonValue* n = o.find("n");
            if (!n || !n->is_array() || n->items.size() != 3) return true;
            for (std::size_t i = 0; i < 3; ++i) {
                const JsonValue& v = n->items[i];
                if ((!v.is_string() && v.kind != JsonValue::Kind::number) || !parse_double_text(v.text, out.n[i])) {
                    // A non-finite number is an answer with an infinite error, not an unreadable one.
                    if (v.text == "nan" || v.text == "NaN") {
                        out.n[i] = NAN;
                        continue;
                    }
                    if (v.text == "inf" || v.text == "-inf" || v.text == "+inf" || v.text == "Infinity" ||
                        v.text == "-Infinity") {
                        out.n[i] = v.text[0] == '-' ? -INFINITY : INFINITY;
                        continue;
                    }
                    return true;
                }
            }
        }
        out.kind = k;
        return true;
    }
    std::vector<std::string> tok;
    std::string cur;
    for (char c : line) {
        if (c == ' ' || c == '\t' || c == ',') {
            if (!cur.empty()) tok.push_back(cur), cur.clear();
        } else {
            cur.push_back(c);
        }
    }
    if (!cur.empty()) tok.push_back(cur);
    std::size_t p = 0;
    if (!tok.empty() && all_digits(tok[0])) {
        has_index = true;
        index = std::stoull(tok[0]);
        p = 1;
    }
    Answer::Kind k;
    if (p >= tok.size() || !status_word(tok[p], k)) return true;
    if (k == Answer::Kind::reflects) {
        if (tok.size() != p + 4) return true;
        for (int i = 0; i < 3; ++i) {
            const std::string& t = tok[p + 1 + static_cast<std::size_t>(i)];
            double v;
            if (!answer_coordinate(t, v)) return true;
            out.n[i] = v;  // NaN and infinities are kept: they count as infinite errors
        }
    } else if (tok.size() != p + 1) {
        // A status without N: nothing more, or three numbers (ignored, as a
        // program printing "%s %g %g %g" for every status writes them).
        if (tok.size() != p + 4) return true;
        for (std::size_t i = p + 1; i < tok.size(); ++i) {
            char* end = nullptr;
            if (tok[i].size() > 1000) return true;
            std::strtod(tok[i].c_str(), &end);
            if (end != tok[i].c_str() + tok[i].size()) return true;
        }
    }
    out.kind = k;
    return true;
}

bool ResultsReader::fetch() {
    std::string line;
    for (;;) {
        LineReader::Status s = lines_.next(line);
        if (s == LineReader::Status::end || s == LineReader::Status::error) {
            if (s == LineReader::Status::error && st_.read_error.empty())
                st_.read_error = "read error after answer line " + std::to_string(lines_.line_number());
            eof_ = true;
            return false;
        }
        bool has_index = false;
        std::uint64_t ix = 0;
        if (s == LineReader::Status::too_long) {
            ++st_.too_long;
            pending_ = Answer{};
            pending_.kind = Answer::Kind::unparsable;
            pending_.text = "<answer line " + std::to_string(lines_.line_number()) + " longer than " +
                            std::to_string(line_limit) + " bytes, starting '" + line + "'>";
        } else if (!parse_answer_line(line, pending_, has_index, ix)) {
            continue;
        }
        pending_.line = lines_.line_number();
        ++st_.lines;
        if (!mode_known_) {
            mode_known_ = true;
            st_.indexed = has_index;
        }
        have_pending_ = true;
        pending_index_ = ix;
        const bool readable = pending_.kind != Answer::Kind::unparsable;
        // The form: an unreadable line takes a position in a positional
        // stream; in an indexed stream it needs an index to be placed.
        pending_drop_ = false;
        pending_dup_ = false;
        if (readable && has_index != st_.indexed) {
            ++st_.mixed;
            pending_drop_ = true;
            return true;
        }
        if (st_.indexed && !has_index) {
            pending_drop_ = true;
            return true;
        }
        // Stream order: compare with the previous answer's index (or "line").
        const bool keyed = st_.indexed || pending_.has_seq;
        const std::uint64_t key = st_.indexed ? ix : pending_.seq;
        if (keyed) {
            if (have_prev_ && key == prev_key_) {
                ++st_.duplicates;
                if (!same_answer(pending_, prev_)) ++st_.contradicting;
                pending_dup_ = true;
                return true;
            }
            if (have_prev_ && key < prev_key_) ++st_.out_of_order;
            have_prev_ = true;
            prev_key_ = key;
            prev_ = pending_;
        }
        return true;
    }
}

void ResultsReader::drop_pending() {
    ++st_.extra;
    if (pending_.kind == Answer::Kind::unparsable) ++st_.unparsable_unmatched;
    have_pending_ = false;
}

void ResultsReader::check_record_order(std::uint64_t index) {
    if (have_record_ && index <= last_record_ && order_error_.empty())
        order_error_ = "the dataset's indices do not ascend (index " + std::to_string(index) + " after " +
                       std::to_string(last_record_) + "): indexed answers cannot be matched to it";
    have_record_ = true;
    last_record_ = index;
}

bool ResultsReader::take(std::uint64_t index, bool positional_too, Answer& out) {
    for (;;) {
        if (!have_pending_ && !eof_) fetch();
        if (!have_pending_) break;
        if (pending_dup_) {  // counted as a duplicate; takes no record
            have_pending_ = false;
            continue;
        }
        if (pending_drop_) {
            drop_pending();
            continue;
        }
        if (!st_.indexed) {
            if (!positional_too) return false;
            have_pending_ = false;
            out = pending_;
            return true;
        }
        if (pending_index_ < index) {  // an index no record has, or out of order
            drop_pending();
            continue;
        }
        break;
    }
    if (mode_known_ && st_.indexed) check_record_order(index);
    if (have_pending_ && st_.indexed && pending_index_ == index) {
        have_pending_ = false;
        out = pending_;
        return true;
    }
    return false;
}

Answer ResultsReader::answer_for(std::uint64_t index) {
    Answer a;
    if (take(index, true, a)) {
        ++st_.matched;
        return a;
    }
    Answer missing;
    missing.kind = Answer::Kind::missing;
    return missing;
}

void ResultsReader::skip_record(std::uint64_t index) {
    Answer a;
    if (take(index, false, a)) ++st_.ignored;
}

const MatchStats& ResultsReader::finish() {
    for (;;) {
        if (!have_pending_ && !eof_) fetch();
        if (!have_pending_) break;
        if (pending_dup_) {
            have_pending_ = false;
            continue;
        }
        drop_pending();
    }
    return st_;
}

bool parse_builtin(const std::string& name, Builtin& out) {
    if (name == "fast") return out = Builtin::fast, true;
    if (name == "seed") return out = Builtin::seed, true;
    if (name == "exact") return out = Builtin::exact, true;
    if (name == "certified") return out = Builtin::certified, true;
    return false;
}

std::string answer_text(Answer::Kind kind, const std::array<double, 3>& n) {
    std::string s = to_string(kind);
    if (kind == Answer::Kind::reflects) {
        char buf[40];
        for (double v : n) {
            char* e = write_hex_double(buf, v);
            s += ' ';
            s.append(buf, static_cast<std::size_t>(e - buf));
        }
    }
    return s;
}

std::string program_input_line(const DatasetRecord& rec, bool hex) {
    const DoubleQuery& q = rec.query;
    std::string s;
    char buf[40];
    auto put = [&](double v) {
        if (!s.empty()) s.push_back(' ');
        char* e = hex ? write_hex_double(buf, v) : write_shortest_decimal(buf, v);
        s.append(buf, static_cast<std::size_t>(e - buf));
    };
    for (double v : q.s) put(v);
    for (double v : q.l) put(v);
    for (double v : q.center) put(v);
    if (!rec.ellipsoid) {
        put(q.radius);
        return s;
    }
    for (const Number& a : rec.axes) {
        if (a.is_double()) {
            put(a.as_double());
        } else {
            s.push_back(' ');
            s += a.exact_text();
        }
    }
    return s;
}

}  // namespace alhazen::datasets
