// The cost warning of `tribomc check` (issue 15; docs/scenes.md "Cost estimate"): a scene whose
// samples would meet more than about 1e5 events each, estimated from the parameters before anything
// runs (model/cost_estimate.hpp), e.g. a unit slip that makes omega1 tiny.
#pragma once

#include <string>

namespace tribomc::io {

struct Scene;

/// One line (no trailing newline) when a sample would meet more than `limit` events over the
/// horizon, at the nominal parameters or at any corner of the uncertain inputs' 0.1 % / 99.9 %
/// quantile box (mapped through eq. 15 in a physical scene); "" otherwise and for test models.
std::string cost_warning(const Scene& s, double limit = 1e5);

}  // namespace tribomc::io
