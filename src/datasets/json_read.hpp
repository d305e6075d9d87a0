// A small JSON reader for the datasets component (docs/datasets.md, "Reading
// datasets"): parses one JSON text (RFC 8259) into a tree, so that `verify`
// can read dataset records, JSONL results and manifests.
//
// Numbers are kept as their source text (never converted through a double
// here), strings are unescaped (\uXXXX including surrogate pairs, to UTF-8).
// JsonFlat is the same grammar read into a flat array of nodes whose texts
// are views into the input, for hot loops (verify reads a dataset record per
// line): no allocation once its node array has grown, but it declines
// (returns false, no reason) any text with a backslash in a string or
// nested deeper than json_max_depth, and any text parse_json rejects; a
// caller then uses parse_json, which gives the reason.  For a text both
// accept, both give the same tree (tests/datasets/test_records.cpp).
// Degenerate inputs: trailing garbage, unterminated strings, bad escapes,
// nesting deeper than max_depth are errors with the byte offset.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace alhazen::datasets {

/// One JSON value.
struct JsonValue {
    enum class Kind { null, boolean, number, string, array, object };
    Kind kind = Kind::null;
    bool boolean = false;
    std::string text;                        ///< number source text, or the unescaped string
    std::vector<JsonValue> items;            ///< array elements
    std::vector<std::pair<std::string, JsonValue>> members;  ///< object members, in order

    /// Returns the member named `key`, or nullptr (objects only).
    const JsonValue* find(std::string_view key) const noexcept;
    bool is_string() const noexcept { return kind == Kind::string; }
    bool is_array() const noexcept { return kind == Kind::array; }
    bool is_object() const noexcept { return kind == Kind::object; }
};

/// The deepest nesting accepted.
inline constexpr int json_max_depth = 64;

/// Parses `text` as exactly one JSON value (surrounding white space allowed);
/// returns false and sets `error` ("offset N: reason") on malformed input.
bool parse_json(std::string_view text, JsonValue& out, std::string& error);

/// A JSON text read into views (see the file comment).  Node 0 is the root;
/// a node's children are linked by `next` (0 ends the list).
class JsonFlat {
public:
    struct Node {
        JsonValue::Kind kind = JsonValue::Kind::null;
        bool boolean = false;
        std::string_view text;  ///< number text or string contents (no escapes)
        std::string_view key;   ///< the member name, for a member of an object
        std::uint32_t first = 0, next = 0, count = 0;  ///< first child, next sibling, number of children
    };
    /// A node of a parsed text (valid while the JsonFlat and the text live).
    class Ref {
    public:
        Ref() = default;
        Ref(const JsonFlat* d, std::uint32_t i) : d_(d), i_(i) {}
        explicit operator bool() const noexcept { return d_ != nullptr; }
        JsonValue::Kind kind() const noexcept { return node().kind; }
        bool boolean() const noexcept { return node().boolean; }
        std::string_view text() const noexcept { return node().text; }
        std::size_t size() const noexcept { return node().count; }
        bool is_string() const noexcept { return kind() == JsonValue::Kind::string; }
        bool is_array() const noexcept { return kind() == JsonValue::Kind::array; }
        bool is_object() const noexcept { return kind() == JsonValue::Kind::object; }
        /// The k-th child (k < size()).
        Ref item(std::size_t k) const noexcept;
        /// The first member named `key`, or a null Ref (objects only).
        Ref find(std::string_view key) const noexcept;
        /// Calls f(name, member) for every member in order (objects only).
        template <class F>
        void each_member(F&& f) const {
            for (std::uint32_t c = node().first; c != 0; c = d_->nodes_[c].next) f(d_->nodes_[c].key, Ref(d_, c));
        }

    private:
        const Node& node() const noexcept { return d_->nodes_[i_]; }
        const JsonFlat* d_ = nullptr;
        std::uint32_t i_ = 0;
    };

    /// Returns true with the tree of `text` (kept as views into it); false
    /// when the text is malformed or outside what the flat form holds.
    bool parse(std::string_view text);
    Ref root() const noexcept { return Ref(this, 0); }

private:
    friend class FlatParser;
    std::vector<Node> nodes_;
    std::size_t used_ = 0;
};

}  // namespace alhazen::datasets
