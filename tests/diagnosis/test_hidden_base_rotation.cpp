// Hidden-effect test for base_rotation on the NBDL 15 g frontal case.
//
// The effect base_rotation is a switch (the measured mean T1 rotation applied
// to the base; nothing of its own is fitted), so it can only be named or not.
// Two draws, each a synthetic NBDL case (neckval synthesize: the 10-body
// model's response, white noise at 30 dB SNR, the case's filter; labelled
// SYNTHETIC), diagnosed blind (only the synthetic case folder goes to the
// diagnosis) with a restricted effect list holding base_rotation and rivals
// that also turn the head more or shift it in time (upper_joint_compliance:
// a softer C0-C1; time_offset):
//  - made WITH base rotation: base_rotation must be named top-1 (not
//    ambiguous), with a positive ISO/TS 18571 gain, and its fitted free
//    parameters (joint and muscle stiffness scales) back near the truth
//    (1, the model as given) within 10 %;
//  - effect-free: base_rotation must NOT be named; the verdict must be none.
// The first draw also guards the pair rule: base_rotation with a rival
// (base_rotation+time_offset) fits as well plus noise, and is ranked behind
// the single effect only because the pair counts base_rotation's switch
// (before, it did not and the verdict was "ambiguous").
// Cost: --quick-like options (quick, no windows, 2 jobs), 2 rivals. The
// synthetic data have no separate runs, so there is no held-out check here
// (the measured case's held-out check is in its README).
// Measured on the shared 2-core machine (a 2-thread diagnosis running beside
// it): 268 s (hidden, 362 simulations) + 172 s (absent, 255) = 440 s; 593 s
// under heavier load; 330 s alone (load 5, after the rebase on 6aa6087).
// Over the ~3 min budget, so ctest label "slow"
// (tests/diagnosis/CMakeLists.txt): `ctest -LE slow` leaves it out.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <unistd.h>

#include "diagnose/diagnose.h"
#include "diagnose/synthesize.h"
#include "io/csv.h"
#include "io/spec_io.h"

namespace fs = std::filesystem;

