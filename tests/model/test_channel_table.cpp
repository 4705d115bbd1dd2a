// The channel-quantity table: the loader validates a channel's fields
// against it, `measure` is a field of its own, and docs/case-format.md's
// quantity table is generated from it.
// Project headers first: glibc <signal.h> defines the macro si_value.
#include "io/spec_io.h"
#include "model/channel_quantities.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <unistd.h>
#include <sstream>

#include "common/generated_docs.h"

namespace fs = std::filesystem;

namespace neckval {
namespace {

TEST(ChannelTable, NamesUniqueStagesKnown) {
    std::set<std::string> names;
    for (const auto& q : getChannelQuantityTable()) {
        EXPECT_TRUE(names.insert(q.name).second) << q.name;
        EXPECT_TRUE(q.stage >= -1 && q.stage <= 2) << q.name;
        EXPECT_FALSE(q.si_unit.empty()) << q.name;
    }
    EXPECT_EQ(findChannelQuantity("neck_load"), nullptr);
    ASSERT_NE(findChannelQuantity("point_acceleration"), nullptr);
    EXPECT_EQ(findChannelQuantity("point_acceleration")->stage, 2);  // a station acceleration
    EXPECT_EQ(findChannelQuantity("joint_moment")->stage, -1);       // reads q, u, t only
}

// cases/biosid-lateral-hnp with its head acceleration channel's text
// replaced, loaded from a scratch copy; returns the error, or "" and the
// channel in *out.
std::string loadWithChannelEdit(const std::string& from, const std::string& to, ChannelSpec* out = nullptr) {
    const fs::path src = fs::path(NECKVAL_SOURCE_DIR), tmp = fs::temp_directory_path() / ("neckval_channel_table_" + std::to_string(::getpid()));
    fs::remove_all(tmp);
    fs::create_directories(tmp / "cases");
    fs::copy(src / "cases/biosid-lateral-hnp", tmp / "cases/biosid-lateral-hnp", fs::copy_options::recursive);
    fs::copy(src / "models", tmp / "models", fs::copy_options::recursive);
    const fs::path f = tmp / "cases/biosid-lateral-hnp/case.toml";
    std::stringstream ss;
    ss << std::ifstream(f).rdbuf();
    std::string text = ss.str();
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    std::ofstream(f) << text;
    std::string err;
    try {
        const CaseSpec cs = loadCase((tmp / "cases/biosid-lateral-hnp").string());
        for (const auto& c : cs.channels)
            if (c.name == "head_accel_resultant" && out) *out = c;
    } catch (const std::exception& e) {
        err = e.what();
    }
    fs::remove_all(tmp);
    return err;
}

TEST(ChannelTable, MeasureIsItsOwnField) {
    ChannelSpec ch;
    EXPECT_EQ(loadWithChannelEdit("component = \"resultant\"", "component = \"resultant\"", &ch), "");
    EXPECT_EQ(ch.component, "resultant");  // no hidden "|accelerometer"
    EXPECT_EQ(ch.measure, "accelerometer");
}

TEST(ChannelTable, LoaderChecksFieldsAgainstTheTable) {
    const std::string bad = loadWithChannelEdit("measure = \"accelerometer\"", "measure = \"sensor\"");
    EXPECT_NE(bad.find("channel[3].measure: 'sensor' for point_acceleration; expected one of: kinematic, accelerometer"),
              std::string::npos)
        << bad;
    const std::string comp = loadWithChannelEdit("component = \"resultant\"", "component = \"w\"");
    EXPECT_NE(comp.find("expected one of: x, y, z, resultant"), std::string::npos) << comp;
    const std::string unused = loadWithChannelEdit("component = \"resultant\"", "component = \"resultant\"\njoint = \"HN\"");
    EXPECT_NE(unused.find("channel[3].joint: not used by quantity point_acceleration"), std::string::npos) << unused;
    const std::string cut = loadWithChannelEdit("component = \"resultant\"", "component = \"resultant\"\ncut = \"above_body\"");
    EXPECT_NE(cut.find("channel[3].cut: not used by quantity point_acceleration"), std::string::npos) << cut;
    const std::string missing = loadWithChannelEdit("body = \"head\"\ncomponent", "component");
    EXPECT_NE(missing.find("channel[3].body: missing"), std::string::npos) << missing;
}

TEST(ChannelTable, CaseFormatDocMatchesTheTable) {
    EXPECT_EQ(testing::checkGeneratedBlock(std::string(NECKVAL_SOURCE_DIR) + "/docs/case-format.md",
                                           "channel quantities", formatChannelQuantityTable()),
              "");
}

}  // namespace
}  // namespace neckval
