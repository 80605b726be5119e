// Scene files: TOML (toml++) → validated Scene (DESIGN.md "Scene files"; every key is in
// docs/scenes.md with its type, default, allowed values and meaning).
//
// Loading is the one place where configuration errors are raised: every problem (not TOML,
// empty, binary, unknown key, wrong type, NaN/inf, out of range, contradictory effects, invalid
// distribution, design that cannot take the inputs) throws tribomc::ConfigError whose what() is
// one line naming the dotted key, the value and what is allowed, e.g.
//   model.kk = 0.95: unknown key (did you mean model.k?) (allowed: keys of [model]: kind, eps, …)
//   solver.rtol = 2: out of range (allowed: 0 < rtol < 1)
// A Scene that loaded is valid: consumers need not re-check it.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tribomc/model/physical.hpp"
#include "tribomc/solver/solve.hpp"
#include "tribomc/uq/spec.hpp"

namespace tribomc::io {

class JsonWriter;

/// Which [effects] a scene set explicitly (the others are implied by the model, DESIGN.md).
struct EffectsSource {
    bool impacts = false, stick = false, heat = false, wear = false;
};

struct Scene {
    /// Nominal problem: parameters ([model]), effects, [solver], [classify], [outputs].
    /// problem.effects.events mirrors outputs.events and problem.effects.series is on when
    /// outputs.series is non-empty; `solve` may switch both on for one trajectory.
    solver::Problem problem;
    /// [uncertain.NAME], in canonical order (model::scalar_param_names(); x1, x2, … for test
    /// models) — not file order. This is the column order of /inputs/values.
    std::vector<uq::DistributionSpec> uncertain;
    /// [correlation] (only mc, lhs and sobol designs take one).
    std::optional<uq::CorrelationSpec> correlation;
    uq::DesignSpec design;
    /// [design.target]; target.enabled is true when the scene has that table.
    uq::TargetSpec target;
    uq::SensitivitySpec sensitivity;
    /// [regime], when the scene has it.
    std::optional<uq::RegimeSpec> regime;
    /// Effects set explicitly in [effects] (or by --set).
    EffectsSource effects_explicit;
    /// [physical] (issue 7, io/physical_io.hpp): the dimensional inputs in SI units as given (a
    /// key given only as [uncertain.NAME] holds its median). problem.params then holds their map
    /// through eq. 15 at these nominal values; io::sample_params() maps each sample.
    std::optional<model::Physical> physical;
    bool has_physical() const { return physical.has_value(); }
    /// physical.unchecked: the [physical] keys whose plausibility for machine elements is not
    /// checked (model/plausibility.hpp; the model's own ranges still are).
    std::vector<std::string> physical_unchecked;
    /// Where the scene came from (a path, or a label such as "<string>").
    std::string origin;
    /// The scene as run: the file's table with --set applied, re-serialised as canonical TOML
    /// (sections and keys sorted, numbers in shortest round-trip form, comments dropped).
    /// Deterministic, so it can be stored in the HDF5 root attribute `scene` and compared by
    /// --resume; parse_scene(text) gives the same Scene.
    std::string text;

    /// The uncertain input with this name, or nullptr.
    const uq::DistributionSpec* find_uncertain(std::string_view name) const;
    bool is_uncertain(std::string_view name) const { return find_uncertain(name) != nullptr; }
    /// Names of the uncertain inputs, in order.
    std::vector<std::string> input_names() const;
};

/// Read, parse and validate the scene file at `path`, after applying `sets` ("KEY=VALUE" with a
/// dotted KEY; VALUE is a TOML value, or else a bare string). Throws ConfigError.
Scene load_scene(const std::string& path, const std::vector<std::string>& sets = {});

/// The text of a scene file, read at most 16 MiB + 1 bytes (so /dev/zero or a huge file costs
/// nothing). Returns false with `why` ("is a directory", "cannot open: …", "more than 16 MiB", …)
/// when the path is not a readable scene-sized file.
bool read_scene_text(const std::string& path, std::string& text, std::string& why);
/// The same for scene text; `origin` labels messages about the text itself (parse errors).
Scene parse_scene(std::string_view text, const std::string& origin, const std::vector<std::string>& sets = {});

/// The effective scene, every default filled in, as TOML (what `tribomc check` prints). With
/// `comments`, effects say whether they are implied or explicit. parse_scene() of it gives the
/// same Scene.
std::string effective_toml(const Scene& s, bool comments = true);

/// Scalar outputs a scene's model produces: solver::scalar_names(), or {"y"} for test models.
std::vector<std::string> output_names(model::ModelKind kind);
/// Number of solver runs the design asks for: N·R (mc, lhs, sobol), N·(d+2)·R (saltelli),
/// trajectories·(d+1) (morris), the product of points (grid) — uq::Design::size().
long long planned_runs(const Scene& s);

// ---- JSON views (shared by `check --json` and `solve --json`) --------------------------------

/// `params` object: canonical names (MODEL.md) with values, h_U as in a scene file
/// (1, {"ramp": τr} or {"times": […], "values": […]}); test models: kind's a (and b).
void write_params_json(JsonWriter& w, const model::Params& p);
/// `effects` object: {"impacts": true, "stick": true, "heat": false, "wear": false}.
void write_effects_json(JsonWriter& w, const model::Effects& e);
/// The `check --json` object: scene, kind, params, effects, effects_explicit, solver, classify,
/// outputs, uncertain (list, in order), correlation, design (with runs and target), sensitivity, regime.
/// close_object false: the object is left open for the caller's members (check's `preflight`).
void write_scene_json(JsonWriter& w, const Scene& s, bool close_object = true);

// ---- key documentation -------------------------------------------------------------------------

/// One key the parser knows (docs/scenes.md has a row for each; a test keeps them in sync).
struct KeyDoc {
    std::string section;        // "model", "solver", "design.target", "uncertain.NAME", …
    std::string key;            // "k", "horizon", …
    std::string type;           // "float", "integer", "boolean", "string", "array of floats", …
    std::string default_value;  // as TOML text, or a phrase ("implied", "required")
    std::string allowed;        // the accepted values
    std::string doc;            // one line
};
const std::vector<KeyDoc>& scene_key_docs();

/// Damerau–Levenshtein (optimal string alignment) distance, ASCII case-insensitive.
std::size_t edit_distance(std::string_view a, std::string_view b);
/// The known name nearest to `name` when it is close enough to be a typo, else "".
std::string nearest_name(std::string_view name, const std::vector<std::string>& known);

}  // namespace tribomc::io
