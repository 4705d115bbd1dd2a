#include "pipeline/baseline.h"

#include <cmath>
#include <cstdio>
#include <map>

#include "score/iso18571.h"

namespace neckval {
using nlohmann::json;

namespace {

const char* kScoreReason =
    "ISO/TS 18571 scores move smoothly with the curves: integrator accuracy (1e-7) and libm "
    "differences change them by < 1e-4, while a 1 % change in a peak moves them by > 0.005";
const char* kTimeReason = "two output samples (0.1 ms each): a peak may move to the neighbouring sample";
const char* kValueReason =
    "0.1 % of the channel's largest magnitude: integration and output interpolation reproduce "
    "values to ~1e-5 relative; any change of model physics or data moves them further";

double getNum(const json& j) { return j.is_number() ? j.get<double>() : NAN; }

}  // namespace

json makeBaseline(const json& result, const json& previous) {
    json b;
    b["case"] = result.at("case");
    b["about"] = "Regression baseline: made by `neckval baseline " + result.at("case").get<std::string>() +
                 " --write` from a run judged correct; tolerances state their reasons.";
    // Per-channel absolute tolerance from the largest magnitude over variants.
    std::map<std::string, double> maxAbs;
    std::map<std::string, std::string> units;
    for (const auto& v : result.at("variants"))
        for (auto it = v.at("key_values").begin(); it != v.at("key_values").end(); ++it) {
            const double m = std::max(std::abs(getNum(it.value().at("max"))), std::abs(getNum(it.value().at("min"))));
            if (std::isfinite(m)) maxAbs[it.key()] = std::max(maxAbs[it.key()], m);
            units[it.key()] = it.value().at("unit");
        }
    json tol;
    tol["score_abs"] = {{"value", 0.002}, {"reason", kScoreReason}};
    tol["time_abs_ms"] = {{"value", 0.2}, {"reason", kTimeReason}};
    json ch = json::object();
    for (const auto& [name, m] : maxAbs) {
        if (!previous.is_null() && previous.contains("tolerances") && previous["tolerances"].contains("channels") &&
            previous["tolerances"]["channels"].contains(name)) {
            ch[name] = previous["tolerances"]["channels"][name];
            continue;
        }
        ch[name] = {{"abs", std::max(1e-3 * m, 1e-9)}, {"unit", units[name]}, {"reason", kValueReason}};
    }
    tol["channels"] = ch;
    b["tolerances"] = tol;
    json vars = json::object();
    for (const auto& v : result.at("variants")) {
        json jv;
        jv["ok"] = v.at("ok");
        json sc = json::object();
        for (const auto& s : v.at("scores")) {
            const auto& iso = s.at("iso18571");
            sc[s.at("channel").get<std::string>()] = {{"total", iso.at("total")}, {"corridor", iso.at("corridor")},
                                                       {"phase", iso.at("phase")}, {"magnitude", iso.at("magnitude")},
                                                       {"slope", iso.at("slope")}, {"grade", iso.at("grade")}};
        }
        jv["scores"] = sc;
        jv["key_values"] = v.at("key_values");
        json rq = json::object();
        for (const auto& r : v.at("requirements"))
            rq[r.at("id").get<std::string>()] = {{"pass", r.at("pass")}, {"value", r.at("value")}, {"unit", r.at("unit")},
                                                  {"channel", r.at("channel")}};
        jv["requirements"] = rq;
        vars[v.at("name").get<std::string>()] = jv;
    }
    b["variants"] = vars;
    return b;
}

BaselineCheck checkBaseline(const json& result, const json& expected) {
    BaselineCheck c;
    const json& tol = expected.at("tolerances");
    const double scoreTol = tol.at("score_abs").at("value");
    const double timeTol = tol.at("time_abs_ms").at("value");
    char buf[400];
    auto check = [&](bool ok, const std::string& what) {
        ++c.compared;
        if (!ok) {
            ++c.failed;
            c.pass = false;
        }
        c.lines.push_back(std::string(ok ? "ok    " : "FAIL  ") + what);
    };
    auto near = [](double a, double b, double t) {
        if (std::isnan(a) && std::isnan(b)) return true;
        return std::abs(a - b) <= t;
    };
    std::map<std::string, const json*> got;
    for (const auto& v : result.at("variants")) got[v.at("name").get<std::string>()] = &v;
    for (auto it = expected.at("variants").begin(); it != expected.at("variants").end(); ++it) {
        const std::string name = it.key();
        const json& e = it.value();
        if (!got.count(name)) {
            check(false, "variant '" + name + "' is in the baseline but was not run");
            continue;
        }
        const json& g = *got[name];
        check(g.at("ok") == e.at("ok"), name + ": simulation " + (g.at("ok").get<bool>() ? "ran" : "FAILED") +
                                            " (baseline: " + (e.at("ok").get<bool>() ? "ran" : "failed") + ")");
        if (!g.at("ok").get<bool>()) continue;
        std::map<std::string, const json*> gs;
        std::map<std::string, double> gsamples;
        for (const auto& s : g.at("scores")) {
            gs[s.at("channel").get<std::string>()] = &s.at("iso18571");
            if (s.contains("samples")) gsamples[s.at("channel").get<std::string>()] = getNum(s.at("samples"));
        }
        for (auto s = e.at("scores").begin(); s != e.at("scores").end(); ++s) {
            if (!gs.count(s.key())) {
                check(false, name + " " + s.key() + ": no score in this run");
                continue;
            }
            // The phase score moves in steps of one sample of shift (a
            // correlation peak between two samples may flip to its
            // neighbour): its tolerance grows by one step, the total's by
            // the phase weight times that step.
            const Iso18571Settings iso;
            const double samples = gsamples.count(s.key()) ? gsamples[s.key()] : 0;
            const double phaseStep = samples > 0 ? iso.kP / (iso.max_shift_fraction * samples) : 0;
            for (const char* part : {"total", "corridor", "phase", "magnitude", "slope"}) {
                const double a = getNum(gs[s.key()]->at(part)), b = getNum(s.value().at(part));
                const double t = scoreTol + (std::string(part) == "phase"   ? phaseStep
                                             : std::string(part) == "total" ? iso.w_phase * phaseStep
                                                                            : 0.0);
                std::snprintf(buf, sizeof buf, "%s %s ISO 18571 %s %.4f (baseline %.4f, tol %.4f)", name.c_str(),
                              s.key().c_str(), part, a, b, t);
                check(near(a, b, t), buf);
            }
        }
        const json& gk = g.at("key_values");
        for (auto k = e.at("key_values").begin(); k != e.at("key_values").end(); ++k) {
            if (!gk.contains(k.key())) {
                check(false, name + " " + k.key() + ": channel missing in this run");
                continue;
            }
            const double vt = tol.at("channels").at(k.key()).at("abs");
            const std::string unit = k.value().at("unit");
            for (const char* part : {"max", "min"}) {
                const double a = getNum(gk[k.key()].at(part)), b = getNum(k.value().at(part));
                std::snprintf(buf, sizeof buf, "%s %s %s %.6g %s (baseline %.6g, tol %.3g)", name.c_str(),
                              k.key().c_str(), part, a, unit.c_str(), b, vt);
                check(near(a, b, vt), buf);
                const std::string tp = std::string(part) + "_time_ms";
                const double ta = getNum(gk[k.key()].at(tp)), tb = getNum(k.value().at(tp));
                // An extreme's time is defined only to its spread (the span of
                // samples within 0.1 % of the largest magnitude of it: a plateau,
                // two near-equal peaks): the tolerance grows by it (this run's
                // or the baseline's, the larger; older baselines have none).
                const std::string sp = std::string(part) + "_spread_ms";
                double spread = gk[k.key()].contains(sp) ? getNum(gk[k.key()].at(sp)) : 0;
                if (k.value().contains(sp)) spread = std::max(spread, getNum(k.value().at(sp)));
                if (!std::isfinite(spread)) spread = 0;
                if (std::abs(b) > 10 * vt) {
                    std::snprintf(buf, sizeof buf, "%s %s %s time %.2f ms (baseline %.2f, tol %.2f)", name.c_str(),
                                  k.key().c_str(), part, ta, tb, timeTol + spread);
                    check(near(ta, tb, timeTol + spread), buf);
                }
            }
        }
        std::map<std::string, const json*> gr;
        for (const auto& r : g.at("requirements")) gr[r.at("id").get<std::string>()] = &r;
        for (auto r = e.at("requirements").begin(); r != e.at("requirements").end(); ++r) {
            if (!gr.count(r.key())) {
                check(false, name + " requirement " + r.key() + ": not checked in this run");
                continue;
            }
            const bool pa = gr[r.key()]->at("pass"), pb = r.value().at("pass");
            std::snprintf(buf, sizeof buf, "%s requirement %s: %s (baseline %s)", name.c_str(), r.key().c_str(),
                          pa ? "pass" : "fail", pb ? "pass" : "fail");
            check(pa == pb, buf);
        }
    }
    for (const auto& [name, v] : got)
        if (!expected.at("variants").contains(name)) check(false, "variant '" + name + "' has no baseline (run with --write)");
    return c;
}

}  // namespace neckval
