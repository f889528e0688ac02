#include "granval/compare/compare.hpp"

#include "granval/compare/metrics.hpp"
#include "granval/core/error.hpp"
#include "granval/core/schema.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

namespace granval::compare {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double mean_finite(const std::vector<double>& v) {
    double sum = 0.0;
    std::size_t n = 0;
    for (double d : v)
        if (std::isfinite(d)) sum += d, ++n;
    return n ? sum / static_cast<double>(n) : kNaN;
}

double max_of(const std::vector<double>& v) {
    double m = kNaN;
    for (double d : v)
        if (std::isfinite(d) && !(d <= m)) m = d;
    return m;
}

// Last finite entry (the final state within the overlap).
double last_finite(const std::vector<double>& v) {
    for (std::size_t i = v.size(); i-- > 0;)
        if (std::isfinite(v[i])) return v[i];
    return kNaN;
}

double relative(double s, double d) {
    return (std::isfinite(s) && std::isfinite(d) && d != 0.0) ? (s - d) / d : kNaN;
}

} // namespace

TimeMetrics time_metrics(const Aligned& a) {
    TimeMetrics m;
    const std::size_t nt = a.nt(), nx = a.nx();
    m.t = a.t;
    for (auto* v :
         {&m.rmse_h, &m.nrmse_h, &m.area_error, &m.area_error_rel, &m.one_minus_iou, &m.hausdorff,
          &m.runout_error, &m.gate_height_exp, &m.gate_height_sim, &m.max_height_exp, &m.max_height_sim})
        v->assign(nt, kNaN);
    m.runout_exp = a.runout_exp;
    m.runout_sim = a.runout_sim;
    const std::span<const double> x(a.x);
    for (std::size_t it = 0; it < nt; ++it) {
        const std::span<const double> he(&a.h_exp[it * nx], nx), hs(&a.h_sim[it * nx], nx);
        m.rmse_h[it] = rmse(hs, he, Samples::grains);
        m.nrmse_h[it] = m.rmse_h[it] / a.column_height;
        m.area_error[it] = area_difference(x, hs, he);
        m.area_error_rel[it] = m.area_error[it] / a.column_area;
        m.one_minus_iou[it] = one_minus_iou(x, hs, he);
        m.hausdorff[it] = hausdorff(x, hs, x, he);
        m.runout_error[it] = a.runout_sim[it] - a.runout_exp[it];
        m.gate_height_exp[it] = value_at(x, he, 0.0);
        m.gate_height_sim[it] = value_at(x, hs, 0.0);
        m.max_height_exp[it] = max_finite(he);
        m.max_height_sim[it] = max_finite(hs);
    }
    return m;
}

Coverage coverage(const Aligned& a) {
    Coverage c;
    std::size_t both = 0;
    for (std::size_t i = 0; i < a.h_exp.size() && i < a.h_sim.size(); ++i)
        if (std::isfinite(a.h_exp[i]) && std::isfinite(a.h_sim[i])) ++both;
    c.samples = a.h_exp.empty() ? 0.0 : static_cast<double>(both) / static_cast<double>(a.h_exp.size());
    std::size_t fronts = 0;
    for (std::size_t i = 0; i < a.runout_exp.size() && i < a.runout_sim.size(); ++i)
        if (std::isfinite(a.runout_exp[i]) && std::isfinite(a.runout_sim[i])) ++fronts;
    c.fronts =
        a.runout_exp.empty() ? 0.0 : static_cast<double>(fronts) / static_cast<double>(a.runout_exp.size());
    return c;
}

