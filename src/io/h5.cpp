#include "tribomc/io/h5.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <mutex>

namespace tribomc::io {

void silence_errors() {
    static std::once_flag once;
    std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

namespace {

// One line: control characters (HDF5 puts a newline after ctime() in some descriptions) become
// spaces, runs of spaces one, no trailing separators.
std::string one_line(std::string s) {
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
    std::string out;
    for (char c : s)
        if (!(c == ' ' && (out.empty() || out.back() == ' '))) out.push_back(c);
    while (!out.empty() && (out.back() == ' ' || out.back() == ',')) out.pop_back();
    return out;
}

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// The text of `field = '...'` in an HDF5 error description, or "".
std::string quoted_field(const std::string& desc, const std::string& field) {
    std::size_t pos = 0;
    while ((pos = desc.find(field + " = '", pos)) != std::string::npos) {
        // a whole word: "name = '" must not match inside "filename = '"
        if (pos == 0 || !std::isalpha(static_cast<unsigned char>(desc[pos - 1]))) {
            const std::size_t b = pos + field.size() + 4;
            const std::size_t e = desc.find('\'', b);
            if (e != std::string::npos) return desc.substr(b, e - b);
            return {};
        }
        pos += field.size();
    }
    return {};
}

struct StackEntry {
    std::string minor, desc;
};

herr_t collect(unsigned, const H5E_error2_t* e, void* data) {
    auto* out = static_cast<std::vector<StackEntry>*>(data);
    StackEntry x;
    char buf[256] = {0};
    H5E_type_t type;
    if (H5Eget_msg(e->min_num, &type, buf, sizeof buf) > 0) x.minor = buf;
    if (e->desc) x.desc = e->desc;
    out->push_back(std::move(x));
    return 0;
}

// The stack, innermost (most specific) entry first.
std::vector<StackEntry> error_stack() {
    std::vector<StackEntry> st;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect, &st);
    return st;
}

std::string cause_of(const std::vector<StackEntry>& st) {
    if (st.empty()) return {};
    const StackEntry& e = st.front();
    // HSYS_*_ERROR: "..., errno = 28, error message = 'No space left on device'"
    const std::string sys = quoted_field(e.desc, "error message");
    if (!sys.empty()) return one_line(sys);
    // HMPI_*_ERROR pushes the MPI error string, then the call ("MPI_File_write_at failed").
    if (lower(e.minor) == "mpi error string") {
        std::string c = one_line(e.desc);
        if (st.size() > 1 && !st[1].desc.empty()) c += " (" + one_line(st[1].desc) + ")";
        return c;
    }
    std::string desc = one_line(e.desc.substr(0, e.desc.find(": time = ")));
    const std::string minor = one_line(e.minor);
    if (desc.empty()) return minor;
    if (minor.empty() || lower(desc).find(lower(minor)) != std::string::npos) return desc;
    if (lower(minor).find(lower(desc)) != std::string::npos) return minor;
    return minor + " (" + desc + ")";
}

// The file an HDF5 call was on, when the stack recorded it ("name = 'x.h5'" / "filename = 'x.h5'").
std::string file_of(const std::vector<StackEntry>& st) {
    for (const auto& e : st) {
        std::string f = quoted_field(e.desc, "filename");
        if (f.empty()) f = quoted_field(e.desc, "name");
        if (!f.empty()) return f;
    }
    return {};
}

std::string file_name(hid_t loc) {
    const ssize_t n = H5Fget_name(loc, nullptr, 0);
    if (n <= 0) return {};
    std::string s(static_cast<std::size_t>(n) + 1, '\0');
    H5Fget_name(loc, s.data(), s.size());
    s.resize(static_cast<std::size_t>(n));
    return s;
}

std::string object_name(hid_t loc, const std::string& path) {
    if (!path.empty() && path.front() == '/') return path;
    std::string base;
    if (H5Iget_type(loc) != H5I_FILE) {
        const ssize_t n = H5Iget_name(loc, nullptr, 0);
        if (n > 0) {
            base.assign(static_cast<std::size_t>(n) + 1, '\0');
            H5Iget_name(loc, base.data(), base.size());
            base.resize(static_cast<std::size_t>(n));
        }
    }
    if (path.empty()) return base.empty() ? "/" : base;
    if (base.empty() || base == "/") return "/" + path;
    return base + "/" + path;
}

// "OBJECT in FILE" for messages about an open object.
std::string located(hid_t loc) {
    const std::string f = file_name(loc);
    return object_name(loc, {}) + (f.empty() ? "" : " in " + f);
}

}  // namespace

std::string error_stack_cause() { return cause_of(error_stack()); }

void fail(const std::string& what, hid_t loc, const std::string& path) {
    // The stack first: the H5Fget_name/H5Iget_name calls below clear it.
    const std::vector<StackEntry> st = error_stack();
    const std::string cause = cause_of(st);
    std::string object, file;
    if (loc >= 0 && H5Iis_valid(loc) > 0) {
        object = object_name(loc, path);
        file = file_name(loc);
    } else {
        object = path;
        file = file_of(st);
    }
    std::string msg = "HDF5: " + what;
    if (!object.empty()) msg += " " + object;
    if (!file.empty() && what.find(file) == std::string::npos) msg += " in " + file;
    msg += " failed";
    if (!cause.empty()) msg += ": " + cause;
    throw H5Error(one_line(msg), cause);
}

Handle::Handle(hid_t id, Kind kind, const std::string& what, hid_t loc, const std::string& path)
    : id_(id), kind_(kind) {
    if (id < 0) fail(what, loc, path);
}

Handle::~Handle() { close(); }

Handle::Handle(Handle&& o) noexcept : id_(o.id_), kind_(o.kind_) { o.id_ = -1; }

Handle& Handle::operator=(Handle&& o) noexcept {
    if (this != &o) {
        close();
        id_ = o.id_;
        kind_ = o.kind_;
        o.id_ = -1;
    }
    return *this;
}

void Handle::close() {
    if (id_ < 0) return;
    switch (kind_) {
        case Kind::File: H5Fclose(id_); break;
        case Kind::Group: H5Gclose(id_); break;
        case Kind::Dataset: H5Dclose(id_); break;
        case Kind::Dataspace: H5Sclose(id_); break;
        case Kind::Datatype: H5Tclose(id_); break;
        case Kind::Attribute: H5Aclose(id_); break;
        case Kind::Plist: H5Pclose(id_); break;
    }
    id_ = -1;
}

void check(herr_t status, const std::string& what, hid_t loc, const std::string& path) {
    if (status < 0) fail(what, loc, path);
}

using K = Handle::Kind;

Handle create_file(const std::string& path) {
    silence_errors();
    return Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), K::File,
                  "creating file " + path);
}

