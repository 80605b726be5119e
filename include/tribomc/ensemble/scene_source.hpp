// Where `tribomc run` takes its scene from (docs/result-file.md "Resuming"): a scene file, or a
// result file, whose root attribute `scene` holds the scene as run (--set applied), so that
//   tribomc run FILE.h5 --resume
// continues FILE.h5 with nothing retyped, also when the killed run left only FILE.h5.tmp (killed
// while creating the file: the scene reached the disk first, result_file.hpp).
#pragma once

#include <cstdint>
#include <string>

#include "tribomc/ensemble/run.hpp"

namespace tribomc::ensemble {

struct SceneSource {
    std::string text;    // the scene's TOML text (before o.sets are applied)
    std::string origin;  // for messages: the scene path, or "FILE.h5:scene"
    std::string out;     // the result file: --out, else FILE.h5 itself, else the scene's stem + .h5
    bool from_result_file = false;
    bool from_partial = false;  // the scene came from FILE.h5.tmp (FILE.h5 itself does not exist)
    std::int64_t events_cap = -1;  // the result file's /events cap (−1: none, or a scene file)
};

/// Rank 0 (reads files). Throws ConfigError naming SCENE: an unreadable scene file, a result file
/// without a `scene` attribute, a FILE.h5.tmp whose scene cannot be read.
SceneSource scene_source(const RunOptions& o);

}  // namespace tribomc::ensemble
