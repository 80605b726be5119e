// Reading one sample back from an ensemble result file (for `tribomc solve FILE.h5 --sample I`):
// the scene text as run, the input names and row I of /inputs/values, and row I's stored outcome.
// Serial HDF5, no MPI. Errors: ConfigError naming FILE or --sample (exit 2 for the command line).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tribomc::io {

struct StoredSample {
    std::string scene;                 // root attribute `scene` (parse_scene gives the run's Scene)
    std::int64_t seed = 0;
    std::int64_t n_samples = 0;
    std::int64_t index = 0;
    std::vector<std::string> names;    // /inputs/names
    std::vector<double> inputs;        // /inputs/values[index, :]
    int status = -1;                   // /samples/status[index]: 0 ok, 1 failed, −1 not yet run
    std::string orbit;                 // /samples/orbit[index] as its class name
    std::string reason;                // /samples/reason[index] (or the staging text of a run
                                       // that has not finished)
    std::vector<std::string> scalar_names;
    std::vector<double> scalars;       // /samples/<name>[index], in scalar_names order
};

/// Read sample `index` of the result file at `path`. Throws ConfigError("FILE", path, …) when the
/// file is not a tribomc result file, ConfigError("--sample", index, "0 <= I < N") out of range.
StoredSample read_stored_sample(const std::string& path, std::int64_t index);

/// True when `path` is an HDF5 file (so `solve` can tell a result file from a scene).
bool is_result_file(const std::string& path);

/// Throw ConfigError("FILE", path, allowed, why) unless `path` is a readable HDF5 file; `why`
/// says what is wrong: "no such file", "is a directory", the system's reason it cannot be read
/// ("Permission denied"), or "not an HDF5 file".
void require_hdf5_file(const std::string& path,
                       const std::string& allowed = "an HDF5 result file of tribomc run");

}  // namespace tribomc::io