Handle open_file(const std::string& path, bool writable) {
    silence_errors();
    return Handle(H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT), K::File,
                  (writable ? "opening file for writing " : "opening file ") + path);
}

bool is_hdf5(const std::string& path) {
    silence_errors();
    return H5Fis_hdf5(path.c_str()) > 0;
}

bool exists(hid_t loc, const std::string& path) {
    // H5Lexists must be asked one component at a time.
    std::string prefix;
    std::size_t pos = 0;
    while (pos <= path.size()) {
        const std::size_t slash = path.find('/', pos);
        const std::string part = path.substr(pos, slash == std::string::npos ? std::string::npos : slash - pos);
        if (!part.empty()) {
            prefix += (prefix.empty() ? "" : "/") + part;
            if (H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
        }
        if (slash == std::string::npos) break;
        pos = slash + 1;
    }
    return true;
}

Handle create_group(hid_t loc, const std::string& path) {
    Handle lcpl(H5Pcreate(H5P_LINK_CREATE), K::Plist, "H5Pcreate link creation list");
    check(H5Pset_create_intermediate_group(lcpl, 1), "H5Pset_create_intermediate_group");
    return Handle(H5Gcreate2(loc, path.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT), K::Group, "creating group", loc,
                  path);
}

Handle open_group(hid_t loc, const std::string& path) {
    return Handle(H5Gopen2(loc, path.c_str(), H5P_DEFAULT), K::Group, "opening group", loc, path);
}

Handle open_dataset(hid_t loc, const std::string& path) {
    return Handle(H5Dopen2(loc, path.c_str(), H5P_DEFAULT), K::Dataset, "opening dataset", loc, path);
}

void unlink(hid_t loc, const std::string& path) {
    if (exists(loc, path)) check(H5Ldelete(loc, path.c_str(), H5P_DEFAULT), "deleting link", loc, path);
}

Handle vlen_string_type() {
    Handle t(H5Tcopy(H5T_C_S1), K::Datatype, "H5Tcopy");
    check(H5Tset_size(t, H5T_VARIABLE), "H5Tset_size");
    check(H5Tset_cset(t, H5T_CSET_UTF8), "H5Tset_cset");
    return t;
}

Handle fixed_string_type(std::size_t length) {
    Handle t(H5Tcopy(H5T_C_S1), K::Datatype, "H5Tcopy");
    check(H5Tset_size(t, length), "H5Tset_size");
    check(H5Tset_strpad(t, H5T_STR_NULLPAD), "H5Tset_strpad");
    return t;
}

namespace {
Handle scalar_space() { return Handle(H5Screate(H5S_SCALAR), K::Dataspace, "H5Screate"); }

Handle replace_attr(hid_t obj, const std::string& name, hid_t type) {
    if (H5Aexists(obj, name.c_str()) > 0) check(H5Adelete(obj, name.c_str()), "deleting attribute " + name + " of", obj);
    Handle sp = scalar_space();
    return Handle(H5Acreate2(obj, name.c_str(), type, sp, H5P_DEFAULT, H5P_DEFAULT), K::Attribute,
                  "creating attribute " + name + " of", obj);
}
}  // namespace

void write_attr(hid_t obj, const std::string& name, const std::string& value) {
    Handle t = vlen_string_type();
    Handle a = replace_attr(obj, name, t);
    const char* p = value.c_str();
    check(H5Awrite(a, t, &p), "writing attribute " + name + " of", obj);
}

void write_attr(hid_t obj, const std::string& name, std::int64_t value) {
    Handle a = replace_attr(obj, name, H5T_STD_I64LE);
    check(H5Awrite(a, H5T_NATIVE_INT64, &value), "writing attribute " + name + " of", obj);
}

void write_attr(hid_t obj, const std::string& name, double value) {
    Handle a = replace_attr(obj, name, H5T_IEEE_F64LE);
    check(H5Awrite(a, H5T_NATIVE_DOUBLE, &value), "writing attribute " + name + " of", obj);
}

void write_attr(hid_t obj, const std::string& name, const std::vector<std::string>& values) {
    Handle t = vlen_string_type();
    if (H5Aexists(obj, name.c_str()) > 0) check(H5Adelete(obj, name.c_str()), "deleting attribute " + name + " of", obj);
    const hsize_t n = values.size();
    Handle sp(H5Screate_simple(1, &n, nullptr), K::Dataspace, "H5Screate_simple");
    Handle a(H5Acreate2(obj, name.c_str(), t, sp, H5P_DEFAULT, H5P_DEFAULT), K::Attribute,
             "creating attribute " + name + " of", obj);
    std::vector<const char*> p;
    for (const auto& v : values) p.push_back(v.c_str());
    if (!values.empty()) check(H5Awrite(a, t, p.data()), "writing attribute " + name + " of", obj);
}

bool has_attr(hid_t obj, const std::string& name) { return H5Aexists(obj, name.c_str()) > 0; }

std::string read_attr_string(hid_t obj, const std::string& name) {
    Handle a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), K::Attribute, "opening attribute " + name + " of", obj);
    Handle ft(H5Aget_type(a), K::Datatype, "H5Aget_type of attribute " + name + " of", obj);
    if (H5Tget_class(ft) != H5T_STRING)
        throw H5Error("HDF5: attribute " + name + " of " + located(obj) + " is not a string", "not a string");
    // An array of strings (a per-column `units`) would be read past the one pointer below.
    Handle space(H5Aget_space(a), K::Dataspace, "H5Aget_space of attribute " + name + " of", obj);
    if (H5Sget_simple_extent_npoints(space) != 1)
        throw H5Error("HDF5: attribute " + name + " of " + located(obj) + " is not a single string",
                      "not a single string");
    if (H5Tis_variable_str(ft) > 0) {
        Handle t = vlen_string_type();
        char* p = nullptr;
        check(H5Aread(a, t, &p), "reading attribute " + name + " of", obj);
        std::string s = p ? p : "";
        Handle sp = scalar_space();
        H5Dvlen_reclaim(t, sp, H5P_DEFAULT, &p);
        return s;
    }
    const std::size_t n = H5Tget_size(ft);
    std::string s(n, '\0');
    check(H5Aread(a, ft, s.data()), "reading attribute " + name + " of", obj);
    s.resize(std::strlen(s.c_str()));
    return s;
}

