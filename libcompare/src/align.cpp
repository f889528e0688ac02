#include "granval/compare/align.hpp"

#include "granval/compare/metrics.hpp"
#include "granval/core/collapse.hpp"
#include "granval/core/error.hpp"
#include "granval/core/format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

namespace granval::compare {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(double v) { return format_significant(v, 6); }

} // namespace

double median_spacing(const std::vector<double>& v) {
    if (v.size() < 2) return 0.0;
    std::vector<double> d(v.size() - 1);
    for (std::size_t i = 1; i < v.size(); ++i)
        d[i - 1] = v[i] - v[i - 1];
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    return d[d.size() / 2];
}

ProfileSeries to_gate_frame(const ProfileSeries& s) {
    ProfileSeries out = s;
    const double dir = s.flow_direction;
    const std::size_t nx = s.nx(), nt = s.nt();
    for (std::size_t ix = 0; ix < nx; ++ix)
        out.x[ix] = dir * (s.x[ix] - s.gate_x);
    for (std::size_t it = 0; it < nt; ++it)
        out.front[it] = dir * (s.front[it] - s.gate_x);
    if (dir < 0) {
        std::reverse(out.x.begin(), out.x.end());
        for (std::size_t it = 0; it < nt; ++it) {
            std::reverse(out.h.begin() + static_cast<std::ptrdiff_t>(it * nx),
                         out.h.begin() + static_cast<std::ptrdiff_t>((it + 1) * nx));
            if (!out.confidence.empty())
                std::reverse(out.confidence.begin() + static_cast<std::ptrdiff_t>(it * nx),
                             out.confidence.begin() + static_cast<std::ptrdiff_t>((it + 1) * nx));
        }
    }
    out.gate_x = 0.0;
    out.flow_direction = +1;
    return out;
}

ProfileSeries resample_x(const ProfileSeries& s, const std::vector<double>& xq) {
    ProfileSeries out = s;
    out.x = xq;
    out.confidence.clear();
    const std::size_t nq = xq.size(), nx = s.nx(), nt = s.nt();
    out.h.assign(nt * nq, kNaN);
    // Bracketing index and weight of every query position, shared by all profiles.
    std::vector<std::size_t> j0(nq);
    std::vector<double> w(nq, kNaN);
    for (std::size_t q = 0; q < nq; ++q) {
        if (!(xq[q] >= s.x.front() && xq[q] <= s.x.back())) continue;
        auto it = std::upper_bound(s.x.begin(), s.x.end(), xq[q]);
        std::size_t j = static_cast<std::size_t>(it - s.x.begin());
        if (j >= nx) j = nx - 1;
        if (j == 0) j = 1;
        if (nx == 1) {
            j0[q] = 0;
            w[q] = 0.0;
            continue;
        }
        j0[q] = j - 1;
        w[q] = (xq[q] - s.x[j - 1]) / (s.x[j] - s.x[j - 1]);
    }
    for (std::size_t it = 0; it < nt; ++it) {
        const double* row = &s.h[it * nx];
        double* dst = &out.h[it * nq];
        for (std::size_t q = 0; q < nq; ++q) {
            if (std::isnan(w[q])) continue;
            const double a = row[j0[q]];
            const double b = nx == 1 ? a : row[j0[q] + 1];
            dst[q] = w[q] == 0.0 ? a : (w[q] == 1.0 ? b : (1.0 - w[q]) * a + w[q] * b);
        }
    }
    return out;
}

