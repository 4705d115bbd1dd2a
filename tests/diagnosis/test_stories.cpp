// The sources' diagnosis stories, reproduced blind.
//
// - VDT L7 (seed 000): Estep's ball-and-socket model misses the head's
//   z response; the viscoelastic slip joint fixes it. Here the reference is
//   the viscoelastic configuration's response from the INDEPENDENT truth
//   (tests/common/truth/vdt_truth: hand-derived planar equations by their
//   own RK4 at 10 us, not Simbody and not the effect catalog) with lab
//   noise (truth/measure.h: AR(1) 25-35 dB, a drawn CFC the diagnosis is
//   told, offset, drift, clock jitter), the model diagnosed is the
//   ball-and-socket one, and the diagnosis must name axial_compliance.
//   How the truth differs from what the effect builds: its solver and step,
//   its equations in the torso's frame, the pulse entering as acceleration
//   read from the CSV (bench/README.md, "VDT L7 truths").
// - BioSID sim 1 against the sim 2 reference (seed 003): the linear,
//   undamped model lacks dissipation and the stiffening at large angles.
//   With damping free (from 0) in the recalibration, the diagnosis must not
//   stop at "none": it must find that refitting (adding dissipation) helps,
//   and name bilinear_stiffness as the structural fix.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>

#include <unistd.h>

#include "diagnose/diagnose.h"
#include "diagnose/synthesize.h"
#include "io/csv.h"
#include "io/spec_io.h"
#include "truth/measure.h"
#include "truth/vdt_truth.h"

namespace fs = std::filesystem;

