#include "granval/compare/report.hpp"

#include "granval/compare/svg.hpp"
#include "granval/core/atomic_file.hpp"
#include "granval/core/error.hpp"
#include "granval/core/h5.hpp"
#include "html.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace granval::compare {
namespace fs = std::filesystem;
namespace html {

std::string page_head(std::string_view title) {
    return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
           svg::escape(title) +
           "</title>\n<style>\n"
           "body{font-family:sans-serif;margin:1.5em auto;max-width:1150px;color:#222;padding:0 1em}\n"
           "h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid "
           "#ccc;padding-bottom:.2em;margin-top:1.6em}\n"
           "table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #ccc;padding:.25em "
           ".6em;text-align:left;"
           "vertical-align:top}th{background:#f3f3f3}td.num{text-align:right;font-variant-numeric:tabular-"
           "nums}\n"
           ".badge{display:inline-block;padding:.1em "
           ".6em;border-radius:.8em;font-weight:bold;font-size:.9em}\n"
           ".pass{background:#d4f4d4;color:#145214}.fail{background:#f8d0d0;color:#7a1010}.none{background:#"
           "eee;color:#555}\n"
           ".figures{display:flex;flex-wrap:wrap;gap:10px}.figures svg{border:1px solid #ddd}\n"
           "code,.mono{font-family:monospace;font-size:.9em;word-break:break-all}\n"
           "p.note{color:#555;font-size:.9em}\n"
           "</style>\n</head>\n<body>\n";
}

std::string page_tail() {
    return "</body>\n</html>\n";
}

std::string badge(std::string_view verdict) {
    const std::string cls = verdict == "pass" ? "pass" : (verdict == "fail" ? "fail" : "none");
    return "<span class=\"badge " + cls + "\">" + svg::escape(verdict) + "</span>";
}

} // namespace html

