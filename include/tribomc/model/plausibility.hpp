// Plausibility of the [physical] inputs for machine elements (issue 15; docs/scenes.md "Plausible
// ranges" lists every range and where it comes from). A value can be valid for the model and
// still be a unit slip: a shaft radius of 20 m (mm typed as m), an interference of 0.2 m (µm typed
// as m). Each key has a plausible interval and a few likely slips; a few quantities formed from
// several keys (U0/R1, R2/R1, the bush's effective density) have one too. A key the user vouches
// for is skipped with `physical.unchecked = ["R1"]`.
//
// These are scene-level checks (check, solve, run at load time), never per sample: an uncertain
// input is checked at its distribution's 0.1 % and 99.9 % quantiles, so an unbounded lognormal
// passes, and a sample in its tails is not failed for being implausible. The model's own
// conditions (physical.hpp: positive radii, V0 < V_min, ...) are hard errors checked before
// and per sample.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tribomc/model/physical.hpp"

namespace tribomc::model {

/// The plausible interval [lo, hi] (SI) of one [physical] key.
struct PlausibleRange {
    std::string key;
    double lo = 0.0, hi = 0.0;
    bool zero_ok = false;  // 0 is legal as well: it switches an effect off (K_w, kappa, k2)
    std::string what;      // "a shaft radius"
    std::string source;    // where the interval comes from (docs/scenes.md)
};
/// Every key with a range, in physical_keys() order (phi2_0, omega2_0 and eta have none beyond
/// the model's own).
const std::vector<PlausibleRange>& plausible_ranges();
const PlausibleRange* find_plausible_range(const std::string& key);

/// A plausible interval of a quantity formed from several keys.
struct DerivedRange {
    std::string name;               // "U0/R1"
    std::vector<std::string> keys;  // the keys it is formed from, in formula order
    double lo = 0.0, hi = 0.0;
    bool lo_open = false;
    std::function<double(const Physical&)> value;
    std::string what, source;
};
const std::vector<DerivedRange>& derived_ranges();

/// How far x lies outside the key's plausible range, in decades (log10; 0 inside, or for a key
/// without a range). For ordering the keys of a failed bound.
double plausibility_distance(const std::string& key, double x);
/// The keys of a bound ordered by plausibility_distance at `p`, farthest first (ties keep the
/// given order), and one line listing them with their values and distances.
std::vector<std::string> order_by_distance(const Physical& p, const std::vector<std::string>& keys);
std::string distance_list(const Physical& p, const std::vector<std::string>& ordered);

/// "in mm? 20 mm = 0.02": the conversions of a likely unit slip that land x in the key's
/// plausible range; "" when none does.
std::string slip_hint(const std::string& key, double x);

/// What the plausibility checks see of a scene: the nominal values, the 0.1 % / 99.9 % quantiles
/// of the uncertain physical inputs, and the keys in physical.unchecked.
struct PlausibilityInputs {
    std::map<std::string, std::pair<double, double>> quantiles;  // key → (q 0.001, q 0.999)
    std::vector<std::string> unchecked;
};

/// Single-key ranges: every given nominal value and every uncertain input's two quantiles. Throws
/// ConfigError naming physical.KEY (or uncertain.KEY for a quantile), the value, the plausible
/// range and the likely slip; keys in `unchecked` are skipped.
void check_plausible_keys(const Physical& p, const PlausibilityInputs& in);
/// Derived ranges, over every corner of the uncertain inputs' quantile box; a range is skipped
/// when one of its keys is unchecked. The error names the key farthest from its own range and
/// lists every key of the range, ordered by that distance.
void check_plausible_derived(const Physical& p, const PlausibilityInputs& in);

}  // namespace tribomc::model
