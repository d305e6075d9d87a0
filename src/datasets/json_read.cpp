// Recursive-descent JSON reader (RFC 8259 grammar), see json_read.hpp.
// Handles: all escapes including surrogate pairs (a lone surrogate is an
// error), numbers validated against the grammar and kept as text, depth
// limit, trailing content after the value (error).
// FlatParser (JsonFlat) follows Parser step for step (the same white space,
// literals, number grammar, member and element loops, depth count) but
// stores views instead of copies; where Parser would unescape (a backslash)
// or fail, it gives up, so every text it accepts Parser accepts with the
// same tree.
#include "datasets/json_read.hpp"

#include <cctype>
#include <cstring>

namespace alhazen::datasets {

const JsonValue* JsonValue::find(std::string_view key) const noexcept {
    for (const auto& m : members)
        if (m.first == key) return &m.second;
    return nullptr;
}

namespace {

class Parser {
public:
    explicit Parser(std::string_view t) : t_(t) {}

    bool document(JsonValue& out, std::string& error) {
        skip();
        if (!value(out, 0)) {
            error = "offset " + std::to_string(pos_) + ": " + why_;
            return false;
        }
        skip();
        if (pos_ != t_.size()) {
            error = "offset " + std::to_string(pos_) + ": unexpected text after the JSON value";
            return false;
        }
        return true;
    }

private:
    std::string_view t_;
    std::size_t pos_ = 0;
    std::string why_;

    bool fail(const char* why) {
        why_ = why;
        return false;
    }
    void skip() {
        while (pos_ < t_.size() && (t_[pos_] == ' ' || t_[pos_] == '\t' || t_[pos_] == '\n' || t_[pos_] == '\r')) ++pos_;
    }
    bool literal(std::string_view word) {
        if (t_.substr(pos_, word.size()) != word) return fail("invalid literal");
        pos_ += word.size();
        return true;
    }

    bool value(JsonValue& v, int depth) {
        if (depth > json_max_depth) return fail("nesting too deep");
        if (pos_ >= t_.size()) return fail("unexpected end of input");
        char c = t_[pos_];
        if (c == '{') return object(v, depth);
        if (c == '[') return array(v, depth);
        if (c == '"') {
            v.kind = JsonValue::Kind::string;
            return string(v.text);
        }
        if (c == 't') return v.kind = JsonValue::Kind::boolean, v.boolean = true, literal("true");
        if (c == 'f') return v.kind = JsonValue::Kind::boolean, v.boolean = false, literal("false");
        if (c == 'n') return v.kind = JsonValue::Kind::null, literal("null");
        return number(v);
    }

    bool object(JsonValue& v, int depth) {
        v.kind = JsonValue::Kind::object;
        ++pos_;
        skip();
        if (pos_ < t_.size() && t_[pos_] == '}') return ++pos_, true;
        for (;;) {
            skip();
            if (pos_ >= t_.size() || t_[pos_] != '"') return fail("expected a member name");
            std::string key;
            if (!string(key)) return false;
            skip();
            if (pos_ >= t_.size() || t_[pos_] != ':') return fail("expected ':'");
            ++pos_;
            skip();
            v.members.emplace_back(std::move(key), JsonValue{});
            if (!value(v.members.back().second, depth + 1)) return false;
            skip();
            if (pos_ < t_.size() && t_[pos_] == ',') {
                ++pos_;
                continue;
            }
            if (pos_ < t_.size() && t_[pos_] == '}') return ++pos_, true;
            return fail("expected ',' or '}'");
        }
    }

    bool array(JsonValue& v, int depth) {
        v.kind = JsonValue::Kind::array;
        ++pos_;
        skip();
        if (pos_ < t_.size() && t_[pos_] == ']') return ++pos_, true;
        for (;;) {
            skip();
            v.items.emplace_back();
            if (!value(v.items.back(), depth + 1)) return false;
            skip();
            if (pos_ < t_.size() && t_[pos_] == ',') {
                ++pos_;
                continue;
            }
            if (pos_ < t_.size() && t_[pos_] == ']') return ++pos_, true;
            return fail("expected ',' or ']'");
        }
    }

    bool hex4(unsigned& out) {
        if (pos_ + 4 > t_.size()) return fail("truncated \\u escape");
        out = 0;
        for (int i = 0; i < 4; ++i) {
            char c = t_[pos_++];
            out <<= 4;
            if (c >= '0' && c <= '9') out |= static_cast<unsigned>(c - '0');
            else if (c >= 'a' && c <= 'f') out |= static_cast<unsigned>(c - 'a' + 10);
            else if (c >= 'A' && c <= 'F') out |= static_cast<unsigned>(c - 'A' + 10);
            else return fail("bad hex digit in \\u escape");
        }
        return true;
    }

