// The effect catalog: named model extensions the diagnosis can try.
//
// Each effect is a ModelSpec edit (a time-varying parameter, a different
// joint law shape, an added mass, a structural variant) or an edit of the
// simulated channels (a time shift, gravity in or out of an accelerometer
// reading), with a few parameters and their bounds. None touches Simbody:
// the diagnosis edits a ModelSpec and asks for a Series.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "model/series.h"
#include "model/spec.h"

namespace neckval {

struct EffectParam {
    std::string name, unit, meaning;  // unit of the value as fitted and reported
    double lo = 0, hi = 0;            // in `unit`
    bool log_scale = false;           // searched in log space
    double start = NAN;               // a typical value to start the search from (NaN: the middle)
    double none = NAN;                // on the parameter that measures the effect's size: the value
                                      // at which the effect vanishes (a ratio 1, a mass 0); else NaN
};

// The error of a fitted size parameter relative to the size of the hidden
// effect, |fitted - hidden| / |hidden - none|: a stiffness that decays to
// 0.8 % or to 1.5 % of itself has lost 99.2 % or 98.5 %, a 0.7 % error in
// what the decay did, not the 88 % the raw ratios differ by. NaN for a
// parameter that does not measure a size (an onset, a shape).
double calcSizeError(const EffectParam& p, double fitted, double hidden);

struct EffectInfo {
    std::string id, title;
    std::string cause;   // the named cause in plain words
    std::string needs;   // what a case must have for it to apply
};

const std::vector<EffectInfo>& getEffectCatalog();
const EffectInfo& findEffect(const std::string& id);  // throws listing the ids

// Parameters of `id` for this case (bounds depend on the case's interval
// and nominal values). Empty `why_not` when applicable.
std::vector<EffectParam> findEffectParams(const std::string& id, const CaseSpec& cs,
                                          const ModelSpec& base, std::string* why_not);

// A model (and channel set, and output time shift) with the effect applied.
struct EffectedModel {
    ModelSpec model;
    std::vector<ChannelSpec> channels;
    std::string variant;  // a structural effect may switch to a variant's model
    double time_shift = 0;  // s; simulated channels are read at t - time_shift
};
EffectedModel applyEffect(const std::string& id, const std::vector<double>& values, const CaseSpec& cs,
                          const ModelSpec& base);

// Calibration parameters (the case's [[diagnosis.free]], or stiffness and
// damping scales on the effect joints when none are declared).
std::vector<FreeParamSpec> findFreeParams(const CaseSpec& cs, const ModelSpec& base);
void applyFreeParams(ModelSpec& m, const ModelSpec& nominal, const std::vector<FreeParamSpec>& fp,
                     const std::vector<double>& x);

// Joints the effects act on (the case's diagnosis.joints, or all with laws).
std::vector<std::string> findEffectJoints(const CaseSpec& cs, const ModelSpec& m);

}  // namespace neckval