ProfileSeries resample_t(const ProfileSeries& s, const std::vector<double>& tq, double shift) {
    ProfileSeries out = s;
    const std::size_t nx = s.nx(), nq = tq.size(), nt = s.nt();
    out.t = tq;
    out.confidence.clear();
    out.h.assign(nq * nx, kNaN);
    out.front.assign(nq, kNaN);
    std::size_t j = 0;
    for (std::size_t q = 0; q < nq; ++q) {
        const double tt = tq[q] - shift;
        if (nt == 0 || !(tt >= s.t.front() && tt <= s.t.back())) continue;
        while (j + 1 < nt && s.t[j + 1] < tt)
            ++j; // queries increase, so the bracket only moves forwards
        while (j > 0 && s.t[j] > tt)
            --j;
        const std::size_t k = std::min(j + 1, nt - 1);
        const double w = k == j ? 0.0 : (tt - s.t[j]) / (s.t[k] - s.t[j]);
        const double* a = &s.h[j * nx];
        const double* b = &s.h[k * nx];
        double* dst = &out.h[q * nx];
        if (w == 0.0) {
            std::copy(a, a + nx, dst);
            out.front[q] = s.front[j];
        } else {
            for (std::size_t ix = 0; ix < nx; ++ix)
                dst[ix] = (1.0 - w) * a[ix] + w * b[ix];
            out.front[q] = (1.0 - w) * s.front[j] + w * s.front[k];
        }
    }
    return out;
}

LagFit fit_lag(const ProfileSeries& e, const ProfileSeries& s, double range, double step) {
    LagFit fit;
    fit.range = range;
    if (!(range > 0.0) || e.nt() == 0 || s.nt() == 0) return fit;
    if (!(step > 0.0)) step = median_spacing(e.t);
    if (!(step > 0.0)) step = range / 10.0;
    // Frames valid for every lag: t - lag inside the simulation for all |lag| <= range.
    std::vector<std::size_t> frames;
    for (std::size_t it = 0; it < e.nt(); ++it)
        if (e.t[it] - range >= s.t.front() && e.t[it] + range <= s.t.back()) frames.push_back(it);
    if (frames.empty()) return fit;
    std::vector<double> tq(frames.size());
    for (std::size_t k = 0; k < frames.size(); ++k)
        tq[k] = e.t[frames[k]];
    const std::size_t nx = e.nx();
    auto rmse_at = [&](double lag) {
        const ProfileSeries r = resample_t(s, tq, lag);
        SquaredError total;
        for (std::size_t k = 0; k < frames.size(); ++k) {
            const SquaredError se = squared_error(std::span(&e.h[frames[k] * nx], nx),
                                                  std::span(&r.h[k * nx], nx), Samples::grains);
            total.sum += se.sum;
            total.count += se.count;
        }
        return total.count ? std::sqrt(total.sum / static_cast<double>(total.count)) : kNaN;
    };
    const auto n = static_cast<long>(std::floor(range / step + 1e-9));
    std::vector<double> lags, values;
    for (long i = -n; i <= n; ++i) {
        lags.push_back(static_cast<double>(i) * step);
        values.push_back(rmse_at(lags.back()));
    }
    std::size_t best = 0;
    for (std::size_t i = 0; i < values.size(); ++i)
        if (std::isfinite(values[i]) && !(values[i] >= values[best])) best = i;
    double lag = lags[best];
    if (best > 0 && best + 1 < values.size()) {
        const double f0 = values[best - 1], f1 = values[best], f2 = values[best + 1];
        const double curv = f0 - 2.0 * f1 + f2;
        if (curv > 0.0) lag += 0.5 * step * (f0 - f2) / curv;
    }
    fit.fitted = true;
    fit.lag = lag;
    fit.rmse_at_lag = std::min(rmse_at(lag), values[best]);
    fit.rmse_at_zero = rmse_at(0.0);
    return fit;
}

