// Malformed case and model files: each defect gives a SpecError
// "<file>:<line>: <key>: ...; expected ..." naming the file, the line and the
// (qualified) key. Each test copies cases/biosid-lateral-hnp and models/ into
// a fresh temporary tree (so the case's `model = "../../models/..."` still
// resolves), applies ONE textual defect and loads it.
// Project header first: glibc <signal.h> (pulled in by gtest) defines a
// macro `si_value`, which units.h uses as a parameter name.
#include "io/spec_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>


namespace fs = std::filesystem;
using neckval::loadCase;
using neckval::SpecError;

namespace {

const fs::path kSource = fs::path(NECKVAL_SOURCE_DIR);

std::string readText(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

int lineOf(const std::string& text, size_t pos) {
    int line = 1;
    for (size_t i = 0; i < pos && i < text.size(); ++i) line += text[i] == '\n';
    return line;
}

class CaseErrors : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        root_ = fs::temp_directory_path() /
                (std::string("neckval_test_case_errors_") + info->name() + "_" + std::to_string(::getpid()));
        fs::remove_all(root_);
        fs::create_directories(root_ / "cases");
        fs::copy(kSource / "cases" / "biosid-lateral-hnp", root_ / "cases" / "biosid-lateral-hnp",
                 fs::copy_options::recursive);
        fs::copy(kSource / "models", root_ / "models", fs::copy_options::recursive);
        caseDir_ = (root_ / "cases" / "biosid-lateral-hnp").string();
        casePath_ = (root_ / "cases" / "biosid-lateral-hnp" / "case.toml").string();
        modelPath_ = (root_ / "models" / "biosid-hnp.toml").string();
    }
    void TearDown() override { fs::remove_all(root_); }
    // The copy's case.toml as the source's again (several edits in one test).
    void restoreCase() {
        fs::copy_file(kSource / "cases" / "biosid-lateral-hnp" / "case.toml", casePath_, fs::copy_options::overwrite_existing);
    }

    // Replaces the unique occurrence of `from` in `file` by `to`; returns the
    // line on which the replacement starts (1-based).
    int edit(const std::string& file, const std::string& from, const std::string& to) {
        std::string text = readText(file);
        const size_t pos = text.find(from);
        EXPECT_NE(pos, std::string::npos) << "'" << from << "' not in " << file;
        EXPECT_EQ(text.find(from, pos + 1), std::string::npos) << "'" << from << "' not unique";
        if (pos == std::string::npos) return -1;
        text.replace(pos, from.size(), to);
        std::ofstream(file) << text;
        return lineOf(text, pos);
    }
    int lineOfText(const std::string& file, const std::string& what) {
        const std::string text = readText(file);
        const size_t pos = text.find(what);
        EXPECT_NE(pos, std::string::npos) << "'" << what << "' not in " << file;
        return lineOf(text, pos);
    }
    void append(const std::string& toml) { std::ofstream(casePath_, std::ios::app) << toml; }
    std::string loadError() {
        try {
            loadCase(caseDir_);
        } catch (const SpecError& e) {
            return e.what();
        } catch (const std::exception& e) {
            ADD_FAILURE() << "not a SpecError: " << e.what();
            return "";
        }
        ADD_FAILURE() << "the defective case loaded without error";
        return "";
    }
    fs::path root_;
    std::string caseDir_, casePath_, modelPath_;
};

#define EXPECT_HAS(msg, part) \
    EXPECT_NE((msg).find(part), std::string::npos) << "message: " << (msg) << "\nmissing: " << (part)

std::string at(const std::string& file, int line) { return file + ":" + std::to_string(line) + ": "; }

}  // namespace

TEST_F(CaseErrors, UnmodifiedCopyLoads) {
    // Control: the copy itself is valid, so each failure below is its defect's.
    const auto cs = loadCase(caseDir_);
    EXPECT_EQ(cs.id, "biosid-lateral-hnp");
    EXPECT_EQ(cs.model.id, "biosid-hnp");
    EXPECT_EQ(cs.variants.size(), 4u);
}

