#include "granval/core/profile_series.hpp"

#include "granval/core/atomic_file.hpp"
#include "granval/core/error.hpp"
#include "granval/core/h5.hpp"
#include "granval/core/schema.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace granval {

double ProfileSeries::runout(std::size_t it) const { return std::abs(front.at(it) - gate_x); }

void ProfileSeries::validate(const std::string& where) const {
    auto bad = [&](const std::string& what) { throw Error(where + ": " + what); };
    if (x.empty()) bad("'x' is empty: a profile series needs at least one position");
    for (std::size_t i = 1; i < x.size(); ++i)
        if (!(x[i] > x[i - 1])) bad("'x' must be strictly increasing (x[" + std::to_string(i) + "] = " +
                                    std::to_string(x[i]) + " after " + std::to_string(x[i - 1]) + ")");
    for (std::size_t i = 1; i < t.size(); ++i)
        if (!(t[i] > t[i - 1])) bad("'t' must be strictly increasing (t[" + std::to_string(i) + "] = " +
                                    std::to_string(t[i]) + " after " + std::to_string(t[i - 1]) + ")");
    if (h.size() != t.size() * x.size())
        bad("'h' has " + std::to_string(h.size()) + " values, expected nt * nx = " + std::to_string(t.size()) +
            " * " + std::to_string(x.size()));
    if (front.size() != t.size())
        bad("'front' has " + std::to_string(front.size()) + " values, expected nt = " + std::to_string(t.size()));
    if (!confidence.empty() && confidence.size() != h.size())
        bad("'confidence' has " + std::to_string(confidence.size()) + " values, expected nt * nx");
    // Heights: NaN (unknown) or finite in [0, kMaxHeight]; confidence: NaN or in [0, 1]. The frame and the
    // position name the sample.
    auto sample = [&](std::size_t i) {
        const std::size_t it = i / x.size(), ix = i % x.size();
        return "frame " + std::to_string(it) +
               (it < t.size() ? " (t = " + config::format_real(t[it]) + " s)" : "") +
               ", x = " + config::format_real(x[ix]) + " m";
    };
    for (std::size_t i = 0; i < h.size(); ++i) {
        const double v = h[i];
        if (std::isnan(v)) continue;
        if (!(v >= 0.0 && v <= kMaxHeight))
            bad("'h' at " + sample(i) + " is " + config::format_real(v) +
                " m; heights are NaN (unknown) or in [0, " + config::format_real(kMaxHeight) + "] m");
    }
    for (std::size_t i = 0; i < confidence.size(); ++i) {
        const double v = confidence[i];
        if (!std::isnan(v) && !(v >= 0.0 && v <= 1.0))
            bad("'confidence' at " + sample(i) + " is " + config::format_real(v) +
                "; expected NaN or a value in [0, 1]");
    }
    for (std::size_t it = 0; it < front.size(); ++it)
        if (std::isinf(front[it]))
            bad("'front' at frame " + std::to_string(it) + " is " + config::format_real(front[it]) +
                "; expected a position in m or NaN");
    if (source != "experiment" && source != "simulation")
        bad("attribute 'source' is '" + source + "', expected 'experiment' or 'simulation'");
    if (flow_direction != 1 && flow_direction != -1)
        bad("attribute 'flow_direction' is " + std::to_string(flow_direction) + ", expected +1 or -1");
    if (!std::isfinite(gate_x)) bad("attribute 'gate_x' must be a finite position in m");
    if (!std::isfinite(t0)) bad("attribute 't0' must be a finite time in s");
}

void write_profile_series(const std::filesystem::path& path, const ProfileSeries& s) {
    s.validate("profile series for '" + path.string() + "'");
    AtomicFile out(path);
    {
        h5::Handle file = h5::create_file(out.temp_path());
        h5::Handle g = h5::create_group(file, "profiles");
        const auto nt = static_cast<hsize_t>(s.nt()), nx = static_cast<hsize_t>(s.nx());
        h5::write_dataset(g, "x", s.x);
        h5::write_dataset(g, "t", s.t);
        h5::write_dataset(g, "h", s.h.data(), {nt, nx});
        h5::write_dataset(g, "front", s.front);
        if (!s.confidence.empty()) h5::write_dataset(g, "confidence", s.confidence.data(), {nt, nx});
        h5::write_attribute(g, "schema_version", kProfileSchemaVersion);
        h5::write_attribute(g, "units", std::string("SI"));
        h5::write_attribute(g, "source", s.source);
        h5::write_attribute(g, "gate_x", s.gate_x);
        h5::write_attribute(g, "flow_direction", static_cast<std::int64_t>(s.flow_direction));
        h5::write_attribute(g, "t0", s.t0);
        h5::write_attribute(g, "column_height", s.column_height);
        h5::write_attribute(g, "column_length", s.column_length);
        for (const auto& [key, value] : s.provenance) h5::write_attribute(g, "provenance." + key, value);
        g.reset();
        h5::close_file(file, path);
    }
    out.commit();
}

