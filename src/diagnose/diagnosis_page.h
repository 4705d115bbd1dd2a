// The diagnosis page (diagnosis.html and its plots) of one diagnosis.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "diagnose/diagnose.h"

namespace neckval {
// `j` is the diagnosis' JSON (toJson), `ref` the reference
// channels on `ref_t`; everything is written into `dir`.
void writeDiagnosisPage(const DiagnosisResult& r, const CaseSpec& cs, const nlohmann::json& j,
                        const std::vector<double>& ref_t,
                        const std::vector<std::pair<std::string, std::vector<double>>>& ref, const std::string& dir);
}  // namespace neckval