std::int64_t read_attr_int(hid_t obj, const std::string& name) {
    Handle a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), K::Attribute, "opening attribute " + name + " of", obj);
    std::int64_t v = 0;
    check(H5Aread(a, H5T_NATIVE_INT64, &v), "reading attribute " + name + " of", obj);
    return v;
}

double read_attr_double(hid_t obj, const std::string& name) {
    Handle a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), K::Attribute, "opening attribute " + name + " of", obj);
    double v = 0;
    check(H5Aread(a, H5T_NATIVE_DOUBLE, &v), "reading attribute " + name + " of", obj);
    return v;
}

Handle create_dataset(hid_t loc, const std::string& path, hid_t type, const std::vector<hsize_t>& d,
                      const void* fill, const std::vector<hsize_t>& chunk) {
    Handle sp(H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr), K::Dataspace,
              "creating the dataspace of", loc, path);
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), K::Plist, "H5Pcreate");
    if (!chunk.empty()) check(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), "H5Pset_chunk");
    // Early allocation with the fill value written at allocation: every row exists from the start,
    // so rows written later with independent MPI-IO change raw data only, never metadata.
    check(H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_EARLY), "H5Pset_alloc_time");
    if (fill) {
        check(H5Pset_fill_value(dcpl, type, fill), "setting the fill value of", loc, path);
        check(H5Pset_fill_time(dcpl, H5D_FILL_TIME_ALLOC), "H5Pset_fill_time");
    }
    Handle lcpl(H5Pcreate(H5P_LINK_CREATE), K::Plist, "H5Pcreate");
    check(H5Pset_create_intermediate_group(lcpl, 1), "H5Pset_create_intermediate_group");
    return Handle(H5Dcreate2(loc, path.c_str(), type, sp, lcpl, dcpl, H5P_DEFAULT), K::Dataset,
                  "creating dataset", loc, path);
}