Aligned align(const ProfileSeries& experiment, const ProfileSeries& simulation, const AlignOptions& opt,
              const std::string& exp_name, const std::string& sim_name) {
    if (experiment.source != "experiment")
        throw Error(exp_name + ": attribute 'source' is '" + experiment.source +
                    "', expected 'experiment' as the first input of compare");
    if (simulation.source != "simulation")
        throw Error(sim_name + ": attribute 'source' is '" + simulation.source +
                    "', expected 'simulation' as the second input of compare");
    if (experiment.nt() == 0) throw Error(exp_name + ": the series holds no frame (t is empty)");
    if (simulation.nt() == 0) throw Error(sim_name + ": the series holds no profile (t is empty)");
    const ProfileSeries e = to_gate_frame(experiment);
    const ProfileSeries s = to_gate_frame(simulation);

    const double x_lo = std::max(e.x.front(), s.x.front()), x_hi = std::min(e.x.back(), s.x.back());
    if (!(x_hi > x_lo))
        throw Error("compare: the x ranges do not overlap in the gate frame: " + exp_name + " covers [" +
                    fmt(e.x.front()) + ", " + fmt(e.x.back()) + "] m, " + sim_name + " covers [" +
                    fmt(s.x.front()) + ", " + fmt(s.x.back()) + "] m (check gate_x and flow_direction)");
    const double t_lo = std::max(e.t.front(), s.t.front()), t_hi = std::min(e.t.back(), s.t.back());
    if (!(t_hi >= t_lo))
        throw Error("compare: the time ranges since release do not overlap: " + exp_name + " covers [" +
                    fmt(e.t.front()) + ", " + fmt(e.t.back()) + "] s, " + sim_name + " covers [" +
                    fmt(s.t.front()) + ", " + fmt(s.t.back()) + "] s");
    if (opt.dx < 0.0 || !std::isfinite(opt.dx))
        throw Error("compare: grid spacing dx must be >= 0 m, got " + fmt(opt.dx));

    double dx = opt.dx > 0.0 ? opt.dx : std::max(median_spacing(e.x), median_spacing(s.x));
    if (!(dx > 0.0)) dx = x_hi - x_lo;
    // The aligned arrays hold positions x frames samples per series: bounded before they are allocated.
    const double positions = std::floor((x_hi - x_lo) / dx + 1e-9) + 1.0;
    const double frame_count = static_cast<double>(
        std::count_if(e.t.begin(), e.t.end(), [&](double t) { return t >= t_lo && t <= t_hi; }));
    if (positions * std::max(frame_count, 1.0) > kMaxAlignedSamples)
        throw Error("compare: a grid spacing of " + fmt(dx) + " m gives " + fmt(positions) +
                    " positions over [" + fmt(x_lo) + ", " + fmt(x_hi) + "] m at " + fmt(frame_count) +
                    " frames, above the limit of " + fmt(kMaxAlignedSamples) +
                    " samples; use a larger --grid-dx");
    const auto n = static_cast<std::size_t>(positions);
    std::vector<double> grid(n);
    for (std::size_t i = 0; i < n; ++i)
        grid[i] = x_lo + static_cast<double>(i) * dx;

    Aligned a;
    a.x = grid;
    a.exp_flow_direction = experiment.flow_direction;
    a.sim_flow_direction = simulation.flow_direction;
    const ProfileSeries eg = resample_x(e, grid);
    const ProfileSeries sg = resample_x(s, grid);
    std::vector<double> frames;
    for (double t : e.t)
        if (t >= t_lo && t <= t_hi) frames.push_back(t);
    const ProfileSeries ef = resample_t(eg, frames);
    const ProfileSeries sf = resample_t(sg, frames);
    a.t = frames;
    a.h_exp = ef.h;
    a.h_sim = sf.h;
    a.runout_exp = ef.front;
    a.runout_sim = sf.front;

    if (std::isfinite(experiment.column_height) && experiment.column_height > 0.0) {
        a.column_height = experiment.column_height;
        a.column_height_source = "experiment attribute column_height";
    } else if (std::isfinite(simulation.column_height) && simulation.column_height > 0.0) {
        a.column_height = simulation.column_height;
        a.column_height_source = "simulation attribute column_height";
    } else {
        a.column_height = max_finite(std::span(eg.h.data(), eg.nx()));
        a.column_height_source = "highest point of the experiment's first profile";
        if (!(a.column_height > 0.0))
            throw Error(exp_name +
                        ": cannot normalise: attribute 'column_height' is missing and the first profile "
                        "holds no grains");
    }
    const double l0 =
        std::isfinite(experiment.column_length) ? experiment.column_length : simulation.column_length;
    a.column_area = std::isfinite(l0) && l0 > 0.0 ? a.column_height * l0 : profile_area(e, 0);
    if (!(a.column_area > 0.0)) a.column_area = a.column_height * (x_hi - x_lo);
    a.lag = fit_lag(eg, sg, opt.lag_range, opt.lag_step);
    return a;
}

} // namespace granval::compare
