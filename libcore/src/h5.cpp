#include "granval/core/h5.hpp"

#include "granval/core/atomic_file.hpp"
#include "granval/core/error.hpp"

#include <algorithm>
#include <cerrno>
#include <type_traits>

namespace granval::h5 {
namespace {

// HDF5 prints a stack trace to stderr on every failed call unless told not to; granval reports its own
// errors. And no clean-up at exit: a file whose close failed (a full disk) stays half-open inside the
// library, and closing it again at exit crashes; every file granval writes is closed explicitly before.
struct SilenceHdf5 {
    SilenceHdf5() {
        H5dont_atexit();
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }
};
const SilenceHdf5 silence_once;

template <class T>
hid_t native_type() {
    if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
    else if constexpr (std::is_same_v<T, float>) return H5T_NATIVE_FLOAT;
    else if constexpr (std::is_same_v<T, std::int32_t>) return H5T_NATIVE_INT32;
    else if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
    else if constexpr (std::is_same_v<T, std::uint8_t>) return H5T_NATIVE_UINT8;
    else static_assert(sizeof(T) == 0, "unsupported HDF5 element type");
}

// The system's reason for the last failed write, for messages: HDF5 leaves errno from the failed call.
std::string last_cause() {
    return system_cause("write failed");
}

[[noreturn]] void fail(hid_t loc, const std::string& what) {
    throw Error("HDF5 file '" + file_name(loc) + "': " + what);
}

// The i-th name (in name order) of the links or attributes of loc: H5Lget_name_by_idx or H5Aget_name_by_idx.
template <class GetName>
std::string name_by_index(GetName get, hid_t loc, hsize_t i) {
    const ssize_t n = get(loc, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (n < 0) fail(loc, "cannot read a name");
    std::string s(static_cast<std::size_t>(n) + 1, '\0');
    get(loc, ".", H5_INDEX_NAME, H5_ITER_INC, i, s.data(), s.size(), H5P_DEFAULT);
    s.resize(static_cast<std::size_t>(n));
    return s;
}

} // namespace

std::string file_name(hid_t loc) {
    const ssize_t n = H5Fget_name(loc, nullptr, 0);
    if (n <= 0) return "?";
    std::string s(static_cast<std::size_t>(n) + 1, '\0');
    H5Fget_name(loc, s.data(), s.size());
    s.resize(static_cast<std::size_t>(n));
    return s;
}

namespace {
// File access: closing the file closes whatever is still open in it, so H5Fclose's result is the file's.
Handle strong_close_access() {
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    if (fapl.id() < 0 || H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG) < 0)
        throw Error("HDF5: cannot set up file access properties");
    return fapl;
}
} // namespace

Handle create_file(const std::filesystem::path& path) {
    const Handle fapl = strong_close_access();
    errno = 0;
    const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    if (id < 0) throw Error("cannot create HDF5 file '" + path.string() + "': " + last_cause());
    return {id, H5Fclose};
}

Handle open_file(const std::filesystem::path& path, bool writable) {
    if (!std::filesystem::exists(path)) throw Error("file not found: '" + path.string() + "'");
    const Handle fapl = strong_close_access();
    const hid_t id = H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, fapl);
    if (id < 0) throw Error("'" + path.string() + "' is not a readable HDF5 file");
    return {id, H5Fclose};
}

void close_file(Handle& file, const std::filesystem::path& path) {
    if (file.id() < 0) return;
    errno = 0;
    const bool flushed = H5Fflush(file, H5F_SCOPE_GLOBAL) >= 0;
    const std::string cause = flushed ? std::string() : last_cause();
    errno = 0;
    const bool closed = file.close();
    if (!flushed || !closed)
        throw Error("cannot write HDF5 file '" + path.string() + "': " + (flushed ? last_cause() : cause) +
                    " (the file is incomplete and was not kept)");
}

Handle create_group(hid_t loc, const std::string& name) {
    const hid_t id = H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (id < 0) fail(loc, "cannot create group '" + name + "'");
    return {id, H5Gclose};
}

Handle open_group(hid_t loc, const std::string& name) {
    if (!exists(loc, name)) fail(loc, "group '" + name + "' is missing");
    const hid_t id = H5Gopen2(loc, name.c_str(), H5P_DEFAULT);
    if (id < 0) fail(loc, "cannot open group '" + name + "'");
    return {id, H5Gclose};
}

bool exists(hid_t loc, const std::string& name) { return H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0; }

bool has_attribute(hid_t loc, const std::string& name) { return H5Aexists(loc, name.c_str()) > 0; }

std::vector<std::string> children(hid_t loc) {
    H5G_info_t info;
    if (H5Gget_info(loc, &info) < 0) fail(loc, "cannot list a group");
    std::vector<std::string> names;
    for (hsize_t i = 0; i < info.nlinks; ++i) names.push_back(name_by_index(H5Lget_name_by_idx, loc, i));
    return names;
}

std::vector<hsize_t> dataset_shape(hid_t loc, const std::string& name) {
    if (!exists(loc, name)) fail(loc, "dataset '" + name + "' is missing");
    Handle set(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose);
    Handle space(H5Dget_space(set), H5Sclose);
    std::vector<hsize_t> shape(static_cast<std::size_t>(std::max(0, H5Sget_simple_extent_ndims(space))));
    H5Sget_simple_extent_dims(space, shape.data(), nullptr);
    return shape;
}

