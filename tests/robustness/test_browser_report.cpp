// The report as a person sees it: `neckval run --all` and a BioSID
// diagnosis are opened in Debian's headless Chromium (browser_harness.h).
// Every HTML page of the report must load with no console error or warning,
// no failed load, every picture decoded (naturalWidth > 0), and every local
// link pointing at a file that exists. Screenshots are kept under
// build/browser/ for a person to look at (index.png, diagnosis.png, and
// one per page). Static checks (test_full_report) read the HTML as text;
// this one finds what only a browser sees: a PNG that does not decode, a
// link a browser resolves differently, a page that logs an error.
#include "browser_harness.h"
#include "cli_harness.h"

#include <gtest/gtest.h>

#include <algorithm>

using namespace neckval_test;

namespace {

const fs::path kShots = fs::path(NECKVAL_BINARY_DIR) / "browser";

// Pictures that did not decode and local links to missing files, of the page
// now loaded from `page` (a file in the report).
std::vector<std::string> findBrokenAssets(Browser& b, const fs::path& page) {
    std::vector<std::string> bad;
    const auto imgs = b.evaluate(
        "Array.from(document.images).map(i => [i.getAttribute('src'), i.complete && i.naturalWidth > 0])");
    for (const auto& i : imgs)
        if (!i[1].get<bool>()) bad.push_back("picture did not load: " + i[0].get<std::string>());
    const auto links = b.evaluate("Array.from(document.querySelectorAll('a[href]')).map(a => a.getAttribute('href'))");
    for (const auto& l : links) {
        std::string href = l.get<std::string>();
        if (href.rfind("http:", 0) == 0 || href.rfind("https:", 0) == 0 || href.rfind("mailto:", 0) == 0) continue;
        const auto hash = href.find('#');
        const std::string anchor = hash == std::string::npos ? "" : href.substr(hash + 1);
        href = href.substr(0, hash);
        if (href.empty()) {  // an anchor on this page
            if (!anchor.empty() && !b.evaluate("document.getElementById(" + nlohmann::json(anchor).dump() + ") !== null").get<bool>())
                bad.push_back("dead anchor: #" + anchor);
            continue;
        }
        if (!fs::exists(page.parent_path() / href)) bad.push_back("dead link: " + href);
    }
    return bad;
}

// Loads every .html file under `dir`, checks it, keeps a screenshot.
int checkEveryPage(Browser& b, const fs::path& dir, const std::string& tag) {
    int pages = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (e.path().extension() != ".html") continue;
        ++pages;
        const std::string rel = fs::relative(e.path(), dir).string();
        b.navigate("file://" + fs::absolute(e.path()).string());
        for (const auto& p : b.problems()) ADD_FAILURE() << rel << ": " << p;
        for (const auto& p : findBrokenAssets(b, e.path())) ADD_FAILURE() << rel << ": " << p;
        // Screenshots of the index, the case pages and the diagnosis page
        // (a plot page is its picture, already a PNG on disk).
        if (std::count(rel.begin(), rel.end(), '/') > 1) continue;
        std::string shot = tag + "_" + rel;
        for (auto& c : shot)
            if (c == '/') c = '_';
        b.screenshot(kShots / (shot.substr(0, shot.size() - 5) + ".png"));
    }
    return pages;
}

}  // namespace

TEST(BrowserReport, EveryPageLoadsCleanWithEveryPictureAndLink) {
    const fs::path scratch = fs::temp_directory_path() / ("neckval_browser_" + std::to_string(::getpid()));
    const fs::path out = findFullRunReport(scratch);  // read only: the full-report test reads it too
    const fs::path profile = fs::temp_directory_path() / ("neckval_browser_profile_" + std::to_string(::getpid()));
    fs::create_directories(kShots);
    Browser b(profile);
    const int pages = checkEveryPage(b, out, "report");
    EXPECT_GE(pages, 1);
    // The first screen a person sees, kept as it renders at 1400 x 1000: the
    // verdict table comes first (only the title above it), on that screen.
    b.navigate("file://" + (out / "index.html").string());
    b.screenshot(kShots / "index.png");
    // Below the title: the line naming the failing cases, then the verdict
    // table, both on the first screen.
    const auto first = b.evaluate(
        "(() => { const p = document.body.firstElementChild.nextElementSibling; const e = p.nextElementSibling;"
        " return [p.tagName, p.innerText, e.tagName, Array.from(e.querySelectorAll('th')).map(t => t.innerText).join('|'),"
        " e.getBoundingClientRect().top]; })()");
    EXPECT_EQ(first[0].get<std::string>(), "P");
    EXPECT_NE(first[1].get<std::string>().find("Gating checks fail"), std::string::npos) << first[1];
    EXPECT_NE(first[1].get<std::string>().find("part572-hybrid2-hnp"), std::string::npos) << first[1];
    EXPECT_EQ(first[2].get<std::string>(), "TABLE") << "the verdict table comes next";
    EXPECT_NE(first[3].get<std::string>().find("verdict"), std::string::npos) << first[3];
    EXPECT_LT(first[4].get<double>(), 300.0) << "the verdict table starts within the first screen";
    std::printf("%d report pages checked; screenshots in %s\n", pages, kShots.c_str());
    fs::remove_all(scratch);
    fs::remove_all(profile);
}

