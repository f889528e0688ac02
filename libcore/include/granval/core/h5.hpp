#pragma once
// Thin RAII layer over the HDF5 C API: just what the profile series, snapshots and checkpoints need.
// Errors name the file and the object.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace granval::h5 {

class Handle {
public:
    using Closer = herr_t (*)(hid_t);
    Handle() = default;
    Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), closer_(o.closer_) {}
    Handle& operator=(Handle&& o) noexcept {
        if (this != &o) {
            reset();
            id_ = std::exchange(o.id_, H5I_INVALID_HID);
            closer_ = o.closer_;
        }
        return *this;
    }
    ~Handle() { reset(); }
    /// Closes without looking at the result (destructors, error paths).
    void reset() {
        if (id_ >= 0 && closer_) closer_(id_);
        id_ = H5I_INVALID_HID;
    }
    /// Closes and reports whether the close succeeded (for a file: whether its last data reached the disk).
    [[nodiscard]] bool close() {
        const bool ok = id_ < 0 || !closer_ || closer_(id_) >= 0;
        id_ = H5I_INVALID_HID;
        return ok;
    }
    [[nodiscard]] hid_t id() const { return id_; }
    operator hid_t() const { return id_; } // NOLINT: handles pass where the C API wants hid_t

private:
    hid_t id_ = H5I_INVALID_HID;
    Closer closer_ = nullptr;
};

/// Name of the file an object lives in (for messages).
std::string file_name(hid_t loc);

/// Creates (truncates) a file. Closing it closes every object still open in it (H5F_CLOSE_STRONG), so
/// close_file() reports the real outcome of the last writes.
Handle create_file(const std::filesystem::path& path);
Handle open_file(const std::filesystem::path& path, bool writable = false);
/// Flushes and closes a file that was written; throws granval::Error naming `path` and the cause (a full
/// disk, a file-size limit) when either fails. Every writer calls it before renaming the file into place.
void close_file(Handle& file, const std::filesystem::path& path);
Handle create_group(hid_t loc, const std::string& name);
Handle open_group(hid_t loc, const std::string& name);
bool exists(hid_t loc, const std::string& name);
bool has_attribute(hid_t loc, const std::string& name);
/// Names of the links (groups, datasets) directly under loc, in name order.
std::vector<std::string> children(hid_t loc);
/// Shape of a dataset.
std::vector<hsize_t> dataset_shape(hid_t loc, const std::string& name);

template <class T>
void write_dataset(hid_t loc, const std::string& name, const T* data, const std::vector<hsize_t>& dims);
template <class T>
void write_dataset(hid_t loc, const std::string& name, const std::vector<T>& data) {
    write_dataset(loc, name, data.data(), {static_cast<hsize_t>(data.size())});
}
/// Reads a whole dataset converted to T; dims receives its shape.
template <class T>
std::vector<T> read_dataset(hid_t loc, const std::string& name, std::vector<hsize_t>* dims = nullptr);

void write_attribute(hid_t loc, const std::string& name, double value);
void write_attribute(hid_t loc, const std::string& name, std::int64_t value);
void write_attribute(hid_t loc, const std::string& name, const std::string& value);
std::optional<double> read_attribute_double(hid_t loc, const std::string& name);
std::optional<std::int64_t> read_attribute_int(hid_t loc, const std::string& name);
std::optional<std::string> read_attribute_string(hid_t loc, const std::string& name);
std::vector<std::string> attribute_names(hid_t loc);

} // namespace granval::h5