    static void utf8(std::string& s, unsigned cp) {
        if (cp < 0x80) {
            s.push_back(static_cast<char>(cp));
        } else if (cp < 0x800) {
            s.push_back(static_cast<char>(0xC0 | (cp >> 6)));
            s.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
        } else if (cp < 0x10000) {
            s.push_back(static_cast<char>(0xE0 | (cp >> 12)));
            s.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
            s.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
        } else {
            s.push_back(static_cast<char>(0xF0 | (cp >> 18)));
            s.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
            s.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
            s.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
        }
    }

    bool string(std::string& out) {
        ++pos_;  // opening quote
        out.clear();
        while (pos_ < t_.size()) {
            char c = t_[pos_++];
            if (c == '"') return true;
            if (static_cast<unsigned char>(c) < 0x20) return fail("control character in a string");
            if (c != '\\') {
                out.push_back(c);
                continue;
            }
            if (pos_ >= t_.size()) break;
            char e = t_[pos_++];
            switch (e) {
                case '"': out.push_back('"'); break;
                case '\\': out.push_back('\\'); break;
                case '/': out.push_back('/'); break;
                case 'b': out.push_back('\b'); break;
                case 'f': out.push_back('\f'); break;
                case 'n': out.push_back('\n'); break;
                case 'r': out.push_back('\r'); break;
                case 't': out.push_back('\t'); break;
                case 'u': {
                    unsigned cp;
                    if (!hex4(cp)) return false;
                    if (cp >= 0xDC00 && cp <= 0xDFFF) return fail("lone low surrogate");
                    if (cp >= 0xD800 && cp <= 0xDBFF) {
                        unsigned lo;
                        if (t_.substr(pos_, 2) != "\\u") return fail("lone high surrogate");
                        pos_ += 2;
                        if (!hex4(lo)) return false;
                        if (lo < 0xDC00 || lo > 0xDFFF) return fail("bad surrogate pair");
                        cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
                    }
                    utf8(out, cp);
                    break;
                }
                default: return fail("bad escape");
            }
        }
        return fail("unterminated string");
    }

    bool digits() {
        std::size_t start = pos_;
        while (pos_ < t_.size() && std::isdigit(static_cast<unsigned char>(t_[pos_]))) ++pos_;
        return pos_ > start;
    }

    bool number(JsonValue& v) {
        std::size_t start = pos_;
        if (pos_ < t_.size() && t_[pos_] == '-') ++pos_;
        if (pos_ < t_.size() && t_[pos_] == '0') {
            ++pos_;
        } else if (!digits()) {
            return fail("invalid value");
        }
        if (pos_ < t_.size() && t_[pos_] == '.') {
            ++pos_;
            if (!digits()) return fail("digits expected after '.'");
        }
        if (pos_ < t_.size() && (t_[pos_] == 'e' || t_[pos_] == 'E')) {
            ++pos_;
            if (pos_ < t_.size() && (t_[pos_] == '+' || t_[pos_] == '-')) ++pos_;
            if (!digits()) return fail("digits expected in exponent");
        }
        v.kind = JsonValue::Kind::number;
        v.text = std::string(t_.substr(start, pos_ - start));
        return true;
    }
};

}  // namespace

bool parse_json(std::string_view text, JsonValue& out, std::string& error) {
    out = JsonValue{};
    return Parser(text).document(out, error);
}

class FlatParser {
public:
    FlatParser(std::string_view t, std::vector<JsonFlat::Node>& nodes, std::size_t& used)
        : t_(t), nodes_(nodes), used_(used) {}

    bool document() {
        used_ = 0;
        skip();
        if (!value(alloc(), 0)) return false;
        skip();
        return pos_ == t_.size();
    }

private:
    std::string_view t_;
    std::size_t pos_ = 0;
    std::vector<JsonFlat::Node>& nodes_;
    std::size_t& used_;

