// granval sweep CASE.toml --experiment EXP.h5 --param key=values ... --out DIR: one case over a list or grid
// of parameter values, each run simulated and compared in a child process, the scores tabulated for
// calibration. Runs already complete are skipped; under mpirun every rank takes its share of the runs.
#include "commands.hpp"
#include "granval/study/process.hpp"
#include "granval/study/sweep.hpp"
#include "granval/core/atomic_file.hpp"
#include "granval/core/error.hpp"
#include "granval/core/schema.hpp"

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <thread>

namespace granval::app {
namespace fs = std::filesystem;

void add_sweep_command(CLI::App& app) {
    struct Args {
        std::string case_file, experiment, out, tolerances;
        std::vector<std::string> params, sets;
        bool list = false, dry_run = false, table_only = false;
        unsigned jobs = 0;
        double dx = 0.0, end_time = 0.0, wait = 86400.0;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd =
        app.add_subcommand("sweep", "Run one case over a list or grid of parameter values and tabulate "
                                    "the scores against an experiment (for calibration)");
    cmd->add_option("case", args->case_file, "case file (TOML)")->required();
    cmd->add_option("--experiment", args->experiment,
                    "experiment profile series (HDF5) to score every run against")
        ->required();
    cmd->add_option(
           "--param", args->params,
           "section.key=v1,v2,... or section.key=lo:hi:n (repeatable; runs are their grid, or --list)")
        ->required();
    cmd->add_option("--out,-o", args->out, "sweep folder: one folder per run, sweep.csv")->required();
    cmd->add_flag("--list", args->list, "zip the parameters (run i takes value i of each) instead of a grid");
    cmd->add_option("--set", args->sets, "override a case key in every run (repeatable)");
    cmd->add_option("--dx", args->dx, "particle spacing of every run (m)");
    cmd->add_option("--end-time", args->end_time, "end time of every run (s)");
    cmd->add_option("--tolerances", args->tolerances,
                    "tolerance file for compare (default: each run's resolved case)");
    cmd->add_option("--jobs,-j", args->jobs,
                    "runs at a time on this machine (default: one per core, OpenMP threads "
                    "split between them)");
    cmd->add_option("--wait", args->wait,
                    "rank 0 waits up to this many s for the other ranks' runs before tabulating");
    cmd->add_flag("--dry-run", args->dry_run, "print the runs this process would start and stop");
    cmd->add_flag("--table-only", args->table_only, "only rewrite sweep.csv from the runs present");
    cmd->callback([args] {
        const Args& a = *args;
        std::vector<study::SweepParameter> params;
        for (const std::string& p : a.params)
            params.push_back(study::parse_sweep_parameter(p));
        const auto runs = a.list ? study::expand_list(params) : study::expand_grid(params);
        const fs::path out = a.out;
        std::vector<std::string> names;
        for (std::size_t i = 0; i < runs.size(); ++i)
            names.push_back(study::run_name(i, runs[i]));
        const study::RankShare share = study::rank_share_from_env();
        const std::string self = study::self_executable().string();

        if (!a.table_only) {
            if (!fs::exists(a.case_file)) throw Error("case file '" + a.case_file + "' does not exist");
            if (!fs::exists(a.experiment)) throw Error("experiment '" + a.experiment + "' does not exist");
            std::vector<study::Job> jobs;
            for (std::size_t i : study::share_of(runs.size(), share)) {
                study::Job job{names[i], out / names[i], {}};
                std::vector<std::string> sim{
                    self, "simulate", a.case_file, "--out", (job.dir / "simulation").string(), "--quiet"};
                for (const std::string& s : a.sets)
                    sim.insert(sim.end(), {"--set", s});
                for (const std::string& s : runs[i])
                    sim.insert(sim.end(), {"--set", s});
                if (a.dx > 0.0) sim.insert(sim.end(), {"--dx", config::format_real(a.dx)});
                if (a.end_time > 0.0) sim.insert(sim.end(), {"--end-time", config::format_real(a.end_time)});
                std::vector<std::string> cmp{self,          "compare",
                                             a.experiment,  (job.dir / "simulation" / "profiles.h5").string(),
                                             "--out",       (job.dir / "compare").string(),
                                             "--case-name", names[i]};
                if (!a.tolerances.empty()) cmp.insert(cmp.end(), {"--tolerances", a.tolerances});
                job.steps = {sim, cmp};
                jobs.push_back(std::move(job));
            }
            if (a.dry_run) {
                std::cout << "rank " << share.rank << " of " << share.size << ": " << jobs.size() << " of "
                          << runs.size() << " runs\n";
                for (const study::Job& j : jobs) {
                    std::cout << j.name
                              << (fs::exists(j.dir / study::kCompleteMarker) ? " (complete, skipped)" : "")
                              << "\n";
                    for (const auto& step : j.steps) {
                        std::cout << "  ";
                        for (const std::string& w : step)
                            std::cout << w << ' ';
                        std::cout << "\n";
                    }
                }
                return;
            }
            ensure_writable_directory(out);
            const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
            const unsigned parallel = a.jobs > 0 ? a.jobs : cores;
            if (!std::getenv(
                    "OMP_NUM_THREADS")) // split the cores between the runs instead of oversubscribing
                setenv("OMP_NUM_THREADS", std::to_string(std::max(1u, cores / parallel)).c_str(), 1);
            const auto outcomes = study::run_jobs(jobs, parallel, &std::cerr);
            std::size_t failed = 0;
            for (const auto& o : outcomes)
                failed += o.state == study::JobState::failed;
            if (share.rank != 0) {
                if (failed)
                    throw Error(std::to_string(failed) + " run(s) of rank " + std::to_string(share.rank) +
                                " failed");
                return;
            }
            // Rank 0 tabulates once every rank's runs have a marker.
            const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.wait);
            auto all_marked = [&] {
                for (const std::string& n : names)
                    if (!fs::exists(out / n / study::kCompleteMarker) &&
                        !fs::exists(out / n / study::kFailedMarker))
                        return false;
                return true;
            };
            while (share.size > 1 && !all_marked() && std::chrono::steady_clock::now() < deadline)
                std::this_thread::sleep_for(std::chrono::seconds(2));
        }
        ensure_writable_directory(out);
        const std::string table = study::sweep_table_csv(names, out, runs);
        write_text_atomic(out / "sweep.csv", table);
        std::cout << table << "table: " << (out / "sweep.csv").string() << "\n";
        std::size_t failed = 0;
        for (const std::string& n : names)
            failed += fs::exists(out / n / study::kFailedMarker);
        if (failed)
            throw Error(std::to_string(failed) + " of " + std::to_string(names.size()) +
                        " runs failed; each failed folder keeps its log.txt and .failed");
    });
}

} // namespace granval::app
