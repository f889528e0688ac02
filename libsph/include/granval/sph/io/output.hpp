#pragma once
// Writers of a run folder (docs/formats.md): particles.h5 + particles.xdmf (ParaView time series),
// diagnostics.csv, probes.csv and profiles.h5. Every file is written under a temporary name while the run
// goes and renamed when it ends (complete, failed or interrupted), so nothing looks complete before it is.
#include "granval/core/h5.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace granval::sph {

/// One particle set at one output time, fields converted to double for writing.
struct SnapshotSet {
    std::string name;
    std::vector<double> position;                       ///< [N, 3] (z = 0 in 2D, as ParaView expects)
    std::map<std::string, std::vector<double>> vectors; ///< [N, 3]
    std::map<std::string, std::vector<double>> scalars; ///< [N]
    [[nodiscard]] std::size_t size() const { return position.size() / 3; }
};

class SnapshotWriter {
public:
    /// Opens DIR/particles.h5.partial (truncating, or appending after `existing_outputs` on resume).
    SnapshotWriter(std::filesystem::path dir, std::size_t existing_outputs);
    SnapshotWriter(const SnapshotWriter&) = delete;
    SnapshotWriter& operator=(const SnapshotWriter&) = delete;
    ~SnapshotWriter();

    void write(double time, const std::vector<SnapshotSet>& sets);
    /// Closes the file, renames it to particles.h5 and writes particles.xdmf for every snapshot written.
    /// After a failed write() it leaves only particles.h5.partial; throws when the close or the rename fails.
    void finish();
    [[nodiscard]] std::size_t outputs() const { return times_.size(); }

private:
    void write_snapshot(double time, const std::vector<SnapshotSet>& sets);
    std::string xdmf() const;
    std::filesystem::path dir_;
    h5::Handle file_;
    std::vector<double> times_;
    struct SetLayout {
        std::string name;
        std::size_t count;
        std::vector<std::string> vectors, scalars;
    };
    std::vector<std::vector<SetLayout>> layout_; // per output, what the XDMF must reference
    bool finished_ = false;
    bool failed_ = false; ///< a write failed: the file is never renamed into place
};

/// Rows of a CSV time series kept in memory (small: one row per output) and written atomically.
struct TimeSeriesTable {
    std::vector<std::string> columns;
    std::vector<std::vector<double>> rows;
    void write_csv(const std::filesystem::path& path) const;
};

} // namespace granval::sph
