#pragma once
// Checkpoints for interruption and resume: the full integrator state of the particle sets (x, v, a, rho,
// drho, m, id at step n, so the kick-drift-kick continues exactly), named per-particle state arrays of the
// solver (the soil's stress, plastic strain, solid fraction, ...), the output bookkeeping and the in-memory
// time series. The resolved case is stored with it; resuming under a different case is refused, except for
// the keys that may change between sessions (time.end, output.checkpoint_interval, sph.threads).
#include "granval/core/atomic_file.hpp"
#include "granval/core/error.hpp"
#include "granval/core/h5.hpp"
#include "granval/sph/io/case.hpp"
#include "granval/sph/base/particles.hpp"

#include <filesystem>
#include <map>
#include <sstream>
#include <set>
#include <vector>

namespace granval::sph {

template <int Dim, class Real>
struct CheckpointData {
    ParticleSet<Dim, Real> fluid;                  ///< the water of a water-only run
    std::vector<ParticleSet<Dim, Real>> sets;      ///< the sets of a granular run, by name (soil, wall, water)
    std::map<std::string, std::vector<double>> fields; ///< named solver state arrays (granular runs)
    double time = 0.0;
    long steps = 0;
    std::size_t outputs = 0;
    double next_output = 0.0;
    double wall_time = 0.0;
    std::vector<std::vector<double>> diagnostics, probes, profile_h;
    std::vector<double> profile_t, profile_front;
};

namespace detail {
inline void write_table(hid_t g, const std::string& name, const std::vector<std::vector<double>>& rows) {
    const std::size_t cols = rows.empty() ? 0 : rows.front().size();
    std::vector<double> flat;
    for (const auto& r : rows) flat.insert(flat.end(), r.begin(), r.end());
    h5::write_dataset(g, name, flat.data(), {static_cast<hsize_t>(rows.size()), static_cast<hsize_t>(cols)});
}
inline std::vector<std::vector<double>> read_table(hid_t g, const std::string& name) {
    std::vector<hsize_t> dims;
    const std::vector<double> flat = h5::read_dataset<double>(g, name, &dims);
    std::vector<std::vector<double>> rows(dims.at(0));
    for (std::size_t r = 0; r < rows.size(); ++r)
        rows[r].assign(flat.begin() + static_cast<std::ptrdiff_t>(r * dims[1]),
                       flat.begin() + static_cast<std::ptrdiff_t>((r + 1) * dims[1]));
    return rows;
}
template <int Dim, class Real>
void write_set(hid_t f, const std::string& group, const ParticleSet<Dim, Real>& s) {
    h5::Handle g = h5::create_group(f, group);
    for (int d = 0; d < Dim; ++d) {
        const std::string ax = std::to_string(d);
        h5::write_dataset(g, "x" + ax, s.x[d]);
        h5::write_dataset(g, "v" + ax, s.v[d]);
        h5::write_dataset(g, "a" + ax, s.a[d]);
    }
    h5::write_dataset(g, "rho", s.rho);
    h5::write_dataset(g, "drho", s.drho); // the water's next midpoint density starts from it (integrator.hpp)
    h5::write_dataset(g, "m", s.m);
    h5::write_dataset(g, "id", s.id);
}

template <int Dim, class Real>
ParticleSet<Dim, Real> read_set(hid_t f, const std::string& group, const std::string& name) {
    h5::Handle g = h5::open_group(f, group);
    ParticleSet<Dim, Real> s;
    s.name = name;
    const std::vector<double> rho = h5::read_dataset<double>(g, "rho");
    const std::vector<double> m = h5::read_dataset<double>(g, "m");
    // drho: absent from the checkpoints of versions before the midpoint density (0: first order for one step)
    const std::vector<double> drho =
        h5::exists(g, "drho") ? h5::read_dataset<double>(g, "drho") : std::vector<double>(m.size(), 0.0);
    if (drho.size() != m.size())
        throw Error("checkpoint group '" + group + "': drho has " + std::to_string(drho.size()) +
                    " values, expected " + std::to_string(m.size()) + " (one per particle)");
    const std::vector<std::int64_t> id = h5::read_dataset<std::int64_t>(g, "id");
    std::array<std::vector<double>, Dim> x, v, a;
    for (int d = 0; d < Dim; ++d) {
        const std::string ax = std::to_string(d);
        x[d] = h5::read_dataset<double>(g, "x" + ax);
        v[d] = h5::read_dataset<double>(g, "v" + ax);
        a[d] = h5::read_dataset<double>(g, "a" + ax);
    }
    for (std::size_t i = 0; i < id.size(); ++i) {
        Vec<Dim, Real> pos;
        for (int d = 0; d < Dim; ++d) pos[d] = static_cast<Real>(x[d][i]);
        s.add(pos, static_cast<Real>(rho[i]), static_cast<Real>(m[i]), id[i]);
        s.drho[i] = static_cast<Real>(drho[i]);
        for (int d = 0; d < Dim; ++d) {
            s.v[d][i] = static_cast<Real>(v[d][i]);
            s.a[d][i] = static_cast<Real>(a[d][i]);
        }
    }
    return s;
}
} // namespace detail

template <int Dim, class Real>
CheckpointData<Dim, Real> read_checkpoint(const std::filesystem::path& path, const config::Config& cfg);

/// Writes the checkpoint under a temporary name, reads it back, and only then renames it onto `path`: a
/// failed write (full disk, file-size limit) throws naming the file and the cause and leaves the last good
/// checkpoint as it was.
template <int Dim, class Real>
void write_checkpoint(const std::filesystem::path& path, const CheckpointData<Dim, Real>& ck, const config::Config& cfg) {
    AtomicFile out(path);
    {
        h5::Handle f = h5::create_file(out.temp_path());
        h5::write_attribute(f, "case", cfg.to_toml());
        h5::write_attribute(f, "time", ck.time);
        h5::write_attribute(f, "steps", static_cast<std::int64_t>(ck.steps));
        h5::write_attribute(f, "outputs", static_cast<std::int64_t>(ck.outputs));
        h5::write_attribute(f, "next_output", ck.next_output);
        h5::write_attribute(f, "wall_time", ck.wall_time);
        detail::write_set(f, "fluid", ck.fluid);
        std::string names;
        for (const auto& set : ck.sets) {
            detail::write_set(f, "set_" + set.name, set);
            names += (names.empty() ? "" : ",") + set.name;
        }
        h5::write_attribute(f, "sets", names);
        {
            h5::Handle fg = h5::create_group(f, "fields");
            for (const auto& [name, values] : ck.fields)
                h5::write_dataset(fg, name, values);
        }
        detail::write_table(f, "diagnostics", ck.diagnostics);
        detail::write_table(f, "probes", ck.probes);
        detail::write_table(f, "profile_h", ck.profile_h);
        h5::write_dataset(f, "profile_t", ck.profile_t);
        h5::write_dataset(f, "profile_front", ck.profile_front);
        h5::close_file(f, out.temp_path());
    }
    try {
        const CheckpointData<Dim, Real> back = read_checkpoint<Dim, Real>(out.temp_path(), cfg);
        if (back.steps != ck.steps || back.fluid.size() != ck.fluid.size() ||
            back.sets.size() != ck.sets.size())
            throw Error("it reads back with other contents");
    } catch (const Error& e) {
        throw Error("checkpoint '" + out.temp_path().string() + "' does not read back (" + e.what() +
                    "); it was not kept");
    }
    out.commit();
}

/// Refuses (granval::Error naming the key and both values) a checkpoint written under another case, except
/// for the keys that may change between sessions.
inline void check_resume_case(hid_t file, const std::filesystem::path& path, const config::Config& cfg) {
    const auto stored = h5::read_attribute_string(file, "case");
    if (!stored) throw Error("checkpoint '" + path.string() + "' has no stored case");
    const config::Config then = config::parse(case_schema(), *stored, "checkpoint '" + path.string() + "'");
    static const std::set<std::string> may_change = {"time.end", "output.checkpoint_interval", "sph.threads",
                                                     "case.description"};
    const config::Config now = config::parse(case_schema(), cfg.to_toml(), "case");
    for (const config::KeySpec& k : case_schema().keys()) {
        if (may_change.count(k.key)) continue;
        auto text = [&](const config::Config& c) {
            const std::string toml = c.to_toml();
            const std::string leaf = "\n" + k.key.substr(k.key.rfind('.') + 1) + " = ";
            const std::string sec = "[" + k.key.substr(0, k.key.rfind('.')) + "]";
            const auto s0 = toml.find(sec);
            const auto at = toml.find(leaf, s0);
            return toml.substr(at, toml.find('\n', at + 1) - at);
        };
        if (text(then) != text(now))
            throw Error("--resume: key '" + k.key + "' differs from the checkpointed run (" + text(then).substr(1) +
                        " there, " + text(now).substr(1) + " now); only time.end, output.checkpoint_interval and "
                        "sph.threads may change when resuming");
    }
}

/// check_resume_case() of the checkpoint file at `path`.
inline void check_resume_case(const std::filesystem::path& path, const config::Config& cfg) {
    h5::Handle f = h5::open_file(path);
    check_resume_case(f, path, cfg);
}

template <int Dim, class Real>
CheckpointData<Dim, Real> read_checkpoint(const std::filesystem::path& path, const config::Config& cfg) {
    h5::Handle f = h5::open_file(path);
    check_resume_case(f, path, cfg);
    CheckpointData<Dim, Real> ck;
    ck.time = h5::read_attribute_double(f, "time").value();
    ck.steps = static_cast<long>(h5::read_attribute_int(f, "steps").value());
    ck.outputs = static_cast<std::size_t>(h5::read_attribute_int(f, "outputs").value());
    ck.next_output = h5::read_attribute_double(f, "next_output").value();
    ck.wall_time = h5::read_attribute_double(f, "wall_time").value();
    ck.fluid = detail::read_set<Dim, Real>(f, "fluid", "fluid");
    if (const auto names = h5::read_attribute_string(f, "sets"); names && !names->empty()) {
        std::stringstream ss(*names);
        for (std::string name; std::getline(ss, name, ',');) ck.sets.push_back(detail::read_set<Dim, Real>(f, "set_" + name, name));
    }
    if (h5::exists(f, "fields")) {
        h5::Handle fg = h5::open_group(f, "fields");
        for (const std::string& name : h5::children(fg)) ck.fields[name] = h5::read_dataset<double>(fg, name);
    }
    ck.diagnostics = detail::read_table(f, "diagnostics");
    ck.probes = detail::read_table(f, "probes");
    ck.profile_h = detail::read_table(f, "profile_h");
    ck.profile_t = h5::read_dataset<double>(f, "profile_t");
    ck.profile_front = h5::read_dataset<double>(f, "profile_front");
    return ck;
}

} // namespace granval::sph