TEST_F(CaseErrors, UnknownKey) {
    const int line = edit(casePath_, "integrator = \"rk-merson\"",
                          "integrater = \"rk3\"\nintegrator = \"rk-merson\"");
    const auto m = loadError();
    EXPECT_HAS(m, at(casePath_, line) + "simulation.integrater: unknown key");
    EXPECT_HAS(m, "expected one of: accuracy, integrator, max_steps, output_dt, t_end");
}

TEST_F(CaseErrors, MissingRequiredKey) {
    edit(casePath_, "column = \"pendulum_accel\"\n", "");
    const int line = lineOfText(casePath_, "[input]");  // a missing key: the table's line
    const auto m = loadError();
    EXPECT_HAS(m, at(casePath_, line) + "input.column: missing; expected a string");
}

TEST_F(CaseErrors, WrongType) {
    const int line = edit(casePath_, "accuracy = 1e-4", "accuracy = \"1e-4\"");
    const auto m = loadError();
    EXPECT_HAS(m, at(casePath_, line) + "simulation.accuracy: is a string; expected a number");
}

TEST_F(CaseErrors, WrongUnitDimension) {
    const int line = edit(casePath_, "radius = { value = 1.657, unit = \"m\"",
                          "radius = { value = 1.657, unit = \"s\"");
    const auto m = loadError();
    EXPECT_HAS(m, at(casePath_, line) + "input.radius.unit: unit 's' has dimension s");
    EXPECT_HAS(m, "expected a unit of m");
}

TEST_F(CaseErrors, MissingSource) {
    const int line = edit(casePath_,
                          "kind = \"stated\", source = \"seed 003: R travels on a circle of radius r = 1.657 m\" }",
                          "kind = \"stated\" }");
    const auto m = loadError();
    EXPECT_HAS(m, at(casePath_, line) + "input.radius.source: missing; expected a string");
}

TEST_F(CaseErrors, EmptySource) {
    const int line = edit(casePath_, "source = \"seed 003: R travels on a circle of radius r = 1.657 m\"",
                          "source = \"\"");
    EXPECT_HAS(loadError(), at(casePath_, line) + "input.radius.source: is empty");
}

TEST_F(CaseErrors, UnknownVariantLawParam) {
    const int line = edit(casePath_, "[variant.sim2]",
                          "[variant.sim1.set]\n"
                          "\"head.mas\" = { value = 4.0, unit = \"kg\", kind = \"assumed\", source = \"test\" }\n"
                          "\n[variant.sim2]") +
                     1;
    const auto m = loadError();
    EXPECT_HAS(m, at(casePath_, line) + "variant.sim1.set.head.mas: names no parameter of model biosid-hnp");
}

TEST_F(CaseErrors, UnknownVariantJointLawKey) {
    const int line = edit(casePath_, "joints = \"NP, HN\"\nkl1 = { value = 4.6",
                          "joints = \"NP, HN\"\nk_lin = { value = 4.6, unit = \"N m/deg\", kind = \"assumed\", source = \"test\" }\nkl1 = { value = 4.6") +
                     1;
    const auto m = loadError();
    EXPECT_HAS(m, at(casePath_, line) + "variant.sim1.law.k_lin: unknown key");
    EXPECT_HAS(m, "kl1");  // the list of what is expected
}

// [[variant.NAME.add_law]] is read as the model's [[law]]: a joint the model
// lacks, and a second law whose parameters a joint's law already has.
TEST_F(CaseErrors, VariantAddedLawOnUnknownJointOrTwiceOnAJoint) {
    const std::string o = "kind = \"assumed\", source = \"test\"";
    const std::string law = "type = \"linear_torsion_spring\"\ntorsion_k = { value = 1, unit = \"N m/rad\", " + o + " }\n";
    const int line = edit(casePath_, "[variant.sim2]", "[[variant.sim1.add_law]]\njoint = \"XX\"\n" + law + "\n[variant.sim2]") + 1;
    const std::string m = loadError();
    EXPECT_HAS(m, at(casePath_, line) + "variant.sim1.add_law[0].joint: 'XX' names no joint");
}

