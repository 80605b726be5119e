// Thin helpers over HDF5's C API (1.10): RAII handles, attributes, and hyperslab reads/writes of
// 1-D and 2-D datasets. Used by the ensemble's result file and by replay; knows nothing of the
// contract's names (that is include/tribomc/ensemble/result_file.hpp).
//
// Errors: every failed HDF5 call throws tribomc::io::H5Error naming the call and the object; the
// HDF5 error stack printing is switched off by silence_errors() (we report, not HDF5).
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace tribomc::io {

class H5Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Turn off HDF5's automatic error-stack printing (once per process).
void silence_errors();

/// Owning hid_t with the right close function.
class Handle {
public:
    enum class Kind { File, Group, Dataset, Dataspace, Datatype, Attribute, Plist };
    Handle() = default;
    Handle(hid_t id, Kind kind, const std::string& what);  // throws H5Error when id < 0
    ~Handle();
    Handle(Handle&& o) noexcept;
    Handle& operator=(Handle&& o) noexcept;
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    hid_t id() const { return id_; }
    operator hid_t() const { return id_; }
    bool valid() const { return id_ >= 0; }
    void close();

private:
    hid_t id_ = -1;
    Kind kind_ = Kind::Plist;
};

/// Throw H5Error("what") when status < 0.
void check(herr_t status, const std::string& what);

// Files -----------------------------------------------------------------------------------------
Handle create_file(const std::string& path);                 // serial (sec2), truncates
Handle open_file(const std::string& path, bool writable);    // serial (sec2)
bool is_hdf5(const std::string& path);

// Groups and links ------------------------------------------------------------------------------
bool exists(hid_t loc, const std::string& path);             // every component exists
Handle create_group(hid_t loc, const std::string& path);     // intermediate groups created
Handle open_group(hid_t loc, const std::string& path);
Handle open_dataset(hid_t loc, const std::string& path);
void unlink(hid_t loc, const std::string& path);             // no-op when absent

// Types -----------------------------------------------------------------------------------------
Handle vlen_string_type();
Handle fixed_string_type(std::size_t length);                // NUL-padded

// Attributes (on any object) -------------------------------------------------------------------
void write_attr(hid_t obj, const std::string& name, const std::string& value);  // vlen string
void write_attr(hid_t obj, const std::string& name, std::int64_t value);
void write_attr(hid_t obj, const std::string& name, double value);
std::string read_attr_string(hid_t obj, const std::string& name);
std::int64_t read_attr_int(hid_t obj, const std::string& name);
double read_attr_double(hid_t obj, const std::string& name);
bool has_attr(hid_t obj, const std::string& name);

// Datasets --------------------------------------------------------------------------------------
/// Create a dataset of `dims` with the file type `type`, early allocation and the fill value
/// `fill` (nullptr: HDF5's default) written at allocation; `chunk` non-empty → chunked layout.
Handle create_dataset(hid_t loc, const std::string& path, hid_t type, const std::vector<hsize_t>& dims,
                      const void* fill, const std::vector<hsize_t>& chunk = {});
std::vector<hsize_t> dims(hid_t dset);

/// Write/read rows [row0, row0 + nrows) of a 1-D (cols = 0) or 2-D dataset (all columns), with
/// the memory type `mem` and transfer property list `dxpl` (H5P_DEFAULT or an MPI-IO list).
void write_rows(hid_t dset, hid_t mem, std::int64_t row0, std::int64_t nrows, const void* buf,
                hid_t dxpl = H5P_DEFAULT);
void read_rows(hid_t dset, hid_t mem, std::int64_t row0, std::int64_t nrows, void* buf,
               hid_t dxpl = H5P_DEFAULT);
/// Write/read a rectangular block rows [row0, row0+nrows) × cols [col0, col0+ncols) of a 2-D dataset.
void read_block(hid_t dset, hid_t mem, std::int64_t row0, std::int64_t nrows, std::int64_t col0,
                std::int64_t ncols, void* buf);

/// Whole small datasets (serial helpers for /summary and /inputs/names).
void write_vector(hid_t loc, const std::string& path, const std::vector<double>& v,
                  const std::vector<hsize_t>& shape = {});
void write_vector(hid_t loc, const std::string& path, const std::vector<std::int64_t>& v,
                  const std::vector<hsize_t>& shape = {});
void write_strings(hid_t loc, const std::string& path, const std::vector<std::string>& v);  // vlen
void write_scalar(hid_t loc, const std::string& path, double v);
void write_scalar(hid_t loc, const std::string& path, std::int64_t v);
std::vector<double> read_doubles(hid_t loc, const std::string& path);
std::vector<std::int64_t> read_int64s(hid_t loc, const std::string& path);
std::vector<std::string> read_strings(hid_t loc, const std::string& path);  // vlen or fixed
/// Member names of a group, in HDF5's name order.
std::vector<std::string> list_group(hid_t loc, const std::string& path);

}  // namespace tribomc::io
