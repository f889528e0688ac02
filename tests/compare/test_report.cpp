#include "granval/compare/pipeline.hpp"
#include "granval/compare/report.hpp"
#include "granval/compare/report_index.hpp"
#include "granval/compare/scores.hpp"
#include "granval/compare/snapshots.hpp"
#include "granval/compare/svg.hpp"
#include "granval/compare/tolerances.hpp"
#include "granval/core/error.hpp"
#include "granval/core/h5.hpp"
#include "granval/core/hash.hpp"
#include "synthetic.hpp"
#include "test_util.hpp"

#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace granval::compare;
namespace fs = std::filesystem;
using granval::compare::testing::error_of;
using granval::compare::testing::fresh_dir;
using granval::compare::testing::slurp;
using granval::compare::testing::SyntheticCollapse;

namespace {

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1))
        ++n;
    return n;
}

const char* kTolerances = R"([case]
name = "ignored by compare"
[validation]
nrmse_h_max = 0.5
area_error_max = 0.5
one_minus_iou_max = 0.5
hausdorff_max = 0.5
runout_error_max = 0.01
final_height_error_max = 0.5
collapse_duration_error_max = 0.5
profile_times = [0.0, 0.1, 0.5]
note = "These tolerances judge a <test> fixture."
)";

// Writes an experiment and a simulation whose runout is 10 % long: the runout score fails, the rest pass.
struct Fixture {
    fs::path dir, exp, sim, tol;
    explicit Fixture(const std::string& name) : dir(fresh_dir(name)) {
        SyntheticCollapse e;
        SyntheticCollapse s = e;
        s.source = "simulation";
        s.final_runout = e.final_runout * 1.1;
        s.frame_interval = 0.01;
        exp = dir / "exp.h5";
        sim = dir / "sim.h5";
        tol = dir / "case.toml";
        granval::write_profile_series(exp, e.series());
        granval::write_profile_series(sim, s.series());
        std::ofstream(tol) << kTolerances;
    }
};

} // namespace

