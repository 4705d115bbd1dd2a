// Checks a generated table in a doc against what the code generates now.
// The doc holds it between "<!-- BEGIN generated: what -->" and
// "<!-- END generated: what -->". With NECKVAL_UPDATE_DOCS=1 in the
// environment the doc is rewritten in place instead (then review the diff).
#pragma once
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace neckval::testing {

// "" if the doc's block equals `want` (or was updated), else why not.
inline std::string checkGeneratedBlock(const std::string& doc_path, const std::string& what, const std::string& want) {
    std::ifstream f(doc_path);
    std::stringstream ss;
    ss << f.rdbuf();
    std::string doc = ss.str();
    const std::string b = "<!-- BEGIN generated: " + what + " -->\n", e = "<!-- END generated: " + what + " -->";
    const auto i = doc.find(b), j = doc.find(e);
    if (i == std::string::npos || j == std::string::npos || j < i) return doc_path + ": markers for '" + what + "' missing";
    if (doc.compare(i + b.size(), j - i - b.size(), want) == 0) return "";
    if (const char* u = std::getenv("NECKVAL_UPDATE_DOCS"); u && std::string(u) == "1") {
        doc.replace(i + b.size(), j - i - b.size(), want);
        std::ofstream(doc_path) << doc;
        return "";
    }
    return doc_path + ": the generated table '" + what +
           "' differs from the code's; rerun with NECKVAL_UPDATE_DOCS=1 to rewrite it, then review the diff";
}

}  // namespace neckval::testing
