#include "model/requirement_kinds.h"

#include <sstream>

namespace neckval {
namespace {

using F = FieldUnit;
using R = RequirementSpec;

RequirementKindInfo kindOf(std::string kind, std::string passes_when, std::vector<RequirementFieldInfo> fields,
                           bool other_channel = false, bool direction = false) {
    RequirementKindInfo k;
    k.kind = std::move(kind);
    k.passes_when = std::move(passes_when);
    k.fields = std::move(fields);
    k.other_channel = other_channel;
    k.direction = direction;
    return k;
}

std::vector<RequirementKindInfo> makeTable() {
    const RequirementFieldInfo lo{"lo", F::channel, &R::lo, "lowest allowed maximum"},
        hi{"hi", F::channel, &R::hi, "highest allowed maximum"},
        time{"time", F::time, &R::time, "the expected time"},
        time_tol{"time_tol", F::time, &R::time_tol, "its tolerance"},
        value{"value", F::channel, &R::value, "the expected value"},
        value_tol{"value_tol", F::channel, &R::value_tol, "its tolerance"};
    std::vector<RequirementKindInfo> t;
    t.push_back(kindOf("peak_within", "lo <= max(channel) <= hi", {lo, hi}));
    t.push_back(kindOf("peak_at_most", "max(channel) <= hi", {hi}));
    t.push_back(kindOf("crossing_time", "the channel first reaches `level` within `time` +/- `time_tol`",
                       {{"level", F::channel, &R::level, "the level crossed"}, time, time_tol}, false, true));
    t.push_back(kindOf("value_at_crossing",
                       "when `other_channel` first reaches `level`, the channel is within `value` +/- `value_tol`",
                       {{"level", F::other_channel, &R::level, "the level other_channel crosses"}, value, value_tol}, true,
                       true));
    t.push_back(kindOf("peak_time", "the channel's maximum lies within `time` +/- `time_tol`", {time, time_tol}));
    t.push_back(kindOf("value_at_peak",
                       "when `other_channel` is at its maximum, the channel is within `value` +/- `value_tol`",
                       {value, value_tol}, true));
    RequirementKindInfo target = kindOf("peak_target",
                                        "the extremum with the sign of `value` lies within `value` +/- `value_tol` at `time` "
                                        "+/- `time_tol`",
                                        {value, value_tol, time, time_tol});
    target.check_values = [](const R& r) -> std::pair<std::string, std::string> {
        if (r.value == 0) return {"value", "must be non-zero: its sign selects the maximum or the minimum"};
        return {};
    };
    t.push_back(target);
    RequirementKindInfo hic = kindOf("hic_target",
                                     "the HIC of an acceleration channel (window at most `window`) within `value` +/- "
                                     "`value_tol`",
                                     {{"value", F::number, &R::value, "the expected HIC"},
                                      {"value_tol", F::number, &R::value_tol, "its tolerance"},
                                      {"window", F::time, &R::window, "the HIC's maximum window"}});
    hic.channel_si = "m/s^2";
    hic.channel_si_problem = "is not an acceleration channel";
    hic.check_values = [](const R& r) -> std::pair<std::string, std::string> {
        if (!(r.window > 0)) return {"window", "must be > 0 (the HIC's maximum window, e.g. 15 or 36 ms)"};
        return {};
    };
    t.push_back(hic);
    // A deceleration pulse's corridor, 49 CFR 572.7(c)(3)(ii): t1 where the
    // rising curve first crosses the low level, t2 where it first crosses
    // the high level, t3 where the decaying curve last crosses the high
    // level, t4 where the decaying curve first crosses the low level (after
    // t3). Read at channel class `cfc` (SAE J211-1 App. C; 0: as simulated).
    const RequirementFieldInfo low{"low_level", F::channel, &R::low_level, "the lower level (t1, t4)"},
        high{"high_level", F::channel, &R::high_level, "the upper level (t2, t3)"},
        cfc{"cfc", F::number, &R::cfc, "the channel class the pulse is read at (0: unfiltered)"},
        lo_t{"lo", F::time, &R::lo, "the shortest allowed interval"},
        hi_t{"hi", F::time, &R::hi, "the longest allowed interval"};
    auto pulseKind = [&](std::string kind, std::string passes_when, std::vector<RequirementFieldInfo> fields) {
        bool has_low = false, has_lo = false;
        for (const auto& f : fields) has_low |= f.key == "low_level", has_lo |= f.key == "lo";
        RequirementKindInfo k = kindOf(std::move(kind), std::move(passes_when), std::move(fields));
        k.check_values = [has_low, has_lo](const R& r) -> std::pair<std::string, std::string> {
            if (r.cfc != 0 && r.cfc != 60 && r.cfc != 180 && r.cfc != 600 && r.cfc != 1000)
                return {"cfc", "must be 0 (unfiltered), 60, 180, 600 or 1000 (an SAE J211 channel class)"};
            if (!(r.high_level > 0)) return {"high_level", "must be > 0 (a deceleration level)"};
            if (has_low && !(r.low_level > 0 && r.low_level < r.high_level))
                return {"low_level", "must be > 0 and below high_level"};
            if (has_lo && r.lo > r.hi) return {"hi", "must not be below lo"};
            return {};
        };
        return k;
    };
    t.push_back(pulseKind("pulse_rise",
                          "t2 - t1 <= hi: t1, t2 the first rising crossings of `low_level` and `high_level` "
                          "(572.7(c)(3))",
                          {low, high, hi_t, cfc}));
    t.push_back(pulseKind("pulse_dwell", "lo <= t3 - t2 <= hi: t3 the last falling crossing of `high_level`",
                          {high, lo_t, hi_t, cfc}));
    t.push_back(pulseKind("pulse_fall", "t4 - t3 <= hi: t4 the first falling crossing of `low_level` after t3",
                          {low, high, hi_t, cfc}));
    t.push_back(pulseKind("pulse_mean", "lo <= the channel's mean over t2..t3 <= hi",
                          {high, {"lo", F::channel, &R::lo, "the lowest allowed mean"}, {"hi", F::channel, &R::hi, "the highest allowed mean"}, cfc}));
    // 572.7(b): "The pendulum shall not reverse direction until the head's
    // center of gravity returns to the original zero time position relative
    // to the pendulum arm."
    RequirementKindInfo rev = kindOf(
        "no_reversal_before_return",
        "the channel (a speed, positive along the travel) stays >= -`value_tol` until `other_channel` first falls "
        "back to `level` after its maximum; fails if it never does inside the scoring interval (the rule cannot be "
        "checked)",
        {{"level", F::other_channel, &R::level, "other_channel's value that counts as returned"},
         {"value_tol", F::channel, &R::value_tol, "the backward speed that counts as a reversal"}},
        true);
    rev.channel_si = "m/s";
    rev.channel_si_problem = "is not a speed channel";
    rev.check_values = [](const R& r) -> std::pair<std::string, std::string> {
        if (r.value_tol < 0) return {"value_tol", "must be >= 0"};
        return {};
    };
    t.push_back(rev);
    return t;
}

}  // namespace

const std::vector<RequirementKindInfo>& getRequirementKindTable() {
    static const std::vector<RequirementKindInfo> t = makeTable();
    return t;
}

const RequirementKindInfo* findRequirementKind(const std::string& kind) {
    for (const auto& k : getRequirementKindTable())
        if (k.kind == kind) return &k;
    return nullptr;
}

std::string listRequirementKinds() {
    const auto& t = getRequirementKindTable();
    std::string s;
    for (size_t i = 0; i < t.size(); ++i) s += (i == 0 ? "" : i + 1 == t.size() ? " or "
                                                                                : ", ") +
                                               t[i].kind;
    return s;
}

std::string formatRequirementKindTable() {
    std::ostringstream os;
    os << "| kind | passes when | fields |\n|---|---|---|\n";
    const RequirementKindInfo* last_direction = nullptr;
    for (const auto& k : getRequirementKindTable())
        if (k.direction) last_direction = &k;
    for (const auto& k : getRequirementKindTable()) {
        os << "| `" << k.kind << "` | " << k.passes_when << " | ";
        std::string f;
        if (k.other_channel) f = "`other_channel`";
        for (const auto& x : k.fields) {
            const char* u = x.unit == FieldUnit::channel         ? "channel unit"
                            : x.unit == FieldUnit::other_channel ? "other_channel's unit"
                            : x.unit == FieldUnit::time          ? "time"
                                                                 : "number";
            f += (f.empty() ? "`" : ", `") + x.key + "` (" + u + ")";
        }
        if (k.direction) f += ", `direction`";
        os << f << " |\n";
        if (&k == last_direction)
            os << "| (both crossings) | `direction = \"falling\"`: the first crossing back down through `level` after the "
                  "channel's maximum (a table row on the way back, e.g. 572.7(b)'s 60 deg at 75 ms) | `direction` (default "
                  "`rising`) |\n";
    }
    return os.str();
}

}  // namespace neckval
