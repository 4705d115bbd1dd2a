#include "io/spec_io.h"
#include "model/suggest.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "io/csv.h"
#include "io/param_range.h"
#include "io/peer_scores.h"
#include "io/param_set.h"
#include "io/toml_fields.h"
#include "io/units.h"
#include "model/channel_quantities.h"
#include "model/requirement_kinds.h"
#include "model/force_laws.h"
#include "model/spatial_laws.h"

namespace fs = std::filesystem;

namespace neckval {
namespace {

const std::set<std::string> kProvenanceKinds = {"measured", "published", "stated", "derived",
                                                "assumed", "calibrated", "reconstructed",
                                                "model_result", "setting"};

Provenance readProvenance(const TomlTable& t) {
    Provenance p;
    p.kind = t.str("kind");
    if (!kProvenanceKinds.count(p.kind))
        t.fail("kind", "'" + p.kind +
                           "'; expected one of: measured, published, stated, derived, "
                           "assumed, calibrated, reconstructed, model_result, setting");
    p.source = t.str("source");
    if (p.source.empty()) t.fail("source", "is empty; say where the number came from");
    return p;
}

// A quantity: { value = 35.0 | [..], unit = "in-lb/deg", kind = "...", source = "..." }
// optionally with of_time = { kind = "ramp"|"decay"|"piecewise", ... }.
Param readParam(const TomlTable& parent, const std::string& key, const std::string& si_unit,
                size_t size, bool provenance_required = true) {
    const TomlTable q = parent.sub(key);
    q.allowOnly({"value", "unit", "kind", "source", "of_time"});
    Param p;
    p.si_unit = si_unit;
    p.unit = q.str("unit");
    Unit u;
    try {
        u = parseUnitExpecting(p.unit, si_unit);
    } catch (const std::invalid_argument& e) {
        q.fail("unit", e.what());
    }
    p.value = q.numbers("value");
    if (size != 0 && p.value.size() != size)
        q.fail("value", "has " + std::to_string(p.value.size()) + " numbers; expected " +
                            (size == 1 ? std::string("a single number") : std::to_string(size)));
    for (double& v : p.value) v *= u.to_si;
    if (provenance_required || q.has("kind") || q.has("source"))
        p.origin = readProvenance(q);
    else
        p.origin = {"setting", "run setting"};
    if (q.has("of_time")) {
        const TomlTable f = q.sub("of_time");
        f.allowOnly({"kind", "end_value", "t0", "tau", "rate", "times", "values", "time_unit"});
        TimeFunction tf;
        tf.kind = f.str("kind");
        double ts = 1.0;
        try {
            ts = parseUnitExpecting(f.str("time_unit"), "s").to_si;
        } catch (const std::invalid_argument& e) {
            f.fail("time_unit", e.what());
        }
        if (tf.kind == "ramp" || tf.kind == "decay") {
            tf.end_value = f.num("end_value") * u.to_si;
            tf.t0 = f.num("t0") * ts;
            if (tf.kind == "ramp" && !(tf.t0 > 0)) f.fail("t0", "must be > 0 for a ramp");
            if (tf.kind == "decay") {
                // tau, or its inverse `rate` (per time_unit) where a source prints the rate.
                if (f.has("tau") == f.has("rate")) f.fail("tau", "give exactly one of tau and rate for a decay");
                tf.tau = f.has("tau") ? f.num("tau") * ts : ts / f.num("rate");
                if (!(tf.tau > 0) || !std::isfinite(tf.tau)) f.fail(f.has("tau") ? "tau" : "rate", "must be > 0");
            }
        } else if (tf.kind == "piecewise") {
            tf.times = f.numbers("times");
            tf.values = f.numbers("values");
            if (tf.times.size() != tf.values.size() || tf.times.size() < 2)
                f.fail("times", "times and values must have the same length, at least 2");
            for (size_t i = 0; i < tf.times.size(); ++i) {
                tf.times[i] *= ts;
                tf.values[i] *= u.to_si;
                if (i && !(tf.times[i] > tf.times[i - 1])) f.fail("times", "must strictly increase");
            }
        } else if (tf.kind != "constant") {
            f.fail("kind", "'" + tf.kind + "'; expected constant, ramp, decay or piecewise");
        }
        p.of_time = tf;
    }
    return p;
}

double readSetting(const TomlTable& t, const std::string& key, const std::string& si_unit,
                   double def) {
    if (!t.has(key)) return def;
    return readParam(t, key, si_unit, 1, false).scalar();
}

void readLawParams(const TomlTable& t, const std::string& type, const std::string& joint,
                   ParamMap& out, bool all_required, const std::set<std::string>& extra_keys) {
    std::set<std::string> allowed = extra_keys;
    for (const auto& info : lawParamInfo(type)) allowed.insert(info.name);
    t.allowOnly(allowed);
    for (const auto& info : lawParamInfo(type)) {
        if (!t.has(info.name)) {
            if (all_required && info.required)
                t.fail(info.name, "missing; expected " + info.meaning + " [" + info.si_unit + "]");
            continue;
        }
        Param p = readParam(t, info.name, info.si_unit, 1);
        if (all_required && out.count(joint + "." + info.name))
            t.fail(info.name, "'" + joint + "." + info.name + "' is already set by another law on joint " + joint);
        // Rates and angles that divide, and coefficients with a physical range.
        if (const std::string bad = info.findProblem(p.scalar()); !bad.empty()) t.fail(info.name, bad);
        out[joint + "." + info.name] = p;
    }
}

// One [[law]] table (the model's, or a variant's [[variant.NAME.add_law]]):
// its joint, type, coordinate and all required parameters, into `params`
// (which must not already hold a parameter of that joint and name).
// A relative_rotation law (rotational_stop) acts between two bodies: it has
// `name` (its parameters' prefix, neither a joint's nor a body's name),
// `body` and `relative_to` instead of `joint`, and no coordinate.
JointLawSpec readJointLaw(const TomlTable& l, const std::set<std::string>& jointNames,
                          const std::set<std::string>& bodyNames, ParamMap& params) {
    JointLawSpec ls;
    ls.type = l.str("type");
    try {
        findJointLaw(ls.type);
    } catch (const std::invalid_argument& e) {
        l.fail("type", e.what());
    }
    if (findJointLaw(ls.type).coordinate == "relative_rotation") {
        l.allowOnly({"name", "type", "description", "body", "relative_to", "axis", "stop_angle", "stop_k", "stop_h"});
        ls.joint = l.str("name");
        if (jointNames.count(ls.joint) || bodyNames.count(ls.joint))
            l.fail("name", "'" + ls.joint + "' is a joint or body name; expected the contact's own name");
        ls.body = l.str("body");
        ls.relative_to = l.str("relative_to");
        if (!bodyNames.count(ls.body)) l.fail("body", "'" + ls.body + "' names no body");
        if (!bodyNames.count(ls.relative_to)) l.fail("relative_to", "'" + ls.relative_to + "' names no body");
        if (ls.body == ls.relative_to) l.fail("relative_to", "'" + ls.relative_to + "' is the body itself; expected another body");
        ls.axis = l.has("axis") ? l.str("axis") : "y";
        if (ls.axis != "x" && ls.axis != "y" && ls.axis != "z") l.fail("axis", "'" + ls.axis + "'; expected x, y or z");
        readLawParams(l, ls.type, ls.joint, params, true, {"name", "type", "description", "body", "relative_to", "axis"});
        return ls;
    }
    ls.joint = l.str("joint");
    if (!jointNames.count(ls.joint)) l.fail("joint", "'" + ls.joint + "' names no joint");
    ls.coordinate = l.str("coordinate", false);
    if (!ls.coordinate.empty() && ls.coordinate != "rotation_x" && ls.coordinate != "rotation_z")
        l.fail("coordinate", "'" + ls.coordinate + "'; expected rotation_x or rotation_z (a bushing6's phi_x or phi_z), or none");
    if (!ls.coordinate.empty() && findJointLaw(ls.type).coordinate != "rotation")
        l.fail("coordinate", "a " + ls.coordinate + " needs a rotation law; " + ls.type + " acts on a translation");
    readLawParams(l, ls.type, ls.joint, params, true, {"joint", "type", "description", "coordinate"});
    return ls;
}

// [muscle_active] (model/muscle_hill.h): the contractile element of every
// muscle, "muscle.active.<key>"; `enabled` 0 builds the passive muscles
// alone; stretch_gain 0 leaves the stretch reflex off, vestibular_gain 0 the vestibular drive. [initial_state] equilibrium = 1: start from the static equilibrium
// under gravity (model/equilibrium.h).
void readActiveMuscleParts(const TomlTable& top, ModelSpec& m, bool anyMuscle) {
    struct Key {
        const char *name, *si;
        double lo, hi;
    };
    static const Key keys[] = {{"enabled", "1", 0, 1}, {"sigma_max", "N/m^2", 0, 1e7}, {"gamma", "1", 1e-3, 10}, {"v_max", "1/s", 0.1, 100}, {"Af", "1", 1e-3, 10}, {"Flen", "1", 1, 10}, {"tau_act", "s", 1e-4, 1}, {"tau_deact", "s", 1e-4, 1}, {"bracing", "1", 0, 1}, {"reflex", "1", 0, 1}, {"onset", "s", 0, 10}, {"delay", "s", 0, 10}, {"stretch_gain", "1", 0, 100}, {"stretch_delay", "s", 1e-4, 1}, {"stretch_stages", "1", 1, 20}, {"stretch_threshold", "1", 0, 1}, {"vestibular_gain", "s^2/m", 0, 10}, {"vestibular_delay", "s", 1e-4, 1}, {"vestibular_stages", "1", 1, 20}, {"vestibular_threshold", "m/s^2", 0, 1e4}};
    if (top.has("muscle_active")) {
        const TomlTable t = top.sub("muscle_active");
        if (!anyMuscle) t.fail("enabled", "an active part needs [[muscle]] elements");
        std::set<std::string> allowed;
        for (const Key& k : keys) allowed.insert(k.name);
        t.allowOnly(allowed);
        for (const Key& k : keys) {
            Param p = readParam(t, k.name, k.si, 1);
            if (!(p.scalar() >= k.lo && p.scalar() <= k.hi))
                t.fail(k.name, "must lie in [" + std::to_string(k.lo) + ", " + std::to_string(k.hi) + "] " + k.si);
            if ((std::string(k.name) == "stretch_stages" || std::string(k.name) == "vestibular_stages") &&
                p.scalar() != std::round(p.scalar()))
                t.fail(k.name, "must be a whole number of delay stages");
            m.params[std::string("muscle.active.") + k.name] = p;
        }
    }
    if (top.has("initial_state")) {
        const TomlTable t = top.sub("initial_state");
        t.allowOnly({"equilibrium"});
        m.params["initial_state.equilibrium"] = readParam(t, "equilibrium", "1", 1);
    }
}

// Seed 002's spatial parts (model/builder_spatial.h). [element6_defaults]
// holds every parameter of intervertebralParamInfo() but A; each
// [[element6]] names a bushing6 joint, gives its A and may override any
// default; all are stored per joint as "<joint>.<name>" so a variant can set
// one joint's value. [muscle_law] k, a, cap_fraction; each [[muscle]] has
// origin_body/origin, insertion_body/insertion, area, and mirror = true adds
// the twin with y negated (names "<name>.L" as given, "<name>.R" mirrored).
void readSpatialParts(const TomlTable& top, ModelSpec& m, const std::set<std::string>& jointNames,
                      const std::set<std::string>& bodyNames) {
    std::set<std::string> names;
    for (const auto& i : intervertebralParamInfo()) names.insert(i.name);
    const bool anyElement = top.has("element6");
    const TomlTable def = top.sub("element6_defaults", anyElement);
    std::set<std::string> defKeys = names;
    defKeys.erase("A");
    if (anyElement) def.allowOnly(defKeys);
    for (const TomlTable& e : top.arrayOfTables("element6", false)) {
        std::set<std::string> keys = names;
        keys.insert({"joint", "description"});
        e.allowOnly(keys);
        const std::string j = e.str("joint");
        if (!jointNames.count(j)) e.fail("joint", "'" + j + "' names no joint");
        const BodySpec* b = m.bodyByJoint(j);
        if (b->joint != "bushing6") e.fail("joint", "'" + j + "' is a " + b->joint + " joint; a 6x6 element needs bushing6");
        for (const auto& i : intervertebralParamInfo()) {
            const bool own = e.has(i.name);
            if (!own && i.name == "A") e.fail("A", "missing; expected the level factor A [1]");
            if (!own && !def.has(i.name)) def.fail(i.name, "missing; expected " + i.meaning + " [" + i.si_unit + "]");
            Param p = readParam(own ? e : def, i.name, i.si_unit, 1);
            if (p.scalar() < 0 && i.name.size() == 3 && i.name[0] == 'd')
                (own ? e : def).fail(i.name, "damping must be >= 0");
            m.params[j + "." + i.name] = p;
        }
        m.elements6.push_back(j);
    }
    const bool anyMuscle = top.has("muscle");
    const TomlTable law = top.sub("muscle_law", anyMuscle);
    if (anyMuscle) {
        law.allowOnly({"k", "a", "cap_fraction"});
        m.params["muscle.k"] = readParam(law, "k", "N/m^2", 1);
        m.params["muscle.a"] = readParam(law, "a", "1", 1);
        if (!(m.params["muscle.a"].scalar() > 0)) law.fail("a", "strain asymptote must be > 0");
        m.params["muscle.cap_fraction"] = readParam(law, "cap_fraction", "1", 1);
        const double cf = m.params["muscle.cap_fraction"].scalar();
        if (!(cf > 0 && cf < 1)) law.fail("cap_fraction", "must lie in (0, 1)");
    }
    readActiveMuscleParts(top, m, anyMuscle);
    std::set<std::string> muscleNames;
    for (const TomlTable& t : top.arrayOfTables("muscle", false)) {
        t.allowOnly({"name", "origin_body", "origin", "insertion_body", "insertion", "area", "mirror", "description"});
        MuscleSpec ms;
        const std::string name = t.str("name");
        ms.origin_body = t.str("origin_body");
        ms.insertion_body = t.str("insertion_body");
        for (const auto& [k, bn] : {std::pair<std::string, std::string>{"origin_body", ms.origin_body},
                                    {"insertion_body", ms.insertion_body}})
            if (!bodyNames.count(bn) || bn == "ground") t.fail(k, "'" + bn + "' is not a body of the model");
        const Param o = readParam(t, "origin", "m", 3), in = readParam(t, "insertion", "m", 3);
        const Param area = readParam(t, "area", "m^2", 1);
        if (!(area.scalar() > 0)) t.fail("area", "must be > 0");
        const bool mirror = t.boolean("mirror", false);
        for (int side = 0; side < (mirror ? 2 : 1); ++side) {
            ms.name = mirror ? name + (side ? ".R" : ".L") : name;
            if (!muscleNames.insert(ms.name).second) t.fail("name", "'" + ms.name + "' is used twice");
            Param po = o, pi = in;
            if (side) {
                po.value[1] = -po.value[1];
                pi.value[1] = -pi.value[1];
                po.origin.source += " (mirrored: y negated)";
                pi.origin.source += " (mirrored: y negated)";
            }
            m.params["muscle." + ms.name + ".origin"] = po;
            m.params["muscle." + ms.name + ".insertion"] = pi;
            m.params["muscle." + ms.name + ".area"] = area;
            m.muscles.push_back(ms);
        }
    }
}

}  // namespace

ModelSpec loadModel(const std::string& path) {
    const toml::table root = parseTomlFile(path);
    const TomlTable top(root, path, "");
    top.allowOnly({"model", "body", "law", "element6_defaults", "element6", "muscle_law", "muscle", "muscle_active",
                   "initial_state"});
    ModelSpec m;
    m.path = path;
    const TomlTable mt = top.sub("model");
    mt.allowOnly({"id", "title", "description", "frame", "gravity", "source"});
    m.id = mt.str("id");
    m.title = mt.str("title");
    m.description = mt.str("description", false);
    m.frame_convention = mt.str("frame");
    m.params["gravity"] = readParam(mt, "gravity", "m/s^2", 3);

    std::set<std::string> names = {"ground"}, jointNames;
    for (const TomlTable& b : top.arrayOfTables("body", true)) {
        b.allowOnly({"name", "parent", "joint", "joint_name", "description", "mass", "com",
                     "inertia", "p_parent", "p_child", "q0", "axis", "x0", "locked", "points",
                     "rest_angle_y", "inertia_products"});
        BodySpec bs;
        bs.name = b.str("name");
        if (names.count(bs.name)) b.fail("name", "'" + bs.name + "' is used twice");
        bs.parent = b.str("parent");
        if (!names.count(bs.parent))
            b.fail("parent", "'" + bs.parent + "' is not ground or an earlier body");
        bs.joint = b.str("joint");
        if (bs.joint != "pin" && bs.joint != "weld" && bs.joint != "slider" && bs.joint != "pin_slider" &&
            bs.joint != "bushing6")
            b.fail("joint", "'" + bs.joint +
                                "'; expected pin (about z), slider (along axis), "
                                "pin_slider (pin, then slide along the rotated axis), bushing6 (6 dof) or weld");
        bs.joint_name = b.str("joint_name");
        if (!jointNames.insert(bs.joint_name).second)
            b.fail("joint_name", "'" + bs.joint_name + "' is used twice");
        bs.description = b.str("description", false);
        const std::string pre = bs.name + ".";
        m.params[pre + "mass"] = readParam(b, "mass", "kg", 1);
        if (!(m.params[pre + "mass"].scalar() > 0)) b.fail("mass", "must be > 0 kg");
        m.params[pre + "com"] = readParam(b, "com", "m", 3);
        m.params[pre + "inertia"] = readParam(b, "inertia", "kg m^2", 0);
        const auto& in = m.params[pre + "inertia"].value;
        if (in.size() != 1 && in.size() != 3)
            b.fail("inertia", "expected Izz (planar) or [Ixx, Iyy, Izz] principal about the com");
        for (double v : in)
            if (!(v > 0)) b.fail("inertia", "moments of inertia must be > 0");
        m.params[pre + "p_parent"] = readParam(b, "p_parent", "m", 3);
        m.params[pre + "p_child"] = readParam(b, "p_child", "m", 3);
        const bool rot = bs.joint == "pin" || bs.joint == "pin_slider";
        const bool slide = bs.joint == "slider" || bs.joint == "pin_slider";
        if (rot) m.params[pre + "q0"] = readParam(b, "q0", "rad", 1);
        else if (b.has("q0")) b.fail("q0", "only a pin or pin_slider joint has an initial angle");
        if (slide) {
            m.params[pre + "axis"] = readParam(b, "axis", "1", 3);
            const auto& ax = m.params[pre + "axis"].value;
            const double n = std::sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
            if (!(std::abs(n - 1) < 1e-9)) b.fail("axis", "must be a unit vector (its length is " + std::to_string(n) + ")");
            if (b.has("x0")) m.params[pre + "x0"] = readParam(b, "x0", "m", 1);
        } else {
            if (b.has("axis")) b.fail("axis", "only a slider or pin_slider joint has a slide axis");
            if (b.has("x0")) b.fail("x0", "only a slider or pin_slider joint has an initial slide");
        }
        if (bs.joint == "bushing6" || (bs.joint == "weld" && b.has("rest_angle_y")))
            m.params[pre + "rest_angle_y"] = readParam(b, "rest_angle_y", "rad", 1);
        else if (b.has("rest_angle_y")) b.fail("rest_angle_y", "only a bushing6 or weld joint has a rest angle about y");
        if (b.has("inertia_products")) {  // [Ixy, Ixz, Iyz] of the inertia tensor about the com
            if (bs.joint != "bushing6" && !b.has("rest_angle_y"))
                b.fail("inertia_products", "only read for bushing6 bodies and welds with rest_angle_y (3-D models)");
            m.params[pre + "inertia_products"] = readParam(b, "inertia_products", "kg m^2", 3);
        }
        for (const auto& c : b.strings("locked")) {
            if (!((c == "rotation" && rot) || (c == "translation" && slide)))
                b.fail("locked", "'" + c + "'; a " + bs.joint + " joint can lock: " +
                                     (rot && slide ? "rotation, translation" : rot ? "rotation"
                                                                           : slide ? "translation"
                                                                                   : "nothing"));
            bs.locked.push_back(c);
        }
        if (b.has("points")) {
            const TomlTable pts = b.sub("points");
            for (const auto& k : pts.keys()) {
                m.params[pre + "point." + k] = readParam(pts, k, "m", 3);
                bs.points.push_back(k);
            }
        }
        names.insert(bs.name);
        m.bodies.push_back(bs);
    }
    for (const TomlTable& l : top.arrayOfTables("law", false))
        m.laws.push_back(readJointLaw(l, jointNames, names, m.params));
    readSpatialParts(top, m, jointNames, names);
    return m;
}

namespace {

ChannelSpec readChannel(const TomlTable& c) {
    c.allowOnly({"name", "quantity", "unit", "body", "relative_to", "point", "joint",
                 "component", "sign", "compare", "convention", "measure", "cut"});
    ChannelSpec ch;
    ch.name = c.str("name");
    ch.quantity = c.str("quantity");
    const ChannelQuantityInfo* q = findChannelQuantity(ch.quantity);
    if (!q) c.fail("quantity", "'" + ch.quantity + "'; expected one of: " + listChannelQuantities());
    ch.si_unit = q->si_unit;
    ch.unit = c.str("unit");
    try {
        parseUnitExpecting(ch.unit, ch.si_unit);
    } catch (const std::invalid_argument& e) {
        c.fail("unit", e.what());
    }
    // The fields the quantity's table entry reads: required ones present,
    // unused ones absent, component and measure from its lists.
    auto field = [&](const char* key, FieldUse use) {
        if (use == FieldUse::unused && c.has(key)) c.fail(key, "not used by quantity " + q->name);
        return c.str(key, use == FieldUse::required);
    };
    auto choice = [&](const char* key, const std::vector<std::string>& allowed) {
        if (allowed.empty()) return field(key, FieldUse::unused);
        const std::string v = c.str(key);
        for (const auto& a : allowed)
            if (v == a) return v;
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        c.fail(key, "'" + v + "' for " + q->name + "; expected one of: " + list);
        return v;
    };
    ch.body = field("body", q->body);
    ch.relative_to = field("relative_to", q->relative_to);
    ch.point = field("point", q->point);
    ch.joint = field("joint", q->joint);
    ch.component = choice("component", q->components);
    ch.measure = choice("measure", q->measures);
    if (q->cuts.empty())
        field("cut", FieldUse::unused);
    else
        ch.cut = c.has("cut") ? choice("cut", q->cuts) : q->cuts.front();
    ch.sign = c.num("sign", false, 1.0);
    if (ch.sign != 1.0 && ch.sign != -1.0) c.fail("sign", "expected 1 or -1");
    ch.compare = c.boolean("compare", true);
    ch.convention = c.str("convention");
    return ch;
}

}  // namespace

namespace {

std::vector<std::string> splitList(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string j; std::getline(ss, j, ',');) {
        while (!j.empty() && j.front() == ' ') j.erase(j.begin());
        while (!j.empty() && j.back() == ' ') j.pop_back();
        if (!j.empty()) out.push_back(j);
    }
    return out;
}

// [[...free]] under t ([diagnosis] or a variant): the parameters a fit may
// change, each a scale on nominal values or a value in the parameters' unit.
// `extra`: parameters a variant's added laws bring (they may be free too).
std::vector<FreeParamSpec> readFreeParams(const TomlTable& t, const CaseSpec& cs, const ParamMap& extra = {}) {
    std::vector<FreeParamSpec> out;
    for (const TomlTable& f : t.arrayOfTables("free", false)) {
        f.allowOnly({"name", "mode", "params", "lo", "hi"});
        FreeParamSpec fp;
        fp.name = f.str("name");
        fp.mode = f.str("mode");
        fp.params = splitList(f.str("params"));
        if (fp.params.empty()) f.fail("params", "empty; expected a comma-separated list of model parameters");
        for (const auto& p : fp.params) {
            const Param* found = nullptr;
            if (const auto it = cs.model.params.find(p); it != cs.model.params.end()) found = &it->second;
            if (const auto it = extra.find(p); !found && it != extra.end()) found = &it->second;
            if (!found || found->value.size() != 1)
                f.fail("params", "'" + p + "' is not a scalar parameter of model " + cs.model.id +
                                     (extra.empty() ? "" : " or of this variant's added laws"));
            fp.si_unit = found->si_unit;
        }
        if (fp.mode == "scale") {
            fp.lo = f.num("lo");
            fp.hi = f.num("hi");
            fp.unit = "1";
        } else if (fp.mode == "value") {
            const Param lo = readParam(f, "lo", fp.si_unit, 1, false), hi = readParam(f, "hi", fp.si_unit, 1, false);
            fp.lo = lo.scalar();
            fp.hi = hi.scalar();
            fp.unit = lo.unit;
        } else {
            f.fail("mode", "'" + fp.mode + "'; expected scale (a factor on the nominal values) or value");
        }
        if (!(fp.hi > fp.lo)) f.fail("hi", "must be above lo");
        out.push_back(fp);
    }
    return out;
}

// [diagnosis]: free parameters and what the effects act on (docs/case-format.md).
void readDiagnosis(const TomlTable& d, CaseSpec& cs) {
    d.allowOnly({"free", "joints", "upper_joint", "head_body", "noise_db", "min_change", "axial_compliance_variant",
                 "axial_compliance_free", "stiffness_params", "damping_params", "base_rotation", "bending_axis"});
    for (const char* key : {"stiffness_params", "damping_params"}) {
        auto& list = std::string(key) == "stiffness_params" ? cs.diagnosis.stiffness_params : cs.diagnosis.damping_params;
        list = splitList(d.str(key, false));
        for (const auto& p : list)
            if (!cs.model.params.count(p)) d.fail(key, "'" + p + "' is not a parameter of model " + cs.model.id);
    }
    DiagnosisSpec& ds = cs.diagnosis;
    ds.joints = splitList(d.str("joints", false));
    for (const auto& j : ds.joints)
        if (!cs.model.bodyByJoint(j)) d.fail("joints", "'" + j + "' names no joint of model " + cs.model.id);
    ds.upper_joint = d.str("upper_joint", false);
    if (!ds.upper_joint.empty() && !cs.model.bodyByJoint(ds.upper_joint))
        d.fail("upper_joint", "'" + ds.upper_joint + "' names no joint of model " + cs.model.id);
    ds.head_body = d.str("head_body", false, "head");
    ds.bending_axis = d.str("bending_axis", false);
    if (!ds.bending_axis.empty() && ds.bending_axis != "x" && ds.bending_axis != "y" && ds.bending_axis != "z")
        d.fail("bending_axis", "'" + ds.bending_axis + "'; expected x (lateral bending), y (flexion) or z (axial rotation)");
    if (!ds.bending_axis.empty() && cs.model.elements6.empty())
        d.fail("bending_axis", "model " + cs.model.id + " has no 6x6 elements to bend");
    ds.noise_db = d.num("noise_db", false, 30);
    ds.min_change = d.num("min_change", false, 0.02);
    if (!(ds.min_change >= 0 && ds.min_change < 1)) d.fail("min_change", "expected a fraction of the channel RMS in [0, 1)");
    ds.structural_axial = d.str("axial_compliance_variant", false);
    ds.structural_free = splitList(d.str("axial_compliance_free", false));
    if (!ds.structural_axial.empty()) {
        try {
            cs.variant(ds.structural_axial);
        } catch (const std::invalid_argument& e) {
            d.fail("axial_compliance_variant", e.what());
        }
    }
    if (d.has("base_rotation")) {
        const TomlTable brt = d.sub("base_rotation");
        const TomlTable* br = &brt;
        br->allowOnly({"file", "column", "pivot"});
        const std::string path = (fs::path(cs.dir) / br->str("file")).lexically_normal().string();
        const CsvTable t = readCsv(path);
        const CsvColumn& a = t.column(br->str("column"));
        try {
            parseUnitExpecting(a.unit.text, "rad/s^2");
        } catch (const std::invalid_argument& e) {
            br->fail("column", e.what());
        }
        ds.base_rotation_t = t.time();
        ds.base_rotation_accel = a.values;
        ds.base_rotation_pivot = br->str("pivot");
        ds.base_rotation_source = br->str("file") + ", column " + a.name;
        const BodySpec* pb = nullptr;
        for (const auto& b : cs.model.bodies)
            if (b.name == ds.base_rotation_pivot) pb = &b;
        if (!pb) br->fail("pivot", "'" + ds.base_rotation_pivot + "' names no body of model " + cs.model.id);
    }
    ds.free = readFreeParams(d, cs);
}

}  // namespace