std::vector<hsize_t> dims(hid_t dset) {
    Handle sp(H5Dget_space(dset), K::Dataspace, "H5Dget_space of", dset);
    const int rank = H5Sget_simple_extent_ndims(sp);
    if (rank < 0) fail("H5Sget_simple_extent_ndims of", dset);
    std::vector<hsize_t> d(static_cast<std::size_t>(rank));
    if (rank > 0) H5Sget_simple_extent_dims(sp, d.data(), nullptr);
    return d;
}

namespace {
std::string rows_text(const char* verb, std::int64_t row0, std::int64_t nrows) {
    return std::string(verb) + " rows " + std::to_string(row0) + " to " + std::to_string(row0 + nrows - 1) + " of";
}

struct Selection {
    Handle file, mem;
};
Selection select_rows(hid_t dset, std::int64_t row0, std::int64_t nrows, std::int64_t col0 = 0,
                      std::int64_t ncols = -1) {
    Selection s;
    s.file = Handle(H5Dget_space(dset), K::Dataspace, "H5Dget_space of", dset);
    const int rank = H5Sget_simple_extent_ndims(s.file);
    hsize_t d[2] = {0, 0};
    H5Sget_simple_extent_dims(s.file, d, nullptr);
    if (rank < 1 || rank > 2)
        throw H5Error("HDF5: row access to " + located(dset) + " needs a 1-D or 2-D dataset, not rank " +
                          std::to_string(rank),
                      "wrong rank");
    if (row0 < 0 || nrows < 0 || static_cast<hsize_t>(row0 + nrows) > d[0])
        throw H5Error("HDF5: rows " + std::to_string(row0) + " to " + std::to_string(row0 + nrows - 1) + " of " +
                          located(dset) + " are out of range (it has " + std::to_string(d[0]) + " rows)",
                      "rows out of range");
    hsize_t start[2] = {static_cast<hsize_t>(row0), static_cast<hsize_t>(col0)};
    hsize_t count[2] = {static_cast<hsize_t>(nrows), ncols < 0 ? d[1] - static_cast<hsize_t>(col0)
                                                               : static_cast<hsize_t>(ncols)};
    check(H5Sselect_hyperslab(s.file, H5S_SELECT_SET, start, nullptr, count, nullptr), "selecting rows of", dset);
    s.mem = Handle(H5Screate_simple(rank, count, nullptr), K::Dataspace, "H5Screate_simple");
    return s;
}
}  // namespace