std::vector<Scalar> scalar_metrics(const Aligned& a, const TimeMetrics& m, const CollapseDuration& de,
                                   const CollapseDuration& ds) {
    const Coverage cov = coverage(a);
    const std::size_t nx = a.nx();
    SquaredError pooled;
    for (std::size_t it = 0; it < a.nt(); ++it) {
        const SquaredError se = squared_error(std::span(&a.h_sim[it * nx], nx),
                                              std::span(&a.h_exp[it * nx], nx), Samples::grains);
        pooled.sum += se.sum;
        pooled.count += se.count;
    }
    const double rmse_all = pooled.count ? std::sqrt(pooled.sum / static_cast<double>(pooled.count)) : kNaN;
    const double re = last_finite(m.runout_exp), rs = last_finite(m.runout_sim);
    const double he = last_finite(m.max_height_exp), hs = last_finite(m.max_height_sim);
    double runout_ss = 0.0;
    std::size_t runout_n = 0;
    for (double e : m.runout_error)
        if (std::isfinite(e)) runout_ss += e * e, ++runout_n;
    const double runout_rms = runout_n ? std::sqrt(runout_ss / static_cast<double>(runout_n)) : kNaN;
    const double haus = max_of(m.hausdorff);
    std::vector<Scalar> out = {
        {"nrmse_h", rmse_all / a.column_height, "-",
         "RMSE of h pooled over every aligned frame and every position holding grains in either, / H0"},
        {"rmse_h", rmse_all, "m",
         "RMSE of h pooled over every aligned frame and every position holding grains in either"},
        {"area_error", mean_finite(m.area_error_rel), "-", "time mean of int |h_sim - h_exp| dx, / A0"},
        {"one_minus_iou", mean_finite(m.one_minus_iou), "-",
         "time mean of 1 - IoU of the regions under the two profiles"},
        {"hausdorff", haus / a.column_height, "-",
         "largest Hausdorff distance between the surface curves, / H0"},
        {"hausdorff_m", haus, "m", "largest Hausdorff distance between the surface curves"},
        {"runout_error", relative(rs, re), "-", "(final runout_sim - final runout_exp) / final runout_exp"},
        {"runout_error_rms", runout_rms / re, "-",
         "RMS over time of runout_sim - runout_exp, / final runout_exp"},
        {"final_runout_exp", re, "m", "runout of the experiment at the last aligned frame"},
        {"final_runout_sim", rs, "m", "runout of the simulation at the last aligned frame"},
        {"final_height_error", relative(hs, he), "-",
         "(final H_sim - final H_exp) / final H_exp, H = highest point"},
        {"final_height_exp", he, "m", "highest point of the experiment's profile at the last aligned frame"},
        {"final_height_sim", hs, "m", "highest point of the simulation's profile at the last aligned frame"},
        {"collapse_duration_error", relative(ds.duration, de.duration), "-",
         "(T_sim - T_exp) / T_exp, T = collapse duration (Wang et al. 2017)"},
        {"collapse_duration_exp", de.duration, "s",
         "collapse duration of the experiment (NaN: never settles)"},
        {"collapse_duration_sim", ds.duration, "s",
         "collapse duration of the simulation (NaN: never settles)"},
    };
    // The runout scores count the frames whose fronts are known in both; the others the samples of h.
    for (Scalar& s : out)
        s.coverage =
            s.key.rfind("runout", 0) == 0 || s.key.rfind("final_runout", 0) == 0 ? cov.fronts : cov.samples;
    return out;
}

const Scalar* Comparison::find(std::string_view key) const {
    for (const Scalar& s : scalars)
        if (s.key == key) return &s;
    return nullptr;
}

double Comparison::value(std::string_view key) const {
    const Scalar* s = find(key);
    if (!s) throw Error("internal: no scalar metric '" + std::string(key) + "'");
    return s->value;
}