namespace {
// "dir/*.csv": every matching file (relative to the case folder), sorted;
// a '*' in the file name only. None is an error.
std::vector<std::string> globFiles(const TomlTable& t, const std::string& key, const std::string& case_dir) {
    const std::string pat = t.str(key);
    const fs::path pp(pat);
    const std::string fname = pp.filename().string();
    const auto star = fname.find('*');
    const fs::path dir = fs::path(case_dir) / pp.parent_path();
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) t.fail(key, "'" + pat + "': folder " + dir.string() + " not found");
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string n = e.path().filename().string();
        const bool match = star == std::string::npos
                               ? n == fname
                               : n.size() >= fname.size() - 1 && n.compare(0, star, fname, 0, star) == 0 &&
                                     n.compare(n.size() - (fname.size() - star - 1), std::string::npos, fname, star + 1) == 0;
        if (match) out.push_back((pp.parent_path() / n).string());
    }
    std::sort(out.begin(), out.end());
    if (out.empty()) t.fail(key, "'" + pat + "' matches no file");
    return out;
}

// [reference] run_inputs = { files = "input/runs/*.csv", variants = [...] }:
// each run's own input, matched to the runs by file stem.
void readRunInputs(const TomlTable& ri, CaseSpec& cs) {
    ri.allowOnly({"files", "variants"});
    if (cs.reference.runs.empty()) ri.fail("files", "run inputs need [reference] runs to match");
    const std::vector<std::string> files = globFiles(ri, "files", cs.dir);
    cs.reference.run_input_variants = ri.strings("variants");
    if (cs.reference.run_input_variants.empty())
        ri.fail("variants", "missing or empty; expected the variants to drive by each run's own input");
    const auto stem = [](const std::string& f) { return fs::path(f).stem().string(); };
    for (const auto& run : cs.reference.runs) {
        std::string match;
        for (const auto& f : files)
            if (stem(f) == stem(run)) match = f;
        cs.reference.run_inputs.push_back(match);
    }
    for (const auto& f : files) {
        bool used = false;
        for (const auto& m : cs.reference.run_inputs) used = used || m == f;
        if (!used) ri.fail("files", "'" + f + "' matches no run of [reference] runs (matched by file stem)");
    }
}

