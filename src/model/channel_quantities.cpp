#include "model/channel_quantities.h"

#include <sstream>

namespace neckval {
namespace {

constexpr FieldUse U = FieldUse::unused, O = FieldUse::optional, R = FieldUse::required;
const std::vector<std::string> kXyz = {"x", "y", "z"}, kXyzr = {"x", "y", "z", "resultant"};
const std::vector<std::string> kMeasures = {"kinematic", "accelerometer"};
const std::vector<std::string> kLoadMeasures = {"total", "zeroed"};

// The descriptors of model/channel_quantity_entries.h, in its order (the
// builder's functions are in the same order).
std::vector<ChannelQuantityInfo> makeTable() {
#define NECKVAL_CHANNEL_QUANTITY(function, ...) __VA_ARGS__,
    return {
#include "model/channel_quantity_entries.h"
    };
#undef NECKVAL_CHANNEL_QUANTITY
}

std::string join(const std::vector<std::string>& v, const char* sep) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
    return s;
}

}  // namespace

const std::vector<ChannelQuantityInfo>& getChannelQuantityTable() {
    static const std::vector<ChannelQuantityInfo> t = makeTable();
    return t;
}

const ChannelQuantityInfo* findChannelQuantity(const std::string& name) {
    for (const auto& q : getChannelQuantityTable())
        if (q.name == name) return &q;
    return nullptr;
}

std::string listChannelQuantities() {
    std::vector<std::string> names;
    for (const auto& q : getChannelQuantityTable()) names.push_back(q.name);
    return join(names, ", ");
}

std::string formatChannelQuantityTable() {
    static const char* kStage[] = {"none", "position", "velocity", "acceleration"};
    std::ostringstream os;
    os << "| quantity | SI unit | what | stage | required fields | optional fields | component | measure | notes |\n"
          "|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& q : getChannelQuantityTable()) {
        std::vector<std::string> req, opt;
        const std::pair<const char*, FieldUse> fields[] = {
            {"body", q.body}, {"relative_to", q.relative_to}, {"point", q.point}, {"joint", q.joint}};
        for (const auto& [name, use] : fields)
            if (use != FieldUse::unused) (use == FieldUse::required ? req : opt).push_back(std::string("`") + name + "`");
        if (!q.components.empty()) req.push_back("`component`");
        if (!q.measures.empty()) req.push_back("`measure`");
        if (!q.cuts.empty()) opt.push_back("`cut` (" + join(q.cuts, ", ") + ")");
        os << "| `" << q.name << "` | " << q.si_unit << " | " << q.meaning << " | " << kStage[q.stage + 1] << " | "
           << join(req, ", ") << " | " << join(opt, ", ") << " | " << join(q.components, ", ") << " | "
           << join(q.measures, ", ") << " | " << q.fields_note << " |\n";
    }
    return os.str();
}

}  // namespace neckval
