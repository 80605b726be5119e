// The pre-flight block as text (check's `#` lines) and as JSON members (check --json `preflight`).
#include <fmt/format.h>

#include <cmath>
#include <string>

#include "tribomc/ensemble/preflight.hpp"

namespace tribomc::ensemble {

namespace {

std::string B(std::int64_t b) { return format_bytes(static_cast<double>(b)); }

std::string seconds_text(double s) {
    if (!std::isfinite(s)) return "?";
    if (s < 120) return fmt::format("{:.2g} s", s);
    if (s < 7200) return fmt::format("{:.1f} min", s / 60);
    if (s < 172800) return fmt::format("{:.1f} h", s / 3600);
    return fmt::format("{:.1f} days", s / 86400);
}

std::string verdict(const Preflight& p) {
    const bool over = static_cast<double>(p.peak_disk_bytes) > static_cast<double>(p.allowed_bytes);
    return over ? "tribomc run refuses (--allow-large overrides)" : "within it";
}

// The limit tribomc run applies, min(--max-output, 0.9 × free), or why there is none.
std::string allowed_text(const Preflight& p) {
    if (p.free_bytes < 0 && p.max_output <= 0) return "no limit (free space unknown, no --max-output)";
    return fmt::format("{} (min(--max-output{}, 0.9 x free))", B(p.allowed_bytes),
                       p.max_output > 0 ? " = " + B(p.max_output) : std::string(" none"));
}

}  // namespace

std::string preflight_text(const Preflight& p) {
    std::string t = fmt::format("# pre-flight of tribomc run --out {} ({} samples; docs/preflight.md)\n", p.free_path, p.n);
    std::string parts;
    for (int i = 0; i < kPartCount; ++i)
        parts += fmt::format("{}{} {}", i ? ", " : "", to_string(static_cast<Part>(i)), B(p.parts[static_cast<std::size_t>(i)]));
    t += fmt::format("#   result file  {} expected ({})\n", B(p.file_bytes), parts);
    if (p.events)
        t += fmt::format("#                {} with every sample's events at the cap ({} per sample; the pilot stored {:.4g})\n",
                         B(p.file_bytes_max), p.events_cap, p.events_per_sample);
    t += fmt::format("#   peak disk    {} (the file, the final phase's copy with its reserve of {}, event staging {}){}\n",
                     B(p.peak_disk_bytes), B(p.reserve_bytes), B(p.staging_bytes),
                     p.events ? fmt::format("; {} at the event cap", B(p.peak_disk_bytes_max)) : std::string());
    t += fmt::format("#   free space   {} on the filesystem of {}; allowed: {}: {}\n",
                     p.free_bytes >= 0 ? B(p.free_bytes) : std::string("unknown"), p.free_path, allowed_text(p), verdict(p));
    const MemoryEstimate& m = p.memory;
    t += fmt::format("#   memory       {} per rank on {} rank{} (baseline {}, one solve {}, {} buffered row{} {}, "
                     "post-pass {}); --max-memory {}: {}\n",
                     B(m.total), p.ranks, p.ranks == 1 ? "" : "s", B(m.baseline), B(m.sample), m.buffer_rows,
                     m.buffer_rows == 1 ? "" : "s", B(m.row_buffer), B(m.postpass), B(m.limit),
                     p.memory_error.empty() ? "within it" : "tribomc run refuses: " + p.memory_error);
    if (p.pilot_samples > 0)
        t += fmt::format("#   pilot        {} sample{} in {} (rows spread over the design, run as the ensemble runs them)\n",
                         p.pilot_samples, p.pilot_samples == 1 ? "" : "s", seconds_text(p.pilot_seconds));
    if (std::isfinite(p.seconds))
        t += fmt::format("#   time         {} on {} rank{} (samples {} at {:.3g} ms each in the pilot, post-pass {}, I/O {} "
                         "at an assumed 500 MB/s; {} to {} from the pilot's 95 % interval)\n",
                         seconds_text(p.seconds), p.ranks, p.ranks == 1 ? "" : "s", seconds_text(p.seconds_compute),
                         1e3 * p.sample_seconds, seconds_text(p.seconds_postpass), seconds_text(p.seconds_io),
                         seconds_text(p.seconds_lo), seconds_text(p.seconds_hi));
    return t;
}

std::string datasets_text(const Preflight& p) {
    std::string t = "# datasets of the expected result file: part, path, shape, bytes (data, header, strings), phase\n";
    for (const DatasetSize& d : p.datasets) {
        std::string shape;
        for (std::size_t i = 0; i < d.dims.size(); ++i) shape += fmt::format("{}{}", i ? "x" : "", d.dims[i]);
        t += fmt::format("#   {:<11} {:<48} {:>14} {:>10}  {}\n", to_string(d.part), d.path, shape.empty() ? "-" : shape,
                         B(d.bytes), d.final_phase ? "final phase" : "created");
    }
    return t;
}

void write_preflight_json(io::JsonWriter& w, const Preflight& p) {
    w.field("file_bytes", p.file_bytes);
    w.field("file_bytes_max", p.file_bytes_max);
    w.field("peak_disk_bytes", p.peak_disk_bytes);
    w.key("parts").begin_object();
    for (int i = 0; i < kPartCount; ++i) w.field(to_string(static_cast<Part>(i)), p.parts[static_cast<std::size_t>(i)]);
    w.end_object();
    w.field("memory_bytes_per_rank", p.memory.total);
    w.key("free_bytes");
    if (p.free_bytes >= 0) w.value(p.free_bytes);
    else w.null();
    if (std::isfinite(p.seconds)) w.field("seconds", p.seconds);
}

}  // namespace tribomc::ensemble
