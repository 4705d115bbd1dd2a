// The report says which variant is the case's default ([case] default_variant,
// the one simulate, sweep, diagnose and calibrate use without --variant):
// "(default)" beside its name wherever the pages list the variants (the
// index's and the case page's verdict tables, the case page's variant
// sections and injury table, the all-variants plots' legends), the default
// listed first, and result.json's case-level `default_variant`. The marker
// follows the field: moved to another variant it moves, unset it is gone.
// BioSID lateral (default sim2), three of its variants, in-process.
#include "cli_harness.h"
// Project headers first (glibc's <signal.h> macros, see tests/io).
#include "io/spec_io.h"
#include "pipeline/run_case.h"
#include "report/report.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

using namespace neckval_test;
using nlohmann::json;

namespace {

const char* kMark = "(default)";

// The text of an HTML element from `anchor` to the next `end` (empty when
// `anchor` is absent: the caller asserts on it).
std::string from(const std::string& html, const std::string& anchor, const std::string& end) {
    const auto a = html.find(anchor);
    if (a == std::string::npos) return {};
    return html.substr(a, html.find(end, a) - a);
}

bool marked(const std::string& s) { return s.find(kMark) != std::string::npos; }

struct Pages {
    std::string index, page, injury;
};

Pages readPages(const fs::path& dir) {
    Pages p{readText(dir / "index.html"), readText(dir / "biosid-lateral-hnp" / "index.html"), {}};
    p.injury = from(p.page, "<h2 id=\"injury\">", "</table>");
    return p;
}

// Every place that lists the variants marks `def` and only it, and lists
// it first; `order` is the expected order of the listing.
void expectMarked(const Pages& p, const std::string& def, const std::vector<std::string>& order) {
    for (const std::string& v : order) {
        SCOPED_TRACE("variant " + v + ", default '" + def + "'");
        const bool want = v == def;
        // The verdict rows: the name's link, then the rest of its cell.
        const std::string idxCell = from(p.index, "biosid-lateral-hnp/index.html#" + v + "\">" + v + "</a>", "</td>");
        const std::string pageCell = from(p.page, "<td><a href=\"#" + v + "\">" + v + "</a>", "</td>");
        const std::string heading = from(p.page, "<h2 id=\"" + v + "\">", "</h2>");
        const std::string injuryCell = from(p.injury, "<tr><td>" + v, "</td>");
        ASSERT_FALSE(idxCell.empty());
        ASSERT_FALSE(pageCell.empty());
        ASSERT_FALSE(heading.empty());
        ASSERT_FALSE(injuryCell.empty());
        EXPECT_EQ(marked(idxCell), want) << idxCell;
        EXPECT_EQ(marked(pageCell), want) << pageCell;
        EXPECT_EQ(marked(heading), want) << heading;
        EXPECT_EQ(marked(injuryCell), want) << injuryCell;
    }
    // The listings' order: each variant's entry after the one before it.
    size_t idx = 0, row = 0, sec = 0, inj = 0;
    for (const std::string& v : order) {
        SCOPED_TRACE("order at " + v);
        const size_t i = p.index.find("index.html#" + v + "\">"), r = p.page.find("<td><a href=\"#" + v + "\">"),
                     s = p.page.find("<h2 id=\"" + v + "\">"), j = p.injury.find("<tr><td>" + v);
        EXPECT_GE(i, idx);
        EXPECT_GE(r, row);
        EXPECT_GE(s, sec);
        EXPECT_GE(j, inj);
        idx = i, row = r, sec = s, inj = j;
    }
    // The case list under the index's table names the default.
    const std::string item = from(p.index, "<li><a href=\"biosid-lateral-hnp/index.html\">", "</li>");
    ASSERT_FALSE(item.empty());
    if (def.empty())
        EXPECT_EQ(item.find("default"), std::string::npos) << item;
    else
        EXPECT_NE(item.find("default: " + def + ";"), std::string::npos) << item;
}

TEST(ReportPages, DefaultVariantIsMarkedListedFirstAndInResultJson) {
    const fs::path out = fs::temp_directory_path() / ("neckval-report-pages-" + std::to_string(::getpid()));
    fs::remove_all(out);
    const neckval::CaseSpec cs = neckval::loadCase((kSourceDir / "cases" / "biosid-lateral-hnp").string());
    ASSERT_EQ(cs.default_variant, "sim2");  // case.toml: the variant the seed reports as its reference
    std::vector<neckval::CaseResult> results = neckval::runCases({{cs, {"sim1", "sim2", "sim3"}}}, 2);
    ASSERT_EQ(results.size(), 1u);
    neckval::RunSummary s;
    s.jobs = 2;
    neckval::writeReport(results, out.string(), s);

    // As run: the default sim2 first, the others in the run's order.
    expectMarked(readPages(out), "sim2", {"sim2", "sim1", "sim3"});
    const json j = json::parse(readText(out / "biosid-lateral-hnp" / "result.json"));
    EXPECT_EQ(j.at("default_variant"), "sim2");
    // The all-variants plots' legends (the .gp that draws them).
    const std::string gp = readText(out / "biosid-lateral-hnp" / "all-variants" / "hn_moment.gp");
    EXPECT_NE(gp.find("title \"sim2 (default)\""), std::string::npos) << gp;
    EXPECT_EQ(gp.find("title \"sim1 (default)\""), std::string::npos);
    EXPECT_LT(gp.find("title \"sim2"), gp.find("title \"sim1"));

    // The marker follows the field, not a name or a position.
    neckval::CaseResult moved = results.front();
    moved.spec.default_variant = "sim3";
    s.cases = {&moved};
    neckval::writeCasePages(moved, s, out.string());
    neckval::writeIndexHtml(s, out.string());
    expectMarked(readPages(out), "sim3", {"sim3", "sim1", "sim2"});
    // None set: nothing marked, the run's order, result.json null.
    neckval::CaseResult none = results.front();
    none.spec.default_variant.clear();
    s.cases = {&none};
    neckval::writeCasePages(none, s, out.string());
    neckval::writeIndexHtml(s, out.string());
    const Pages p = readPages(out);
    expectMarked(p, "", {"sim1", "sim2", "sim3"});
    EXPECT_EQ(p.page.find(kMark), std::string::npos);
    EXPECT_EQ(p.index.find(kMark), std::string::npos);
    EXPECT_TRUE(neckval::makeResultJson(none).at("default_variant").is_null());
    fs::remove_all(out);
}

// The index's severity-series table has a column per variant run at two
// severities or more; a variant of one severity only is named above it
// (15 such columns made the NBDL table wider than the page). Two copies of
// BioSID's run stand in for two severities; the second lacks sim3.
TEST(ReportPages, SeriesTableColumnsAreTheVariantsOfTwoSeveritiesOrMore) {
    const fs::path out = fs::temp_directory_path() / ("neckval-report-series-" + std::to_string(::getpid()));
    fs::remove_all(out);
    fs::create_directories(out);
    const neckval::CaseSpec cs = neckval::loadCase((kSourceDir / "cases" / "biosid-lateral-hnp").string());
    std::vector<neckval::CaseResult> results = neckval::runCases({{cs, {"sim1", "sim2", "sim3"}}}, 2);
    ASSERT_EQ(results.size(), 1u);
    neckval::CaseResult low = results.front(), high = results.front();
    low.spec.series = high.spec.series = "test series";
    low.spec.severity = "1 g", high.spec.severity = "2 g";
    high.spec.id = "biosid-high";
    high.variants.erase(high.variants.begin() + 2);  // sim3 at 1 g only
    ASSERT_EQ(high.variants.back().variant, "sim2");
    neckval::RunSummary s;
    s.cases = {&low, &high};
    neckval::writeIndexHtml(s, out.string());
    const std::string index = readText(out / "index.html");
    const std::string table = from(index, "<h2>Severity series: test series</h2>", "</table>");
    ASSERT_FALSE(table.empty());
    EXPECT_NE(table.find("<th>R: sim1</th>"), std::string::npos) << table;
    EXPECT_NE(table.find("<th>R: sim2</th>"), std::string::npos) << table;
    EXPECT_EQ(table.find("<th>R: sim3</th>"), std::string::npos) << table;
    EXPECT_NE(table.find("one severity only, on that case's page: 1 g: <code>sim3</code>."), std::string::npos) << table;
    fs::remove_all(out);
}

// The injury notes name the condyle offset only when there is one ("the
// moment is taken 0 mm from them" read as a defect on every case, all of
// which take the moment about the condyles themselves).
TEST(ReportPages, InjuryNotesNameACondyleOffsetOnlyWhenThereIsOne) {
    const fs::path out = fs::temp_directory_path() / ("neckval-report-injury-" + std::to_string(::getpid()));
    fs::remove_all(out);
    const neckval::CaseSpec cs = neckval::loadCase((kSourceDir / "cases" / "biosid-lateral-hnp").string());
    std::vector<neckval::CaseResult> results = neckval::runCases({{cs, {"sim2"}}}, 1);
    ASSERT_EQ(results.size(), 1u);
    neckval::CaseResult r = results.front();
    ASSERT_TRUE(r.spec.injury.present);
    r.spec.injury.nij = "hybrid3-50m-inposition";  // the clause belongs to the Nij moment
    for (const double offset : {0.0, 0.018}) {
        SCOPED_TRACE(offset);
        r.spec.injury.condyle_offset = offset;
        fs::remove_all(out);
        neckval::RunSummary s;
        s.jobs = 1;
        neckval::writeReport({r}, out.string(), s);
        const std::string notes = from(readText(out / "biosid-lateral-hnp" / "index.html"), "<li>Not validation", "</li>");
        ASSERT_FALSE(notes.empty());
        EXPECT_NE(notes.find("about the occipital condyles"), std::string::npos) << notes;
        EXPECT_EQ(notes.find("taken 0 mm"), std::string::npos) << notes;
        EXPECT_EQ(notes.find("taken 18 mm from them") != std::string::npos, offset > 0) << notes;
    }
    fs::remove_all(out);
}

}  // namespace
