// The JSON writer: structure, escaping, numbers (shortest round trip, NaN/inf as null), misuse.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "tribomc/io/json.hpp"

using tribomc::io::json_number;
using tribomc::io::json_quote;
using tribomc::io::JsonWriter;

TEST_CASE("JsonWriter builds nested objects and arrays compactly", "[io][json]") {
    JsonWriter w;
    w.begin_object();
    w.field("status", "ok").field("n", 3).field("tau", 12.5).field("flag", true);
    w.key("events").begin_array().value(1).value(-2).begin_object().field("kind", "impact").end_object().end_array();
    w.key("empty").begin_object().end_object();
    w.key("none").begin_array().end_array();
    w.end_object();
    REQUIRE(w.complete());
    CHECK(w.str() ==
          R"({"status":"ok","n":3,"tau":12.5,"flag":true,"events":[1,-2,{"kind":"impact"}],"empty":{},"none":[]})");
}

TEST_CASE("JsonWriter indents when asked", "[io][json]") {
    JsonWriter w(2);
    w.begin_object().field("a", 1).key("b").begin_array().value("x").value(2.5).end_array();
    w.key("c").begin_object().end_object();
    w.key("d").begin_array().begin_object().field("t", 1).end_object().value(3).end_array();
    w.end_object();
    CHECK(w.str() ==
          "{\n  \"a\": 1,\n  \"b\": [\"x\", 2.5],\n  \"c\": {},\n  \"d\": [\n    {\n      \"t\": 1\n    },\n    3\n  ]\n}");
}

TEST_CASE("JsonWriter writes NaN and infinities as null", "[io][json]") {
    JsonWriter w;
    w.begin_array()
        .value(std::nan(""))
        .value(std::numeric_limits<double>::infinity())
        .value(-std::numeric_limits<double>::infinity())
        .value(nullptr)
        .value(0.0)
        .end_array();
    CHECK(w.str() == "[null,null,null,null,0]");
    CHECK(json_number(NAN) == "null");
}

TEST_CASE("json_number is the shortest text that reads back to the same double", "[io][json]") {
    CHECK(json_number(0.1) == "0.1");
    CHECK(json_number(1e-12) == "1e-12");
    CHECK(json_number(2.5) == "2.5");
    CHECK(json_number(-0.987) == "-0.987");
    CHECK(json_number(100.0) == "100");
    for (double x : {1.0 / 3.0, 2.0 / 3.0, 6.02214076e23, 5e-324, 1.7976931348623157e308, -1.2345678901234567e-89}) {
        const std::string s = json_number(x);
        CHECK(std::strtod(s.c_str(), nullptr) == x);
        CHECK(s.size() <= 24);
    }
}

TEST_CASE("JsonWriter writes integers exactly", "[io][json]") {
    JsonWriter w;
    w.begin_array()
        .value(std::numeric_limits<std::int64_t>::max())
        .value(std::numeric_limits<std::int64_t>::min())
        .value(std::numeric_limits<std::uint64_t>::max())
        .value(false)
        .end_array();
    CHECK(w.str() == "[9223372036854775807,-9223372036854775808,18446744073709551615,false]");
}

TEST_CASE("json_quote escapes quotes, backslashes and control characters", "[io][json]") {
    CHECK(json_quote("plain") == "\"plain\"");
    CHECK(json_quote("say \"hi\"") == "\"say \\\"hi\\\"\"");
    CHECK(json_quote("a\\b") == "\"a\\\\b\"");
    CHECK(json_quote("l1\nl2\tt\r\b\f") == "\"l1\\nl2\\tt\\r\\b\\f\"");
    CHECK(json_quote(std::string("\x01\x1f\x7f", 3)) == "\"\\u0001\\u001f\\u007f\"");
    CHECK(json_quote(std::string("nul\0x", 5)) == "\"nul\\u0000x\"");
}

TEST_CASE("json_quote keeps valid UTF-8 and replaces invalid bytes by U+FFFD", "[io][json]") {
    CHECK(json_quote("θ(1,τ) ω₀²") == "\"θ(1,τ) ω₀²\"");
    CHECK(json_quote("\xff") == "\"\\ufffd\"");
    CHECK(json_quote("a\xe2\x82") == "\"a\\ufffd\\ufffd\"");            // truncated 3-byte sequence
    CHECK(json_quote("\xc0\xaf") == "\"\\ufffd\\ufffd\"");              // overlong '/'
    CHECK(json_quote("\xed\xa0\x80") == "\"\\ufffd\\ufffd\\ufffd\"");    // UTF-16 surrogate
    CHECK(json_quote("\xf0\x9f\x98\x80") == "\"\xf0\x9f\x98\x80\"");    // U+1F600 is fine
}

TEST_CASE("JsonWriter rejects misuse with logic_error", "[io][json]") {
    {
        JsonWriter w;
        w.begin_object();
        CHECK_THROWS_AS(w.value(1), std::logic_error);  // no key
    }
    {
        JsonWriter w;
        w.begin_array();
        CHECK_THROWS_AS(w.key("k"), std::logic_error);  // key in an array
        CHECK_THROWS_AS(w.end_object(), std::logic_error);
    }
    {
        JsonWriter w;
        w.value(1);
        CHECK(w.complete());
        CHECK_THROWS_AS(w.value(2), std::logic_error);  // second top-level value
    }
    {
        JsonWriter w;
        w.begin_object().key("a");
        CHECK_THROWS_AS(w.key("b"), std::logic_error);
        CHECK_THROWS_AS(w.end_object(), std::logic_error);  // dangling key
        CHECK_FALSE(w.complete());
    }
}

TEST_CASE("JsonWriter::take returns the text and resets", "[io][json]") {
    JsonWriter w;
    w.begin_array().value(std::vector<double>{1.5, NAN}).end_array();
    CHECK(w.take() == "[[1.5,null]]");
    CHECK(w.str().empty());
    w.value("again");
    CHECK(w.str() == "\"again\"");
}
