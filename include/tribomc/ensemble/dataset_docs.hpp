// What every dataset of a result file holds, in one table (docs/result-file.md "Attributes"):
// the `units` and `description` attributes the run writes on each dataset, so that a file opened
// in h5py, HDFView or h5dump explains itself without this repository.
//
// The table is keyed by path pattern: components are literal names, `*` (any one name, captured)
// or `prefix*` (a name with that prefix, the rest captured). The first capture of a pattern that
// has one is the dataset's quantity (a scalar such as p_max under /summary/p_max/mean, a series
// name, an input name), substituted for {q} in the description; units "=q" take the quantity's
// own units (from the per-sample quantity table, or an input's units).
//
// Units: an SI unit string ("s", "Pa", "rad/s"); "1" for a dimensionless number (every model
// quantity is dimensionless in the file: p = P/P*, θ = T1/T*, τ = t/t*, counts, fractions,
// probabilities); "" for labels (text, enum classes, flags, indices, codes).
//
// A dataset the table does not know gets no attributes, and the test that walks produced files
// (tests/ensemble/check_attributes.py) fails on it: add its entry here when adding a dataset.
#pragma once

#include <hdf5.h>

#include <optional>
#include <string>
#include <vector>

namespace tribomc::ensemble {

struct DatasetDoc {
    std::string units;        // see above; for /inputs/values the per-column units are separate
    std::string description;  // one line
};

/// The entry of the dataset at `path` ("/summary/p_max/mean", leading slash), or nullopt.
std::optional<DatasetDoc> dataset_doc(const std::string& path);

/// The units of a per-sample quantity (a /samples scalar or label, a series name), "" labels;
/// nullopt for names the table does not know.
std::optional<std::string> quantity_units(const std::string& name);

/// The units of each uncertain input: "1" for model parameters (dimensionless), the SI unit of a
/// [physical] key (docs/scenes.md), "1" for test-model inputs.
std::vector<std::string> input_units(const std::vector<std::string>& names);

/// Write `units` and `description` on every dataset of the open file the table knows (replacing
/// earlier ones); /inputs/values and /inputs_dimensionless/values get `units` as an array with
/// one string per column, and the per-sample scales keep their `unit` attribute as an alias.
/// Serial: call on one rank (creation and final phase). Returns the paths it did not know.
std::vector<std::string> describe_datasets(hid_t file);

}  // namespace tribomc::ensemble
