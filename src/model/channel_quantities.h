// The channel-quantity table: one entry per quantity a [[channel]] may ask
// for (model/channel_quantity_entries.h), with the function that computes
// it, its SI unit, the Simbody stage it needs, the fields it reads (body,
// relative_to, point, joint, component, measure) and what it means. The
// loader validates channels against it, the builder takes each quantity's
// stage and function from it (model/builder_channels.cpp) and
// docs/case-format.md's table is generated from it
// (tests/model/test_channel_table checks the docs). Adding a quantity: one
// entry there, its function (model/builder_channels.cpp, or a
// spatial::SpatialParts function in builder_spatial.cpp) and a test.
#pragma once
#include <string>
#include <vector>

namespace neckval {

enum class FieldUse { unused,
                      optional,
                      required };

struct ChannelQuantityInfo {
    std::string name, si_unit, meaning;
    // The stage the state must be realized to: -1 none (reads t, q, u and
    // the laws' history only), 0 position, 1 velocity, 2 acceleration.
    int stage = 0;
    FieldUse body = FieldUse::unused, relative_to = FieldUse::unused, point = FieldUse::unused,
             joint = FieldUse::unused;
    std::vector<std::string> components;  // allowed values of `component`; empty: no component
    std::vector<std::string> measures;    // allowed values of `measure`; empty: no measure
    std::string fields_note;              // what the fields mean, for the docs
    std::vector<std::string> cuts;        // allowed values of `cut`, the first the default; empty: no cut
};

const std::vector<ChannelQuantityInfo>& getChannelQuantityTable();
const ChannelQuantityInfo* findChannelQuantity(const std::string& name);  // nullptr if unknown
std::string listChannelQuantities();                                      // "a, b, c", for error messages
// The table as markdown, for docs/case-format.md.
std::string formatChannelQuantityTable();

}  // namespace neckval
