// Parameter sets and `neckval calibrate` (diagnose/calibration.h,
// io/param_set.h).
//
// - Round trip: a set written, read back and applied to a variant gives
//   exactly the model parameters the fit's own path (applyFreeParams) gives.
// - Known answer on BioSID: a reference simulated with the stiffnesses
//   scaled by 1.25 and the damping by 0.8 (set parameter by parameter with
//   ModelSpec::setParam, not through the free-parameter or parameter-set
//   code) is calibrated from the seed values (1, 1). This is a SELF-CHECK:
//   the truth comes from the same simulator, so it shows the fit finds the
//   minimum and the set carries it, not that the model is right.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <unistd.h>

#include "diagnose/calibration.h"
#include "diagnose/effects.h"
#include "io/csv.h"
#include "io/param_set.h"
#include "io/spec_io.h"
#include "model/builder.h"
#include "sim/simulate.h"

namespace fs = std::filesystem;

namespace neckval {
namespace {

const std::string kSrc = NECKVAL_SOURCE_DIR;

fs::path scratch(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("neckval_calib_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

TEST(ParamSet, WriteReadApplyGivesTheFitsModelParameters) {
    const CaseSpec cs = loadCase(kSrc + "/cases/biosid-lateral-hnp");
    const ModelSpec nominal = cs.modelFor("sim2");
    const auto free = findFreeParams(cs, nominal);
    ASSERT_EQ(free.size(), 2u);  // stiffness_scale, damping_scale (BioSID declares none: the defaults)
    const std::vector<double> x = {1.2345678901234567, 0.7654321};
    ModelSpec expected = nominal;
    applyFreeParams(expected, nominal, free, x);

    ParamSet ps;
    ps.name = "round-trip";
    ps.model = nominal.id;
    ps.created = "2026-01-01T00:00:00Z";
    ps.code_version = "test";
    ps.cases.push_back({cs.id, cs.dir, "sim2", "test", {"reference"}, {}, 1.0, 0.5});
    for (size_t i = 0; i < free.size(); ++i) ps.free.push_back(makeParamSetFree(free[i], nominal, x[i], 0.01));
    const fs::path d = scratch("roundtrip");
    const std::string file = (d / "set.toml").string();
    writeParamSetAtomic(ps, file);
    const ParamSet back = readParamSet(file);
    EXPECT_EQ(back.model, nominal.id);
    EXPECT_EQ(back.fittedOn(), cs.id + " runs reference");
    ASSERT_EQ(back.free.size(), 2u);
    EXPECT_EQ(back.free[0].value, x[0]);  // %.17g: the double itself
    EXPECT_EQ(back.free[1].se, 0.01);

    CaseSpec applied = cs;
    applyParamSet(applied, "sim2", back);
    const ModelSpec got = applied.modelFor("sim2");
    int changed = 0;
    for (const auto& [name, p] : expected.params) {
        ASSERT_TRUE(got.params.count(name)) << name;
        EXPECT_EQ(got.params.at(name).value, p.value) << name;  // bit for bit: SI written, SI read
        changed += p.value != nominal.params.at(name).value;
    }
    EXPECT_EQ(changed, 12);  // 10 stiffnesses, 2 dampings
    ASSERT_TRUE(applied.variant("sim2").param_set.has_value());
    EXPECT_EQ(applied.variant("sim2").param_set->fitted_on, cs.id + " runs reference");
    EXPECT_EQ(got.params.at("HN.kl1").origin.kind, "calibrated");
    fs::remove_all(d);
}

TEST(Calibrate, RecoversAKnownStiffnessAndDampingScaleOnBiosid_SelfCheck) {
    const fs::path root = scratch("known");
    // case.toml names ../../models/: the same layout in the scratch tree
    const fs::path caseDir = root / "cases" / "biosid";
    fs::create_directories(root / "cases");
    fs::copy(kSrc + "/cases/biosid-lateral-hnp", caseDir, fs::copy_options::recursive);
    fs::copy(kSrc + "/models", root / "models", fs::copy_options::recursive);
    const CaseSpec cs = loadCase(caseDir.string());
    // The truth: every NP/HN law stiffness x 1.25, damping x 0.8, set one by one.
    ModelSpec truth = cs.modelFor("sim2");
    for (const std::string j : {"NP", "HN"}) {
        for (const std::string k : {"kl1", "kl2", "ku1", "ku2", "kh"})
            truth.setParam(j + "." + k, truth.params.at(j + "." + k).scalar() * 1.25, {"assumed", "test truth"});
        truth.setParam(j + ".c", truth.params.at(j + ".c").scalar() * 0.8, {"assumed", "test truth"});
    }
    SimbodyModel model(truth, loadDrive(cs));
    const Series s = simulate(model, cs.sim, cs.channels, nullptr);
    std::vector<CsvOutColumn> cols{{"time", "s", &s.t}};
    for (const auto& c : s.channels)
        if (c.name == "hp_rotation" || c.name == "hn_moment") cols.push_back({c.name, c.unit, &c.values});
    writeCsvAtomic((caseDir / cs.reference.file).string(), {"synthetic truth: stiffness x 1.25, damping x 0.8"}, cols);

    CalibrationOptions o;
    o.name = "known";
    o.code_version = "test";
    o.cma_iterations = 6;
    o.polish_evals = 60;
    const ParamSet ps = calibrateCases({{caseDir.string(), "sim2", {}}}, o);
    ASSERT_EQ(ps.free.size(), 2u);
    std::printf("recovered %s %.6f +/- %.2g (truth 1.25), %s %.6f +/- %.2g (truth 0.8); J %.3g -> %.3g, %d simulations\n",
                ps.free[0].name.c_str(), ps.free[0].value, ps.free[0].se, ps.free[1].name.c_str(), ps.free[1].value,
                ps.free[1].se, ps.objective_before, ps.objective_after, ps.simulations);
    // 0.1 %: noise-free truth, so what is left is the polish's stopping
    // tolerance (1e-4 of the [0.5, 2] range: 1.5e-4) and the fit's integrator
    // accuracy (1e-5 against the reference's 1e-4); measured 4e-6.
    EXPECT_NEAR(ps.free[0].value, 1.25, 0.001 * 1.25) << ps.free[0].name;
    EXPECT_NEAR(ps.free[1].value, 0.8, 0.001 * 0.8) << ps.free[1].name;
    EXPECT_GT(ps.free[0].se, 0);
    EXPECT_LT(ps.objective_after, 1e-3 * ps.objective_before);
    ASSERT_EQ(ps.scores.size(), 1u);  // no runs: the reference
    for (size_t c = 0; c < ps.scores[0].channels.size(); ++c) {
        EXPECT_LT(ps.scores[0].seed[c], 0.95) << ps.scores[0].channels[c];       // the seed misses the truth
        EXPECT_GT(ps.scores[0].calibrated[c], 0.99) << ps.scores[0].channels[c];  // the set finds it
    }
    fs::remove_all(root);
}

}  // namespace
}  // namespace neckval
