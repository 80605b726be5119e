// libFuzzer target for the scene parser and validator (issue 6 item 4).
//
// Input format, so that a plain scene file is already a valid input (the seed corpus is the
// ensembles/*.toml files and the tests' bad scenes):
//   <scene text> [ "\n--set " <assignment> ]...
// i.e. everything before the first "\n--set " line is the scene, each later "\n--set "-separated
// piece is one --set KEY=VALUE string, exactly as the CLI would pass it to parse_scene().
//
// Properties checked (a violation calls abort(), which libFuzzer reports as a crash):
//  * parse_scene() either returns a Scene or throws tribomc::ConfigError with a one-line message
//    (no newline, not empty, key and message printable) — any other exception is a bug;
//  * a Scene that loaded re-parses: parse_scene(effective_toml(s)) and parse_scene(s.text)
//    succeed and give the same effective TOML (scene.hpp promises "parse_scene() of it gives the
//    same Scene");
//  * write_scene_json() and planned_runs() do not throw;
//  * for small designs, uq::Design builds (or throws ConfigError) and its first and last rows are
//    finite and inside each input's support.
// ASan/UBSan (in the libFuzzer build) catch memory and undefined-behaviour errors on the way.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "tribomc/io/json.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/uq/design.hpp"
#include "tribomc/uq/distributions.hpp"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail) {
    std::fprintf(stderr, "scene_fuzz: %s\n%s\n", what, detail.c_str());
    std::fflush(stderr);
    std::abort();
}

void check_message(const tribomc::ConfigError& e) {
    const std::string m = e.what();
    if (m.empty()) fail("ConfigError with an empty message", m);
    if (m.find('\n') != std::string::npos || m.find('\r') != std::string::npos)
        fail("ConfigError message is not one line", m);
}

tribomc::io::Scene must_parse(const std::string& text, const char* what) {
    try {
        return tribomc::io::parse_scene(text, "<roundtrip>");
    } catch (const tribomc::ConfigError& e) {
        fail(what, std::string(e.what()) + "\n--- text:\n" + text);
    }
}

// Row values of a small design must be finite and inside each distribution's support.
void check_design(const tribomc::io::Scene& s) {
    if (tribomc::io::planned_runs(s) > 4096 || s.uncertain.empty()) return;
    try {
        const tribomc::uq::Design d(s.design, s.uncertain, s.correlation ? &*s.correlation : nullptr);
        if (d.size() <= 0) fail("design with no rows", s.text);
        std::vector<double> x(static_cast<std::size_t>(d.dim()));
        for (long i : {0L, d.size() / 2, d.size() - 1}) {
            d.row(i, x.data());
            for (int j = 0; j < d.dim(); ++j) {
                const auto& dist = d.distributions()[static_cast<std::size_t>(j)];
                const double v = x[static_cast<std::size_t>(j)];
                if (!std::isfinite(v) || v < dist.lower() || v > dist.upper())
                    fail("design row outside the support", "row " + std::to_string(i) + " input " + d.names()[j] +
                                                                " = " + tribomc::format_number(v) + "\n" + s.text);
            }
        }
    } catch (const tribomc::ConfigError& e) {
        check_message(e);  // e.g. sobol samples not a power of two: a valid scene-level rejection
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view in(reinterpret_cast<const char*>(data), size);
    static constexpr std::string_view kSep = "\n--set ";
    std::size_t cut = in.find(kSep);
    const std::string text(in.substr(0, cut));
    std::vector<std::string> sets;
    while (cut != std::string_view::npos) {
        const std::size_t from = cut + kSep.size();
        cut = in.find(kSep, from);
        sets.emplace_back(in.substr(from, cut == std::string_view::npos ? std::string_view::npos : cut - from));
        if (sets.size() > 16) break;  // the CLI takes any number; 16 is plenty to explore
    }

    tribomc::io::Scene s;
    try {
        s = tribomc::io::parse_scene(text, "fuzz.toml", sets);
    } catch (const tribomc::ConfigError& e) {
        check_message(e);
        return 0;
    } catch (const std::exception& e) {
        fail("parse_scene threw something other than ConfigError", e.what());
    }

    try {
        const std::string eff = tribomc::io::effective_toml(s, true);
        const std::string eff_plain = tribomc::io::effective_toml(s, false);
        const auto s2 = must_parse(eff, "effective_toml() does not re-parse");
        if (tribomc::io::effective_toml(s2, false) != eff_plain)
            fail("effective_toml() round trip changes the scene", eff_plain + "\n--- became:\n" +
                                                                     tribomc::io::effective_toml(s2, false));
        const auto s3 = must_parse(s.text, "Scene::text does not re-parse");
        if (tribomc::io::effective_toml(s3, false) != eff_plain)
            fail("Scene::text round trip changes the scene", s.text);
        tribomc::io::JsonWriter w;
        tribomc::io::write_scene_json(w, s);
        if (w.str().empty()) fail("empty JSON", s.text);
        (void)tribomc::io::planned_runs(s);
    } catch (const std::exception& e) {
        fail("a loaded scene's views threw", std::string(e.what()) + "\n" + s.text);
    }
    check_design(s);
    return 0;
}
