// granval: the command line. Thin over the libraries; every subcommand lives in cmd_<name>.cpp.
#include "commands.hpp"
#include "granval/core/error.hpp"

#include <csignal>
#include <iostream>

int main(int argc, char** argv) {
    // A file-size limit (ulimit -f) then fails the write with EFBIG, which is reported like a full disk,
    // instead of killing the process without a word.
    std::signal(SIGXFSZ, SIG_IGN);
    CLI::App app{"granval: a two-fluid SPH model of granular column collapse, checked against laboratory footage"};
    app.set_version_flag("--version", std::string("granval ") + GRANVAL_VERSION);
    app.require_subcommand(1);
    granval::app::add_simulate_command(app);
    granval::app::add_cases_command(app);
    granval::app::add_extract_command(app);
    granval::app::add_render_command(app);
    granval::app::add_calibrate_command(app);
    granval::app::add_compare_command(app);
    granval::app::add_report_command(app);
    granval::app::add_profile_command(app);
    granval::app::add_validate_command(app);
    granval::app::add_sweep_command(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const granval::Interrupted& e) {
        std::cerr << "granval: " << e.what() << "\n";
        return 130;
    } catch (const granval::Error& e) {
        std::cerr << "granval: error: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "granval: internal error: " << e.what() << "\n";
        return 3;
    }
    return 0;
}
