// Internal: the key tables of the scene parser (one table per section; adding a key is one
// entry) and the typed readers they use. Not a public header.
#pragma once

#include <toml++/toml.h>

#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "tribomc/io/scene.hpp"

namespace tribomc::io::detail {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// An interval for a number read from the scene; ends open or closed. allow_inf admits ±inf
/// (truncnormal bounds); NaN is never admitted.
struct Range {
    double lo = -kInf, hi = kInf;
    bool lo_open = false, hi_open = false;
    bool allow_inf = false;
    bool contains(double x) const;
    /// "0 < rtol < 1", "horizon > 0", "a finite number".
    std::string text(const std::string& name) const;
};
Range gt(double lo);
Range ge(double lo);
Range open(double lo, double hi);
Range closed(double lo, double hi);
Range any_finite();

/// A key of one section. T is the struct the section fills (SolverOptions, DesignSpec, …).
/// `read` parses and range-checks the value (path = dotted key, for messages); `write` puts the
/// effective value into a table (for check's output and the docs' defaults); `mask` says for
/// which model kinds (model section) or distribution kinds (uncertain.NAME) the key applies;
/// `required` for which of those it must be given.
template <class T>
struct Key {
    std::string name, type, allowed, doc;
    std::function<void(T&, const toml::node&, const std::string& path, const Scene& scene)> read;
    std::function<void(const T&, toml::table& out)> write;  // may write nothing (optional keys)
    std::string default_text;  // documentation default when write(T{}) does not say it
    unsigned mask = ~0u;
    unsigned required = 0u;
};

// ---- typed readers (each throws a one-line ConfigError naming `path`) ----------------------
double read_real(const toml::node& n, const std::string& path, const Range& r, const std::string& allowed);
long long read_int(const toml::node& n, const std::string& path, long long lo, long long hi, const std::string& allowed);
bool read_bool(const toml::node& n, const std::string& path);
std::string read_string(const toml::node& n, const std::string& path, const std::string& allowed);
/// A string that must be one of `names`; suggests the nearest on a typo.
std::string read_name(const toml::node& n, const std::string& path, const std::vector<std::string>& names);
std::vector<double> read_reals(const toml::node& n, const std::string& path, const Range& r, const std::string& allowed,
                               std::size_t min_len, std::size_t max_len);
/// A list of distinct names from `names` (a single string is taken as a list of one).
std::vector<std::string> read_names(const toml::node& n, const std::string& path, const std::vector<std::string>& names,
                                    std::size_t min_len, std::size_t max_len);
const toml::table& read_table(const toml::node& n, const std::string& path, const std::string& allowed);
/// Unknown keys of `t` (a table at `section`) → ConfigError with the nearest known key.
void check_known(const toml::table& t, const std::string& section, const std::vector<std::string>& known);

std::string join(const std::vector<std::string>& v, const std::string& sep = ", ");
std::string quoted_list(const std::vector<std::string>& v);

// ---- the key tables (scene_keys.cpp), in documentation order ----------------------------------
const std::vector<Key<model::Params>>& model_keys();
unsigned model_mask(const model::Params& p);
const std::vector<double>& default_gfunction_a();
const std::vector<Key<Scene>>& effects_keys();
const std::vector<Key<solver::SolverOptions>>& solver_keys();
const std::vector<Key<solver::ClassifyOptions>>& classify_keys();
const std::vector<Key<solver::OutputOptions>>& outputs_keys();
const std::vector<std::string>& series_names();
const std::vector<Key<uq::DistributionSpec>>& dist_keys();
const std::vector<std::pair<std::string, uq::DistKind>>& dist_kinds();
unsigned dist_mask(const uq::DistributionSpec& d);
const std::vector<Key<uq::CorrelationSpec>>& correlation_keys();
const std::vector<Key<uq::DesignSpec>>& design_keys();
const std::vector<Key<uq::TargetSpec>>& target_keys();
std::vector<std::string> target_output_names(model::ModelKind kind);
const std::vector<Key<uq::SensitivitySpec>>& sensitivity_keys();
const std::vector<Key<uq::RegimeSpec>>& regime_keys();

}  // namespace tribomc::io::detail