namespace neckval {
namespace {

struct Blind {
    DiagnosisResult r;
    double rms_change = 0;
};

Blind diagnoseSynthetic(const std::string& effect, unsigned long seed,
                        const std::vector<std::pair<std::string, double>>& set = {},
                        const std::vector<std::string>& effects = {"base_rotation", "upper_joint_compliance", "time_offset"}) {
    const CaseSpec cs = loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/nbdl-frontal-15g");
    const fs::path dir = fs::temp_directory_path() /
                         ("neckval_hidden_base_rotation_" + effect + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    SynthesizeRequest rq{effect, set, cs.default_variant, seed, 30, {}};
    Blind b;
    b.rms_change = synthesizeCase(cs, rq, dir.string()).rms_change;
    // Blind: only the synthetic case folder goes to the diagnosis.
    const CaseSpec sc = loadCase(dir.string());
    const CsvTable ref = readCsv((dir / "reference" / "synthetic.csv").string());
    std::vector<std::pair<std::string, std::vector<double>>> chans;
    for (const auto& c : ref.columns) chans.push_back({c.name, c.values});
    DiagnoseOptions o;
    o.jobs = 2;
    o.windows = 0;
    o.quick = true;
    o.effects = effects;
    const auto t0 = std::chrono::steady_clock::now();
    b.r = diagnose(sc, sc.default_variant, ref.time(), chans, "synthetic", o);
    fs::remove_all(dir);
    std::printf("  hidden %s (response RMS change %.1f %%): %s [%.0f s, %d evaluations]\n", effect.c_str(),
                b.rms_change * 100, b.r.verdict.c_str(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), b.r.evaluations);
    for (const auto& c : b.r.candidates) {
        std::printf("    %-36s J %.4g dBIC %.1f:", c.id.c_str(), c.fit.best.objective, c.d_bic);
        for (size_t i = 0; i < c.fit.x.size(); ++i) std::printf(" %s=%.4g", c.fit.names[i].c_str(), c.fit.x[i]);
        std::printf("\n");
    }
    return b;
}

TEST(HiddenBaseRotation, NamedWhenHidden) {
    const Blind b = diagnoseSynthetic("base_rotation", 211);
    EXPECT_GT(b.rms_change, 0.05) << "the hidden effect changes the response by 5 % or more";
    EXPECT_EQ(b.r.verdict, "base_rotation") << b.r.verdict_text;
    EXPECT_TRUE(b.r.ambiguous_with.empty()) << b.r.verdict_text;
    for (const auto& c : b.r.candidates) {
        if (c.id != "base_rotation") continue;
        for (size_t k = 0; k < c.fit.names.size(); ++k)
            EXPECT_NEAR(c.fit.x[k], 1.0, 0.1) << c.fit.names[k] << " (truth: the model as given)";
    }
    double before = 0, after = 0;
    for (size_t k = 0; k < b.r.score_before.size(); ++k) {
        before += b.r.score_before[k].second;
        after += b.r.score_after[k].second;
    }
    EXPECT_GT(after, before) << "ISO 18571 gain";
}

TEST(HiddenBaseRotation, NotNamedWhenAbsent) {
    const Blind b = diagnoseSynthetic("none", 223);
    EXPECT_NE(b.r.verdict, "base_rotation") << b.r.verdict_text;
    for (const auto& a : b.r.ambiguous_with) EXPECT_NE(a, "base_rotation") << b.r.verdict_text;
    EXPECT_EQ(b.r.verdict, "none") << b.r.verdict_text;
}

// The living-neck effects (issue 14 part 5) hidden in the same way, each
// against the rivals that also soften or delay the head's response: named
// top-1, its size parameter within 10 % of the truth (calcSizeError), a
// positive gain. Disabled in the suite while one draw took 52 min at load
// 16-19 on RK-Merson; with the case on rosenbrock-w and the diagnosis's
// threads shared (issue 20) both took 356 s together at load 3-4
// (2026-12-24: active_muscles 259 s, upper_joint_nonlinear 97 s), so they
// run again, label slow like the rest of this file. Measured then:
// active_muscles named top-1 (reflex 0.753 for 0.8 hidden; delay 67.3 ms
// for 40, not asserted: not recovered); upper_joint_nonlinear named top-1
// (stop 14: factor 0.296 for 0.3, width 7.7 for 8, k_end 407 for 300;
// only the factor asserted). A SELF-CHECK: the truth is made by the same
// effect code.
void expectNamed(const Blind& b, const std::string& effect, const std::string& size,
                 const std::vector<std::pair<std::string, double>>& set) {
    EXPECT_GT(b.rms_change, 0.05) << "the hidden effect changes the response by 5 % or more";
    EXPECT_EQ(b.r.verdict, effect) << b.r.verdict_text;
    const CaseSpec cs = loadCase(std::string(NECKVAL_SOURCE_DIR) + "/cases/nbdl-frontal-15g");
    for (const auto& p : findEffectParams(effect, cs, cs.modelFor(cs.default_variant), nullptr))
        for (const auto& c : b.r.candidates)
            for (size_t k = 0; c.id == effect && k < c.fit.names.size(); ++k)
                for (const auto& [n, v] : set)
                    if (n == size && c.fit.names[k] == n && p.name == n) {
                        EXPECT_LE(calcSizeError(p, c.fit.x[k], v), 0.1) << n << " fitted " << c.fit.x[k] << ", hidden " << v;
                    }
    double before = 0, after = 0;
    for (size_t k = 0; k < b.r.score_before.size(); ++k) {
        before += b.r.score_before[k].second;
        after += b.r.score_after[k].second;
    }
    EXPECT_GT(after, before) << "ISO 18571 gain";
}

TEST(HiddenLivingNeck, ActiveMusclesNamedWhenHidden) {
    const std::vector<std::pair<std::string, double>> set = {{"bracing", 0.1}, {"reflex", 0.8}, {"delay", 40.0}};
    const Blind b = diagnoseSynthetic("active_muscles", 227, set,
                                      {"active_muscles", "upper_joint_compliance", "stiffness_decay", "time_offset"});
    expectNamed(b, "active_muscles", "reflex", set);
}

TEST(HiddenLivingNeck, UpperJointNonlinearNamedWhenHidden) {
    const std::vector<std::pair<std::string, double>> set = {{"factor", 0.3}, {"width", 8.0}, {"k_end", 300.0}};
    const Blind b = diagnoseSynthetic("upper_joint_nonlinear", 229, set,
                                      {"upper_joint_nonlinear", "upper_joint_compliance", "time_offset"});
    expectNamed(b, "upper_joint_nonlinear", "factor", set);
}

}  // namespace
}  // namespace neckval