namespace {

using svg::format_number;

std::string json_text(const Json& j) {
    if (j.is_string()) return j.string();
    if (j.is_number() || j.is_null()) return format_number(j.number_or(std::nan("")), 5);
    return j.dump(0);
}

// The rows of a JSON array of objects as an HTML table with the given columns.
std::string json_table(const Json& rows, const std::vector<std::pair<std::string, std::string>>& columns) {
    std::ostringstream o;
    o << "<table>\n<tr>";
    for (const auto& c : columns)
        o << "<th>" << svg::escape(c.second) << "</th>";
    o << "</tr>\n";
    for (const Json& r : rows.items()) {
        o << "<tr>";
        for (const auto& c : columns) {
            const Json* v = r.find(c.first);
            const bool num = v && (v->is_number() || v->is_null());
            o << "<td" << (num ? " class=\"num\"" : "") << ">" << (v ? svg::escape(json_text(*v)) : "")
              << "</td>";
        }
        o << "</tr>\n";
    }
    o << "</table>\n";
    return o.str();
}

std::vector<double> row(const std::vector<double>& h, std::size_t it, std::size_t nx) {
    return {h.begin() + static_cast<std::ptrdiff_t>(it * nx),
            h.begin() + static_cast<std::ptrdiff_t>((it + 1) * nx)};
}

std::string profile_figures(const ReportData& d) {
    const Aligned& a = d.aligned;
    const std::vector<double> times = representative_times(a.t, d.profile_times);
    double hmax = 0.0;
    for (double v : a.h_exp)
        if (std::isfinite(v)) hmax = std::max(hmax, v);
    for (double v : a.h_sim)
        if (std::isfinite(v)) hmax = std::max(hmax, v);
    std::ostringstream o;
    o << "<div class=\"figures\">\n";
    for (std::size_t k = 0; k < times.size(); ++k) {
        const auto it =
            static_cast<std::size_t>(std::lower_bound(a.t.begin(), a.t.end(), times[k]) - a.t.begin());
        svg::Plot p;
        p.id = "profile-" + std::to_string(k);
        p.title = "t = " + format_number(a.t[it], 3) + " s";
        p.x_label = "x' (m from the gate, along the flow)";
        p.y_label = "h (m)";
        p.width = 370;
        p.height = 250;
        p.y_min = 0.0;
        p.y_max = hmax > 0.0 ? hmax * 1.08 : 1.0;
        if (!d.h_exp_lo.empty())
            p.bands.push_back({"experiment spread", a.x, row(d.h_exp_lo, it, a.nx()),
                               row(d.h_exp_hi, it, a.nx()), "#555555"});
        p.lines.push_back({"experiment", a.x, row(a.h_exp, it, a.nx()), "#222222", false, 1.8});
        p.lines.push_back({"simulation", a.x, row(a.h_sim, it, a.nx()), "#d62728", true, 1.8});
        o << p.render();
    }
    o << "</div>\n";
    return o.str();
}

// One quantity of both sides against time: experiment solid, simulation dashed, legend where curves settle.
std::string experiment_and_simulation(const std::string& id, const std::string& title,
                                      const std::string& y_label, const std::vector<double>& t,
                                      const std::vector<double>& exp, const std::vector<double>& sim) {
    svg::Plot p{.title = title, .x_label = "t (s since release)", .y_label = y_label};
    p.id = id;
    p.y_min = 0.0;
    p.legend = svg::Plot::Corner::bottom_right;
    p.lines = {{"experiment", t, exp, "#222222", false, 1.8}, {"simulation", t, sim, "#d62728", true, 1.8}};
    return p.render();
}

std::string time_figures(const ReportData& d) {
    const TimeMetrics& m = d.per_time;
    std::ostringstream o;
    o << "<div class=\"figures\">\n";
    o << experiment_and_simulation("runout", "Runout against time", "runout (m)", m.t, m.runout_exp,
                                   m.runout_sim);
    o << experiment_and_simulation("gate-height", "Height at the gate against time", "h at x' = 0 (m)", m.t,
                                   m.gate_height_exp, m.gate_height_sim);
    svg::Plot err{.title = "Errors against time", .x_label = "t (s since release)", .y_label = "error (-)"};
    err.id = "errors";
    err.y_min = 0.0;
    std::vector<double> haus_rel(m.hausdorff.size());
    for (std::size_t i = 0; i < haus_rel.size(); ++i)
        haus_rel[i] = m.hausdorff[i] / d.aligned.column_height;
    err.lines = {{"NRMSE of h", m.t, m.nrmse_h, svg::palette(0)},
                 {"1 - IoU", m.t, m.one_minus_iou, svg::palette(1)},
                 {"area error / A0", m.t, m.area_error_rel, svg::palette(2)},
                 {"Hausdorff / H0", m.t, haus_rel, svg::palette(3)}};
    double top = 0.0; // headroom above the curves for the legend
    for (const svg::Line& l : err.lines)
        for (double v : l.y)
            if (std::isfinite(v)) top = std::max(top, v);
    if (top > 0.0) err.y_max = 1.45 * top;
    o << err.render();
    o << "</div>\n";
    return o.str();
}

std::string snapshot_figures(const ReportData& d) {
    std::ostringstream o;
    o << "<p class=\"note\">Cell averages over the particles carrying each field, at the outputs nearest to "
         "representative times (simulation clock).</p>\n<div class=\"figures\">\n";
    for (std::size_t k = 0; k < d.snapshots.size(); ++k) {
        const FieldSnapshot& f = d.snapshots[k];
        svg::Heatmap h;
        h.id = "snapshot-" + std::to_string(k);
        std::string label = f.field;
        std::replace(label.begin(), label.end(), '_', ' ');
        h.title = label + ", t = " + format_number(f.time, 3) + " s";
        h.x_label = "x (m)";
        h.y_label = "y (m)";
        h.unit = f.unit;
        h.x0 = f.x0, h.y0 = f.y0, h.cell = f.cell, h.nx = f.nx, h.ny = f.ny;
        h.value = f.value;
        h.diverging = f.field.find("pressure") != std::string::npos; // signed: dilation draws water in
        if (f.field.ends_with("_fraction")) h.min = 0.0, h.max = 1.0;
        h.width = 370;
        o << h.render();
    }
    o << "</div>\n";
    return o.str();
}

std::string scores_table(const Scores& s) {
    std::ostringstream o;
    o << "<table class=\"scores\">\n<tr><th>score</th><th>value</th><th>unit</th><th>tolerance (|value| "
         "&le;)</th>"
         "<th>result</th><th>coverage</th><th>definition</th></tr>\n";
    for (const ScoreEntry& e : s.scores) {
        const auto p = e.pass();
        o << "<tr class=\"score\" data-key=\"" << svg::escape(e.key) << "\"><td><code>" << svg::escape(e.key)
          << "</code></td><td class=\"num\">" << format_number(e.value, 4) << "</td><td>"
          << svg::escape(e.unit) << "</td><td class=\"num\">"
          << (e.tolerance ? format_number(*e.tolerance, 4) : "") << "</td><td>"
          << (p ? html::badge(e.coverage >= s.min_coverage ? (*p ? "pass" : "fail") : "insufficient data")
                : "")
          << "</td><td class=\"num\">" << format_number(100.0 * e.coverage, 3) << " %</td><td>"
          << svg::escape(e.doc) << "</td></tr>\n";
    }
    o << "</table>\n";
    return o.str();
}

std::string facts_table(const std::vector<std::pair<std::string, std::string>>& facts) {
    std::ostringstream o;
    o << "<table class=\"facts\">\n";
    for (const auto& [k, v] : facts)
        o << "<tr><th>" << svg::escape(k) << "</th><td class=\"mono\">" << svg::escape(v) << "</td></tr>\n";
    o << "</table>\n";
    return o.str();
}

std::vector<double> dataset_or_empty(hid_t g, const std::string& name) {
    return h5::exists(g, name) ? h5::read_dataset<double>(g, name) : std::vector<double>{};
}

} // namespace

