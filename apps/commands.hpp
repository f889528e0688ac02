#pragma once
// One function per subcommand, each in its own cmd_<name>.cpp; main.cpp only wires them up.
#include <CLI/CLI.hpp>
#include <filesystem>

namespace granval::compare {
struct Scores;
}

namespace granval::app {

void add_simulate_command(CLI::App& app);
void add_cases_command(CLI::App& app);
/// `granval extract`: footage to profile series (libvision).
void add_extract_command(CLI::App& app);
/// `granval render`: synthetic footage with known truth (libvision).
void add_render_command(CLI::App& app);
/// `granval calibrate`: CAL.toml from point pairs (libvision).
void add_calibrate_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_report_command(CLI::App& app);
/// `granval profile`: other simulators' particle snapshots to profile series (libsph io).
void add_profile_command(CLI::App& app);
void add_validate_command(CLI::App& app);
void add_sweep_command(CLI::App& app);

/// The judged scores and where the report is (shared by compare and validate).
void print_scores(const compare::Scores& scores, const std::filesystem::path& out);

} // namespace granval::app
