// granval simulate CASE.toml --out DIR: runs a case (libsph does the work).
#include "commands.hpp"
#include "granval/core/error.hpp"
#include "granval/core/schema.hpp"
#include "granval/sph/io/case.hpp"
#include "granval/sph/io/simulate.hpp"

#include <iostream>
#include <optional>

namespace granval::app {

void add_simulate_command(CLI::App& app) {
    struct Args {
        std::string case_file, out;
        std::vector<std::string> sets;
        std::optional<double> dx, end_time; // validated like the keys they stand for, 0 included
        bool quiet = false, resume = false, force = false;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand("simulate", "Run an SPH case (TOML) into an output folder");
    cmd->add_option("case", args->case_file, "case file (TOML); keys in docs/cases.md")->required();
    cmd->add_option("--out,-o", args->out, "output folder")->required();
    cmd->add_option("--set", args->sets, "override a key: section.key=value (repeatable)");
    cmd->add_option("--dx", args->dx, "shortcut for --set sph.dx=METRES");
    cmd->add_option("--end-time", args->end_time, "shortcut for --set time.end=SECONDS");
    cmd->add_flag("--quiet,-q", args->quiet, "no progress on stderr");
    cmd->add_flag("--resume", args->resume, "continue an interrupted run from DIR/checkpoint.h5");
    cmd->add_flag("--force", args->force,
                  "start a run whose estimated steps, outputs, file size or memory exceed the limits "
                  "(docs/cases.md)");
    cmd->callback([args] {
        std::vector<std::string> sets = args->sets;
        if (args->dx) sets.push_back("sph.dx=" + config::format_real(*args->dx));
        if (args->end_time) sets.push_back("time.end=" + config::format_real(*args->end_time));
        const config::Config cfg = config::load(sph::case_schema(), args->case_file, sets);
        sph::RunOptions opt;
        opt.out_dir = args->out;
        opt.quiet = args->quiet;
        opt.resume = args->resume;
        opt.force = args->force;
        opt.case_file = args->case_file;
        const sph::RunSummary s = sph::run_simulation(cfg, opt);
        if (!args->quiet)
            std::cerr << "granval: " << s.status << ": " << s.steps << " steps to t = " << config::format_real(s.time)
                      << " s in " << config::format_real(s.wall_time) << " s wall, "
                      << config::format_real(s.particle_steps_per_second) << " particle-steps/s; results in " << args->out
                      << "\n";
    });
}

} // namespace granval::app