ProfileSeries read_profile_series(const std::filesystem::path& path) {
    const std::string where = "profile series '" + path.string() + "'";
    h5::Handle file = h5::open_file(path);
    if (!h5::exists(file, "profiles")) throw Error(where + ": group '/profiles' is missing (not a profile series)");
    h5::Handle g = h5::open_group(file, "profiles");
    const auto version = h5::read_attribute_int(g, "schema_version");
    if (!version) throw Error(where + ": attribute 'schema_version' is missing");
    if (*version != kProfileSchemaVersion)
        throw Error(where + ": schema_version is " + std::to_string(*version) + ", this build reads version " +
                    std::to_string(kProfileSchemaVersion));
    const auto units = h5::read_attribute_string(g, "units");
    if (!units || *units != "SI")
        throw Error(where + ": attribute 'units' is '" + units.value_or("<missing>") + "', expected 'SI'");
    auto required_string = [&](const char* key) {
        auto v = h5::read_attribute_string(g, key);
        if (!v) throw Error(where + ": attribute '" + std::string(key) + "' is missing");
        return *v;
    };
    auto required_double = [&](const char* key) {
        auto v = h5::read_attribute_double(g, key);
        if (!v) throw Error(where + ": attribute '" + std::string(key) + "' is missing");
        return *v;
    };
    ProfileSeries s;
    s.x = h5::read_dataset<double>(g, "x");
    s.t = h5::read_dataset<double>(g, "t");
    std::vector<hsize_t> dims;
    s.h = h5::read_dataset<double>(g, "h", &dims);
    if (dims.size() != 2 || dims[0] != s.t.size() || dims[1] != s.x.size())
        throw Error(where + ": dataset 'h' must have shape [nt, nx] = [" + std::to_string(s.t.size()) + ", " +
                    std::to_string(s.x.size()) + "]");
    s.front = h5::read_dataset<double>(g, "front");
    if (h5::exists(g, "confidence")) s.confidence = h5::read_dataset<double>(g, "confidence");
    s.source = required_string("source");
    s.gate_x = required_double("gate_x");
    // Checked before the conversion: a NaN or huge value has no int (undefined behaviour).
    const double flow_direction = required_double("flow_direction");
    if (flow_direction != 1.0 && flow_direction != -1.0)
        throw Error(where + ": attribute 'flow_direction' is " + format_real(flow_direction) +
                    ", expected +1 or -1");
    s.flow_direction = static_cast<int>(flow_direction);
    s.t0 = required_double("t0");
    s.column_height = h5::read_attribute_double(g, "column_height").value_or(s.column_height);
    s.column_length = h5::read_attribute_double(g, "column_length").value_or(s.column_length);
    for (const std::string& name : h5::attribute_names(g))
        if (name.rfind("provenance.", 0) == 0)
            s.provenance[name.substr(11)] = h5::read_attribute_string(g, name).value_or("");
    s.validate(where);
    return s;
}

void write_profile_series_csv(const std::filesystem::path& path, const ProfileSeries& s) {
    std::ostringstream out;
    out << std::setprecision(9);
    out << "# granval profile series, source=" << s.source << ", gate_x=" << s.gate_x
        << " m, flow_direction=" << s.flow_direction << ", t0=" << s.t0 << " s\n";
    out << "t_s,x_m,h_m" << (s.confidence.empty() ? "" : ",confidence") << "\n";
    for (std::size_t it = 0; it < s.nt(); ++it)
        for (std::size_t ix = 0; ix < s.nx(); ++ix) {
            out << s.t[it] << ',' << s.x[ix] << ',' << s.h_at(it, ix);
            if (!s.confidence.empty()) out << ',' << s.confidence[it * s.nx() + ix];
            out << '\n';
        }
    write_text_atomic(path, out.str());
    std::ostringstream fronts;
    fronts << std::setprecision(9) << "t_s,front_m,runout_m\n";
    for (std::size_t it = 0; it < s.nt(); ++it) fronts << s.t[it] << ',' << s.front[it] << ',' << s.runout(it) << '\n';
    std::filesystem::path fpath = path;
    fpath.replace_extension(".front.csv");
    write_text_atomic(fpath, fronts.str());
}

} // namespace granval
