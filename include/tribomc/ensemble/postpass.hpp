// The post-pass over a finished result file (DESIGN.md "Data flow"): quantiles, histograms,
// exceedance probabilities and series bands need the data, so they are computed from the file,
// one column (or one block of series columns) at a time: memory is a few columns, not the file.
// The columns are shared out among the ranks; each rank returns its /summary entries, which rank 0
// writes. Statistics come from tribomc::uq (stats.hpp); this file only reads and arranges.
// The same pass also computes /sensitivity, /regime and /bifurcation (ensemble/sensitivity_pass.hpp)
// from the design the file's `scene` attribute describes; those items go with the scalar columns
// (item j to the rank holding scalar j mod n_scalars).
//
// Finiteness (DESIGN.md: no NaN or inf in /summary or /sensitivity): a statistic that is undefined
// (no valid value, a std of one value, a constant output) is not stored; write_entries() leaves out
// any entry holding a non-finite number, so nothing undefined reaches the file.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "tribomc/ensemble/result_file.hpp"
#include "tribomc/solver/options.hpp"

namespace tribomc::ensemble {

/// One dataset to write under the file root (e.g. "summary/p_max/quantiles").
struct SummaryEntry {
    std::string path;
    std::vector<hsize_t> shape;    // empty: 1-D of the data's length; {0}: a scalar
    std::vector<double> d;         // float64 data, or
    std::vector<std::int64_t> i;   // int64 data when is_int
    bool is_int = false;
    std::vector<std::string> s{};  // variable-length strings when is_string (1-D)
    bool is_string = false;
    /// Every number finite (always true for int and string entries).
    bool finite() const;

    /// float64 data (shape {0}: a scalar), int64 data, or variable-length strings.
    static SummaryEntry doubles(std::string path, std::vector<double> d, std::vector<hsize_t> shape = {});
    static SummaryEntry ints(std::string path, std::vector<std::int64_t> i, std::vector<hsize_t> shape = {});
    static SummaryEntry strings(std::string path, std::vector<std::string> s);
};

/// A whole 1-D column of n rows (e.g. "samples/status"), read in blocks.
std::vector<std::int8_t> read_int8_column(hid_t file, const std::string& path, std::int64_t n);
std::vector<double> read_double_column(hid_t file, const std::string& path, std::int64_t n);

struct PostpassOptions {
    std::vector<double> quantile_levels;                 // default: uq::default_quantile_levels()
    /// scalar → limits (outputs.exceed). A limit with a unit is compared with each row's value in SI
    /// (si_values.hpp; the scene comes from the file's `scene` attribute).
    std::map<std::string, std::vector<solver::ExceedLimit>> exceed;
    double level = 0.95;                                 // CI level (sensitivity.level)
    std::int64_t block_bytes = 32 << 20;                 // largest series block read at once
    /// Rows that count for /summary (empty: all); ok rows only in any case.
    std::function<bool(std::int64_t)> counts;
    /// Independent replicates of a randomised design (design.replicates = R > 1: lhs, sobol,
    /// saltelli) and the replicate of each row. The rows of one scrambled design are not iid, so
    /// /summary/<scalar>/mean_ci is then the Student-t interval over the R replicate means, with
    /// R − 1 degrees of freedom (DESIGN.md: intervals for randomised QMC from the replicates).
    int replicates = 1;
    std::function<int(std::int64_t)> replicate_of;
    /// Also compute /sensitivity, /regime, /bifurcation (sensitivity_pass.hpp) when the file has a
    /// `scene` attribute.
    bool analysis = true;
};

/// The post-pass entries of scalar columns `scalars` (indices into layout.scalars) and series
/// `series` (indices into layout.series), read from the open file `f` (serial, read-only).
/// Only rows with status 0 count.
std::vector<SummaryEntry> postpass(hid_t f, const Layout& layout, const std::vector<int>& scalars,
                                   const std::vector<int>& series, const PostpassOptions& o);

/// Wire format for sending entries to rank 0.
std::vector<char> pack(const std::vector<SummaryEntry>& e);
std::vector<SummaryEntry> unpack(std::span<const char> buf);
/// Write entries (replacing datasets that exist), leaving out every entry that is not finite().
/// Returns the number of entries left out.
std::size_t write_entries(hid_t f, const std::vector<SummaryEntry>& e);

}  // namespace tribomc::ensemble