TEST(Svg, NiceTicksAndEscaping) {
    const auto t = svg::nice_ticks(0.0, 1.0, 5);
    ASSERT_EQ(t.size(), 6u);
    EXPECT_DOUBLE_EQ(t[1], 0.2);
    EXPECT_EQ(svg::nice_ticks(0.013, 0.087, 4).front(), 0.02);
    EXPECT_EQ(svg::escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    svg::Plot p{.title = "T", .x_label = "x", .y_label = "y"};
    p.id = "demo";
    p.lines.push_back({"one", {0.0, 1.0, 2.0}, {0.0, std::nan(""), 1.0}});
    const std::string s = p.render();
    EXPECT_EQ(count(s, "<polyline"), 2u); // broken at the NaN
    EXPECT_NE(s.find("data-figure=\"demo\""), std::string::npos);
    EXPECT_NE(s.find("class=\"legend\""), std::string::npos);
}

TEST(Tolerances, ReadFromTheValidationSectionOfACaseFile) {
    const Tolerances t = parse_tolerances(kTolerances, "case.toml");
    EXPECT_EQ(t.max.size(), judged_metrics().size());
    EXPECT_DOUBLE_EQ(*t.tolerance("runout_error"), 0.01);
    EXPECT_DOUBLE_EQ(t.lag_range, 0.1);
    EXPECT_EQ(t.profile_times.size(), 3u);
}

TEST(Tolerances, MissingKeysAreNamed) {
    const std::string msg =
        error_of([] { parse_tolerances("[validation]\nnrmse_h_max = 0.1\n", "case.toml"); });
    EXPECT_NE(msg.find("case.toml"), std::string::npos) << msg;
    EXPECT_NE(msg.find("runout_error_max"), std::string::npos) << msg;
    EXPECT_NE(msg.find("collapse_duration_error_max"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("nrmse_h_max,"), std::string::npos) << msg; // given, so not listed
    const std::string none = error_of([] { parse_tolerances("[case]\nname = \"x\"\n", "c.toml"); });
    EXPECT_NE(none.find("[validation] section is missing"), std::string::npos) << none;
    const std::string typo =
        error_of([] { parse_tolerances(std::string(kTolerances) + "nrmse_max = 1.0\n", "c.toml"); });
    EXPECT_NE(typo.find("unknown key 'validation.nrmse_max'"), std::string::npos) << typo;
}

TEST(Tolerances, DurationThresholdIsReadAndBoundedByTheSchema) {
    EXPECT_DOUBLE_EQ(parse_tolerances(kTolerances, "case.toml").duration_threshold,
                     granval::CollapseDurationOptions{}.threshold);
    const Tolerances t =
        parse_tolerances(std::string(kTolerances) + "duration_threshold = 0.005\n", "c.toml");
    EXPECT_DOUBLE_EQ(t.duration_threshold, 0.005);
    for (const char* bad : {"0.0", "-0.01", "1.5"}) {
        const std::string msg = error_of([&] {
            parse_tolerances(std::string(kTolerances) + "duration_threshold = " + bad + "\n", "c.toml");
        });
        EXPECT_NE(msg.find("validation.duration_threshold"), std::string::npos) << msg;
        EXPECT_NE(msg.find("c.toml"), std::string::npos) << msg;
    }
}

TEST(Tolerances, SchemaFragmentMergesIntoACaseSchema) {
    granval::config::Schema schema;
    schema.add({.key = "case.name",
                .kind = granval::config::Kind::String,
                .doc = "name",
                .default_value = std::string("x")});
    add_validation_keys(schema);
    EXPECT_NE(schema.find("validation.nrmse_h_max"), nullptr);
    EXPECT_NE(schema.markdown().find("## [validation]"), std::string::npos);
}

TEST(Report, CompareWritesAJudgedReportThatParsesBack) {
    Fixture f("report");
    ComparisonRequest rq;
    rq.experiment = f.exp;
    rq.simulation = f.sim;
    rq.out = f.dir / "reports" / "dry_loose";
    rq.tolerances = f.tol;
    rq.index_root = f.dir / "reports";
    const Scores s = run_comparison(rq);
    EXPECT_EQ(s.case_name, "dry_loose");
    EXPECT_EQ(s.verdict(), "fail");
    ASSERT_NE(s.find("runout_error"), nullptr);
    EXPECT_NEAR(s.find("runout_error")->value, 0.1, 1e-3);
    EXPECT_FALSE(*s.find("runout_error")->pass());
    EXPECT_TRUE(*s.find("nrmse_h")->pass());

    // scores.json parses back to the same scores.
    const Scores r = read_scores(rq.out / "scores.json");
    ASSERT_EQ(r.scores.size(), s.scores.size());
    for (std::size_t i = 0; i < s.scores.size(); ++i) {
        EXPECT_EQ(r.scores[i].key, s.scores[i].key);
        if (std::isfinite(s.scores[i].value)) {
            EXPECT_DOUBLE_EQ(r.scores[i].value, s.scores[i].value);
        }
        EXPECT_EQ(r.scores[i].tolerance, s.scores[i].tolerance);
    }
    EXPECT_EQ(r.verdict(), "fail");
    EXPECT_EQ(s.tolerance_note, "These tolerances judge a <test> fixture.");
    EXPECT_EQ(r.tolerance_note, s.tolerance_note);
    EXPECT_EQ(r.inputs.size(), 3u);
    EXPECT_EQ(r.inputs[0].sha256, granval::sha256_file(f.exp));
    EXPECT_FALSE(r.alignment.at("lag_fit").at("applied").boolean());

    // The page: self-contained, every figure, the scores table with pass and fail.
    const std::string html = slurp(rq.out / "index.html");
    EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
    EXPECT_EQ(count(html, "data-figure=\"profile-"), 3u); // the three profile_times of the case
    for (const char* fig :
         {"data-figure=\"runout\"", "data-figure=\"gate-height\"", "data-figure=\"errors\""})
        EXPECT_NE(html.find(fig), std::string::npos) << fig;
    EXPECT_NE(html.find("<table class=\"scores\">"), std::string::npos);
    EXPECT_NE(html.find("data-key=\"runout_error\""), std::string::npos);
    EXPECT_NE(html.find("badge pass"), std::string::npos);
    EXPECT_NE(html.find("badge fail"), std::string::npos);
    EXPECT_NE(html.find("id=\"reproducibility\""), std::string::npos);
    EXPECT_NE(html.find("What the verdict measures:</strong> These tolerances judge a &lt;test&gt; fixture."),
              std::string::npos);
    EXPECT_NE(html.find(granval::sha256_file(f.exp)), std::string::npos);
    EXPECT_EQ(html.find("<script"), std::string::npos);
    EXPECT_EQ(html.find("src="), std::string::npos);
    EXPECT_EQ(html.find("href=\"http"), std::string::npos);
    EXPECT_EQ(html.find("<link"), std::string::npos);
    EXPECT_TRUE(fs::exists(rq.out / "timeseries.csv"));
    EXPECT_TRUE(fs::exists(rq.out / "aligned.h5"));

    // The index lists the case with its verdict.
    const std::string index = slurp(f.dir / "reports" / "index.html");
    EXPECT_NE(index.find("href=\"dry_loose/index.html\""), std::string::npos);
    EXPECT_NE(index.find("badge fail"), std::string::npos);

    // Rebuilding from the files gives the same page apart from nothing: same data, same figures.
    fs::remove(rq.out / "index.html");
    rebuild_report(rq.out);
    EXPECT_EQ(slurp(rq.out / "index.html"), html);
}

TEST(Report, IndexListsAnUnreadableScoresFileInsteadOfStopping) {
    const fs::path root = fresh_dir("index");
    fs::create_directories(root / "broken");
    std::ofstream(root / "broken" / "scores.json") << "{ not json";
    const std::string index = render_report_index(root);
    EXPECT_NE(index.find("broken/index.html"), std::string::npos);
    EXPECT_NE(index.find("unreadable"), std::string::npos);
}

TEST(Report, RepresentativeTimes) {
    const std::vector<double> t{0.0, 0.1, 0.2, 0.3, 0.4, 0.5};
    EXPECT_EQ(representative_times(t, {}, 3), (std::vector<double>{0.0, 0.3, 0.5}));
    EXPECT_EQ(representative_times(t, {0.12, 9.0}), (std::vector<double>{0.1}));
}

TEST(BadInput, OtherSchemaVersionUnitsAndMissingAttributesAreNamed) {
    Fixture f("badinput");
    ComparisonRequest rq;
    rq.experiment = f.exp;
    rq.simulation = f.sim;
    rq.out = f.dir / "out";
    {
        granval::h5::Handle file = granval::h5::open_file(f.sim, true);
        granval::h5::Handle g = granval::h5::open_group(file, "profiles");
        H5Adelete(g, "schema_version");
        granval::h5::write_attribute(g, "schema_version", std::int64_t{2});
    }
    std::string msg = error_of([&] { run_comparison(rq); });
    EXPECT_NE(msg.find("schema_version is 2"), std::string::npos) << msg;
    EXPECT_NE(msg.find(f.sim.string()), std::string::npos) << msg;
    {
        granval::h5::Handle file = granval::h5::open_file(f.exp, true);
        granval::h5::Handle g = granval::h5::open_group(file, "profiles");
        H5Adelete(g, "units");
        granval::h5::write_attribute(g, "units", std::string("mm"));
    }
    msg = error_of([&] { run_comparison(rq); });
    EXPECT_NE(msg.find("'units' is 'mm'"), std::string::npos) << msg;
    rq.require_tolerances = true;
    rq.experiment = f.dir / "missing.h5";
    msg = error_of([&] { run_comparison(rq); });
    EXPECT_NE(msg.find("no tolerances"), std::string::npos) << msg;
    EXPECT_FALSE(fs::exists(rq.out / "index.html"));
}

TEST(Tolerances, AResolvedCaseThatSetNoneIsComparedUnjudged) {
    // A resolved case writes every tolerance, nan where the case gave none ("not judged"): compare takes the
    // folder as one without tolerances instead of refusing nan as out of range, and still judges by a case
    // that gives them.
    Fixture f("resolved_nan");
    std::ofstream(f.dir / "case.resolved.toml") << "[case]\nname = \"dambreak\"\n[validation]\n"
                                                << "nrmse_h_max = nan\narea_error_max = nan\niou_max = nan\n";
    ComparisonRequest rq;
    rq.experiment = f.exp;
    rq.simulation = f.sim;
    rq.out = f.dir / "out";
    const Scores s = run_comparison(rq);
    ASSERT_NE(s.find("runout_error"), nullptr);
    EXPECT_FALSE(s.find("runout_error")->pass().has_value()) << "no tolerance: not judged";
    rq.require_tolerances = true;
    EXPECT_NE(error_of([&] { run_comparison(rq); }).find("no tolerances"), std::string::npos);
    std::ofstream(f.dir / "case.resolved.toml") << kTolerances;
    rq.out = f.dir / "out2";
    EXPECT_TRUE(run_comparison(rq).find("runout_error")->pass().has_value());
}

TEST(Docs, CompareMdHoldsTheValidationKeysAsTheSchemaDescribesThem) {
    granval::config::Schema schema;
    add_validation_keys(schema);
    const std::string doc = slurp(fs::path(GRANVAL_SOURCE_DIR) / "docs" / "compare.md");
    EXPECT_NE(doc.find(schema.markdown()), std::string::npos)
        << "docs/compare.md is out of date: paste the [validation] table printed by Schema::markdown()";
}

namespace {
// A particles.h5 in the solver's layout: two outputs, a soil set carrying both report fields, a water set
// carrying only the pressure.
void write_particles(const fs::path& path) {
    namespace h5 = granval::h5;
    h5::Handle file = h5::create_file(path);
    h5::Handle snaps = h5::create_group(file, "snapshots");
    for (int k = 0; k < 2; ++k) {
        h5::Handle g = h5::create_group(snaps, "00000" + std::to_string(k));
        h5::write_attribute(g, "time", 0.5 * k);
        for (const char* set : {"soil", "water"}) {
            h5::Handle sg = h5::create_group(g, set);
            std::vector<double> pos, p, phi;
            for (int i = 0; i < 40; ++i)
                for (int j = 0; j < 10; ++j) {
                    pos.insert(pos.end(), {0.0025 * i + (set[0] == 'w' ? 0.1 : 0.0), 0.0025 * j, 0.0});
                    p.push_back(k == 0 ? 0.0 : 100.0 * (j - 5));
                    phi.push_back(0.4);
                }
            h5::write_dataset(sg, "position", pos.data(), {400, 3});
            h5::write_dataset(sg, "excess_pore_pressure", p.data(), {400});
            if (set[0] == 's') h5::write_dataset(sg, "water_fraction", phi.data(), {400});
        }
    }
}
} // namespace

TEST(Snapshots, FieldsAreAveragedOntoCellsAtTheNearestOutputs) {
    const fs::path d = fresh_dir("snapshots");
    write_particles(d / "particles.h5");
    const auto snaps =
        read_field_snapshots(d / "particles.h5", {0.1, 0.45, 0.6}, report_snapshot_fields(), 20);
    ASSERT_EQ(snaps.size(), 4u); // two fields at the outputs t = 0 and t = 0.5 (0.45 and 0.6 both pick 0.5)
    EXPECT_EQ(snaps[0].field, "excess_pore_pressure");
    EXPECT_DOUBLE_EQ(snaps[1].time, 0.5);
    EXPECT_EQ(snaps[2].field, "water_fraction");
    for (double v : snaps[2].value)
        if (std::isfinite(v)) {
            EXPECT_DOUBLE_EQ(v, 0.4);
        }
    EXPECT_NEAR(snaps[0].cell, (0.1 + 0.0975) / 20.0, 1e-12); // coarser than 1.5 spacings here
    EXPECT_TRUE(read_field_snapshots(d / "particles.h5", {0.0}, {{"no_such_field", "-"}}).empty());
}

TEST(Snapshots, TheReportDrawsThemAndKeepsThemForARebuild) {
    Fixture f("report_snapshots");
    write_particles(f.dir / "particles.h5");
    ComparisonRequest rq;
    rq.experiment = f.exp;
    rq.simulation = f.sim;
    rq.out = f.dir / "out";
    run_comparison(rq);
    const std::string html = slurp(rq.out / "index.html");
    EXPECT_NE(html.find("id=\"snapshots\""), std::string::npos);
    EXPECT_EQ(count(html, "data-figure=\"snapshot-"), 4u);
    EXPECT_NE(html.find("class=\"colourbar\""), std::string::npos);
    fs::remove(rq.out / "index.html");
    rebuild_report(rq.out);
    EXPECT_EQ(slurp(rq.out / "index.html"), html);
}