std::vector<double> representative_times(const std::vector<double>& t, const std::vector<double>& requested,
                                         std::size_t count) {
    std::vector<double> out;
    if (t.empty()) return out;
    auto nearest = [&](double q) {
        auto it = std::lower_bound(t.begin(), t.end(), q);
        if (it == t.end()) return t.back();
        if (it != t.begin() && q - *(it - 1) < *it - q) --it;
        return *it;
    };
    if (!requested.empty()) {
        for (double q : requested)
            if (q >= t.front() - 1e-9 && q <= t.back() + 1e-9) out.push_back(nearest(q));
    } else {
        for (std::size_t k = 0; k < count; ++k)
            out.push_back(nearest(t.front() + (t.back() - t.front()) * static_cast<double>(k) /
                                                  static_cast<double>(std::max<std::size_t>(1, count - 1))));
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

std::string render_report_html(const ReportData& d) {
    const Scores& s = d.scores;
    std::ostringstream o;
    o << html::page_head("granval validation: " + s.case_name);
    o << "<h1>Validation of <code>" << svg::escape(s.case_name) << "</code> " << html::badge(s.verdict())
      << "</h1>\n";
    o << "<p class=\"note\">Footage (experiment) against the two-fluid SPH model (simulation), both counted "
         "from the "
         "release (t = 0) and drawn in the gate frame x' = flow_direction &middot; (x &minus; gate_x). "
         "Created "
      << svg::escape(s.created_utc) << ". Tolerances from "
      << (s.tolerance_source.empty() ? "none given (not judged)" : svg::escape(s.tolerance_source))
      << ". Definitions: docs/compare.md.</p>\n";
    if (auto it = s.reproducibility.find("footage_synthetic"); it != s.reproducibility.end())
        o << "<p class=\"note\"><strong>The footage is synthetic</strong> (" << svg::escape(it->second)
          << "): these scores compare the model with a rendered shape, not with an experiment.</p>\n";
    if (!s.tolerance_note.empty())
        o << "<p class=\"note\"><strong>What the verdict measures:</strong> " << svg::escape(s.tolerance_note)
          << "</p>\n";

    o << "<h2 id=\"scores\">Scores</h2>\n" << scores_table(s);

    o << "<h2 id=\"profiles\">Profiles at representative times</h2>\n"
         "<p class=\"note\">Experiment solid, simulation dashed (as Figs. 12 and 18 of Wang et al. "
         "2017).</p>\n"
      << profile_figures(d);
    o << "<h2 id=\"time\">Runout, height at the gate and errors against time</h2>\n" << time_figures(d);

    if (!d.snapshots.empty())
        o << "<h2 id=\"snapshots\">Particle fields of the simulation</h2>\n" << snapshot_figures(d);
    o << "<h2 id=\"alignment\">Alignment</h2>\n";
    std::vector<std::pair<std::string, std::string>> al;
    for (const auto& [k, v] : s.alignment.members())
        if (k != "lag_fit") al.emplace_back(k, json_text(v));
    o << facts_table(al);
    if (const Json* lag = s.alignment.find("lag_fit")) {
        o << "<p>Fitted time lag (reported, <strong>never applied</strong> to the scores): ";
        if (lag->at("fitted").boolean())
            o << format_number(lag->at("lag").number(), 4)
              << " s (positive: the experiment runs behind); RMSE of h "
              << format_number(lag->at("rmse_at_lag").number(), 4) << " m at that lag against "
              << format_number(lag->at("rmse_at_zero").number(), 4)
              << " m at zero lag, searched over &plusmn;" << format_number(lag->at("range").number(), 3)
              << " s.</p>\n";
        else
            o << "not fitted (lag range 0, or the series too short for it).</p>\n";
    }

    o << "<h2 id=\"uncertainty\">Uncertainty</h2>\n";
    const Json& u = s.uncertainty;
    o << "<p>Experiments compared: " << json_text(u.at("experiments"))
      << " (the primary experiment and its repeats).</p>\n";
    if (const Json* v = u.find("vv20"); v && !v->items().empty()) {
        o << "<p>ASME V&amp;V 20: comparison error E = S &minus; D and validation uncertainty "
             "u<sub>val</sub> = &radic;(u<sub>num</sub>&sup2; + u<sub>input</sub>&sup2; + "
             "u<sub>D</sub>&sup2;).</p>\n"
          << json_table(*v, {{"quantity", "quantity"},
                             {"unit", "unit"},
                             {"S", "S"},
                             {"D", "D"},
                             {"E", "E"},
                             {"u_num", "u_num"},
                             {"u_input", "u_input"},
                             {"u_D", "u_D"},
                             {"u_val", "u_val"},
                             {"within_u_val", "|E| <= u_val"}});
    }
    if (const Json* g = u.find("gci"); g && !g->items().empty())
        o << "<p>Grid-convergence index (Roache; Celik et al. 2008) of each scalar score over the "
             "resolutions.</p>\n"
          << json_table(*g, {{"metric", "score"},
                             {"grids", "grids"},
                             {"order", "order p"},
                             {"convergence", "convergence"},
                             {"extrapolated", "extrapolated"},
                             {"gci_fine", "GCI fine (rel.)"},
                             {"gci_abs", "GCI fine (abs.)"},
                             {"u_num", "u_num"}});
    else
        o << "<p class=\"note\">No further resolutions given: no grid-convergence index.</p>\n";
    if (const Json* r = u.find("repeat_scores"); r && !r->items().empty())
        o << "<p>Each repeat scored against the primary experiment (the experimental noise floor):</p>\n"
          << json_table(*r, {{"repeat", "repeat"},
                             {"nrmse_h", "nrmse_h"},
                             {"one_minus_iou", "1 - IoU"},
                             {"hausdorff", "Hausdorff / H0"},
                             {"runout_error", "runout error"}});

    o << "<h2 id=\"reproducibility\">Reproducibility</h2>\n";
    std::vector<std::pair<std::string, std::string>> facts;
    for (const auto& [k, v] : s.reproducibility)
        if (k != "resolved_case") facts.emplace_back(k, v);
    o << facts_table(facts);
    if (auto it = s.reproducibility.find("resolved_case"); it != s.reproducibility.end())
        o << "<details><summary>Resolved case (every key, defaults filled in)</summary><pre class=\"mono\">"
          << svg::escape(it->second) << "</pre></details>\n";
    o << "<table class=\"inputs\">\n<tr><th>input</th><th>path</th><th>SHA-256</th></tr>\n";
    for (const InputFile& f : s.inputs)
        o << "<tr><td>" << svg::escape(f.role) << "</td><td class=\"mono\">" << svg::escape(f.path)
          << "</td><td class=\"mono\">" << svg::escape(f.sha256) << "</td></tr>\n";
    o << "</table>\n";
    for (const char* side : {"experiment", "simulation"})
        if (const Json* p = s.provenance.find(side); p && p->is_object() && !p->members().empty()) {
            std::vector<std::pair<std::string, std::string>> pv;
            for (const auto& [k, v] : p->members())
                pv.emplace_back(k, json_text(v));
            o << "<p>Provenance of the " << side << ":</p>\n" << facts_table(pv);
        }
    o << "<p class=\"note\">Written by granval; scores.json holds every number above.</p>\n";
    o << html::page_tail();
    return o.str();
}

void write_report(const fs::path& dir, const ReportData& d) {
    ensure_writable_directory(dir);
    write_scores(dir / "scores.json", d.scores);
    {
        AtomicFile out(dir / "aligned.h5");
        {
            const Aligned& a = d.aligned;
            h5::Handle file = h5::create_file(out.temp_path());
            h5::Handle g = h5::create_group(file, "aligned");
            h5::write_dataset(g, "x", a.x);
            h5::write_dataset(g, "t", a.t);
            const std::vector<hsize_t> dims{a.nt(), a.nx()};
            h5::write_dataset(g, "h_exp", a.h_exp.data(), dims);
            h5::write_dataset(g, "h_sim", a.h_sim.data(), dims);
            h5::write_dataset(g, "runout_exp", a.runout_exp);
            h5::write_dataset(g, "runout_sim", a.runout_sim);
            if (!d.h_exp_lo.empty()) {
                h5::write_dataset(g, "h_exp_lo", d.h_exp_lo.data(), dims);
                h5::write_dataset(g, "h_exp_hi", d.h_exp_hi.data(), dims);
            }
            h5::write_dataset(g, "profile_times", d.profile_times);
            if (!d.snapshots.empty()) {
                h5::Handle sg = h5::create_group(g, "snapshots");
                for (std::size_t k = 0; k < d.snapshots.size(); ++k) {
                    const FieldSnapshot& f = d.snapshots[k];
                    h5::Handle fg = h5::create_group(sg, std::to_string(k));
                    h5::write_dataset(fg, "value", f.value.data(), {f.ny, f.nx});
                    h5::write_attribute(fg, "field", f.field);
                    h5::write_attribute(fg, "unit", f.unit);
                    h5::write_attribute(fg, "time", f.time);
                    h5::write_attribute(fg, "x0", f.x0);
                    h5::write_attribute(fg, "y0", f.y0);
                    h5::write_attribute(fg, "cell", f.cell);
                }
            }
            h5::write_attribute(g, "column_height", a.column_height);
            h5::write_attribute(g, "column_area", a.column_area);
            h5::write_attribute(g, "column_height_source", a.column_height_source);
            g.reset();
            h5::close_file(file, out.temp_path());
        }
        out.commit();
    }
    std::ostringstream csv;
    csv.precision(9);
    const TimeMetrics& m = d.per_time;
    csv << "t_s,rmse_h_m,nrmse_h,area_error_m2,area_error_rel,one_minus_iou,hausdorff_m,runout_exp_m,runout_"
           "sim_m,"
           "runout_error_m,gate_height_exp_m,gate_height_sim_m,max_height_exp_m,max_height_sim_m\n";
    for (std::size_t i = 0; i < m.t.size(); ++i)
        csv << m.t[i] << ',' << m.rmse_h[i] << ',' << m.nrmse_h[i] << ',' << m.area_error[i] << ','
            << m.area_error_rel[i] << ',' << m.one_minus_iou[i] << ',' << m.hausdorff[i] << ','
            << m.runout_exp[i] << ',' << m.runout_sim[i] << ',' << m.runout_error[i] << ','
            << m.gate_height_exp[i] << ',' << m.gate_height_sim[i] << ',' << m.max_height_exp[i] << ','
            << m.max_height_sim[i] << '\n';
    write_text_atomic(dir / "timeseries.csv", csv.str());
    write_text_atomic(dir / "index.html", render_report_html(d));
}

ReportData load_report_data(const fs::path& dir) {
    if (!fs::is_directory(dir)) throw Error("report folder '" + dir.string() + "' does not exist");
    ReportData d;
    d.scores = read_scores(dir / "scores.json");
    const fs::path path = dir / "aligned.h5";
    if (!fs::exists(path))
        throw Error("'" + path.string() +
                    "' is missing: the report is rebuilt from scores.json and aligned.h5 as "
                    "written by granval compare");
    h5::Handle file = h5::open_file(path);
    if (!h5::exists(file, "aligned")) throw Error("'" + path.string() + "': group '/aligned' is missing");
    h5::Handle g = h5::open_group(file, "aligned");
    Aligned& a = d.aligned;
    a.x = h5::read_dataset<double>(g, "x");
    a.t = h5::read_dataset<double>(g, "t");
    a.h_exp = h5::read_dataset<double>(g, "h_exp");
    a.h_sim = h5::read_dataset<double>(g, "h_sim");
    a.runout_exp = h5::read_dataset<double>(g, "runout_exp");
    a.runout_sim = h5::read_dataset<double>(g, "runout_sim");
    d.h_exp_lo = dataset_or_empty(g, "h_exp_lo");
    d.h_exp_hi = dataset_or_empty(g, "h_exp_hi");
    d.profile_times = dataset_or_empty(g, "profile_times");
    if (h5::exists(g, "snapshots")) {
        h5::Handle sg = h5::open_group(g, "snapshots");
        std::vector<std::string> names = h5::children(sg);
        std::sort(names.begin(), names.end(), [](const std::string& l, const std::string& r) {
            return l.size() != r.size() ? l.size() < r.size() : l < r; // numeric order
        });
        for (const std::string& name : names) {
            h5::Handle fg = h5::open_group(sg, name);
            FieldSnapshot f;
            std::vector<hsize_t> dims;
            f.value = h5::read_dataset<double>(fg, "value", &dims);
            if (dims.size() != 2)
                throw Error("'" + path.string() + "': snapshots/" + name + "/value is not 2-D");
            f.ny = dims[0];
            f.nx = dims[1];
            f.field = h5::read_attribute_string(fg, "field").value_or("?");
            f.unit = h5::read_attribute_string(fg, "unit").value_or("");
            f.time = h5::read_attribute_double(fg, "time").value_or(0.0);
            f.x0 = h5::read_attribute_double(fg, "x0").value_or(0.0);
            f.y0 = h5::read_attribute_double(fg, "y0").value_or(0.0);
            f.cell = h5::read_attribute_double(fg, "cell").value_or(1.0);
            d.snapshots.push_back(std::move(f));
        }
    }
    a.column_height = h5::read_attribute_double(g, "column_height").value_or(std::nan(""));
    a.column_area = h5::read_attribute_double(g, "column_area").value_or(std::nan(""));
    a.column_height_source = h5::read_attribute_string(g, "column_height_source").value_or("");
    if (a.h_exp.size() != a.nt() * a.nx() || a.h_sim.size() != a.h_exp.size() ||
        a.runout_exp.size() != a.nt() || a.runout_sim.size() != a.nt())
        throw Error("'" + path.string() + "': datasets do not have the shapes [nt, nx] and [nt] of x and t");
    d.per_time = time_metrics(a);
    return d;
}

void rebuild_report(const fs::path& dir) {
    const ReportData d = load_report_data(dir);
    write_text_atomic(dir / "index.html", render_report_html(d));
}

} // namespace granval::compare
