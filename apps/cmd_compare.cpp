// granval compare EXPERIMENT.h5 SIMULATION.h5 --out DIR: scores and report of one comparison (libcompare does
// the work; see docs/compare.md).
#include "commands.hpp"
#include "granval/compare/pipeline.hpp"
#include "granval/compare/svg.hpp"
#include "granval/core/error.hpp"
#include "granval/core/schema.hpp"

#include <cstdio>
#include <iostream>

namespace granval::app {
namespace {

// FILE=DX, or FILE alone when the series records its spacing in its provenance ("dx").
std::pair<std::filesystem::path, double> parse_resolution(const std::string& text) {
    const std::size_t eq = text.rfind('=');
    if (eq == std::string::npos) return {text, 0.0};
    double dx = 0.0;
    if (eq == 0 || std::sscanf(text.c_str() + eq + 1, "%lf", &dx) != 1 || !(dx > 0.0))
        throw Error("--resolution '" + text +
                    "': expected FILE=DX with the particle spacing DX > 0 in m, or FILE");
    return {text.substr(0, eq), dx};
}

} // namespace

void print_scores(const compare::Scores& s, const std::filesystem::path& out) {
    std::cout << "case " << s.case_name << ": " << s.verdict() << "\n";
    if (!s.tolerance_note.empty()) std::cout << "  " << s.tolerance_note << "\n";
    for (const compare::ScoreEntry& e : s.scores) {
        if (!e.tolerance) continue;
        const auto p = e.pass();
        std::printf("  %-26s %12s  (tolerance %s)  %s\n", e.key.c_str(),
                    compare::svg::format_number(e.value).c_str(),
                    compare::svg::format_number(*e.tolerance).c_str(), *p ? "pass" : "FAIL");
    }
    std::cout << "report: " << (out / "index.html").string() << "\nscores: " << (out / "scores.json").string()
              << "\n";
}

void add_compare_command(CLI::App& app) {
    struct Args {
        compare::ComparisonRequest rq;
        std::string tolerances, index;
        std::vector<std::string> resolutions;
        double lag_range = -1.0;
        double duration_threshold = 0.0;
        double front_stop_distance = 0.0;
        bool strict = false, timings = false;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd =
        app.add_subcommand("compare", "Score a simulation's profile series against an experiment's; "
                                      "write scores.json and an HTML report");
    cmd->add_option("experiment", args->rq.experiment, "experiment profile series (HDF5, docs/formats.md)")
        ->required();
    cmd->add_option("simulation", args->rq.simulation, "simulation profile series (HDF5)")->required();
    cmd->add_option("--out,-o", args->rq.out,
                    "report folder (index.html, scores.json, aligned.h5, timeseries.csv)")
        ->required();
    cmd->add_option("--tolerances", args->tolerances,
                    "case or tolerance file with a [validation] section (default: the simulation folder's "
                    "case.resolved.toml, if it has one)");
    cmd->add_option("--repeat", args->rq.repeats, "a further run of the same experiment (repeatable)");
    cmd->add_option("--resolution", args->resolutions,
                    "the same case at another particle spacing: FILE=DX (m) or FILE (dx from its "
                    "provenance), once or twice, for a GCI");
    cmd->add_option("--dx", args->rq.dx,
                    "particle spacing of the main simulation (m) for the GCI (default: its provenance dx)");
    cmd->add_option("--order", args->rq.assumed_order, "assumed order of accuracy for a two-grid GCI")
        ->default_val(1.0);
    cmd->add_option("--lag-range", args->lag_range,
                    "fit a time lag within +/- this many s and report it (never applied); 0: none "
                    "(default: validation.lag_range, else 0.1)");
    CLI::Option* threshold = cmd->add_option(
        "--duration-threshold", args->duration_threshold,
        "the collapse is over when the profile sweeps less than this fraction of H0 L0 in 0.1 s "
        "(default: validation.duration_threshold, else 0.01)");
    CLI::Option* front_stop =
        cmd->add_option("--front-stop-distance", args->front_stop_distance,
                        "the front has stopped when it moves less than this in 0.1 s, m (default: "
                        "validation.front_stop_distance, else one camera pixel)");
    front_stop->check(CLI::PositiveNumber);
    cmd->add_option("--grid-dx", args->rq.grid_dx,
                    "spacing of the common x grid (m); default: the coarser series'");
    cmd->add_option("--case-name", args->rq.case_name,
                    "name shown in the report (default: the simulation's case)");
    cmd->add_option("--index", args->index, "also rewrite this reports folder's index.html");
    cmd->add_flag("--require-tolerances", args->rq.require_tolerances, "fail when no tolerances are found");
    cmd->add_flag("--strict", args->strict, "exit non-zero when a judged score fails its tolerance");
    cmd->add_flag("--timings", args->timings, "print the time each stage took");
    cmd->callback([args, threshold, front_stop] {
        compare::ComparisonRequest rq = args->rq;
        if (!args->tolerances.empty()) rq.tolerances = args->tolerances;
        if (!args->index.empty()) rq.index_root = args->index;
        if (args->lag_range >= 0.0) rq.lag_range = args->lag_range;
        if (threshold->count() > 0) {
            const double thr = args->duration_threshold;
            if (!(thr > 0.0 && thr <= 1.0))
                throw Error("--duration-threshold " + config::format_real(thr) +
                            ": expected a fraction of the column area H0 L0 in (0, 1]");
            rq.duration_threshold = thr;
        }
        if (front_stop->count() > 0) rq.front_stop_distance = args->front_stop_distance;
        for (const std::string& r : args->resolutions)
            rq.resolutions.push_back(parse_resolution(r));
        compare::ComparisonTimings t;
        const compare::Scores s = compare::run_comparison(rq, &t);
        print_scores(s, rq.out);
        if (args->timings)
            std::printf("timings: read %.3f s, compare %.3f s, uncertainty %.3f s, report %.3f s\n", t.read,
                        t.compare, t.uncertainty, t.report);
        if (args->strict && (s.verdict() == "fail" || s.verdict() == "insufficient data"))
            throw Error("case " + s.case_name + " is judged '" + s.verdict() + "' (see " +
                        (rq.out / "index.html").string() + ")");
    });
}

} // namespace granval::app