    std::uint32_t alloc() {
        if (used_ == nodes_.size()) nodes_.resize(nodes_.empty() ? 64 : 2 * nodes_.size());
        nodes_[used_] = JsonFlat::Node{};
        return static_cast<std::uint32_t>(used_++);
    }
    void skip() {
        while (pos_ < t_.size() && (t_[pos_] == ' ' || t_[pos_] == '\t' || t_[pos_] == '\n' || t_[pos_] == '\r')) ++pos_;
    }
    bool literal(std::string_view word) {
        if (t_.substr(pos_, word.size()) != word) return false;
        pos_ += word.size();
        return true;
    }
    bool value(std::uint32_t v, int depth) {
        if (depth > json_max_depth || pos_ >= t_.size()) return false;
        const char c = t_[pos_];
        if (c == '{') return object(v, depth);
        if (c == '[') return array(v, depth);
        if (c == '"') {
            nodes_[v].kind = JsonValue::Kind::string;
            std::string_view s;
            if (!string(s)) return false;
            nodes_[v].text = s;
            return true;
        }
        if (c == 't') return nodes_[v].kind = JsonValue::Kind::boolean, nodes_[v].boolean = true, literal("true");
        if (c == 'f') return nodes_[v].kind = JsonValue::Kind::boolean, literal("false");
        if (c == 'n') return literal("null");
        return number(v);
    }
    bool object(std::uint32_t v, int depth) {
        nodes_[v].kind = JsonValue::Kind::object;
        ++pos_;
        skip();
        if (pos_ < t_.size() && t_[pos_] == '}') return ++pos_, true;
        std::uint32_t last = 0;
        for (;;) {
            skip();
            if (pos_ >= t_.size() || t_[pos_] != '"') return false;
            std::string_view key;
            if (!string(key)) return false;
            skip();
            if (pos_ >= t_.size() || t_[pos_] != ':') return false;
            ++pos_;
            skip();
            const std::uint32_t m = alloc();
            nodes_[m].key = key;
            link(v, last, m);
            if (!value(m, depth + 1)) return false;
            skip();
            if (pos_ < t_.size() && t_[pos_] == ',') {
                ++pos_;
                continue;
            }
            if (pos_ < t_.size() && t_[pos_] == '}') return ++pos_, true;
            return false;
        }
    }
    bool array(std::uint32_t v, int depth) {
        nodes_[v].kind = JsonValue::Kind::array;
        ++pos_;
        skip();
        if (pos_ < t_.size() && t_[pos_] == ']') return ++pos_, true;
        std::uint32_t last = 0;
        for (;;) {
            skip();
            const std::uint32_t m = alloc();
            link(v, last, m);
            if (!value(m, depth + 1)) return false;
            skip();
            if (pos_ < t_.size() && t_[pos_] == ',') {
                ++pos_;
                continue;
            }
            if (pos_ < t_.size() && t_[pos_] == ']') return ++pos_, true;
            return false;
        }
    }
    void link(std::uint32_t parent, std::uint32_t& last, std::uint32_t child) {
        if (last == 0) nodes_[parent].first = child;
        else nodes_[last].next = child;
        last = child;
        ++nodes_[parent].count;
    }
    // A string without escapes or control characters (else: give up).  Eight
    // bytes at a time while none of them is '"', '\\' or below 0x20 (the
    // has-zero-byte test (v - 0x01..) & ~v & 0x80.. and its has-less-than-0x20
    // form).  A borrow sets false bits only above a true one, so the lowest set
    // bit of the word's mask is exactly the first such byte (little-endian):
    // the scan lands on it; fewer than eight bytes left, byte by byte.
    bool string(std::string_view& out) {
        const std::size_t start = ++pos_;
        constexpr std::uint64_t ones = 0x0101010101010101ULL, highs = 0x8080808080808080ULL;
        while (t_.size() - pos_ >= 8) {
            std::uint64_t x;
            std::memcpy(&x, t_.data() + pos_, 8);
            const std::uint64_t q = x ^ (0x22 * ones), b = x ^ (0x5c * ones);
            const std::uint64_t m = (((q - ones) & ~q) | ((b - ones) & ~b) | ((x - 0x20 * ones) & ~x)) & highs;
            if (m) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
                pos_ += static_cast<std::size_t>(__builtin_ctzll(m) >> 3);
#endif
                break;
            }
            pos_ += 8;
        }
        while (pos_ < t_.size()) {
            const unsigned char c = static_cast<unsigned char>(t_[pos_]);
            if (c == '"') {
                out = t_.substr(start, pos_ - start);
                ++pos_;
                return true;
            }
            if (c < 0x20 || c == '\\') return false;
            ++pos_;
        }
        return false;
    }
    bool digits() {
        const std::size_t start = pos_;
        while (pos_ < t_.size() && t_[pos_] >= '0' && t_[pos_] <= '9') ++pos_;
        return pos_ > start;
    }
    bool number(std::uint32_t v) {
        const std::size_t start = pos_;
        if (pos_ < t_.size() && t_[pos_] == '-') ++pos_;
        if (pos_ < t_.size() && t_[pos_] == '0') ++pos_;
        else if (!digits()) return false;
        if (pos_ < t_.size() && t_[pos_] == '.') {
            ++pos_;
            if (!digits()) return false;
        }
        if (pos_ < t_.size() && (t_[pos_] == 'e' || t_[pos_] == 'E')) {
            ++pos_;
            if (pos_ < t_.size() && (t_[pos_] == '+' || t_[pos_] == '-')) ++pos_;
            if (!digits()) return false;
        }
        nodes_[v].kind = JsonValue::Kind::number;
        nodes_[v].text = t_.substr(start, pos_ - start);
        return true;
    }
};

bool JsonFlat::parse(std::string_view text) { return FlatParser(text, nodes_, used_).document(); }

JsonFlat::Ref JsonFlat::Ref::item(std::size_t k) const noexcept {
    std::uint32_t c = node().first;
    while (k-- > 0) c = d_->nodes_[c].next;
    return Ref(d_, c);
}

JsonFlat::Ref JsonFlat::Ref::find(std::string_view key) const noexcept {
    for (std::uint32_t c = node().first; c != 0; c = d_->nodes_[c].next) {
        const std::string_view k = d_->nodes_[c].key;
        if (k.size() == key.size() && (k.empty() || k[0] == key[0]) && k == key) return Ref(d_, c);
    }
    return Ref();
}

}  // namespace alhazen::datasets