void write_rows(hid_t dset, hid_t mem, std::int64_t row0, std::int64_t nrows, const void* buf, hid_t dxpl) {
    if (nrows == 0) return;
    Selection s = select_rows(dset, row0, nrows);
    check(H5Dwrite(dset, mem, s.mem, s.file, dxpl, buf), rows_text("writing", row0, nrows), dset);
}

void read_rows(hid_t dset, hid_t mem, std::int64_t row0, std::int64_t nrows, void* buf, hid_t dxpl) {
    if (nrows == 0) return;
    Selection s = select_rows(dset, row0, nrows);
    check(H5Dread(dset, mem, s.mem, s.file, dxpl, buf), rows_text("reading", row0, nrows), dset);
}

void read_block(hid_t dset, hid_t mem, std::int64_t row0, std::int64_t nrows, std::int64_t col0,
                std::int64_t ncols, void* buf) {
    if (nrows == 0 || ncols == 0) return;
    Selection s = select_rows(dset, row0, nrows, col0, ncols);
    check(H5Dread(dset, mem, s.mem, s.file, H5P_DEFAULT, buf),
          rows_text("reading", row0, nrows) + " columns " + std::to_string(col0) + " to " +
              std::to_string(col0 + ncols - 1) + " of",
          dset);
}

namespace {
template <class T>
void write_vec(hid_t loc, const std::string& path, const std::vector<T>& v, const std::vector<hsize_t>& shape,
               hid_t ftype, hid_t mtype) {
    std::vector<hsize_t> d = shape.empty() ? std::vector<hsize_t>{v.size()} : shape;
    unlink(loc, path);
    Handle ds = create_dataset(loc, path, ftype, d, nullptr);
    if (!v.empty()) check(H5Dwrite(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "writing dataset", ds);
}
}  // namespace

void write_vector(hid_t loc, const std::string& path, const std::vector<double>& v,
                  const std::vector<hsize_t>& shape) {
    write_vec(loc, path, v, shape, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}

void write_vector(hid_t loc, const std::string& path, const std::vector<std::int64_t>& v,
                  const std::vector<hsize_t>& shape) {
    write_vec(loc, path, v, shape, H5T_STD_I64LE, H5T_NATIVE_INT64);
}

void write_scalar(hid_t loc, const std::string& path, double v) {
    unlink(loc, path);
    Handle sp = scalar_space();
    Handle lcpl(H5Pcreate(H5P_LINK_CREATE), K::Plist, "H5Pcreate");
    check(H5Pset_create_intermediate_group(lcpl, 1), "H5Pset_create_intermediate_group");
    Handle ds(H5Dcreate2(loc, path.c_str(), H5T_IEEE_F64LE, sp, lcpl, H5P_DEFAULT, H5P_DEFAULT), K::Dataset,
              "creating " + path);
    check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v), "writing dataset", ds);
}

void write_scalar(hid_t loc, const std::string& path, std::int64_t v) {
    unlink(loc, path);
    Handle sp = scalar_space();
    Handle lcpl(H5Pcreate(H5P_LINK_CREATE), K::Plist, "H5Pcreate");
    check(H5Pset_create_intermediate_group(lcpl, 1), "H5Pset_create_intermediate_group");
    Handle ds(H5Dcreate2(loc, path.c_str(), H5T_STD_I64LE, sp, lcpl, H5P_DEFAULT, H5P_DEFAULT), K::Dataset,
              "creating " + path);
    check(H5Dwrite(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v), "writing dataset", ds);
}

