// Reading a truth generator's constants from the parsed model spec: the
// numbers only (each truth writes its own equations). A parameter that
// varies in time (a time_varying variant's c(t)) is refused: the truths
// derive constant laws.
#pragma once
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/spec.h"

namespace neckval::truth {

// The scalar `name`, or `fallback` if the model lacks it (NAN: it must exist).
inline double readScalar(const ModelSpec& m, const std::string& name, const std::string& who, double fallback = NAN) {
    const auto it = m.params.find(name);
    if (it == m.params.end()) {
        if (std::isnan(fallback)) throw std::invalid_argument(who + ": the model has no parameter '" + name + "'");
        return fallback;
    }
    if (it->second.of_time && it->second.of_time->kind != "constant")
        throw std::invalid_argument(who + ": '" + name + "' varies in time (a time_varying variant); only constant laws are derived");
    return it->second.value.at(0);
}

// The vector `name` with at least `min_size` components.
inline const std::vector<double>& readVector(const ModelSpec& m, const std::string& name, const std::string& who,
                                             size_t min_size) {
    const auto it = m.params.find(name);
    if (it == m.params.end() || it->second.value.size() < min_size)
        throw std::invalid_argument(who + ": the model has no " + std::to_string(min_size) + "-vector '" + name + "'");
    return it->second.value;
}

inline bool isLocked(const BodySpec& b, const std::string& what) {
    return std::find(b.locked.begin(), b.locked.end(), what) != b.locked.end();
}

}  // namespace neckval::truth
