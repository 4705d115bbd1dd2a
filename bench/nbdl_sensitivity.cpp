// neckval_nbdl_sensitivity [CASE_DIR] [VARIANT...]: seed 002's sensitivity
// study (Table 5, lines 272-301) repeated on any variant of an NBDL frontal
// case (issue 14 part 6: on the new model), both sides of each variation.
//
// The seed ran it on Deng's frontal impact, whose pulse the project lacks;
// this runs it on the case's own pulse (a PROXY, as
// tests/cases/test_case_findings.cpp's NbdlSensitivity tests say). The
// seed's "influence" has no measure; ours is theirs: the largest change over
// 0-200 ms of the head rotation and of the head cg x and z displacements,
// each relative to the variant's own peak. The relative column compares it
// with the head mass's (the larger of its two sides): below 0.2 times it
// "negligible", 0.2-0.5 "smaller", 0.5-1 "smaller or similar", 1-2
// "similar" (the test file reads "similar" as 0.5-2, "smaller" as below 1). Variations scale the variant's own
// values (its parameter set applied), at every intervertebral joint where
// the row is a joint parameter. Prints a markdown table; asserts nothing.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "io/spec_io.h"
#include "pipeline/run_case.h"

using namespace neckval;

namespace {

const char* kJoints[] = {"C7T1", "C6C7", "C5C6", "C4C5", "C3C4", "C2C3", "C1C2", "C0C1"};

struct Row {
    std::string parameter, variation, seed_influence, seed_relative;
    std::vector<std::vector<std::string>> sides;  // one set list per side
};

double calcInfluence(const Series& base, const Series& s) {
    double worst = 0;
    for (const char* ch : {"head_rot_y", "head_disp_x", "head_disp_z"}) {
        const auto &b = base.get(ch).values, &v = s.get(ch).values;
        double peak = 0, diff = 0;
        for (size_t k = 0; k < b.size() && base.t[k] <= 0.2 + 1e-12; ++k)
            peak = std::max(peak, std::abs(b[k])), diff = std::max(diff, std::abs(v[k] - b[k]));
        worst = std::max(worst, diff / peak);
    }
    return worst;
}

std::string set(const std::string& key, double v) {
    char b[64];
    std::snprintf(b, sizeof b, "=%.9g", v);
    return key + b;
}

}  // namespace

