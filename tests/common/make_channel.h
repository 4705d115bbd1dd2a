// A channel spec built in a test, as a case's [[channel]] table would give
// it: section loads get a measure and a cut (the loader's defaults unless
// named), other quantities none.
#pragma once
#include <string>

#include "model/spec.h"

namespace neckval::testing {

inline ChannelSpec makeChannel(const std::string& quantity, const std::string& body, const std::string& joint,
                               const std::string& component, const std::string& measure = "total",
                               const std::string& cut = "below_body") {
    ChannelSpec ch;
    ch.name = quantity + "_" + component;
    ch.quantity = quantity;
    ch.body = body;
    ch.joint = joint;
    ch.component = component;
    const bool section = quantity.rfind("section_", 0) == 0;
    ch.measure = section ? measure : "";
    ch.cut = section ? cut : "";
    return ch;
}

}  // namespace neckval::testing
