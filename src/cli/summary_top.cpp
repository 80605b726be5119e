#include "summary_top.hpp"

#include <fmt/core.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "tribomc/io/h5.hpp"
#include "tribomc/io/h5_extremes.hpp"
#include "tribomc/io/json.hpp"
#include "tribomc/io/physical_h5.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/model/physical.hpp"

namespace tribomc::cli {

namespace {

constexpr std::int64_t kDefaultTop = 10, kMaxTop = 1000000;

std::int64_t parse_count(const std::vector<std::string>& args) {
    if (args.size() < 2) return kDefaultTop;
    const std::string& t = args[1];
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(t.c_str(), &end, 10);
    if (end == t.c_str() || *end != '\0' || errno == ERANGE || v < 1 || v > kMaxTop)
        throw ConfigError("--top", args[0] + " " + t, "--top OUTPUT [N] with an integer 1 <= N <= 1000000", "bad N");
    return v;
}

// Factor and unit of `output` for each listed row in SI (a [physical] scene with --units
// physical): each sample with its own scales, as `summary --units physical` converts.
struct Conversion {
    std::vector<double> factor;
    std::string unit;
};
std::optional<Conversion> physical_conversion(const std::string& file, const io::Extremes& e) {
    io::Handle f = io::open_file(file, false);
    if (!io::read_scales_h5(f))
        throw ConfigError("--units", "physical", "a result file of a scene with [physical]", "this file stores no scales");
    const io::Scene scene = io::parse_scene(io::read_attr_string(f, "scene"), file + ":scene");
    Conversion c;
    for (const auto& r : e.rows) {
        const model::Scales sc = io::sample_scales_h5(f, scene, r.index, 1).at(0);
        const model::UnitScale u = model::result_unit(e.output, sc);
        if (!u.known) return std::nullopt;  // a quantity without a unit: shown as stored
        c.factor.push_back(u.factor);
        c.unit = u.unit;
    }
    return c;
}

std::string num(double x) { return std::isfinite(x) ? fmt::format("{:.6g}", x) : std::string("-"); }

void print_text(const std::string& file, const io::Extremes& e, const std::optional<Conversion>& conv) {
    const std::string unit = conv ? " [" + conv->unit + "]" : std::string();
    fmt::print("top {} sample{} by {} (largest first; {} ok samples with a value; indices 0-based, as\n"
               "`tribomc solve {} --sample I` takes them; equal values: lower index first)\n",
               e.rows.size(), e.rows.size() == 1 ? "" : "s", e.output, e.candidates, file);
    std::string head = fmt::format("  {:>4} {:>8} {:>14} {:<16}", "rank", "sample", e.output + unit, "orbit");
    for (const auto& n : e.input_names) head += fmt::format(" {:>12}", n);
    fmt::print("{}\n", head);
    for (std::size_t k = 0; k < e.rows.size(); ++k) {
        const auto& r = e.rows[k];
        const double v = conv ? r.value * conv->factor[k] : r.value;
        std::string line = fmt::format("  {:>4} {:>8} {:>14} {:<16}", k + 1, r.index, num(v), r.orbit.empty() ? "-" : r.orbit);
        for (double x : r.inputs) line += fmt::format(" {:>12}", num(x));
        fmt::print("{}\n", line);
    }
    if (!e.rows.empty())
        fmt::print("replay the first: tribomc solve {} --sample argmax:{}   (= --sample {}; --events all for every event)\n",
                   file, e.output, e.rows.front().index);
}

void print_json(const std::string& file, const io::Extremes& e, const std::optional<Conversion>& conv) {
    io::JsonWriter w(2);
    w.begin_object().field("file", file).key("top").begin_object();
    w.field("output", e.output).field("order", "largest first").field("candidates", e.candidates);
    if (conv) w.field("unit", conv->unit);
    w.field("input_names", e.input_names).key("rows").begin_array();
    for (std::size_t k = 0; k < e.rows.size(); ++k) {
        const auto& r = e.rows[k];
        w.begin_object().field("rank", static_cast<std::int64_t>(k + 1)).field("index", r.index);
        w.field("value", conv ? r.value * conv->factor[k] : r.value).field("orbit", r.orbit);
        w.key("inputs").begin_object();
        for (std::size_t j = 0; j < e.input_names.size(); ++j) w.field(e.input_names[j], r.inputs[j]);
        w.end_object().end_object();
    }
    w.end_array().end_object().end_object();
    std::puts(w.str().c_str());
}

}  // namespace

void print_top(const std::string& file, const std::vector<std::string>& args, bool json, bool physical) {
    if (args.empty() || args.size() > 2) throw ConfigError("--top", "", "--top OUTPUT [N]", "an output name is needed");
    const std::int64_t n = parse_count(args);
    const io::Extremes e = io::extreme_rows(file, args[0], n, true, "--top");
    const std::optional<Conversion> conv = physical ? physical_conversion(file, e) : std::nullopt;
    if (json) print_json(file, e, conv);
    else print_text(file, e, conv);
}

}  // namespace tribomc::cli
