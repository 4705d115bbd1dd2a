#include "model/suggest.h"

#include <algorithm>
#include <cctype>

namespace neckval {

namespace {
size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diag = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            const size_t up = row[j];
            const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                              std::tolower(static_cast<unsigned char>(b[j - 1]));
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
            diag = up;
        }
    }
    return row[b.size()];
}
}  // namespace

std::vector<std::string> findNearestNames(const std::string& word, const std::vector<std::string>& candidates,
                                          size_t at_most) {
    const size_t limit = std::max<size_t>(2, word.size() / 3);
    std::vector<std::pair<size_t, std::string>> near;
    for (const auto& c : candidates) {
        const size_t d = editDistance(word, c);
        if (d <= limit) near.push_back({d, c});
    }
    std::stable_sort(near.begin(), near.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    std::vector<std::string> out;
    for (size_t i = 0; i < near.size() && i < at_most; ++i) out.push_back(near[i].second);
    return out;
}

std::string describeNearestNames(const std::string& word, const std::vector<std::string>& candidates) {
    const auto near = findNearestNames(word, candidates);
    if (near.empty()) return "";
    std::string s = " (did you mean ";
    for (size_t i = 0; i < near.size(); ++i)
        s += (i ? (i + 1 == near.size() ? " or " : ", ") : "") + ("'" + near[i] + "'");
    return s + "?)";
}

}  // namespace neckval
