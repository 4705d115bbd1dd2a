// The full validation run end to end: `neckval run --all` on the real case
// folders exits 0 and leaves a complete report: a result.json per case and,
// for every picture index.html shows, a non-empty PNG (and its SVG) on disk,
// no two links to the same picture, and no staging (.tmp) left. This is
// what a user opens; a plot that is silently missing or overwritten (an x-y
// plot named like a channel once did that) fails here.
#include "cli_harness.h"

#include <gtest/gtest.h>

#include <regex>
#include <set>

using namespace neckval_test;

TEST(FullReport, EveryCaseEveryPictureOnDisk) {
    const fs::path out = fs::temp_directory_path() / ("neckval_full_report_" + std::to_string(::getpid()));
    fs::remove_all(out);
    const CliResult r = runNeckval({"run", "--all", "--jobs", "2", "--out", out.string()}, kSourceDir, "full");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string index = readText(out / "index.html");
    ASSERT_FALSE(index.empty());
    int cases = 0;
    for (const auto& e : fs::directory_iterator(kSourceDir / "cases"))
        if (fs::exists(e.path() / "case.toml")) {
            ++cases;
            EXPECT_TRUE(fs::exists(out / e.path().filename() / "result.json")) << e.path().filename();
        }
    EXPECT_GE(cases, 7);
    const std::regex img("src=\"([^\"]+\\.png)\"");
    std::set<std::string> seen;
    int pictures = 0;
    for (auto it = std::sregex_iterator(index.begin(), index.end(), img); it != std::sregex_iterator(); ++it) {
        const std::string rel = (*it)[1];
        ++pictures;
        EXPECT_TRUE(seen.insert(rel).second) << rel << " is shown twice";
        const fs::path png = out / rel;
        ASSERT_TRUE(fs::exists(png)) << rel;
        EXPECT_EQ(readText(png).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << rel;
        fs::path svg = png;
        EXPECT_TRUE(fs::exists(svg.replace_extension(".svg"))) << rel;
    }
    std::printf("%d cases, %d pictures in index.html\n", cases, pictures);
    EXPECT_GT(pictures, 100);
    for (const auto& e : fs::recursive_directory_iterator(out))
        EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
    fs::remove_all(out);
}