template <class T>
void write_dataset(hid_t loc, const std::string& name, const T* data, const std::vector<hsize_t>& dims) {
    Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
    if (space.id() < 0) fail(loc, "cannot create dataspace for '" + name + "'");
    Handle set(H5Dcreate2(loc, name.c_str(), native_type<T>(), space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
               H5Dclose);
    if (set.id() < 0) fail(loc, "cannot create dataset '" + name + "'");
    errno = 0;
    if (H5Dwrite(set, native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
        fail(loc, "cannot write dataset '" + name + "': " + last_cause());
}

template <class T>
std::vector<T> read_dataset(hid_t loc, const std::string& name, std::vector<hsize_t>* dims) {
    if (!exists(loc, name)) fail(loc, "dataset '" + name + "' is missing");
    Handle set(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose);
    if (set.id() < 0) fail(loc, "cannot open dataset '" + name + "'");
    Handle space(H5Dget_space(set), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space);
    if (rank < 0) fail(loc, "cannot read the shape of '" + name + "'");
    std::vector<hsize_t> shape(static_cast<std::size_t>(rank));
    H5Sget_simple_extent_dims(space, shape.data(), nullptr);
    std::size_t n = 1;
    for (hsize_t d : shape) n *= static_cast<std::size_t>(d);
    std::vector<T> out(n);
    if (n > 0 && H5Dread(set, native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
        fail(loc, "cannot read dataset '" + name + "' as " + (std::is_floating_point_v<T> ? "float" : "integer"));
    if (dims) *dims = shape;
    return out;
}

#define GRANVAL_H5_INSTANTIATE(T)                                                                            \
    template void write_dataset<T>(hid_t, const std::string&, const T*, const std::vector<hsize_t>&);        \
    template std::vector<T> read_dataset<T>(hid_t, const std::string&, std::vector<hsize_t>*);
GRANVAL_H5_INSTANTIATE(double)
GRANVAL_H5_INSTANTIATE(float)
GRANVAL_H5_INSTANTIATE(std::int32_t)
GRANVAL_H5_INSTANTIATE(std::int64_t)
GRANVAL_H5_INSTANTIATE(std::uint8_t)
#undef GRANVAL_H5_INSTANTIATE

namespace {
void write_scalar_attribute(hid_t loc, const std::string& name, hid_t type, const void* value) {
    if (has_attribute(loc, name)) H5Adelete(loc, name.c_str());
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(H5Acreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (attr.id() < 0 || H5Awrite(attr, type, value) < 0) fail(loc, "cannot write attribute '" + name + "'");
}
} // namespace

void write_attribute(hid_t loc, const std::string& name, double value) {
    write_scalar_attribute(loc, name, H5T_NATIVE_DOUBLE, &value);
}

void write_attribute(hid_t loc, const std::string& name, std::int64_t value) {
    write_scalar_attribute(loc, name, H5T_NATIVE_INT64, &value);
}

void write_attribute(hid_t loc, const std::string& name, const std::string& value) {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, value.empty() ? 1 : value.size());
    H5Tset_strpad(type, H5T_STR_NULLTERM);
    H5Tset_cset(type, H5T_CSET_UTF8);
    const std::string padded = value.empty() ? std::string(1, '\0') : value;
    write_scalar_attribute(loc, name, type, padded.data());
}

namespace {
template <class T>
std::optional<T> read_numeric_attribute(hid_t loc, const std::string& name, hid_t mem_type) {
    if (!has_attribute(loc, name)) return std::nullopt;
    Handle attr(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose);
    Handle type(H5Aget_type(attr), H5Tclose);
    const H5T_class_t cls = H5Tget_class(type);
    if (cls != H5T_FLOAT && cls != H5T_INTEGER)
        fail(loc, "attribute '" + name + "' is not a number");
    T value{};
    if (H5Aread(attr, mem_type, &value) < 0) fail(loc, "cannot read attribute '" + name + "'");
    return value;
}
} // namespace

std::optional<double> read_attribute_double(hid_t loc, const std::string& name) {
    return read_numeric_attribute<double>(loc, name, H5T_NATIVE_DOUBLE);
}

std::optional<std::int64_t> read_attribute_int(hid_t loc, const std::string& name) {
    return read_numeric_attribute<std::int64_t>(loc, name, H5T_NATIVE_INT64);
}

std::optional<std::string> read_attribute_string(hid_t loc, const std::string& name) {
    if (!has_attribute(loc, name)) return std::nullopt;
    Handle attr(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose);
    Handle type(H5Aget_type(attr), H5Tclose);
    if (H5Tget_class(type) != H5T_STRING) fail(loc, "attribute '" + name + "' is not a string");
    if (H5Tis_variable_str(type) > 0) {
        char* buf = nullptr;
        Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
        H5Tset_size(mem, H5T_VARIABLE);
        if (H5Aread(attr, mem, &buf) < 0) fail(loc, "cannot read attribute '" + name + "'");
        std::string s = buf ? buf : "";
        H5free_memory(buf);
        return s;
    }
    const std::size_t size = H5Tget_size(type);
    std::string s(size, '\0');
    if (H5Aread(attr, type, s.data()) < 0) fail(loc, "cannot read attribute '" + name + "'");
    if (const auto nul = s.find('\0'); nul != std::string::npos) s.resize(nul);
    return s;
}

std::vector<std::string> attribute_names(hid_t loc) {
    std::vector<std::string> names;
    H5O_info_t info;
#if H5_VERSION_GE(1, 12, 0)
    H5Oget_info3(loc, &info, H5O_INFO_NUM_ATTRS);
#else
    H5Oget_info2(loc, &info, H5O_INFO_NUM_ATTRS);
#endif
    for (hsize_t i = 0; i < info.num_attrs; ++i) names.push_back(name_by_index(H5Aget_name_by_idx, loc, i));
    return names;
}

} // namespace granval::h5