Comparison compare_series(const ProfileSeries& experiment, const ProfileSeries& simulation,
                          const CompareOptions& options, const std::string& exp_name,
                          const std::string& sim_name) {
    Comparison c;
    c.aligned = align(experiment, simulation, options.align, exp_name, sim_name);
    c.per_time = time_metrics(c.aligned);
    c.duration_exp = collapse_duration(experiment, options.collapse);
    c.duration_sim = collapse_duration(simulation, options.collapse);
    c.scalars = scalar_metrics(c.aligned, c.per_time, c.duration_exp, c.duration_sim);
    // "Negligible" is the one free choice of the paper's definition; a creeping deposit makes the duration
    // depend on it, so the report gives both durations at half and at twice the threshold as well.
    const double thr = options.collapse.threshold;
    c.scalars.push_back({"collapse_duration_threshold", thr, "-",
                         "largest area swept in 0.1 s, / H0 L0, at which a collapse counts as over"});
    for (const auto& [factor, label] : {std::pair{0.5, "half"}, std::pair{2.0, "twice"}}) {
        CollapseDurationOptions o = options.collapse;
        o.threshold = factor * thr;
        const std::string at = std::string("_at_") + label + "_threshold";
        c.scalars.push_back(
            {"collapse_duration_exp" + at, collapse_duration(experiment, o).duration, "s",
             "collapse duration of the experiment at " + std::string(label) + " the threshold"});
        c.scalars.push_back(
            {"collapse_duration_sim" + at, collapse_duration(simulation, o).duration, "s",
             "collapse duration of the simulation at " + std::string(label) + " the threshold"});
    }
    // End of motion by the front (libcore front_stop_duration), beside the area-based duration.
    FrontStopOptions fs = options.front_stop;
    if (!(fs.distance > 0.0)) fs.distance = front_stop_pixel(experiment);
    const double fe = front_stop_duration(experiment, fs).duration;
    const double fsim = front_stop_duration(simulation, fs).duration;
    c.scalars.push_back({"front_stop_distance", fs.distance, "m",
                         "largest front movement in 0.1 s at which the front counts as stopped"});
    c.scalars.push_back({"front_stop_exp", fe, "s",
                         "end of motion of the experiment by its front (NaN: still moving at its end)"});
    c.scalars.push_back({"front_stop_sim", fsim, "s",
                         "end of motion of the simulation by its front (NaN: still moving at its end)"});
    c.scalars.push_back(
        {"front_stop_error", relative(fsim, fe), "-", "(T_front,sim - T_front,exp) / T_front,exp"});
    const double samples = coverage(c.aligned).samples;
    for (Scalar& s : c.scalars)
        if ((s.key.rfind("collapse_duration_", 0) == 0 && s.key != "collapse_duration_threshold") ||
            (s.key.rfind("front_stop_", 0) == 0 && s.key != "front_stop_distance"))
            s.coverage = samples;
    return c;
}

double front_stop_pixel(const ProfileSeries& experiment) {
    if (const auto it = experiment.provenance.find("pixel_size_m"); it != experiment.provenance.end()) {
        try {
            const double px = std::stod(it->second);
            if (px > 0.0 && std::isfinite(px)) return px;
        } catch (const std::exception&) { // not a number: fall back to the grid spacing
        }
    }
    if (experiment.nx() >= 2) return std::abs(experiment.x[1] - experiment.x[0]);
    throw Error(
        "front stop: the experiment has neither a pixel_size_m nor two x samples to take one pixel from");
}