InputExtraSpec readInputExtra(const TomlTable& xt, const CaseSpec& cs) {
    xt.allowOnly({"motion", "file", "column", "axis", "pivot", "variants", "sign_convention", "provenance"});
    if (cs.input.kind != "translational")
        xt.fail("motion", "further base motions need a translational [input] (the base on a slider)");
    InputExtraSpec x;
    x.motion = xt.str("motion");
    if (x.motion == "translation") {
        if (xt.has("pivot")) xt.fail("pivot", "a translation has no pivot");
        x.axis = xt.numbers("axis");
        const double n = x.axis.size() == 3 ? std::sqrt(x.axis[0] * x.axis[0] + x.axis[1] * x.axis[1] + x.axis[2] * x.axis[2]) : 0;
        if (std::abs(n - 1) > 1e-9) xt.fail("axis", "expected a unit vector [x, y, z] in the lab frame");
        const auto& a = cs.model.params.at(cs.model.bodies.front().name + ".axis").value;
        if (std::abs(a[0] * x.axis[0] + a[1] * x.axis[1] + a[2] * x.axis[2]) > 1e-9)
            xt.fail("axis", "must be orthogonal to the main slide's axis (the base's axis)");
    } else if (x.motion == "rotation_y" || x.motion == "rotation") {
        if (x.motion == "rotation_y" && xt.has("axis")) xt.fail("axis", "rotation_y turns about lab y; it takes a pivot, not an axis");
        if (x.motion == "rotation") {
            x.axis = xt.numbers("axis");
            const double n = x.axis.size() == 3 ? std::sqrt(x.axis[0] * x.axis[0] + x.axis[1] * x.axis[1] + x.axis[2] * x.axis[2]) : 0;
            // 1e-3: an axis written to 4 decimals; normalised here.
            if (std::abs(n - 1) > 1e-3) xt.fail("axis", "expected a unit vector [x, y, z] in the lab frame (the rotation's axis)");
            for (double& c : x.axis) c /= n;
        }
        x.pivot = xt.str("pivot");
        const BodySpec& base = cs.model.bodies.front();
        const BodySpec* pb = nullptr;
        for (const auto& b : cs.model.bodies)
            if (b.name == x.pivot) pb = &b;
        if (!pb || !(pb == &base || (pb->parent == base.name && pb->joint == "weld")))
            xt.fail("pivot", "'" + x.pivot + "': expected the base body '" + base.name + "' or a body welded to it");
    } else {
        xt.fail("motion", "'" + x.motion + "'; expected translation, rotation_y or rotation");
    }
    x.file = xt.str("file");
    x.column = xt.str("column");
    x.variants = xt.strings("variants");
    x.sign_convention = xt.str("sign_convention");
    x.origin = readProvenance(xt.sub("provenance"));
    try {
        loadInputExtra(x, cs);
    } catch (const CsvError& e) {
        xt.fail("file", e.what());
    }
    return x;
}
}  // namespace

