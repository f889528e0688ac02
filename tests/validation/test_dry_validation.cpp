// Validation of the dry granular collapse (docs/validation.md, "## Dry granular collapse"): final runout and
// height at a = 0.5, 1.33 and 3 against the published laws, the collapse durations of the dry loose and dense
// columns against Wang et al. (2017), and the resolution study dx = 5 mm / 2.5 mm at a = 1.33. Tens of minutes
// on one core; not in CI (label validation).
#include "cli_helpers.hpp"
#include "granval/core/collapse.hpp"
#include "granval/core/profile_series.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace granval::test;
namespace fs = std::filesystem;

namespace {
struct Deposit {
    double runout, height, duration;
    double runout_5mm;   ///< (L - L0)/L0 where the deposit thins to 5 mm (front_at_thickness, gaps <= 2 dx)
    double runout_7_5mm; ///< the same where it thins to 7.5 mm
};

/// Runs a case at dx with extra --set options; (L_inf - L0)/L0, H_inf/L0 and the collapse duration.
Deposit run_case(const std::string& name, const std::string& file, double dx, const std::string& sets) {
    const fs::path out = fresh_dir(name);
    const Result r = run("simulate " + source("data/cases/" + file) + " --out " + out.string() + " --dx " +
                         std::to_string(dx) + " --quiet --set output.particles=false " + sets);
    EXPECT_EQ(r.code, 0) << r.output;
    const granval::ProfileSeries p = granval::read_profile_series(out / "profiles.h5");
    const double L0 = p.column_length;
    double hmax = 0.0;
    for (std::size_t k = 0; k < p.x.size(); ++k) hmax = std::max(hmax, p.h_at(p.t.size() - 1, k));
    auto edge = [&](double thickness) {
        return (granval::front_at_thickness(p, p.t.size() - 1, thickness, 2.0 * dx) - p.gate_x) / L0;
    };
    const Deposit d{(p.front.back() - p.gate_x) / L0, hmax / L0, granval::collapse_duration(p).duration,
                    edge(0.005), edge(0.0075)};
    std::cout << name << ": (L_inf - L0)/L0 = " << d.runout << " (where 5 / 7.5 mm thick: " << d.runout_5mm
              << " / " << d.runout_7_5mm << "), H_inf/L0 = " << d.height << ", duration " << d.duration
              << " s\n";
    return d;
}

/// The band the laws span at aspect ratio a (docs/validation.md, "Dry granular collapse"), widened by 15 %:
/// Lube et al. 1.2 a below a = 1.8, 1.9 a^(2/3) above; Lajeunesse et al. 1.8 a below a = 3, 2.3 a^(2/3) from
/// there.
std::pair<double, double> band(double a) {
    const double lube = a < 1.8 ? 1.2 * a : 1.9 * std::pow(a, 2.0 / 3.0);
    const double laje = a < 3.0 ? 1.8 * a : 2.3 * std::pow(a, 2.0 / 3.0);
    return {0.85 * std::min(lube, laje), 1.15 * std::max(lube, laje)};
}

} // namespace

// At Table I's E = 150 MPa (docs/validation.md, "Runout and final height against the laws": E acts through
// the artificial viscosity alpha c h, so a reduced E is not neutral here). The a = 0.5 column at dx = 2 mm:
// 15 particles high (at 4 mm it is a wedge of a few particles and runs out 8 % short of the band). About 15
// minutes on one core.
TEST(DryValidation, RunoutAndHeightFollowTheLaws) {
    struct Column {
        double a;
        std::string file;
        double dx;
    };
    for (const Column& c : std::vector<Column>{{0.5, "dry_a0.5.toml", 0.002},
                                               {4.0 / 3.0, "dry_loose.toml", 0.004},
                                               {3.0, "dry_a3.toml", 0.004}}) {
        const Deposit d = run_case("dry_val_a" + std::to_string(c.a), c.file, c.dx, "");
        const auto [lo, hi] = band(c.a);
        EXPECT_GE(d.runout, lo) << "a = " << c.a;
        EXPECT_LE(d.runout, hi) << "a = " << c.a;
        if (c.a < 1.15) {
            EXPECT_NEAR(d.height, c.a, c.dx / 0.06) << "H_inf = H0 (to one particle spacing) below a = 1.15";
        }
    }
}

TEST(DryValidation, CollapseDurationsOfThePaper) {
    const Deposit loose = run_case("dry_val_loose", "dry_loose.toml", 0.004, "");
    const Deposit dense = run_case("dry_val_dense", "dry_dense.toml", 0.004, "");
    EXPECT_NEAR(loose.duration, 0.48, 0.25 * 0.48);
    EXPECT_NEAR(dense.duration, 0.52, 0.25 * 0.52);
}

// The resolution study on the deposit's edge where it is 7.5 mm thick (1.5 particles of the coarse run, the
// thinnest layer both runs hold), at Table I's E. The runout on the contract's front (where the
// deposit is one particle thick) and the edge at 5 mm are printed, not asserted: the first is read on a layer
// whose thickness halves with dx, the second on the coarse run's single, ragged particle layer
// (docs/validation.md, "Resolution study": 23 % and 10 % at 150 MPa; 3.7 % at 7.5 mm). About 6 minutes on one
// core.
TEST(DryValidation, RunoutConvergesWithResolution) {
    const Deposit coarse = run_case("dry_val_dx5", "dry_loose.toml", 0.005, "--set sph.threads=1");
    const Deposit fine = run_case("dry_val_dx2.5", "dry_loose.toml", 0.0025, "--set sph.threads=1");
    EXPECT_LE(std::abs(fine.runout_7_5mm - coarse.runout_7_5mm) / fine.runout_7_5mm, 0.05)
        << "the edge where the deposit is 7.5 mm thick, dx 5 -> 2.5 mm";
    std::cout << "runout change dx 5 -> 2.5 mm: where 7.5 mm thick "
              << (fine.runout_7_5mm - coarse.runout_7_5mm) / fine.runout_7_5mm << ", 5 mm thick "
              << (fine.runout_5mm - coarse.runout_5mm) / fine.runout_5mm << ", contract front "
              << (fine.runout - coarse.runout) / fine.runout << "\n";
}
