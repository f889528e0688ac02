// granval validate [CASE.toml --footage VIDEO --calibration CAL.toml]: simulate, extract, compare and report
// in one command, each step a child process of this executable. With no case: the bundled default of
// data/validation/default.toml (a paper case at a coarse resolution against a bundled footage sample).
#include "commands.hpp"
#include "granval/compare/pipeline.hpp"
#include "granval/core/atomic_file.hpp"
#include "granval/core/error.hpp"
#include "granval/core/schema.hpp"
#include "granval/study/process.hpp"

#include <iostream>
#include <toml++/toml.h>

namespace granval::app {
namespace fs = std::filesystem;
namespace {

// The repository root: the nearest folder above the working directory, then above the executable, holding
// data/validation/default.toml.
fs::path find_project_root() {
    for (fs::path start : {fs::current_path(), study::self_executable().parent_path()})
        for (fs::path p = fs::absolute(start); !p.empty(); p = p.parent_path()) {
            if (fs::exists(p / "data" / "validation" / "default.toml")) return p;
            if (p == p.root_path()) break;
        }
    throw Error(
        "no bundled default: data/validation/default.toml was not found above the working directory or the "
        "executable; give CASE.toml --footage VIDEO --calibration CAL.toml");
}

std::string required_string(const toml::table& t, const char* key, const fs::path& file) {
    auto v = t[key].value<std::string>();
    if (!v) throw Error("'" + file.string() + "': key '" + key + "' (a path) is missing");
    return *v;
}

void run_step(const std::string& what, const std::vector<std::string>& argv, const fs::path& log) {
    std::cerr << "granval validate: " << what << " (log: " << log.string() << ")\n";
    const int rc = study::run_command(argv, log);
    if (rc != 0)
        throw Error(what + " failed with exit status " + std::to_string(rc) + "; see " + log.string());
}

} // namespace

void add_validate_command(CLI::App& app) {
    struct Args {
        std::string case_file, footage, calibration, simulation, experiment, out, tolerances,
            reports = "reports";
        std::vector<std::string> sets;
        double dx = 0.0, end_time = 0.0;
        bool strict = false;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "validate",
        "Simulate a case, extract the footage, compare and report, in one command (no case: the bundled "
        "default of data/validation/default.toml)");
    cmd->add_option("case", args->case_file, "case file (TOML) with a [validation] section");
    cmd->add_option("--footage", args->footage, "side-view video of the experiment");
    cmd->add_option("--calibration", args->calibration, "camera calibration (TOML) of the footage");
    cmd->add_option("--simulation", args->simulation,
                    "reuse this simulate output folder instead of running simulate");
    cmd->add_option("--experiment", args->experiment,
                    "reuse this extracted profile series instead of running extract");
    cmd->add_option("--tolerances", args->tolerances,
                    "file whose [validation] section holds the tolerances (default: the case file)");
    cmd->add_option("--out,-o", args->out, "report folder (default: <reports>/<case name>)");
    cmd->add_option("--reports", args->reports, "reports folder holding every case and index.html")
        ->default_val("reports");
    cmd->add_option("--set", args->sets, "override a case key for simulate: section.key=value (repeatable)");
    cmd->add_option("--dx", args->dx, "particle spacing for simulate (m)");
    cmd->add_option("--end-time", args->end_time, "end time for simulate (s)");
    cmd->add_flag("--strict", args->strict, "exit non-zero when a judged score fails its tolerance");
    cmd->callback([args] {
        Args a = *args;
        if (a.case_file.empty()) {
            const fs::path root = find_project_root();
            const fs::path file = root / "data" / "validation" / "default.toml";
            const toml::table t = toml::parse_file(file.string());
            a.case_file = (root / required_string(t, "case", file)).string();
            if (a.footage.empty() && a.experiment.empty())
                a.footage = (root / required_string(t, "footage", file)).string();
            if (a.calibration.empty() && a.experiment.empty())
                a.calibration = (root / required_string(t, "calibration", file)).string();
            if (a.dx == 0.0) a.dx = t["dx"].value_or(0.0);
            if (a.end_time == 0.0) a.end_time = t["end_time"].value_or(0.0);
            if (a.reports == "reports") a.reports = (root / "reports").string();
            // The default job's own tolerances (what a render of the model itself can meet), when it
            // gives them, instead of the case file's.
            if (a.tolerances.empty() && t["validation"].as_table()) a.tolerances = file.string();
        }
        const std::string named_by = args->case_file.empty()
                                         ? " (named by data/validation/default.toml, the bundled "
                                           "default; it is not in this checkout yet)"
                                         : "";
        if (!fs::exists(a.case_file))
            throw Error("case file '" + a.case_file + "' does not exist" + named_by);
        if (a.experiment.empty() && (a.footage.empty() || a.calibration.empty()))
            throw Error(
                "validate needs --footage VIDEO and --calibration CAL.toml (or --experiment PROFILES.h5)");
        for (const std::string* f : {&a.footage, &a.calibration, &a.experiment})
            if (!f->empty() && !fs::exists(*f)) throw Error("input '" + *f + "' does not exist" + named_by);
        const std::string name = fs::path(a.case_file).stem().string();
        const fs::path out = a.out.empty() ? fs::path(a.reports) / name : fs::path(a.out);
        ensure_writable_directory(out / "logs");
        const std::string self = study::self_executable().string();

        fs::path sim_dir = a.simulation;
        if (sim_dir.empty()) {
            sim_dir = out / "simulation";
            std::vector<std::string> argv{self,    "simulate",       a.case_file,
                                          "--out", sim_dir.string(), "--quiet"};
            for (const std::string& s : a.sets)
                argv.insert(argv.end(), {"--set", s});
            if (a.dx > 0.0) argv.insert(argv.end(), {"--dx", config::format_real(a.dx)});
            if (a.end_time > 0.0) argv.insert(argv.end(), {"--end-time", config::format_real(a.end_time)});
            run_step("simulate " + name, argv, out / "logs" / "simulate.log");
        }
        const fs::path sim_profiles = sim_dir / "profiles.h5";
        if (!fs::exists(sim_profiles))
            throw Error("simulation folder '" + sim_dir.string() +
                        "' holds no profiles.h5 (the profile-series contract)");

        fs::path exp_profiles = a.experiment;
        if (exp_profiles.empty()) {
            exp_profiles = out / "experiment" / "profiles.h5";
            ensure_writable_directory(exp_profiles.parent_path());
            run_step(
                "extract " + a.footage,
                {self, "extract", a.footage, "--calibration", a.calibration, "--out", exp_profiles.string()},
                out / "logs" / "extract.log");
        }

        compare::ComparisonRequest rq;
        rq.experiment = exp_profiles;
        rq.simulation = sim_profiles;
        rq.out = out;
        rq.tolerances = a.tolerances.empty() ? a.case_file : a.tolerances;
        rq.require_tolerances = true;
        rq.case_name = name;
        rq.dx = a.dx;
        rq.index_root = a.reports.empty() ? out.parent_path() : fs::path(a.reports);
        const compare::Scores s = compare::run_comparison(rq);
        print_scores(s, out);
        if (a.strict && (s.verdict() == "fail" || s.verdict() == "insufficient data"))
            throw Error("case " + name + " is judged '" + s.verdict() + "' (see " +
                        (out / "index.html").string() + ")");
    });
}

} // namespace granval::app
