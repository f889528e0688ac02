#include "granval/sph/io/output.hpp"

#include "granval/core/atomic_file.hpp"
#include "granval/core/error.hpp"
#include "granval/core/schema.hpp"

#include <cerrno>
#include <cstdio>
#include <sstream>
#include <system_error>

namespace granval::sph {

namespace fs = std::filesystem;

namespace {
std::string group_name(std::size_t k) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%06zu", k);
    return buf;
}

void write_set(hid_t parent, const SnapshotSet& s) {
    h5::Handle g = h5::create_group(parent, s.name);
    const auto n = static_cast<hsize_t>(s.size());
    h5::write_dataset(g, "position", s.position.data(), {n, 3});
    for (const auto& [name, v] : s.vectors) h5::write_dataset(g, name, v.data(), {n, 3});
    for (const auto& [name, v] : s.scalars) h5::write_dataset(g, name, v.data(), {n});
}
} // namespace

SnapshotWriter::SnapshotWriter(fs::path dir, std::size_t existing_outputs) : dir_(std::move(dir)) {
    const fs::path partial = dir_ / "particles.h5.partial";
    if (existing_outputs > 0) {
        const fs::path done = dir_ / "particles.h5";
        if (fs::exists(done)) fs::rename(done, partial);
        file_ = h5::open_file(partial, true);
        h5::Handle snaps = h5::open_group(file_, "snapshots");
        for (std::size_t k = 0; k < existing_outputs; ++k) {
            const std::string name = group_name(k);
            if (!h5::exists(snaps, name))
                throw Error("resume: '" + partial.string() + "' lacks snapshot " + name + " that the checkpoint expects");
            h5::Handle g = h5::open_group(snaps, name);
            times_.push_back(h5::read_attribute_double(g, "time").value_or(0.0));
            std::vector<SetLayout> sets;
            for (const std::string& set_name : h5::children(g)) {
                h5::Handle sg = h5::open_group(g, set_name);
                SetLayout l{set_name, static_cast<std::size_t>(h5::dataset_shape(sg, "position").at(0)), {}, {}};
                for (const std::string& field : h5::children(sg)) {
                    if (field == "position") continue;
                    (h5::dataset_shape(sg, field).size() == 2 ? l.vectors : l.scalars).push_back(field);
                }
                sets.push_back(std::move(l));
            }
            layout_.push_back(std::move(sets));
        }
        // Snapshots beyond the checkpoint (written after it, before the interruption) are dropped.
        for (std::size_t k = existing_outputs;; ++k) {
            const std::string name = group_name(k);
            if (!h5::exists(snaps, name)) break;
            H5Ldelete(snaps, name.c_str(), H5P_DEFAULT);
        }
        return;
    }
    file_ = h5::create_file(partial);
    h5::Handle snaps = h5::create_group(file_, "snapshots");
}

SnapshotWriter::~SnapshotWriter() {
    try {
        finish();
    } catch (...) { // destructors must not throw; finish() is called explicitly on the normal path
    }
}

void SnapshotWriter::write(double time, const std::vector<SnapshotSet>& sets) {
    if (failed_) throw Error("'" + (dir_ / "particles.h5.partial").string() + "': an earlier write failed");
    try {
        write_snapshot(time, sets);
    } catch (const Error&) {
        failed_ = true; // the file may hold half a snapshot: it is never renamed into place
        throw;
    }
}

void SnapshotWriter::write_snapshot(double time, const std::vector<SnapshotSet>& sets) {
    h5::Handle snaps = h5::open_group(file_, "snapshots");
    h5::Handle g = h5::create_group(snaps, group_name(times_.size()));
    h5::write_attribute(g, "time", time);
    std::vector<SetLayout> layout;
    for (const SnapshotSet& s : sets) {
        write_set(g, s);
        SetLayout l{s.name, s.size(), {}, {}};
        for (const auto& [n, v] : s.vectors) l.vectors.push_back(n);
        for (const auto& [n, v] : s.scalars) l.scalars.push_back(n);
        layout.push_back(std::move(l));
    }
    g.reset();
    snaps.reset();
    errno = 0;
    if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0)
        throw Error("cannot write '" + (dir_ / "particles.h5.partial").string() + "': " +
                    system_cause("write failed") + " (snapshot at t = " + config::format_real(time) + " s)");
    layout_.push_back(std::move(layout));
    times_.push_back(time);
}

std::string SnapshotWriter::xdmf() const {
    std::ostringstream x;
    x.precision(10);
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      << "  <Grid Name=\"run\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    auto data = [&](const std::string& path, std::size_t n, bool vector) {
        x << "<DataItem Dimensions=\"" << n << (vector ? " 3" : "")
          << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">particles.h5:" << path << "</DataItem>";
    };
    auto grid = [&](const SetLayout& l, const std::string& path) {
        x << "    <Grid Name=\"" << l.name << "\" GridType=\"Uniform\">\n"
          << "     <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << l.count << "\"/>\n"
          << "     <Geometry GeometryType=\"XYZ\">";
        data(path + "/position", l.count, true);
        x << "</Geometry>\n";
        for (const auto& [fields, vector] : {std::pair{&l.vectors, true}, std::pair{&l.scalars, false}})
            for (const std::string& f : *fields) {
                x << "     <Attribute Name=\"" << f << "\" AttributeType=\"" << (vector ? "Vector" : "Scalar")
                  << "\" Center=\"Node\">";
                data(path + "/" + f, l.count, vector);
                x << "</Attribute>\n";
            }
        x << "    </Grid>\n";
    };
    for (std::size_t k = 0; k < times_.size(); ++k) {
        x << "   <Grid Name=\"t" << k << "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
          << "    <Time Value=\"" << times_[k] << "\"/>\n";
        for (const SetLayout& l : layout_[k]) grid(l, "/snapshots/" + group_name(k) + "/" + l.name);
        x << "   </Grid>\n";
    }
    x << "  </Grid>\n </Domain>\n</Xdmf>\n";
    return x.str();
}

void SnapshotWriter::finish() {
    if (finished_) return;
    finished_ = true;
    const fs::path partial = dir_ / "particles.h5.partial";
    if (failed_) {
        // The failed write was reported when it happened; the half-written file stays under its temporary
        // name, and neither particles.h5 nor particles.xdmf is written.
        file_.reset();
        return;
    }
    h5::close_file(file_, partial);
    std::error_code ec;
    fs::rename(partial, dir_ / "particles.h5", ec);
    if (ec) throw Error("cannot rename '" + partial.string() + "' to particles.h5: " + ec.message());
    write_text_atomic(dir_ / "particles.xdmf", xdmf());
}

void TimeSeriesTable::write_csv(const fs::path& path) const {
    std::ostringstream out;
    for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
    out << "\n";
    for (const auto& row : rows) {
        for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << config::format_real(row[c]);
        out << "\n";
    }
    write_text_atomic(path, out.str());
}

} // namespace granval::sph
