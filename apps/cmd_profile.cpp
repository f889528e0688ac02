// granval profile: any particle code's snapshots (CSV, VTK XML, Tecplot ASCII) into the contract's profile
// series, with the surface definition of granval's own runs (libsph io/particle_snapshots.hpp).
#include "commands.hpp"
#include "granval/core/error.hpp"
#include "granval/core/profile_series.hpp"
#include "granval/sph/io/particle_snapshots.hpp"

#include <iostream>
#include <memory>

namespace granval::app {

void add_profile_command(CLI::App& app) {
    struct Args {
        std::vector<std::string> files, select;
        std::vector<double> times;
        std::string out, format, zone, phase = "soil", x_name = "x", y_name = "y", csv, source = "simulation";
        double dx = 0.0, bin_dx = 0.0, length = 0.0, gate_x = 0.0, max_gap = -1.0;
        double time_from_name = 0.0, column_height = 0.0, column_length = 0.0;
        int flow_direction = 1;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "profile",
        "Turn particle snapshots of any simulator (CSV, VTP, Tecplot ASCII) into a profile series");
    cmd->add_option("files", args->files, "particle files, in time order (one or more snapshots each)")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--out", args->out, "profile series to write (HDF5, docs/formats.md)")->required();
    cmd->add_option("--dx", args->dx, "particle spacing, m (each particle is a dx square)")
        ->required()
        ->check(CLI::PositiveNumber);
    cmd->add_option("--gate-x", args->gate_x, "position of the column face at release, m")->required();
    cmd->add_option("--flow-direction", args->flow_direction, "+1: grains flow towards +x, -1: towards -x")
        ->check(CLI::IsMember({-1, 1}));
    cmd->add_option("--bin-dx", args->bin_dx, "profile bin width, m (default: --dx)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--length", args->length,
                    "the profile grid runs from x = 0 to this, m (default: the farthest particle edge)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--max-gap", args->max_gap, "largest gap the front walks across, m (default: 2 dx)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--format", args->format, "csv, vtp or tecplot (default: from the extension)");
    cmd->add_option("--select", args->select,
                    "keep particles whose field NAME is one of the values: NAME=V1[,V2...] (repeatable; all "
                    "must hold), e.g. zone=2");
    cmd->add_option("--zone", args->zone, "Tecplot: keep zones whose title contains this text");
    cmd->add_option("--x-field", args->x_name, "field used as x (default x; CSV: x or Points:0)");
    cmd->add_option("--y-field", args->y_name, "field used as y, the vertical (default y)");
    cmd->add_option("--time", args->times,
                    "time of each file that carries none, s (one value per file, in file order)");
    cmd->add_option("--time-from-name", args->time_from_name,
                    "for files without a time: t = this factor x the last number in the file name")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--phase", args->phase,
                    "name of the phase recorded in the series' provenance (default soil)");
    cmd->add_option("--column-height", args->column_height, "initial column height H0, m (series attribute)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--column-length", args->column_length, "initial column length L0, m (series attribute)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--source", args->source,
                    "the series' source attribute: simulation (default), or experiment to put one code's run "
                    "in the reference's place of compare")
        ->check(CLI::IsMember({"simulation", "experiment"}));
    cmd->add_option("--csv", args->csv, "also write the series as CSV");
    cmd->callback([args] {
        if (!args->times.empty() && args->times.size() != args->files.size())
            throw Error("--time: " + std::to_string(args->times.size()) + " values for " +
                        std::to_string(args->files.size()) + " files, expected one per file");
        sph::io::SnapshotReadOptions read;
        read.format = args->format;
        read.zone = args->zone;
        read.x_name = args->x_name;
        read.y_name = args->y_name;
        for (const auto& s : args->select)
            read.select.push_back(sph::io::parse_field_selection(s));
        if (args->time_from_name > 0.0) read.name_time_scale = args->time_from_name;
        std::vector<sph::io::ParticleSnapshot> snaps;
        for (std::size_t i = 0; i < args->files.size(); ++i) {
            if (!args->times.empty()) read.time = args->times[i];
            auto more = sph::io::read_particle_snapshots(args->files[i], read);
            snaps.insert(snaps.end(), std::make_move_iterator(more.begin()),
                         std::make_move_iterator(more.end()));
        }
        sph::io::ProfileFromParticlesOptions conv;
        conv.particle_dx = args->dx;
        conv.bin_dx = args->bin_dx;
        conv.length = args->length;
        conv.gate_x = args->gate_x;
        conv.flow_direction = args->flow_direction;
        conv.max_gap = args->max_gap;
        if (args->column_height > 0.0) conv.column_height = args->column_height;
        if (args->column_length > 0.0) conv.column_length = args->column_length;
        ProfileSeries series = sph::io::profile_series_from_snapshots(snaps, conv);
        series.provenance["phase"] = args->phase;
        series.source = args->source;
        write_profile_series(args->out, series);
        if (!args->csv.empty()) write_profile_series_csv(args->csv, series);
        std::cout << "profile: " << snaps.size() << " snapshots from " << args->files.size()
                  << " file(s), t = " << series.t.front() << " .. " << series.t.back() << " s, "
                  << series.nx() << " bins\n  -> " << args->out << "\n";
    });
}

} // namespace granval::app
