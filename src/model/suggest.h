// "Did you mean": the candidates nearest to a mistyped name, by edit
// distance (Levenshtein, case-insensitive), closest first; only those within
// a third of the name's length (at least 2 edits), so a wild guess gets none.
#pragma once
#include <string>
#include <vector>

namespace neckval {

std::vector<std::string> findNearestNames(const std::string& word, const std::vector<std::string>& candidates,
                                          size_t at_most = 3);
// " (did you mean 'a' or 'b'?)", or "" when nothing is near.
std::string describeNearestNames(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace neckval