Uncertainty assess_uncertainty(const Comparison& main, const ProfileSeries& experiment,
                               const ProfileSeries& simulation, const UncertaintyInputs& in,
                               const CompareOptions& options) {
    Uncertainty u;
    u.experiments = 1 + in.repeats.size();
    CompareOptions quick = options;
    quick.align.lag_range = 0.0;
    quick.align.dx = main.aligned.x.size() > 1 ? main.aligned.x[1] - main.aligned.x[0] : options.align.dx;

    // The experimental side: each quantity over every experiment, and the envelope of the repeats' profiles.
    std::vector<double> runouts{main.value("final_runout_exp")}, heights{main.value("final_height_exp")},
        durations{main.value("collapse_duration_exp")};
    if (!in.repeats.empty()) {
        u.h_exp_lo = main.aligned.h_exp;
        u.h_exp_hi = main.aligned.h_exp;
    }
    for (const auto& [name, rep] : in.repeats) {
        // The repeat against the simulation gives its quantities on the same frames and grid ...
        const Comparison rc =
            compare_series(rep, simulation, quick, "repeat '" + name + "'", "the main simulation");
        runouts.push_back(rc.value("final_runout_exp"));
        heights.push_back(rc.value("final_height_exp"));
        durations.push_back(rc.value("collapse_duration_exp"));
        // ... and against the primary experiment its noise floor. The repeat plays the simulation's part.
        ProfileSeries as_model = rep;
        as_model.source = "simulation";
        const Comparison floor =
            compare_series(experiment, as_model, quick, "the primary experiment", "repeat '" + name + "'");
        u.repeat_scores.emplace_back(name, floor.scalars);
        const ProfileSeries on_grid =
            resample_t(resample_x(to_gate_frame(rep), main.aligned.x), main.aligned.t);
        for (std::size_t i = 0; i < u.h_exp_lo.size(); ++i) {
            const double v = on_grid.h[i];
            if (!std::isfinite(v)) continue;
            if (!(v >= u.h_exp_lo[i])) u.h_exp_lo[i] = v;
            if (!(v <= u.h_exp_hi[i])) u.h_exp_hi[i] = v;
        }
    }

    // The numerical side: every scalar metric on each resolution, then its GCI.
    std::vector<std::pair<double, const Comparison*>> grids;
    std::vector<Comparison> others;
    others.reserve(in.resolutions.size());
    if (!in.resolutions.empty()) {
        if (in.resolutions.size() > 2)
            throw Error("compare: at most two further resolutions are used for a GCI, got " +
                        std::to_string(in.resolutions.size()));
        if (!(in.dx > 0.0))
            throw Error("compare: the main simulation's particle spacing (--dx) is needed with --resolution");
        grids.emplace_back(in.dx, &main);
        for (const Resolution& r : in.resolutions) {
            if (!(r.dx > 0.0) || r.dx == in.dx)
                throw Error("compare: resolution '" + r.name +
                            "' needs a spacing > 0 m different from the main one");
            others.push_back(
                compare_series(experiment, r.series, quick, "the experiment", "resolution '" + r.name + "'"));
            grids.emplace_back(r.dx, &others.back());
        }
        std::sort(grids.begin(), grids.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
        for (const Scalar& s : main.scalars) {
            // What only the experiment determines does not converge with the simulation's spacing.
            if (s.key.ends_with("_exp")) continue;
            MetricGci g;
            g.key = s.key;
            for (const auto& [dx, c] : grids) {
                g.dx.push_back(dx);
                g.values.push_back(c->value(s.key));
            }
            if (std::any_of(g.values.begin(), g.values.end(), [](double v) { return !std::isfinite(v); }))
                continue;
            g.gci = grids.size() == 3
                        ? gci_three_grids(g.dx[0], g.dx[1], g.dx[2], g.values[0], g.values[1], g.values[2])
                        : gci_two_grids(g.dx[0], g.dx[1], g.values[0], g.values[1], in.assumed_order);
            u.gci.push_back(std::move(g));
        }
    }

    // V&V 20 for the quantities the simulation and the experiment both have.
    struct Quantity {
        const char* key;
        const char* unit;
        const std::vector<double>* measured;
    };
    for (const Quantity& q :
         {Quantity{"final_runout", "m", &runouts}, Quantity{"final_height", "m", &heights},
          Quantity{"collapse_duration", "s", &durations}}) {
        QuantityVv20 v;
        v.key = q.key;
        v.unit = q.unit;
        v.experiment = spread(*q.measured);
        const std::string sim_key = std::string(q.key) + "_sim";
        const double s = main.value(sim_key);
        double u_num = 0.0;
        for (const MetricGci& g : u.gci)
            if (g.key == sim_key && grids.front().second == &main) u_num = numerical_uncertainty(g.gci);
        v.result = vv20(s, v.experiment.n ? v.experiment.mean : kNaN, u_num, in.u_input_rel * std::abs(s),
                        v.experiment.u_mean);
        u.vv20.push_back(v);
    }
    return u;
}

} // namespace granval::compare