// [injury] (model/spec.h InjurySpec): channel names checked against the
// case's channels, their SI units and, for Nij, the load components it needs.
static void readInjury(const TomlTable& t, CaseSpec& cs) {
    t.allowOnly({"head_accel", "upper_neck", "nij", "nij_label", "condyle_offset", "note"});
    InjurySpec& in = cs.injury;
    in.present = true;
    auto channelOf = [&](const std::string& name) -> const ChannelSpec* {
        for (const auto& c : cs.channels)
            if (c.name == name) return &c;
        return nullptr;
    };
    auto need = [&](const TomlTable& where, const std::string& key, const std::string& name, const std::string& si,
                    const char* what) {
        const ChannelSpec* c = channelOf(name);
        if (!c) where.fail(key, "'" + name + "' is not a channel of this case");
        if (c->si_unit != si)
            where.fail(key, "'" + name + "' is in " + c->si_unit + "; expected a channel in " + si + " (" + what + ")");
        return c;
    };
    in.head_accel = t.strings("head_accel");
    if (t.has("head_accel")) {
        if (in.head_accel.empty() || in.head_accel.size() > 3)
            t.fail("head_accel", "has " + std::to_string(in.head_accel.size()) +
                                     " channels; expected 1 (a resultant) or 2-3 components of the head cg acceleration");
        std::set<std::string> comps;
        for (const auto& name : in.head_accel) {
            const ChannelSpec* c = need(t, "head_accel", name, "m/s^2", "head cg acceleration");
            const bool resultant = c->component == "resultant";
            if (in.head_accel.size() == 1 && !resultant)
                t.fail("head_accel", "'" + name + "' is component " + (c->component.empty() ? "(none)" : c->component) +
                                         "; one channel must be a resultant (component = \"resultant\"), or give 2-3 components");
            if (in.head_accel.size() > 1 && (resultant || !comps.insert(c->component).second))
                t.fail("head_accel", "'" + name + "': components must be distinct x, y or z (not a resultant)");
        }
    }
    if (t.has("upper_neck")) {
        const TomlTable u = t.sub("upper_neck");
        u.allowOnly({"force_x", "force_y", "force_z", "moment_x", "moment_y"});
        for (auto [key, field] : {std::pair<const char*, std::string*>{"force_x", &in.force_x},
                                  {"force_y", &in.force_y},
                                  {"force_z", &in.force_z}}) {
            *field = u.str(key, false);
            if (!field->empty()) need(u, key, *field, "N", "an upper-neck force");
        }
        for (auto [key, field] : {std::pair<const char*, std::string*>{"moment_x", &in.moment_x},
                                  {"moment_y", &in.moment_y}}) {
            *field = u.str(key, false);
            if (!field->empty()) need(u, key, *field, "N m", "an upper-neck moment");
        }
    }
    in.note = t.str("note", false);
    in.nij = t.str("nij", false);
    if (!in.nij.empty()) {
        if (in.nij != "hybrid3-50m-inposition")
            t.fail("nij", "'" + in.nij + "'; expected hybrid3-50m-inposition (FMVSS 208 intercepts), or no nij");
        if (in.force_x.empty() || in.force_z.empty() || in.moment_y.empty())
            t.fail("nij", "needs upper_neck force_x, force_z and moment_y (Nij is sagittal)");
        in.nij_label = t.str("nij_label");
        in.condyle_offset = readParam(t, "condyle_offset", "m", 1).scalar();
        in.condyle_offset_origin = readParam(t, "condyle_offset", "m", 1).origin;
        if (!(in.condyle_offset >= 0 && in.condyle_offset < 0.1))
            t.fail("condyle_offset", "must lie in [0, 0.1) m (the load point to the occipital condyles)");
    } else {
        for (const char* k : {"nij_label", "condyle_offset"})
            if (t.has(k)) t.fail(k, "only read with nij");
    }
    if (in.head_accel.empty() && in.force_z.empty() && in.moment_x.empty() && in.moment_y.empty())
        t.fail("head_accel", "missing; [injury] needs head_accel or upper_neck channels");
}

