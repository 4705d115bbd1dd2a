// --params FILE and a variant's params key through the real CLI: a
// parameter set (BioSID HN stiffnesses x 1.2, written with the library's
// writer) changes a run's scores, result.json names the set and what it was
// fitted on, the page says so, and the variant route gives the very same
// result as --params.
#include "cli_harness.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/param_set.h"
#include "io/spec_io.h"

using namespace neckval_test;

namespace {

nlohmann::json variantOf(const fs::path& report, const std::string& name) {
    const auto j = nlohmann::json::parse(readText(report / "biosid-lateral-hnp" / "result.json"));
    for (const auto& v : j.at("variants"))
        if (v.at("name") == name) return v;
    ADD_FAILURE() << "no variant " << name << " in " << report;
    return {};
}

TEST(ParamSetCli, ParamsChangesTheResultAndTheReportSaysWhichSet) {
    ScratchTree tree("param_set_cli");
    const fs::path c = tree.addCase("biosid-lateral-hnp");
    const neckval::ModelSpec m = neckval::loadModel((tree.root() / "models/biosid-hnp.toml").string());
    neckval::ParamSet ps;
    ps.name = "test";
    ps.model = m.id;
    ps.created = "2026-01-01T00:00:00Z";
    ps.code_version = "test";
    ps.cases.push_back({"biosid-lateral-hnp", "cases/biosid-lateral-hnp", "sim2", "test", {"reference"}, {}, 1, 0.5, {}});
    const neckval::FreeParamSpec f{"hn_stiffness_scale", "scale", "1", "1", {"HN.kl1", "HN.kl2"}, 0.5, 2.0};
    ps.free.push_back(neckval::makeParamSetFree(f, m, 1.2, 0.01));
    neckval::writeParamSetAtomic(ps, (tree.root() / "models/p.toml").string());

    const std::vector<std::string> base = {"run", "cases/biosid-lateral-hnp", "--jobs", "1", "--variant"};
    auto args = [&](std::vector<std::string> extra) {
        std::vector<std::string> a = base;
        a.insert(a.end(), extra.begin(), extra.end());
        return a;
    };
    const CliResult a = runNeckval(args({"sim2", "--out", "a"}), tree.root());
    ASSERT_EQ(a.code, 0) << a.err;
    const CliResult b = runNeckval(args({"sim2", "--params", "models/p.toml", "--out", "b"}), tree.root());
    ASSERT_EQ(b.code, 0) << b.err;
    ASSERT_TRUE(replaceOnce(c / "case.toml", "[variant.sim2]\n",
                            "[variant.calibrated]\ndescription = \"test set\"\nparams = \"../../models/p.toml\"\n\n[variant.sim2]\n"));
    const CliResult v = runNeckval(args({"calibrated", "--out", "v"}), tree.root());
    ASSERT_EQ(v.code, 0) << v.err;

    const auto ja = variantOf(tree.root() / "a", "sim2"), jb = variantOf(tree.root() / "b", "sim2"),
               jv = variantOf(tree.root() / "v", "calibrated");
    EXPECT_FALSE(ja.contains("parameter_set"));
    ASSERT_TRUE(jb.contains("parameter_set"));
    EXPECT_EQ(jb["parameter_set"]["file"], "models/p.toml");
    EXPECT_EQ(jb["parameter_set"]["fitted_on"], "biosid-lateral-hnp runs reference");
    EXPECT_EQ(jb["parameter_set"]["values"][0], "hn_stiffness_scale = 1.2 +/- 0.01 (1)");
    ASSERT_TRUE(jv.contains("parameter_set"));
    EXPECT_EQ(jv["parameter_set"]["file"], "models/p.toml");  // the case's path, normalised
    // The sim2 stand-in is sim2's own response: the seed scores R = 1 on
    // hn_moment, a 20 % stiffer HN joint cannot.
    double ra = 0, rb = 0;
    for (const auto& s : ja["scores"])
        if (s["channel"] == "hn_moment") ra = s["iso18571"]["total"];
    for (const auto& s : jb["scores"])
        if (s["channel"] == "hn_moment") rb = s["iso18571"]["total"];
    EXPECT_GT(ra, 0.999);
    EXPECT_LT(rb, 0.99);
    EXPECT_EQ(jb["scores"], jv["scores"]);  // --params and the variant's params: the same model
    EXPECT_NE(readText(tree.root() / "b" / "biosid-lateral-hnp" / "index.html").find("Parameter set <code>models/p.toml</code>"), std::string::npos);
}

// A set's command line reproduces it: the search budgets change the result,
// so a non-default --cma-iterations or --polish-evals is recorded (it was
// not, until stop 25: params/nbdl-frontal-t1stop.toml's fit used 16 and 200).
TEST(ParamSetCli, TheRecordedCommandCarriesTheSearchBudgets) {
    ScratchTree tree("param_set_cli_command");
    tree.addCase("biosid-lateral-hnp");
    const CliResult r = runNeckval({"calibrate", "cases/biosid-lateral-hnp", "--variant", "sim2", "--cma-iterations", "1",
                                    "--polish-evals", "3", "-j", "1", "--out", "p.toml"},
                                   tree.root());
    ASSERT_EQ(r.code, 0) << r.err;
    const neckval::ParamSet ps = neckval::readParamSet((tree.root() / "p.toml").string());
    EXPECT_NE(ps.command.find(" --cma-iterations 1"), std::string::npos) << ps.command;
    EXPECT_NE(ps.command.find(" --polish-evals 3"), std::string::npos) << ps.command;
    EXPECT_NE(ps.command.find(" --variant sim2"), std::string::npos) << ps.command;
}

// The run's terminal summary marks the default variant and lists it first,
// as the pages do (report_util.h variantsDefaultFirst).
TEST(RunCli, TheTerminalSummaryMarksTheDefaultVariantFirst) {
    ScratchTree tree("run_cli_default");
    tree.addCase("biosid-lateral-hnp");  // default_variant = "sim2"
    const CliResult r = runNeckval({"run", "cases/biosid-lateral-hnp", "-j", "1", "--out", "r"}, tree.root());
    ASSERT_EQ(r.code, 0) << r.err;
    const size_t at = r.err.find("verdicts (gating");  // the summary, after the progress lines
    ASSERT_NE(at, std::string::npos) << r.err;
    const std::string summary = r.err.substr(at);
    const size_t def = summary.find("sim2 (default)"), other = summary.find(" sim1 ");
    ASSERT_NE(def, std::string::npos) << r.err;
    ASSERT_NE(other, std::string::npos) << r.err;
    EXPECT_LT(def, other) << summary;
    EXPECT_EQ(r.err.find("sim1 (default)"), std::string::npos) << r.err;
}

}  // namespace
