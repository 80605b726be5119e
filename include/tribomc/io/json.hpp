// A small streaming JSON writer (RFC 8259) for the command line's --json output
// (`tribomc check --json`, `tribomc solve --json`, `tribomc summary --json`).
//
// Written by hand because no JSON library is among the project's dependencies and the output
// side needs only this: objects and arrays built in order into a std::string, strings escaped
// (invalid UTF-8 replaced by U+FFFD so the output is always valid JSON), numbers in the shortest
// text that reads back to the same double (fmt "{}"), and NaN/±inf written as null (JSON has no
// such numbers; a missing period or an undefined statistic is null).
//
//   JsonWriter w;                       // compact; JsonWriter w(2) indents by two spaces
//   w.begin_object();
//   w.field("status", "ok").field("tau", 12.5).field("period", NAN);   // NAN -> null
//   w.key("events").begin_array().value(1).value(2).end_array();
//   w.end_object();
//   std::puts(w.str().c_str());         // {"status":"ok","tau":12.5,"period":null,"events":[1,2]}
//
// Misuse (a value without a key inside an object, a key outside an object, unbalanced end_*,
// a second top-level value) throws std::logic_error: it is a programming error, not bad input.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace tribomc::io {

class JsonWriter {
public:
    /// indent < 0: compact, one line. indent >= 0: one object member per line, `indent` spaces
    /// per level; arrays of numbers or strings stay on one line, arrays of containers do not.
    explicit JsonWriter(int indent = -1) : indent_(indent) {}

    JsonWriter& begin_object();
    JsonWriter& end_object();
    JsonWriter& begin_array();
    JsonWriter& end_array();
    /// The next member's name; only directly inside an object, once before each value.
    JsonWriter& key(std::string_view k);

    JsonWriter& null();
    JsonWriter& value(std::nullptr_t) { return null(); }
    JsonWriter& value(std::string_view s);
    JsonWriter& value(const char* s) { return value(std::string_view(s)); }
    JsonWriter& value(const std::string& s) { return value(std::string_view(s)); }
    /// Shortest round-trip text; NaN and ±inf become null.
    JsonWriter& value(double x);
    JsonWriter& value(float x) { return value(static_cast<double>(x)); }
    template <std::integral T>
    JsonWriter& value(T x) {
        if constexpr (std::same_as<T, bool>) return boolean(x);
        else if constexpr (std::is_signed_v<T>) return integer(static_cast<long long>(x));
        else return unsigned_integer(static_cast<unsigned long long>(x));
    }
    /// An array of values.
    template <class T>
    JsonWriter& value(const std::vector<T>& v) {
        begin_array();
        for (const auto& x : v) value(x);
        return end_array();
    }
    /// key(k) then value(v).
    template <class T>
    JsonWriter& field(std::string_view k, const T& v) {
        key(k);
        return value(v);
    }
    /// Insert already-serialised JSON text as one value (trusted: not checked).
    JsonWriter& raw(std::string_view json);

    /// True when exactly one top-level value has been written and every container is closed.
    bool complete() const { return stack_.empty() && top_done_; }
    /// The text so far (complete() tells whether it is a whole document).
    const std::string& str() const { return out_; }
    /// Move the text out and reset the writer.
    std::string take();

private:
    JsonWriter& boolean(bool b);
    JsonWriter& integer(long long x);
    JsonWriter& unsigned_integer(unsigned long long x);
    void before_value(bool container = false);  // separator, indentation, key bookkeeping
    void newline_indent(std::size_t depth);

    struct Level {
        bool object;
        std::size_t count = 0;
        bool have_key = false;
        bool has_container = false;  // an array holding objects/arrays: one element per line
    };
    int indent_;
    std::string out_;
    std::vector<Level> stack_;
    bool top_done_ = false;
};

/// `s` as a JSON string literal, with the quotes. Control characters become \n, \t, \u00XX …;
/// invalid UTF-8 bytes become \ufffd.
std::string json_quote(std::string_view s);
/// The JSON text of a number: shortest round-trip ("0.1", "1e-12", "-0"), "null" for NaN/±inf.
std::string json_number(double x);

}  // namespace tribomc::io