void write_strings(hid_t loc, const std::string& path, const std::vector<std::string>& v) {
    unlink(loc, path);
    Handle t = vlen_string_type();
    Handle ds = create_dataset(loc, path, t, {v.size()}, nullptr);
    std::vector<const char*> p;
    p.reserve(v.size());
    for (const auto& s : v) p.push_back(s.c_str());
    if (!v.empty()) check(H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()), "writing dataset", ds);
}

std::vector<double> read_doubles(hid_t loc, const std::string& path) {
    Handle ds = open_dataset(loc, path);
    Handle sp(H5Dget_space(ds), K::Dataspace, "H5Dget_space of", ds);
    const hssize_t n = H5Sget_simple_extent_npoints(sp);
    std::vector<double> v(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
    if (n > 0) check(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "reading dataset", ds);
    return v;
}

std::vector<std::int64_t> read_int64s(hid_t loc, const std::string& path) {
    Handle ds = open_dataset(loc, path);
    Handle sp(H5Dget_space(ds), K::Dataspace, "H5Dget_space of", ds);
    const hssize_t n = H5Sget_simple_extent_npoints(sp);
    std::vector<std::int64_t> v(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
    if (n > 0) check(H5Dread(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "reading dataset", ds);
    return v;
}

std::vector<std::string> read_strings(hid_t loc, const std::string& path) {
    Handle ds = open_dataset(loc, path);
    Handle sp(H5Dget_space(ds), K::Dataspace, "H5Dget_space of", ds);
    Handle ft(H5Dget_type(ds), K::Datatype, "H5Dget_type of", ds);
    const hssize_t n = H5Sget_simple_extent_npoints(sp);
    std::vector<std::string> out;
    if (n <= 0) return out;
    if (H5Tis_variable_str(ft) > 0) {
        Handle t = vlen_string_type();
        std::vector<char*> p(static_cast<std::size_t>(n), nullptr);
        check(H5Dread(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()), "reading dataset", ds);
        for (char* s : p) out.emplace_back(s ? s : "");
        H5Dvlen_reclaim(t, sp, H5P_DEFAULT, p.data());
    } else {
        const std::size_t len = H5Tget_size(ft);
        std::vector<char> buf(len * static_cast<std::size_t>(n) + 1, '\0');
        check(H5Dread(ds, ft, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), "reading dataset", ds);
        for (hssize_t i = 0; i < n; ++i) {
            const char* s = buf.data() + static_cast<std::size_t>(i) * len;
            out.emplace_back(s, strnlen(s, len));
        }
    }
    return out;
}

std::vector<std::string> list_group(hid_t loc, const std::string& path) {
    Handle g = open_group(loc, path);
    H5G_info_t info;
    check(H5Gget_info(g, &info), "listing group", g);
    std::vector<std::string> names;
    for (hsize_t i = 0; i < info.nlinks; ++i) {
        const ssize_t len = H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
        if (len < 0) fail("reading link name " + std::to_string(i) + " of group", g);
        std::string s(static_cast<std::size_t>(len) + 1, '\0');
        H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, s.data(), s.size(), H5P_DEFAULT);
        s.resize(static_cast<std::size_t>(len));
        names.push_back(s);
    }
    return names;
}

namespace {
herr_t collect_dataset(hid_t, const char* name, const H5O_info_t* info, void* data) {
    if (info->type == H5O_TYPE_DATASET) static_cast<std::vector<std::string>*>(data)->push_back(std::string("/") + name);
    return 0;
}
}  // namespace

std::vector<std::string> list_datasets(hid_t loc) {
    // One recursive visit (H5Ovisit2 with the basic object info: the type) rather than a group
    // open per level: the final phase describes every dataset of the file.
    std::vector<std::string> out;
    check(H5Ovisit2(loc, H5_INDEX_NAME, H5_ITER_INC, collect_dataset, &out, H5O_INFO_BASIC), "visiting the objects of", loc);
    return out;
}

}  // namespace tribomc::io