CaseSpec loadCase(const std::string& case_dir) {
    std::error_code dirEc;
    if (!fs::exists(fs::path(case_dir) / "case.toml", dirEc)) {
        // A mistyped case folder: name the nearest case folders beside it.
        std::vector<std::string> siblings;
        fs::path given = fs::path(case_dir).lexically_normal();
        if (given.filename().empty()) given = given.parent_path();  // "cases/x/"
        const fs::path parent = given.parent_path();
        const fs::path scan = parent.empty() ? fs::path(".") : parent;
        if (fs::is_directory(scan, dirEc))
            for (const auto& e : fs::directory_iterator(scan, dirEc))
                if (fs::exists(e.path() / "case.toml")) siblings.push_back(e.path().filename().string());
        std::sort(siblings.begin(), siblings.end());
        const std::string name = given.filename().string();
        throw SpecError(case_dir + ": not a case folder (no case.toml)" + describeNearestNames(name, siblings));
    }
    CaseSpec cs;
    cs.dir = case_dir;
    cs.path = (fs::path(case_dir) / "case.toml").string();
    const toml::table root = parseTomlFile(cs.path);
    const TomlTable top(root, cs.path, "");
    top.allowOnly({"case", "input", "simulation", "scoring", "reference", "channel",
                   "requirement", "variant", "diagnosis", "xy_plot", "peer", "injury"});
    const TomlTable c = top.sub("case");
    c.allowOnly({"id", "title", "seed", "description", "model", "default_variant", "series", "severity",
                 "series_peaks"});
    cs.series = c.str("series", false);
    cs.severity = c.str("severity", !cs.series.empty());
    cs.series_peaks = c.strings("series_peaks");
    cs.id = c.str("id");
    cs.title = c.str("title");
    cs.seed = c.str("seed");
    cs.description = c.str("description", false);
    cs.model_file = c.str("model");
    const std::string modelPath = (fs::path(case_dir) / cs.model_file).lexically_normal().string();
    cs.model = loadModel(modelPath);

    const TomlTable in = top.sub("input");
    in.allowOnly({"file", "column", "kind", "drives", "radius", "initial_speed", "direction",
                  "measure", "sign_convention", "provenance", "extra", "held"});
    cs.input.file = in.str("file");
    cs.input.column = in.str("column");
    cs.input.kind = in.str("kind");
    if (cs.input.kind != "pendulum_tangential" && cs.input.kind != "translational")
        in.fail("kind", "'" + cs.input.kind + "'; expected pendulum_tangential or translational");
    cs.input.drives = in.str("drives");
    if (cs.model.bodies.empty() || cs.model.bodies.front().name != cs.input.drives)
        in.fail("drives", "'" + cs.input.drives + "' must be the model's first body");
    const BodySpec& base = cs.model.bodies.front();
    if (cs.input.kind == "pendulum_tangential") {
        if (base.joint != "pin" || base.parent != "ground")
            in.fail("kind", "pendulum_tangential drives a pin to ground; body '" + base.name + "' has a " + base.joint);
        if (in.has("measure")) in.fail("measure", "only a translational input has a measure");
        cs.input.radius = readParam(in, "radius", "m", 1).scalar();
        if (!(cs.input.radius > 0)) in.fail("radius", "must be > 0");
    } else {
        if (base.joint != "slider" || base.parent != "ground")
            in.fail("kind", "translational drives a slider to ground; body '" + base.name + "' has a " + base.joint);
        if (in.has("radius")) in.fail("radius", "a translational input has no radius");
        cs.input.measure = in.str("measure");
        if (cs.input.measure != "kinematic" && cs.input.measure != "accelerometer")
            in.fail("measure", "'" + cs.input.measure +
                                   "'; expected kinematic (d2x/dt2) or accelerometer "
                                   "(a - g along the axis: free fall reads 0)");
    }
    cs.input.initial_speed = readParam(in, "initial_speed", "m/s", 1).scalar();
    cs.input.direction = in.num("direction");
    if (cs.input.direction != 1.0 && cs.input.direction != -1.0)
        in.fail("direction", "expected 1 or -1 (sign of the pre-impact angular velocity about z)");
    cs.input.sign_convention = in.str("sign_convention");
    cs.input.origin = readProvenance(in.sub("provenance"));
    if (in.has("held")) {
        const TomlTable h = in.sub("held");
        h.allowOnly({"body", "provenance"});
        cs.input.held_body = h.str("body");
        bool known = false;
        for (const auto& b : cs.model.bodies) known = known || b.name == cs.input.held_body;
        if (!known) h.fail("body", "'" + cs.input.held_body + "' is not a body of model " + cs.model.id);
        if (cs.input.held_body == base.name) h.fail("body", "'" + cs.input.held_body + "' is the driven base; expected another body");
        cs.input.held_origin = readProvenance(h.sub("provenance"));
    }

    const TomlTable sim = top.sub("simulation", false);
    sim.allowOnly({"t_end", "output_dt", "integrator", "accuracy", "max_steps"});
    cs.sim.t_end = readSetting(sim, "t_end", "s", cs.sim.t_end);
    cs.sim.output_dt = readSetting(sim, "output_dt", "s", cs.sim.output_dt);
    cs.sim.integrator = sim.str("integrator", false, cs.sim.integrator);
    if (cs.sim.integrator != "rk-merson" && cs.sim.integrator != "rk3" && cs.sim.integrator != "cpodes" &&
        cs.sim.integrator != "rosenbrock-w")
        sim.fail("integrator", "'" + cs.sim.integrator + "'; expected rk-merson, rk3, cpodes or rosenbrock-w");
    cs.sim.accuracy = sim.num("accuracy", false, cs.sim.accuracy);
    cs.sim.max_steps = sim.num("max_steps", false, cs.sim.max_steps);
    if (!(cs.sim.max_steps >= 10 && cs.sim.max_steps <= 1e8))
        sim.fail("max_steps", "is " + formatSi({cs.sim.max_steps}, "") + "; expected 10 .. 1e8");
    if (!(cs.sim.t_end > 0)) sim.fail("t_end", "is " + formatSi({cs.sim.t_end}, "s") + "; must be > 0");
    if (!(cs.sim.output_dt > 0) || cs.sim.t_end / cs.sim.output_dt > 1e7)
        sim.fail("output_dt", "is " + formatSi({cs.sim.output_dt}, "s") + ": " +
                                  formatSi({cs.sim.t_end / cs.sim.output_dt}, "samples") +
                                  " up to t_end; "
                                  "expected > 0 and at most 1e7 samples");
    if (!(cs.sim.accuracy > 0 && cs.sim.accuracy < 0.1))
        sim.fail("accuracy", "is " + formatSi({cs.sim.accuracy}, "") + "; expected 0 < accuracy < 0.1");

    // After [simulation]: an extra input must cover t_end.
    const std::vector<TomlTable> extraTbls = in.arrayOfTables("extra", false);
    for (const TomlTable& xt : extraTbls) cs.input.extra.push_back(readInputExtra(xt, cs));

    const TomlTable sc = top.sub("scoring", false);
    sc.allowOnly({"interval", "cfc", "filter"});
    cs.scoring.t_end = cs.sim.t_end;
    if (sc.has("interval")) {
        const Param iv = readParam(sc, "interval", "s", 2, false);
        cs.scoring.t_start = iv.value[0];
        cs.scoring.t_end = iv.value[1];
        if (!(cs.scoring.t_end > cs.scoring.t_start)) sc.fail("interval", "end must be after start");
    }
    cs.scoring.cfc = static_cast<int>(sc.num("cfc", false, 0));
    if (cs.scoring.cfc != 0 && cs.scoring.cfc != 60 && cs.scoring.cfc != 180 &&
        cs.scoring.cfc != 600 && cs.scoring.cfc != 1000)
        sc.fail("cfc", "expected 0 (no filter), 60, 180, 600 or 1000");
    cs.scoring.filter_variant = sc.str("filter", false, cs.scoring.filter_variant);

    const TomlTable ref = top.sub("reference", false);
    ref.allowOnly({"file", "label", "provenance", "runs", "corridor", "self_variant", "run_inputs"});
    cs.reference.file = ref.str("file", false);
    cs.reference.self_variant = ref.str("self_variant", false);
    cs.reference.label = ref.str("label", false, "reference");
    if (ref.has("provenance")) cs.reference.origin = readProvenance(ref.sub("provenance"));
    if (ref.has("runs")) cs.reference.runs = globFiles(ref, "runs", case_dir);
    if (ref.has("run_inputs")) readRunInputs(ref.sub("run_inputs"), cs);
    for (const TomlTable& ct : ref.arrayOfTables("corridor", false)) {
        ct.allowOnly({"file", "method"});
        cs.reference.corridors.push_back({ct.str("file"), ct.str("method")});
    }

    std::set<std::string> chNames;
    for (const TomlTable& ct : top.arrayOfTables("channel", true)) {
        ChannelSpec ch = readChannel(ct);
        if (!chNames.insert(ch.name).second) ct.fail("name", "'" + ch.name + "' is used twice");
        // Zeroing subtracts the load at a settled start; a held body has none
        // (its run starts from the nominal posture) and its hold has no rest value.
        if (!cs.input.held_body.empty() && ch.measure == "zeroed" && ch.cut.size() > 6 &&
            ch.cut.compare(ch.cut.size() - 6, 6, "_spine") == 0)
            ct.fail("measure", "zeroed with [input.held] body '" + cs.input.held_body +
                                   "': the hold has no rest value to zero out; expected total");
        // A whole-interface cut (Newton-Euler of the section) would count the
        // hold's reaction as load through the cut when the held body is in
        // the section: above_body X holds X's descendants, below_body X
        // X and its descendants. Only the spine-only cuts take the hold out.
        if (!cs.input.held_body.empty() && (ch.cut == "above_body" || ch.cut == "below_body")) {
            bool inSection = false;
            for (const BodySpec* b = &cs.model.body(cs.input.held_body); b && !inSection;) {
                inSection = b->name == ch.body && (ch.cut == "below_body" || b->name != cs.input.held_body);
                b = b->parent == "ground" ? nullptr : &cs.model.body(b->parent);
            }
            if (inSection)
                ct.fail("cut", "'" + ch.cut + "' of body '" + ch.body + "' holds the [input.held] body '" +
                                   cs.input.held_body +
                                   "': the hold's reaction would be read as load through the "
                                   "cut; expected " +
                                   ch.cut + "_spine");
        }
        cs.channels.push_back(ch);
    }
    for (const auto& name : cs.series_peaks)
        if (!chNames.count(name)) c.fail("series_peaks", "'" + name + "' is not a channel of this case");
    for (const TomlTable& xt : top.arrayOfTables("xy_plot", false)) {
        xt.allowOnly({"name", "x", "y", "title"});
        XYPlotSpec xp{xt.str("name"), xt.str("x"), xt.str("y"), xt.str("title", false)};
        if (!chNames.count(xp.x)) xt.fail("x", "'" + xp.x + "' is not a channel of this case");
        if (!chNames.count(xp.y)) xt.fail("y", "'" + xp.y + "' is not a channel of this case");
        cs.xy_plots.push_back(xp);
    }
    for (const TomlTable& pt : top.arrayOfTables("peer", false)) {
        pt.allowOnly({"name", "file", "label", "provenance", "window_factor", "channels"});
        PeerSpec p{pt.str("name"), pt.str("file"), pt.str("label", false), readProvenance(pt.sub("provenance")), pt.num("window_factor", false, 1.2), {}};
        if (p.origin.kind != "model_result" && p.origin.kind != "published")
            pt.fail("provenance", "kind '" + p.origin.kind + "'; expected model_result (a peer model's result)");
        const TomlTable chs = pt.sub("channels");
        for (const auto& name : chs.keys()) {
            if (!chNames.count(name)) chs.fail(name, "'" + name + "' is not a channel of this case");
            for (const auto& other : cs.peers)
                for (const auto& oc : other.channels)
                    if (oc.channel == name) chs.fail(name, "'" + name + "' already has a peer (" + other.name + ")");
            p.channels.push_back({name, chs.str(name)});
        }
        try {
            readPeerScores((fs::path(case_dir) / p.file).string(), p);
        } catch (const std::exception& e) {
            pt.fail("file", e.what());
        }
        cs.peers.push_back(p);
    }
    if (top.has("injury")) readInjury(top.sub("injury"), cs);
    for (const TomlTable& rt : top.arrayOfTables("requirement", false)) {
        RequirementSpec r;
        // The common keys and every kind's fields (model/requirement_kinds.h).
        std::set<std::string> keys{"id", "kind", "channel", "other_channel", "text",
                                   "variants", "role", "role_reason", "direction", "provenance"};
        for (const auto& k : getRequirementKindTable())
            for (const auto& f : k.fields) keys.insert(f.key);
        rt.allowOnly(keys);
        r.variants = rt.strings("variants");
        r.id = rt.str("id");
        r.kind = rt.str("kind");
        r.channel = rt.str("channel");
        if (!chNames.count(r.channel)) rt.fail("channel", "'" + r.channel + "' is not a channel of this case");
        r.text = rt.str("text");
        r.origin = readProvenance(rt.sub("provenance"));
        r.role = rt.str("role");
        if (r.role != "gating" && r.role != "calibration" && r.role != "informational")
            rt.fail("role", "'" + r.role +
                                "'; expected gating (an independent check), calibration (met by "
                                "construction: an input or parameter was tuned on it) or informational (monitored)");
        r.role_reason = rt.str("role_reason", r.role == "calibration");
        // The kind's fields, in its units (model/requirement_kinds.h).
        const RequirementKindInfo* kind = findRequirementKind(r.kind);
        if (!kind) rt.fail("kind", "'" + r.kind + "'; expected " + listRequirementKinds());
        auto channelOf = [&](const std::string& name) {
            for (const auto& x : cs.channels)
                if (x.name == name) return &x;
            return static_cast<const ChannelSpec*>(nullptr);
        };
        const ChannelSpec* ch = channelOf(r.channel);
        if (!kind->channel_si.empty() && ch->si_unit != kind->channel_si)
            rt.fail("channel", "'" + r.channel + "' " + kind->channel_si_problem);
        const ChannelSpec* oc = nullptr;
        if (kind->other_channel) {
            r.other_channel = rt.str("other_channel");
            oc = channelOf(r.other_channel);
            if (!oc) rt.fail("other_channel", "'" + r.other_channel + "' is not a channel of this case");
        }
        for (const auto& f : kind->fields)
            r.*f.field = f.unit == FieldUnit::number ? rt.num(f.key)
                                                     : readParam(rt, f.key,
                                                                 f.unit == FieldUnit::time      ? std::string("s")
                                                                 : f.unit == FieldUnit::channel ? ch->si_unit
                                                                                                : oc->si_unit,
                                                                 1, false)
                                                           .scalar();
        if (kind->check_values)
            if (const auto [field, problem] = kind->check_values(r); !problem.empty()) rt.fail(field, problem);
        if (rt.has("direction")) {
            if (!kind->direction) {
                std::string with;
                for (const auto& k : getRequirementKindTable())
                    if (k.direction) with += (with.empty() ? "" : " and ") + k.kind;
                rt.fail("direction", "only " + with + " have a direction");
            }
            r.direction = rt.str("direction");
            if (r.direction != "rising" && r.direction != "falling")
                rt.fail("direction", "'" + r.direction + "'; expected rising or falling");
        }
        cs.requirements.push_back(r);
    }
    if (top.has("variant")) {
        const TomlTable vt = top.sub("variant");
        for (const auto& name : vt.keys()) {
            const TomlTable v = vt.sub(name);
            v.allowOnly({"description", "set", "law", "add_law", "lock", "unlock", "params", "free"});
            VariantSpec vs;
            vs.name = name;
            vs.description = v.str("description");
            vs.lock = v.strings("lock");
            vs.unlock = v.strings("unlock");
            vs.params_file = v.str("params", false);
            // [[variant.NAME.add_law]]: laws this variant adds to the model's,
            // read as the model's [[law]] (one law per joint and parameter
            // name, the model's own laws included). Read before the free
            // parameters so that those may name the added laws' parameters.
            {
                std::set<std::string> jointNames, bodyNames;
                bodyNames.insert("ground");
                for (const auto& b : cs.model.bodies) jointNames.insert(b.joint_name), bodyNames.insert(b.name);
                ParamMap all = cs.model.params;
                for (const TomlTable& l : v.arrayOfTables("add_law", false)) {
                    const ParamMap before = all;
                    vs.laws.push_back(readJointLaw(l, jointNames, bodyNames, all));
                    for (const auto& [k, p] : all)
                        if (!before.count(k)) vs.law_params[k] = p;
                }
            }
            vs.free = readFreeParams(v, cs, vs.law_params);
            for (const auto* list : {&vs.lock, &vs.unlock})
                for (const auto& jc : *list) {
                    const auto dot = jc.rfind('.');
                    const BodySpec* b = dot == std::string::npos ? nullptr : cs.model.bodyByJoint(jc.substr(0, dot));
                    const std::string what = dot == std::string::npos ? "" : jc.substr(dot + 1);
                    const bool ok = b && ((what == "rotation" && (b->joint == "pin" || b->joint == "pin_slider")) ||
                                          (what == "translation" && (b->joint == "slider" || b->joint == "pin_slider")));
                    if (!ok) v.fail(list == &vs.lock ? "lock" : "unlock",
                                    "'" + jc + "'; expected JOINT.rotation or JOINT.translation of a joint that has it");
                }
            if (v.has("set")) {
                const TomlTable s = v.sub("set");
                ModelSpec withLaws = cs.model;  // the added laws' ranges apply to their parameters
                withLaws.laws.insert(withLaws.laws.end(), vs.laws.begin(), vs.laws.end());
                for (const auto& pname : s.keys()) {
                    auto it = cs.model.params.find(pname);
                    if (it == cs.model.params.end()) {
                        it = vs.law_params.find(pname);
                        if (it == vs.law_params.end())
                            s.fail(pname, "names no parameter of model " + cs.model.id +
                                              (vs.laws.empty() ? "" : " or of this variant's added laws"));
                    }
                    vs.set[pname] = readParam(s, pname, it->second.si_unit, it->second.value.size());
                    const std::string range = paramRangeProblem(withLaws, pname, vs.set[pname].value);
                    if (!range.empty())
                        s.fail(pname, "is " + formatSi(vs.set[pname].value, it->second.si_unit) + " in SI; " + range);
                }
            }
            if (v.has("law")) {
                const TomlTable l = v.sub("law");
                const toml::node* jn = nullptr;
                (void)jn;
                std::vector<std::string> joints;
                const auto js = l.str("joints");
                std::stringstream ss(js);
                for (std::string j; std::getline(ss, j, ',');) {
                    while (!j.empty() && j.front() == ' ') j.erase(j.begin());
                    while (!j.empty() && j.back() == ' ') j.pop_back();
                    joints.push_back(j);
                }
                for (const auto& j : joints) {
                    const JointLawSpec* law = nullptr;
                    for (const auto& x : cs.model.laws)
                        if (x.joint == j) law = &x;
                    if (!law) l.fail("joints", "'" + j + "' has no joint law in model " + cs.model.id);
                    ParamMap pm;
                    readLawParams(l, law->type, j, pm, false, {"joints"});
                    for (auto& [k, p] : pm) vs.set[k] = p;
                }
            }
            cs.variants.push_back(vs);
        }
    }
    const auto isVariant = [&](const std::string& vn) {
        for (const auto& v : cs.variants)
            if (v.name == vn) return true;
        return false;
    };
    for (size_t i = 0; i < cs.requirements.size(); ++i)
        for (const auto& vn : cs.requirements[i].variants)
            if (!isVariant(vn)) top.arrayOfTables("requirement", false)[i].fail("variants", "'" + vn + "' is not a variant of this case");
    for (size_t i = 0; i < cs.input.extra.size(); ++i)
        for (const auto& vn : cs.input.extra[i].variants)
            if (!isVariant(vn)) extraTbls[i].fail("variants", "'" + vn + "' is not a variant of this case");
    for (const auto& vn : cs.reference.run_input_variants)
        if (!isVariant(vn)) ref.fail("run_inputs", "variants: '" + vn + "' is not a variant of this case");
    if (!cs.reference.self_variant.empty()) {
        bool found = false;
        for (const auto& v : cs.variants) found = found || v.name == cs.reference.self_variant;
        if (!found) ref.fail("self_variant", "'" + cs.reference.self_variant + "' is not a variant of this case");
    }
    if (top.has("diagnosis")) readDiagnosis(top.sub("diagnosis"), cs);
    // A variant's parameter-set file, checked against the model and the
    // declared free parameters (io/param_set.h).
    for (const auto& vs : std::vector<VariantSpec>(cs.variants)) {
        if (vs.params_file.empty()) continue;
        const std::string file = (fs::path(cs.dir) / vs.params_file).lexically_normal().string();
        std::error_code ec;
        if (!fs::is_regular_file(file, ec))
            top.sub("variant").sub(vs.name).fail("params", "'" + vs.params_file + "': " + file +
                                                               " not found; expected a parameter-set file (docs/case-format.md)");
        applyParamSet(cs, vs.name, readParamSet(file));
    }
    cs.default_variant = c.str("default_variant", false);
    if (!cs.default_variant.empty()) {
        try {
            cs.variant(cs.default_variant);
        } catch (const std::invalid_argument&) {
            c.fail("default_variant", "'" + cs.default_variant + "' is not a variant of this case");
        }
    }
    return cs;
}

}  // namespace neckval