TEST_F(CaseErrors, VariantAddedLawThatRepeatsAJointsLaw) {
    // HN already has a nine_parameter law (models/biosid-hnp.toml): its kl1 again.
    const std::string o = "kind = \"assumed\", source = \"test\"";
    std::string nine;
    for (const char* k : {"kl1", "kl2"}) nine += std::string(k) + " = { value = 2, unit = \"N m/deg\", " + o + " }\n";
    const int line = edit(casePath_, "[variant.sim2]",
                          "[[variant.sim1.add_law]]\njoint = \"HN\"\ntype = \"nine_parameter\"\n" + nine + "\n[variant.sim2]") +
                     3;
    const auto m = loadError();
    EXPECT_HAS(m, at(casePath_, line) + "variant.sim1.add_law[0].kl1: 'HN.kl1' is already set by another law on joint HN");
}

// A relative_rotation law (rotational_stop) between two bodies: its name may
// be neither a joint's nor a body's (its parameters are filed under it), its
// bodies must exist and differ, and it takes no joint. `keys` are the lines
// after type; the error is expected on line `offset` of the added table.
std::string stopLaw(const std::string& keys) {
    const std::string o = "kind = \"assumed\", source = \"test\"";
    return "[[variant.sim1.add_law]]\ntype = \"rotational_stop\"\n" + keys + "stop_angle = { value = 30, unit = \"deg\", " + o +
           " }\nstop_k = { value = 100, unit = \"N m/rad\", " + o + " }\n\n[variant.sim2]";
}
struct StopError {
    const char *name, *keys;
    int offset;
    const char* message;
};
const StopError kStopErrors[] = {
    {"NamedLikeAJoint", "name = \"HN\"\nbody = \"head\"\nrelative_to = \"neck\"\n", 2, "name: 'HN' is a joint or body name; expected the contact's own name"},
    {"OnAnUnknownBody", "name = \"stop\"\nbody = \"skull\"\nrelative_to = \"neck\"\n", 3, "body: 'skull' names no body"},
    {"RelativeToItself", "name = \"stop\"\nbody = \"head\"\nrelative_to = \"head\"\n", 4, "relative_to: 'head' is the body itself; expected another body"},
    {"WithAJoint", "name = \"stop\"\njoint = \"HN\"\nbody = \"head\"\nrelative_to = \"neck\"\n", 3, "joint: unknown key"},
};
TEST_F(CaseErrors, VariantAddedStopErrors) {
    for (const StopError& e : kStopErrors) {
        SCOPED_TRACE(e.name);
        restoreCase();
        const int line = edit(casePath_, "[variant.sim2]", stopLaw(e.keys)) + e.offset;
        EXPECT_HAS(loadError(), at(casePath_, line) + "variant.sim1.add_law[0]." + e.message);
    }
}

TEST_F(CaseErrors, UnknownChannelQuantity) {
    const int line = edit(casePath_, "quantity = \"relative_angle\"", "quantity = \"relative_angel\"");
    const auto m = loadError();
    EXPECT_HAS(m, at(casePath_, line) + "channel[0].quantity: 'relative_angel'; expected one of:");
    EXPECT_HAS(m, "relative_angle");
}

TEST_F(CaseErrors, ChannelUnitOfWrongDimension) {
    const int line = edit(casePath_, "joint = \"HN\"\nunit = \"N m\"", "joint = \"HN\"\nunit = \"N m/deg\"") + 1;
    const auto m = loadError();
    EXPECT_HAS(m, at(casePath_, line) + "channel[1].unit:");
    EXPECT_HAS(m, "expected a unit of N m");
}

TEST_F(CaseErrors, BadIntegratorName) {
    const int line = edit(casePath_, "integrator = \"rk-merson\"", "integrator = \"rk45\"");
    const auto m = loadError();
    EXPECT_HAS(m, at(casePath_, line) + "simulation.integrator: 'rk45'; expected rk-merson, rk3, cpodes or rosenbrock-w");
}

TEST_F(CaseErrors, TomlSyntaxError) {
    const int line = edit(casePath_, "accuracy = 1e-4", "accuracy = = 1e-4");
    const auto m = loadError();
    EXPECT_HAS(m, at(casePath_, line) + "TOML syntax error");
}

