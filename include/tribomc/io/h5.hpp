// Thin helpers over HDF5's C API (1.10): RAII handles, attributes, and hyperslab reads/writes of
// 1-D and 2-D datasets. Used by the ensemble's result file and by replay; knows nothing of the
// contract's names (that is include/tribomc/ensemble/result_file.hpp).
//
// Errors: every failed HDF5 call throws tribomc::io::H5Error with a one-line message that says
// which operation, on which object of which file, and why (the innermost entry of HDF5's error
// stack, read with H5Ewalk2), e.g.
//   HDF5: creating file out/r.h5.tmp failed: No such file or directory
//   HDF5: opening dataset /samples/orbit in r.h5 failed: Object not found (component not found)
//   HDF5: writing rows 0 to 63 of /samples/status in r.h5 failed: File too large
// HDF5's own printing of the stack is switched off by silence_errors() (we report, not HDF5).
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tribomc::io {

class H5Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
    H5Error(const std::string& message, std::string cause) : std::runtime_error(message), cause_(std::move(cause)) {}
    /// The cause from HDF5's error stack ("No space left on device", "file exists", ...); empty
    /// when HDF5 recorded none (a check of ours failed).
    const std::string& cause() const { return cause_; }

private:
    std::string cause_;
};

/// The cause of the HDF5 call that just failed, from the calling thread's error stack, on one
/// line: the system's error text when HDF5 recorded errno ("No such file or directory"), an MPI
/// error string with the MPI call, else HDF5's minor message and the innermost description
/// ("Not an HDF5 file: file signature not found"). "" when the stack is empty. Read it before
/// any other HDF5 call: every API call clears the stack.
std::string error_stack_cause();

/// Throw H5Error "HDF5: WHAT [OBJECT] [in FILE] failed: CAUSE" for the call that just failed.
/// `loc` (optional) is the object the call was made on: it names the file (H5Fget_name) and,
/// with `path` relative to it, the object. Without `loc` the file is taken from the error stack
/// when HDF5 recorded it there.
[[noreturn]] void fail(const std::string& what, hid_t loc = H5I_INVALID_HID, const std::string& path = {});

/// Turn off HDF5's automatic error-stack printing (once per process).
void silence_errors();

/// Owning hid_t with the right close function.
class Handle {
public:
    enum class Kind { File, Group, Dataset, Dataspace, Datatype, Attribute, Plist };
    Handle() = default;
    /// Throws H5Error (see fail()) when id < 0; loc/path name the object for the message.
    Handle(hid_t id, Kind kind, const std::string& what, hid_t loc = H5I_INVALID_HID, const std::string& path = {});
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

/// fail(what, loc, path) when status < 0.
void check(herr_t status, const std::string& what, hid_t loc = H5I_INVALID_HID, const std::string& path = {});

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
void write_attr(hid_t obj, const std::string& name, const std::vector<std::string>& values);  // 1-D, vlen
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
/// Paths ("/a/b/c") of every dataset below `loc` (a file or group), depth first in name order.
std::vector<std::string> list_datasets(hid_t loc);

}  // namespace tribomc::io
