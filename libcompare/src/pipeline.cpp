#include "granval/compare/pipeline.hpp"

#include "granval/compare/report.hpp"
#include "granval/compare/report_index.hpp"
#include "granval/core/atomic_file.hpp"
#include "granval/core/error.hpp"
#include "granval/core/hash.hpp"
#include "granval/core/validation_keys.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

namespace granval::compare {
namespace fs = std::filesystem;
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The resolved case next to a simulation's profiles, when it carries a [validation] table.
std::optional<fs::path> resolved_case_with_validation(const fs::path& simulation) {
    const fs::path p = simulation.parent_path() / "case.resolved.toml";
    if (!fs::exists(p)) return std::nullopt;
    try {
        // A resolved case always holds [validation]; a case that set no tolerances has them all nan there
        // ("not judged"), and is compared without tolerances rather than refused.
        const toml::table t = toml::parse_file(p.string());
        const toml::table* v = t["validation"].as_table();
        if (!v) return std::nullopt;
        for (const config::JudgedMetric& j : config::judged_metric_definitions()) {
            const std::optional<double> max = (*v)[std::string(j.key) + "_max"].value<double>();
            if (max && !std::isnan(*max)) return p;
        }
    } catch (const toml::parse_error&) {
    }
    return std::nullopt;
}

// The particle spacing a solver recorded in the series' provenance ("dx", m), 0 when absent.
double provenance_dx(const ProfileSeries& s) {
    const auto it = s.provenance.find("dx");
    if (it == s.provenance.end()) return 0.0;
    char* end = nullptr;
    const double dx = std::strtod(it->second.c_str(), &end);
    return end && *end == '\0' && dx > 0.0 ? dx : 0.0;
}

} // namespace

Scores run_comparison(const ComparisonRequest& rq, ComparisonTimings* timings) {
    ComparisonTimings tm;
    auto t0 = std::chrono::steady_clock::now();
    std::optional<Tolerances> tol;
    std::optional<fs::path> tol_path =
        rq.tolerances ? rq.tolerances : resolved_case_with_validation(rq.simulation);
    if (tol_path)
        tol = load_tolerances(*tol_path);
    else if (rq.require_tolerances)
        throw Error(
            "no tolerances: give --tolerances FILE (a case file with a [validation] section), or compare a "
            "simulation whose folder holds a case.resolved.toml with one");
    ensure_writable_directory(rq.out);

    const ProfileSeries exp = read_profile_series(rq.experiment);
    const ProfileSeries sim = read_profile_series(rq.simulation);
    std::vector<InputFile> inputs{{"experiment", rq.experiment.string(), sha256_file(rq.experiment)},
                                  {"simulation", rq.simulation.string(), sha256_file(rq.simulation)}};
    UncertaintyInputs ui;
    ui.dx = rq.dx > 0.0 ? rq.dx : provenance_dx(sim);
    ui.assumed_order = rq.assumed_order;
    ui.u_input_rel = tol ? tol->u_input : 0.0;
    for (const fs::path& r : rq.repeats) {
        ui.repeats.emplace_back(r.string(), read_profile_series(r));
        inputs.push_back({"repeat", r.string(), sha256_file(r)});
    }
    for (const auto& [path, dx] : rq.resolutions) {
        ProfileSeries r = read_profile_series(path);
        const double r_dx = dx > 0.0 ? dx : provenance_dx(r);
        if (!(r_dx > 0.0))
            throw Error("--resolution '" + path.string() +
                        "': no particle spacing given (FILE=DX) and the series' provenance has no 'dx'");
        ui.resolutions.push_back({path.string(), std::move(r), r_dx});
        inputs.push_back(
            {"resolution dx=" + config::format_real(r_dx) + " m", path.string(), sha256_file(path)});
    }
    if (tol_path) inputs.push_back({"tolerances", tol_path->string(), sha256_file(*tol_path)});
    const fs::path resolved = rq.simulation.parent_path() / "case.resolved.toml";
    std::string resolved_text;
    if (fs::exists(resolved)) {
        inputs.push_back({"resolved case", resolved.string(), sha256_file(resolved)});
        std::ifstream in(resolved, std::ios::binary);
        std::ostringstream buf;
        buf << in.rdbuf();
        resolved_text = buf.str();
    }
    tm.read = seconds_since(t0);

    t0 = std::chrono::steady_clock::now();
    CompareOptions opt;
    opt.align.dx = rq.grid_dx;
    opt.align.lag_range = rq.lag_range ? *rq.lag_range : (tol ? tol->lag_range : 0.1);
    opt.collapse.threshold = rq.duration_threshold
                                 ? *rq.duration_threshold
                                 : (tol ? tol->duration_threshold : CollapseDurationOptions{}.threshold);
    if (rq.front_stop_distance)
        opt.front_stop.distance = *rq.front_stop_distance;
    else if (tol && std::isfinite(tol->front_stop_distance))
        opt.front_stop.distance = tol->front_stop_distance;
    const Comparison c = compare_series(exp, sim, opt, "experiment '" + rq.experiment.string() + "'",
                                        "simulation '" + rq.simulation.string() + "'");
    tm.compare = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    const Uncertainty u = assess_uncertainty(c, exp, sim, ui, opt);
    tm.uncertainty = seconds_since(t0);

    t0 = std::chrono::steady_clock::now();
    std::string name = rq.case_name;
    if (name.empty()) {
        auto it = sim.provenance.find("case");
        name = it != sim.provenance.end() && !it->second.empty()
                   ? fs::path(it->second).stem().string()
                   : fs::absolute(rq.out).lexically_normal().filename().string();
    }
    ReportData d;
    d.scores = make_scores(name, c, &u, tol ? &*tol : nullptr, std::move(inputs), exp, sim);
    if (!resolved_text.empty()) d.scores.reproducibility["resolved_case"] = resolved_text;
    d.aligned = c.aligned;
    d.per_time = c.per_time;
    d.h_exp_lo = u.h_exp_lo;
    d.h_exp_hi = u.h_exp_hi;
    if (tol) d.profile_times = tol->profile_times;
    const std::vector<double> shown = representative_times(c.aligned.t, d.profile_times);
    d.scores.alignment["profile_times"] = Json::numbers(shown);
    // Particle fields of submerged runs, at the first, middle and last overlay time (simulation clock).
    const fs::path particles = rq.simulation.parent_path() / "particles.h5";
    if (fs::exists(particles) && !shown.empty()) {
        const std::vector<double> at{shown.front() + sim.t0, shown[shown.size() / 2] + sim.t0,
                                     shown.back() + sim.t0};
        d.snapshots = read_field_snapshots(particles, at, report_snapshot_fields());
    }
    write_report(rq.out, d);
    if (rq.index_root) write_report_index(*rq.index_root);
    tm.report = seconds_since(t0);
    if (timings) *timings = tm;
    return d.scores;
}

} // namespace granval::compare