TEST_F(CaseErrors, DefectInTheModelFileNamesTheModelFile) {
    // The error is reported against the model file, not the case that names it.
    const int line = edit(modelPath_, "mass = { value = 4.498, unit = \"kg\"", "mass = { value = 4.498, unit = \"lb\"");
    const auto m = loadError();
    EXPECT_HAS(m, at(modelPath_, line) + "body[2].mass.unit: unit 'lb' has dimension kg m s^-2");
    EXPECT_HAS(m, "expected a unit of kg");
}

TEST_F(CaseErrors, MissingModelFile) {
    edit(casePath_, "model = \"../../models/biosid-hnp.toml\"", "model = \"../../models/nonexistent.toml\"");
    const auto m = loadError();
    EXPECT_HAS(m, "nonexistent.toml: file not found");
}

// A requirement must say what its pass means (docs/case-format.md,
// "Requirement roles"): a missing or unknown role is refused at its line.
TEST_F(CaseErrors, RequirementWithoutOrWithAnUnknownRole) {
    const std::string req =
        "\n[[requirement]]\nid = \"peak\"\nkind = \"peak_at_most\"\nchannel = \"hn_moment\"\n"
        "hi = { value = 200, unit = \"N m\" }\ntext = \"t\"\n"
        "provenance = { kind = \"assumed\", source = \"a test\" }\n";
    std::ofstream(casePath_, std::ios::app) << req;
    const int line = lineOfText(casePath_, "[[requirement]]");
    auto m = loadError();
    EXPECT_HAS(m, at(casePath_, line) + "requirement[0].role: missing");
    std::ofstream(casePath_, std::ios::app) << "";
    edit(casePath_, "text = \"t\"\n", "text = \"t\"\nrole = \"prediction\"\n");
    m = loadError();
    EXPECT_HAS(m, "requirement[0].role: 'prediction'; expected gating");
    edit(casePath_, "role = \"prediction\"\n", "role = \"calibration\"\n");
    m = loadError();
    EXPECT_HAS(m, "requirement[0].role_reason: missing");
}

// The 572.7 pendulum kinds check their values at load: a channel class
// J211 does not have, levels out of order, a reversal check on a channel
// that is no speed.
TEST_F(CaseErrors, PulseAndReversalRequirementValues) {
    append(R"toml(
[[requirement]]
id = "rise"
kind = "pulse_rise"
channel = "pendulum_accel"
role = "informational"
role_reason = "an input"
low_level = { value = 5, unit = "g" }
high_level = { value = 20, unit = "g" }
hi = { value = 3, unit = "ms" }
cfc = 50
text = "t"
provenance = { kind = "published", source = "49 CFR 572.7(c)" }
)toml");
    const int line = lineOfText(casePath_, "cfc = 50");
    auto m = loadError();
    EXPECT_HAS(m, at(casePath_, line) + "requirement[0].cfc: must be 0 (unfiltered), 60, 180, 600 or 1000");
    edit(casePath_, "cfc = 50", "cfc = 60");
    edit(casePath_, "low_level = { value = 5,", "low_level = { value = 25,");
    m = loadError();
    EXPECT_HAS(m, "requirement[0].low_level: must be > 0 and below high_level");
    edit(casePath_, "kind = \"pulse_rise\"\nchannel = \"pendulum_accel\"",
         "kind = \"no_reversal_before_return\"\nchannel = \"pendulum_accel\"");
    m = loadError();
    EXPECT_HAS(m, "requirement[0].channel: 'pendulum_accel' is not a speed channel");
}

TEST_F(CaseErrors, SelfVariantThatIsNoVariant) {
    const int line = edit(casePath_, "self_variant = \"sim2\"", "self_variant = \"sim9\"");
    const auto m = loadError();
    EXPECT_HAS(m, at(casePath_, line) + "reference.self_variant: 'sim9' is not a variant of this case");
}

// The diagnosis' floor on what a named effect adds is a fraction of RMS.
TEST_F(CaseErrors, DiagnosisMinChangeOutOfRange) {
    append("\n[diagnosis]\nmin_change = 1.5\n");
    const auto m = loadError();
    EXPECT_HAS(m, "diagnosis.min_change: expected a fraction of the channel RMS in [0, 1)");
    EXPECT_HAS(m, casePath_);
}
