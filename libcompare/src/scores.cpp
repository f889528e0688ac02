#include "granval/compare/scores.hpp"

#include "granval/compare/build_info.hpp"
#include "granval/core/atomic_file.hpp"
#include "granval/core/error.hpp"

#include <cmath>
#include <ctime>
#include <fstream>
#include <sstream>

namespace granval::compare {
namespace {

Json gci_json(const MetricGci& g) {
    Json j = Json::object();
    j["metric"] = g.key;
    j["dx"] = Json::numbers(g.dx);
    j["values"] = Json::numbers(g.values);
    j["grids"] = g.gci.grids;
    j["order"] = g.gci.order;
    j["order_observed"] = g.gci.order_observed;
    j["convergence"] = g.gci.convergence;
    j["extrapolated"] = g.gci.extrapolated;
    j["relative_error"] = g.gci.relative_error;
    j["gci_fine"] = g.gci.gci_fine;
    j["gci_abs"] = g.gci.gci_abs;
    j["safety_factor"] = g.gci.safety_factor;
    j["u_num"] = numerical_uncertainty(g.gci);
    return j;
}

Json provenance_json(const ProfileSeries& s) {
    Json j = Json::object();
    for (const auto& [k, v] : s.provenance)
        j[k] = v;
    return j;
}

} // namespace

std::optional<bool> ScoreEntry::pass() const {
    if (!tolerance) return std::nullopt;
    return std::isfinite(value) && std::abs(value) <= *tolerance;
}

std::string Scores::verdict() const {
    for (const ScoreEntry& e : scores)
        if (e.tolerance && !(e.coverage >= min_coverage)) return "insufficient data";
    bool judged = false;
    for (const ScoreEntry& e : scores)
        if (auto p = e.pass()) {
            judged = true;
            if (!*p) return "fail";
        }
    return judged ? "pass" : "not judged";
}

const ScoreEntry* Scores::find(std::string_view key) const {
    for (const ScoreEntry& e : scores)
        if (e.key == key) return &e;
    return nullptr;
}

std::string utc_now() {
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

std::map<std::string, std::string> build_facts() {
    return {{"commit", kGitCommit},
            {"build_type", kBuildType},
            {"version", GRANVAL_VERSION},
            {"compiler", kCompiler}};
}

Scores make_scores(const std::string& case_name, const Comparison& c, const Uncertainty* u,
                   const Tolerances* tol, std::vector<InputFile> inputs, const ProfileSeries& exp,
                   const ProfileSeries& sim) {
    Scores s;
    s.case_name = case_name;
    s.created_utc = utc_now();
    s.inputs = std::move(inputs);
    if (tol) s.tolerance_source = tol->source;
    if (tol) s.tolerance_note = tol->note;
    if (tol) s.min_coverage = tol->min_coverage;
    for (const Scalar& m : c.scalars) {
        ScoreEntry e{m.key, m.value, m.unit, m.doc, std::nullopt, m.coverage};
        if (tol) e.tolerance = tol->tolerance(m.key);
        s.scores.push_back(std::move(e));
    }
    const Aligned& a = c.aligned;
    Json& al = s.alignment;
    al["frame"] = "gate frame: x' = flow_direction * (x - gate_x); t = 0 at release in both series";
    al["x_begin"] = a.x.front();
    al["x_end"] = a.x.back();
    al["dx"] = a.nx() > 1 ? a.x[1] - a.x[0] : 0.0;
    al["nx"] = a.nx();
    al["t_begin"] = a.t.empty() ? 0.0 : a.t.front();
    al["t_end"] = a.t.empty() ? 0.0 : a.t.back();
    al["nt"] = a.nt();
    al["column_height"] = a.column_height;
    al["column_height_source"] = a.column_height_source;
    al["column_area"] = a.column_area;
    al["experiment_flow_direction"] = a.exp_flow_direction;
    al["simulation_flow_direction"] = a.sim_flow_direction;
    al["mirrored"] = a.exp_flow_direction != a.sim_flow_direction;
    Json lag = Json::object();
    lag["fitted"] = a.lag.fitted;
    lag["applied"] = false;
    lag["range"] = a.lag.range;
    lag["lag"] = a.lag.fitted ? Json(a.lag.lag) : Json();
    lag["rmse_at_lag"] = a.lag.fitted ? Json(a.lag.rmse_at_lag) : Json();
    lag["rmse_at_zero"] = a.lag.fitted ? Json(a.lag.rmse_at_zero) : Json();
    al["lag_fit"] = lag;

    Json& un = s.uncertainty;
    un["experiments"] = u ? u->experiments : std::size_t{1};
    un["gci"] = Json::array();
    un["vv20"] = Json::array();
    un["repeat_scores"] = Json::array();
    if (u) {
        for (const MetricGci& g : u->gci)
            un["gci"].push_back(gci_json(g));
        for (const QuantityVv20& v : u->vv20) {
            Json j = Json::object();
            j["quantity"] = v.key;
            j["unit"] = v.unit;
            j["S"] = v.result.simulation;
            j["D"] = v.result.experiment;
            j["E"] = v.result.error;
            j["u_num"] = v.result.u_num;
            j["u_input"] = v.result.u_input;
            j["u_D"] = v.result.u_d;
            j["u_val"] = v.result.u_val;
            j["experiments"] = v.experiment.n;
            j["experiment_stddev"] = v.experiment.stddev;
            j["within_u_val"] = v.result.within_uncertainty();
            un["vv20"].push_back(j);
        }
        for (const auto& [name, scalars] : u->repeat_scores) {
            Json j = Json::object();
            j["repeat"] = name;
            for (const Scalar& m : scalars)
                j[m.key] = m.value;
            un["repeat_scores"].push_back(j);
        }
    }
    s.reproducibility = build_facts();
    // Provenance the extractor (libvision) and the solver (libsph) write, under the names the report uses.
    struct Fact {
        const char* name;
        const char* provenance_key;
    };
    for (const Fact f :
         {Fact{"t0_method", "t0_method"}, Fact{"calibration_rms_px", "reprojection_rms_px"},
          Fact{"calibration_method", "calibration_method"}, Fact{"calibration_file", "calibration_file"},
          Fact{"footage", "file"}, Fact{"footage_hash", "content_hash"}, Fact{"extractor", "extractor"},
          Fact{"footage_synthetic", "synthetic"}})
        if (auto it = exp.provenance.find(f.provenance_key); it != exp.provenance.end())
            s.reproducibility[f.name] = it->second;
    for (const Fact f : {Fact{"simulation_case", "case"}, Fact{"simulation_case_file", "case_file"},
                         Fact{"simulation_dx", "dx"}, Fact{"simulation_version", "version"}})
        if (auto it = sim.provenance.find(f.provenance_key); it != sim.provenance.end())
            s.reproducibility[f.name] = it->second;
    s.reproducibility["experiment_t0"] = config::format_real(exp.t0) + " s (release in the video clock)";
    s.reproducibility["simulation_t0"] = config::format_real(sim.t0) + " s (release in the simulation clock)";
    s.provenance["experiment"] = provenance_json(exp);
    s.provenance["simulation"] = provenance_json(sim);
    return s;
}

Json to_json(const Scores& s) {
    Json j = Json::object();
    j["schema_version"] = s.schema_version;
    j["case"] = s.case_name;
    j["created_utc"] = s.created_utc;
    j["verdict"] = s.verdict();
    j["tolerance_source"] = s.tolerance_source;
    if (!s.tolerance_note.empty()) j["tolerance_note"] = s.tolerance_note;
    j["min_coverage"] = s.min_coverage;
    Json inputs = Json::array();
    for (const InputFile& f : s.inputs) {
        Json i = Json::object();
        i["role"] = f.role;
        i["path"] = f.path;
        i["sha256"] = f.sha256;
        inputs.push_back(i);
    }
    j["inputs"] = inputs;
    Json scores = Json::array();
    for (const ScoreEntry& e : s.scores) {
        Json i = Json::object();
        i["key"] = e.key;
        i["value"] = e.value;
        i["unit"] = e.unit;
        i["doc"] = e.doc;
        i["tolerance"] = e.tolerance ? Json(*e.tolerance) : Json();
        i["coverage"] = e.coverage;
        const auto p = e.pass();
        i["pass"] = p ? Json(*p) : Json();
        scores.push_back(i);
    }
    j["scores"] = scores;
    j["alignment"] = s.alignment;
    j["uncertainty"] = s.uncertainty;
    Json rep = Json::object();
    for (const auto& [k, v] : s.reproducibility)
        rep[k] = v;
    j["reproducibility"] = rep;
    j["provenance"] = s.provenance;
    return j;
}

Scores scores_from_json(const Json& j, const std::string& where) {
    try {
        Scores s;
        s.schema_version = static_cast<int>(j.at("schema_version", where).number());
        if (s.schema_version != kScoresSchemaVersion)
            throw Error(where + ": schema_version is " + std::to_string(s.schema_version) +
                        ", this build reads " + std::to_string(kScoresSchemaVersion));
        s.case_name = j.at("case", where).string();
        s.created_utc = j.at("created_utc", where).string();
        s.tolerance_source = j.at("tolerance_source", where).string();
        if (const Json* n = j.find("tolerance_note")) s.tolerance_note = n->string();
        if (const Json* m = j.find("min_coverage")) s.min_coverage = m->number();
        for (const Json& i : j.at("inputs", where).items())
            s.inputs.push_back(
                {i.at("role", where).string(), i.at("path", where).string(), i.at("sha256", where).string()});
        for (const Json& i : j.at("scores", where).items()) {
            ScoreEntry e{i.at("key", where).string(), i.at("value", where).number(),
                         i.at("unit", where).string(), i.at("doc", where).string(), std::nullopt};
            if (const Json& t = i.at("tolerance", where); !t.is_null()) e.tolerance = t.number();
            if (const Json* c = i.find("coverage")) e.coverage = c->number();
            s.scores.push_back(std::move(e));
        }
        s.alignment = j.at("alignment", where);
        s.uncertainty = j.at("uncertainty", where);
        for (const auto& [k, v] : j.at("reproducibility", where).members())
            s.reproducibility[k] = v.string();
        s.provenance = j.at("provenance", where);
        return s;
    } catch (const Error& e) {
        const std::string what = e.what();
        if (what.rfind(where, 0) == 0) throw;
        throw Error(where + ": " + what);
    }
}

void write_scores(const std::filesystem::path& path, const Scores& s) {
    write_text_atomic(path, to_json(s).dump(2) + "\n");
}

Scores read_scores(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error("scores file '" + path.string() + "' cannot be read (missing or no permission)");
    std::ostringstream buf;
    buf << in.rdbuf();
    const std::string where = "scores file '" + path.string() + "'";
    return scores_from_json(Json::parse(buf.str(), where), where);
}

} // namespace granval::compare