int main(int argc, char** argv) {
    const std::string dir = argc > 1 ? argv[1] : std::string(NECKVAL_SOURCE_DIR) + "/cases/nbdl-frontal-15g";
    const CaseSpec cs = loadCase(dir);
    std::vector<std::string> variants;
    for (int i = 2; i < argc; ++i) variants.push_back(argv[i]);
    if (variants.empty()) variants.push_back(cs.default_variant);
    const BaseDrive drive = loadDrive(cs);
    for (const auto& variant : variants) {
        const ModelSpec m = cs.modelFor(variant);
        const auto value = [&](const std::string& key) { return m.params.at(key).scalar(); };
        const auto has = [&](const std::string& key) { return m.params.count(key) > 0; };
        const auto atJoints = [&](const std::vector<std::string>& names, double f) {
            std::vector<std::string> sets;
            for (const char* j : kJoints)
                for (const auto& n : names)
                    if (has(std::string(j) + "." + n)) sets.push_back(set(std::string(j) + "." + n, f * value(std::string(j) + "." + n)));
            return sets;
        };
        const auto masses = [&](double f) {
            std::vector<std::string> sets;
            for (const char* b : {"C1", "C2", "C3", "C4", "C5", "C6", "C7"}) sets.push_back(set(std::string(b) + ".mass", f * value(std::string(b) + ".mass")));
            return sets;
        };
        const std::vector<Row> rows = {
            {"head mass", "-0.5, +0.5 kg", "large", "-", {{set("head.mass", value("head.mass") - 0.5)}, {set("head.mass", value("head.mass") + 0.5)}}},
            {"one vertebra's mass (C4)", "50, 200 %", "small", "negligible", {{set("C4.mass", 0.5 * value("C4.mass"))}, {set("C4.mass", 2 * value("C4.mass"))}}},
            {"all vertebral masses", "50, 200 %", "large", "-", {masses(0.5), masses(2)}},
            {"k11", "80, 125 %", "moderate", "smaller", {atJoints({"k11_pos", "k11_neg"}, 0.8), atJoints({"k11_pos", "k11_neg"}, 1.25)}},
            {"k33", "80, 125 %", "-", "negligible", {atJoints({"k33_pos", "k33_neg"}, 0.8), atJoints({"k33_pos", "k33_neg"}, 1.25)}},
            {"k55", "80, 125 %", "large", "-", {atJoints({"k55_pos", "k55_neg"}, 0.8), atJoints({"k55_pos", "k55_neg"}, 1.25)}},
            {"coupling coefficients", "omitted", "moderate", "smaller", {atJoints({"k13", "k15", "k24", "k26", "k35", "k46"}, 0)}},
            {"d11", "50, 200 %", "large", "smaller", {atJoints({"d11"}, 0.5), atJoints({"d11"}, 2)}},
            {"d33", "50, 200 %", "moderate", "negligible", {atJoints({"d33"}, 0.5), atJoints({"d33"}, 2)}},
            {"d55", "50, 200 %", "large", "similar", {atJoints({"d55"}, 0.5), atJoints({"d55"}, 2)}},
            {"joint factor, all joints", "90, 110 %", "large", "smaller", {atJoints({"A"}, 0.9), atJoints({"A"}, 1.1)}},
            {"muscle stiffness", "50, 200 %", "moderate", "smaller", {{set("muscle.k", 0.5 * value("muscle.k"))}, {set("muscle.k", 2 * value("muscle.k"))}}},
        };
        const VariantResult base = runVariant(cs, drive, nullptr, variant);
        if (!base.ok) {
            std::fprintf(stderr, "%s [%s]: %s\n", cs.id.c_str(), variant.c_str(), base.failure.c_str());
            return 1;
        }
        std::vector<std::vector<double>> infl(rows.size());
        for (size_t r = 0; r < rows.size(); ++r)
            for (const auto& sets : rows[r].sides) {
                const VariantResult v = runVariant(cs, drive, nullptr, variant, sets);
                infl[r].push_back(v.ok ? calcInfluence(base.series, v.series) : NAN);
                std::fprintf(stderr, "  %s [%s] %s: %s\n", cs.id.c_str(), variant.c_str(), rows[r].parameter.c_str(),
                             v.ok ? "ok" : v.failure.c_str());
            }
        const double head = std::max(infl[0][0], infl[0][1]);
        std::printf("\n%s [%s]: influence = largest change of head_rot_y, head_disp_x, head_disp_z over 0-200 ms / its peak\n\n",
                    cs.id.c_str(), variant.c_str());
        std::printf("| parameter | variation | seed: influence | seed: relative | ours: low side | ours: high side | ours / head mass | ours: relative |\n|---|---|---|---|---|---|---|---|\n");
        for (size_t r = 0; r < rows.size(); ++r) {
            const double lo = infl[r][0], hi = infl[r].size() > 1 ? infl[r][1] : NAN;
            const double worst = std::isnan(hi) ? lo : std::max(lo, hi);
            const double rel = worst / head;
            const char* word = r == 0      ? "-"
                               : rel < 0.2 ? "negligible"
                               : rel < 0.5 ? "smaller"
                               : rel < 1   ? "smaller or similar"
                               : rel <= 2  ? "similar"
                                           : "larger";
            char hiText[32] = "-";
            if (!std::isnan(hi)) std::snprintf(hiText, sizeof hiText, "%.1f %%", 100 * hi);
            std::printf("| %s | %s | %s | %s | %.1f %% | %s | %.2f | %s |\n", rows[r].parameter.c_str(), rows[r].variation.c_str(),
                        rows[r].seed_influence.c_str(), rows[r].seed_relative.c_str(), 100 * lo, hiText, rel, word);
        }
    }
    return 0;
}