namespace neckval {
namespace {

const std::string kSrc = NECKVAL_SOURCE_DIR;

// The reference's columns as the diagnosis takes them.
std::vector<std::pair<std::string, std::vector<double>>> channelsOf(const CsvTable& ref) {
    std::vector<std::pair<std::string, std::vector<double>>> chans;
    for (const auto& col : ref.columns) chans.push_back({col.name, col.values});
    return chans;
}

// BioSID sim 1 diagnosed against the sim 2 stand-in (quick, no windows),
// only the effects given.
DiagnosisResult diagnoseSim1AgainstSim2(const CaseSpec& cs, const std::vector<std::string>& effects) {
    const CsvTable ref = readCsv(kSrc + "/cases/biosid-lateral-hnp/reference/sim2_standin.csv");
    DiagnoseOptions o;
    o.jobs = 2;
    o.windows = 0;
    o.quick = true;
    o.effects = effects;
    return diagnose(cs, "sim1", ref.time(), channelsOf(ref), "sim2 stand-in", o);
}

TEST(Stories, VdtL7BallAndSocketNeedsAxialCompliance) {
    CaseSpec cs = loadCase(kSrc + "/cases/vdt-10gz-l7");
    for (auto& c : cs.channels) c.compare = c.name == "head_accel_z";
    cs.diagnosis.structural_axial = "viscoelastic";
    cs.diagnosis.structural_free = {"NP.slip_k1", "NP.slip_c1"};
    const ModelSpec truthModel = cs.modelFor("viscoelastic");
    const truth::VdtPulse pulse = truth::loadVdtPulse(cs);
    const int every = static_cast<int>(std::lround(cs.sim.output_dt / 1e-5));
    const truth::VdtTrace clean = truth::solveVdt(truthModel, pulse, {"none", "none", "none", {}, ""}, 1e-5, cs.sim.t_end, every);
    std::mt19937_64 g(11);  // fixed: the same record every run
    const truth::NoiseModel noise = truth::drawNoise("lab", g);
    const truth::Reference ref = truth::measure(clean.t, {{"head_accel_z", clean.az}}, noise, g);
    cs.scoring.cfc = noise.cfc;  // the diagnosis is told the record's filter, as for measured data
    DiagnoseOptions o;
    o.jobs = 2;
    o.windows = 0;
    o.quick = true;
    o.effects = {"axial_compliance", "time_offset", "added_head_mass", "stiffness_decay"};
    const DiagnosisResult r = diagnose(cs, "ball_socket", ref.t, ref.channels, "independent truth, viscoelastic", o);
    std::printf("  L7: %s at %.3f (CFC %d)\n", r.verdict.c_str(), r.confidence, noise.cfc);
    EXPECT_EQ(r.verdict, "axial_compliance") << r.verdict_text;
    EXPECT_GT(r.score_after.at(0).second, r.score_before.at(0).second);
    // The step table (page, terminal, diagnosis.json "steps") accounts for
    // every simulation the diagnosis ran, and the fits are where they went.
    int sum = 0;
    long derivatives = 0;
    std::map<std::string, int> byStep;
    for (const auto& st : r.steps) sum += st.simulations, derivatives += st.integrator_evaluations, byStep[st.step] = st.simulations;
    EXPECT_EQ(sum, r.evaluations);
    EXPECT_EQ(derivatives, r.integrator_evaluations);
    EXPECT_GT(byStep["recalibration and mimicry screen"], 0);
    EXPECT_GT(byStep["single effects"], 0);
    EXPECT_GT(byStep["scores before and after"], 0);
}

// VDT B9 (seed 000): Miller's constant-parameter model cannot match B9;
// Deuel's c(t) (damping rising to 95 ms) and NPs1(t) (flexure stiffness
// decaying after 95 ms) do. Hidden here in synthetic data (the
// time_varying variant's response, 30 dB), diagnosed from the same Table 5.1
// parameters held constant (the model before Deuel's extension), with the
// effects aimed at the seed's two parameters (NPs1 = NP.k1, c = NP.slip_c1):
// the diagnosis must name the time-varying effects (one, or both as a
// pair), with the onset within 10 ms of 95 ms.
TEST(Stories, VdtB9NeedsTimeVaryingNeckParameters) {
    CaseSpec cs = loadCase(kSrc + "/cases/vdt-10gz-b9");
    // the head's z and x accelerations and its rotation: the seed reports all three for B9
    for (auto& c : cs.channels) c.compare = c.name == "head_accel_z" || c.name == "head_accel_x" || c.name == "head_rotation";
    cs.diagnosis.joints = {"NP"};
    cs.diagnosis.stiffness_params = {"NP.k1"};
    cs.diagnosis.damping_params = {"NP.slip_c1"};
    VariantSpec constant = cs.variant("time_varying");
    constant.name = "constant_5_1";
    for (auto& [name, p] : constant.set) p.of_time.reset();
    cs.variants.push_back(constant);
    const fs::path dir = fs::temp_directory_path() / ("neckval_story_b9_" + std::to_string(::getpid()));
    SynthesizeRequest rq{"none", {}, "time_varying", 13, 30, {}};
    synthesizeCase(cs, rq, dir.string());
    const CsvTable ref = readCsv((dir / "reference" / "synthetic.csv").string());
    fs::remove_all(dir);
    const auto chans = channelsOf(ref);
    DiagnoseOptions o;
    o.jobs = 2;
    o.windows = 0;
    o.quick = true;
    o.effects = {"damping_ramp", "stiffness_decay", "time_offset", "added_head_mass"};
    const DiagnosisResult r = diagnose(cs, "constant_5_1", ref.time(), chans, "synthetic time_varying", o);
    std::printf("  B9: %s (breakpoint %.1f ms)\n", r.verdict_text.c_str(), r.breakpoint_ms);
    for (const auto& c : r.candidates) {
        std::printf("    %-32s J %.3g dBIC %.1f:", c.id.c_str(), c.fit.best.objective, c.d_bic);
        for (size_t i = 0; i < c.fit.x.size(); ++i) std::printf(" %s=%.4g", c.fit.names[i].c_str(), c.fit.x[i]);
        std::printf("\n");
    }
    // one of the two, or both as a pair (the seed's finding)
    EXPECT_TRUE(r.verdict.find("damping_ramp") != std::string::npos || r.verdict.find("stiffness_decay") != std::string::npos)
        << r.verdict_text;
    EXPECT_NEAR(r.breakpoint_ms, 95.0, 10.0);
}

TEST(Stories, BiosidSim1AgainstSim2NeedsDissipationAndStiffening) {
    CaseSpec cs = loadCase(kSrc + "/cases/biosid-lateral-hnp");
    // stiffness as a factor, damping as a value from zero (sim 1 has none)
    FreeParamSpec k{"stiffness_scale", "scale", "1", "1", {"HN.kl1", "HN.kl2", "HN.ku1", "HN.ku2", "NP.kl1", "NP.kl2", "NP.ku1", "NP.ku2"}, 0.3, 2.0};
    FreeParamSpec c{"damping", "value", "N m s/rad", "N m s/rad", {"HN.c", "NP.c"}, 0.0, 0.2 * 180 / M_PI};
    cs.diagnosis.free = {k, c};
    const DiagnosisResult r =
        diagnoseSim1AgainstSim2(cs, {"bilinear_stiffness", "hysteresis", "time_offset", "added_head_mass"});
    double recDamping = 0;
    for (const auto& m : r.candidates)
        if (m.id == "recalibrate") recDamping = m.fit.x.at(1);
    EXPECT_GT(recDamping, 0.1) << "the recalibration adds dissipation [N m s/rad]";
    EXPECT_EQ(r.verdict, "bilinear_stiffness") << r.verdict_text;
    double before = 0, after = 0;
    for (size_t i = 0; i < r.score_before.size(); ++i) {
        before += r.score_before[i].second;
        after += r.score_after[i].second;
    }
    EXPECT_GT(after, before + 0.2);
}

TEST(Stories, OneFreeParameterIsCalibratedToo) {
    // By default sim1 frees one parameter (its stiffness scale; it has no
    // damping to scale): Simbody's CMA-ES needs two or more, so a single one
    // is scanned on a grid first (`neckval diagnose --variant sim1` once
    // stopped with a CMA-ES range error).
    const DiagnosisResult r = diagnoseSim1AgainstSim2(loadCase(kSrc + "/cases/biosid-lateral-hnp"), {"hysteresis"});
    const ModelCandidate *nominal = nullptr, *recal = nullptr;
    for (const auto& m : r.candidates) {
        if (m.id == "nominal") nominal = &m;
        if (m.id == "recalibrate") recal = &m;
    }
    ASSERT_TRUE(nominal && recal);
    ASSERT_EQ(recal->fit.x.size(), 1u);
    EXPECT_TRUE(recal->fit.best.ok);
    // The fit cannot be worse than where it started (the nominal value is inside the grid's reach).
    EXPECT_LE(recal->fit.best.objective, nominal->fit.best.objective * (1 + 1e-9));
}

}  // namespace
}  // namespace neckval
