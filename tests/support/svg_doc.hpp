// Test support: a strict subset-of-XML parser for the SVG pictures of `plot` (nesting,
// quoting, entities), element lookup by id and class, and the check that every numeric
// attribute is a finite number on the canvas.  Used by tests/datasets/test_plot*.cpp.
#pragma once

#include <boost/test/unit_test.hpp>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace alhazen_test::svg {

struct Element {
    std::string name;
    std::map<std::string, std::string> attrs;
    std::string text;
    std::vector<Element> children;
};

// A strict subset-of-XML parser: prolog, elements, attributes in double
// quotes, text with the five predefined entities. Returns false with a reason.
class Xml {
public:
    explicit Xml(const std::string& s) : s_(s) {}
    bool parse(Element& root, std::string& err) {
        skip_ws();
        if (s_.compare(p_, 5, "<?xml") == 0) {
            auto e = s_.find("?>", p_);
            if (e == std::string::npos) return err = "unterminated prolog", false;
            p_ = e + 2;
        }
        skip_ws();
        if (!element(root, err)) return false;
        skip_ws();
        if (p_ != s_.size()) return err = "content after the root element", false;
        return true;
    }

private:
    const std::string& s_;
    std::size_t p_ = 0;
    void skip_ws() {
        while (p_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[p_]))) ++p_;
    }
    bool name(std::string& out) {
        std::size_t b = p_;
        while (p_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[p_])) || s_[p_] == '-' || s_[p_] == ':' || s_[p_] == '_'))
            ++p_;
        out = s_.substr(b, p_ - b);
        return !out.empty();
    }
    bool entities(const std::string& raw, std::string& out, std::string& err) {
        out.clear();
        for (std::size_t i = 0; i < raw.size(); ++i) {
            if (raw[i] == '<') return err = "'<' in text or attribute", false;
            if (raw[i] != '&') {
                out.push_back(raw[i]);
                continue;
            }
            auto semi = raw.find(';', i);
            if (semi == std::string::npos) return err = "unterminated entity", false;
            std::string ent = raw.substr(i, semi - i + 1);
            static const std::map<std::string, char> known = {
                {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
            auto it = known.find(ent);
            if (it == known.end()) return err = "unknown entity " + ent, false;
            out.push_back(it->second);
            i = semi;
        }
        return true;
    }
    bool element(Element& el, std::string& err) {
        if (p_ >= s_.size() || s_[p_] != '<') return err = "expected '<'", false;
        ++p_;
        if (!name(el.name)) return err = "bad element name", false;
        for (;;) {
            skip_ws();
            if (p_ >= s_.size()) return err = "unterminated tag <" + el.name, false;
            if (s_.compare(p_, 2, "/>") == 0) return p_ += 2, true;
            if (s_[p_] == '>') {
                ++p_;
                break;
            }
            std::string an;
            if (!name(an)) return err = "bad attribute in <" + el.name, false;
            if (p_ + 1 >= s_.size() || s_[p_] != '=' || s_[p_ + 1] != '"') return err = "unquoted attribute " + an, false;
            p_ += 2;
            auto e = s_.find('"', p_);
            if (e == std::string::npos) return err = "unterminated attribute " + an, false;
            std::string val;
            if (!entities(s_.substr(p_, e - p_), val, err)) return false;
            if (el.attrs.count(an)) return err = "duplicate attribute " + an, false;
            el.attrs[an] = val;
            p_ = e + 1;
        }
        for (;;) {
            auto lt = s_.find('<', p_);
            if (lt == std::string::npos) return err = "unclosed <" + el.name + ">", false;
            std::string txt;
            if (!entities(s_.substr(p_, lt - p_), txt, err)) return false;
            el.text += txt;
            p_ = lt;
            if (s_.compare(p_, 2, "</") == 0) {
                p_ += 2;
                std::string close;
                if (!name(close) || close != el.name) return err = "</" + close + "> closes <" + el.name + ">", false;
                skip_ws();
                if (p_ >= s_.size() || s_[p_] != '>') return err = "bad closing tag", false;
                ++p_;
                return true;
            }
            el.children.emplace_back();
            if (!element(el.children.back(), err)) return false;
        }
    }
};

inline void collect(const Element& e, std::vector<const Element*>& out) {
    out.push_back(&e);
    for (const auto& c : e.children) collect(c, out);
}

struct Doc {
    Element root;
    std::vector<const Element*> all;
    const Element* by_id(const std::string& id) const {
        for (auto* e : all)
            if (e->attrs.count("id") && e->attrs.at("id") == id) return e;
        return nullptr;
    }
    std::vector<const Element*> by_class(const std::string& c) const {
        std::vector<const Element*> v;
        for (auto* e : all)
            if (e->attrs.count("class") && e->attrs.at("class") == c) v.push_back(e);
        return v;
    }
};

inline Doc parse_svg(const std::string& svg) {
    Doc d;
    std::string err;
    Xml x(svg);
    BOOST_TEST_REQUIRE(x.parse(d.root, err), err);
    BOOST_TEST_REQUIRE(d.root.name == "svg");
    BOOST_TEST(d.root.attrs.at("xmlns") == "http://www.w3.org/2000/svg");
    collect(d.root, d.all);
    return d;
}

inline double num(const Element* e, const char* a) { return std::stod(e->attrs.at(a)); }

// Every attribute value that starts like a number (or is a list of numbers,
// as in points/paths) must parse as finite doubles; no "nan"/"inf" anywhere.
inline void check_finite_numbers(const std::string& svg, const Doc& d) {
    std::string lower = svg;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    BOOST_TEST(lower.find("nan") == std::string::npos, "SVG contains nan");
    BOOST_TEST(lower.find("inf") == std::string::npos, "SVG contains inf");
    int numbers = 0;
    for (const Element* e : d.all)
        for (const auto& [name, value] : e->attrs) {
            if (name == "d" || name == "points" || name == "viewBox" || name == "x" || name == "y" || name == "cx" ||
                name == "cy" || name == "r" || name == "x1" || name == "x2" || name == "y1" || name == "y2" ||
                name == "width" || name == "height") {
                std::string t = value;
                for (char& c : t)
                    if (c == 'M' || c == 'L' || c == 'Z' || c == 'z' || c == ',') c = ' ';
                std::istringstream in(t);
                std::string tok;
                while (in >> tok) {
                    char* end = nullptr;
                    double v = std::strtod(tok.c_str(), &end);
                    BOOST_TEST((end && *end == '\0'), name << "=\"" << value << "\": '" << tok << "' is not a number");
                    BOOST_TEST(std::isfinite(v), name << ": " << tok);
                    BOOST_TEST(std::fabs(v) <= 1e7, name << ": " << tok << " is far off the canvas");
                    ++numbers;
                }
            }
        }
    BOOST_TEST(numbers > 10);
}

}  // namespace alhazen_test::svg