TEST(BrowserReport, DiagnosisPageLoadsClean) {
    const fs::path out = fs::temp_directory_path() / ("neckval_browser_diag_" + std::to_string(::getpid()));
    fs::remove_all(out);
    const CliResult r = runNeckval({"diagnose", "cases/biosid-lateral-hnp", "--variant", "sim1", "--quick", "--effects", "hysteresis",
                                    "--windows", "0", "--out", out.string()},
                                   kSourceDir, "browser_diag");
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_TRUE(fs::exists(out / "diagnosis.html")) << r.out;
    fs::create_directories(kShots);
    Browser b(out / ".profile");
    EXPECT_GE(checkEveryPage(b, out, "diagnosis"), 1);
    // The page's numbers, read back as rendered, against diagnosis.json (a
    // formatting bug once printed "BIC weight 40.88" for 0.88; the verdict's
    // confidence is followed by ";" or, when a gate decided, by ", decided by").
    const auto j = nlohmann::json::parse(readText(out / "diagnosis.json"));
    b.navigate("file://" + (out / "diagnosis.html").string());
    const std::string text = b.evaluate("document.body.innerText").get<std::string>();
    const double weight = j.at("verdict").at("confidence").get<double>();
    char want[64];
    if (j.at("verdict").at("decided_by") == "bic") std::snprintf(want, sizeof want, "(confidence %.2f;", weight);
    else std::snprintf(want, sizeof want, "(confidence %.2f, decided by ", weight);
    EXPECT_NE(text.find(want), std::string::npos) << "page does not say '" << want << "':\n"
                                                  << text.substr(0, 600);
    EXPECT_NE(text.find("The result, and how to apply it"), std::string::npos) << "the page says how to apply the fit";
    EXPECT_NE(text.find("What is left:"), std::string::npos) << "the page says whether the residual is noise";
    std::snprintf(want, sizeof want, "%d simulations, ", j.at("evaluations").get<int>());
    EXPECT_NE(text.find(want), std::string::npos) << "page does not say '" << want << "':\n"
                                                  << text.substr(0, 600);
    fs::remove_all(out);
}

// The harness itself: a page with a missing picture, a picture that is not a
// PNG, a dead link, a dead anchor and a console error must give each of
// them (else the tests above could not fail).
TEST(BrowserReport, HarnessSeesEveryKindOfBreakage) {
    const fs::path dir = fs::temp_directory_path() / ("neckval_browser_self_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    writeText(dir / "not_a_png.png", "this is text");
    writeText(dir / "page.html",
              "<!doctype html><html><body><img src=\"missing.png\"><img src=\"not_a_png.png\">"
              "<a href=\"nowhere.html\">x</a><a href=\"#no_such_anchor\">y</a>"
              "<script>console.error('planted');</script></body></html>");
    Browser b(dir / ".profile");
    b.navigate("file://" + (dir / "page.html").string());
    const auto bad = findBrokenAssets(b, dir / "page.html");
    std::string all;
    for (const auto& p : b.problems()) all += p + "\n";
    for (const auto& p : bad) all += p + "\n";
    EXPECT_NE(all.find("planted"), std::string::npos) << all;
    EXPECT_NE(all.find("picture did not load: missing.png"), std::string::npos) << all;
    EXPECT_NE(all.find("picture did not load: not_a_png.png"), std::string::npos) << all;
    EXPECT_NE(all.find("dead link: nowhere.html"), std::string::npos) << all;
    EXPECT_NE(all.find("dead anchor: #no_such_anchor"), std::string::npos) << all;
    EXPECT_NE(all.find("ERR_FILE_NOT_FOUND"), std::string::npos) << all;
    fs::remove_all(dir);
}
