// ModelSpec and CaseSpec: the data a case folder describes, in SI, with the
// origin of every number. Pure data: no Simbody, no files. io/ fills these
// from TOML; model/builder turns a ModelSpec into a Simbody system; the
// diagnosis edits parameters here and never touches Simbody.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace neckval {

// Where a number came from. kind is one of: "measured" (a data file),
// "published" (a table or figure value of a source), "stated" (a value in a
// seed's text), "derived" (computed from others; `source` says how),
// "assumed" (not in any source; `source` says why this value),
// "reconstructed" (rebuilt for a lost figure; `source` says how).
struct Provenance {
    std::string kind;
    std::string source;
};

// How a parameter may change with time (seed 000's SPDNECK extension made
// general). constant: p(t) = value. ramp: linear from `value` at t = 0 to
// `end_value` at t0, then constant (SPDNECK: c = 0.043 t[ms] + 1.5 up to
// 95 ms). decay: `value` until t0, then end_value + (value - end_value)
// exp(-(t - t0)/tau) (SPDNECK2: 879 exp(-0.767 (t - 95)) + 1, t in ms;
// a file may give the rate 1/tau instead of tau, so 0.767/ms is exact).
// piecewise: linear interpolation of (times, values), constant outside.
struct TimeFunction {
    std::string kind = "constant";
    double end_value = 0, t0 = 0, tau = 1;  // SI
    std::vector<double> times, values;
};

// A named numeric parameter (scalar or 3-vector), SI.
struct Param {
    std::vector<double> value;  // SI; size 1 (scalar) or 3 (vector)
    std::string unit;           // the unit it was written in (for display)
    std::string si_unit;        // the SI unit it must have, e.g. "N m/rad"
    Provenance origin;
    std::optional<TimeFunction> of_time;  // time-varying parameter
    double scalar() const { return value.at(0); }
    double at(double t) const;  // value at time t (scalar)
};

using ParamMap = std::map<std::string, Param>;

// Joint kinds: "pin" (rotation q about the common z axis), "slider"
// (translation x along `axis`, a unit vector in the parent frame; the
// child keeps the parent's orientation), "pin_slider" (a pin about z at
// p_parent, then a slide along `axis` of the rotated frame: seed 000's
// slip joint with flexure, the neck sliding along its own axis), "weld",
// "bushing6" (6 dof, seed 002: rest pose p_parent and rest_angle_y about
// the parent's y; see model/builder_spatial.h).
// A coordinate listed in `locked` ("rotation", "translation") is held at
// its initial value: it is built as no degree of freedom at all (ATB's
// locked joint), and a law on it has no effect.
struct BodySpec {
    std::string name;
    std::string parent;               // "ground" or another body, earlier in the list
    std::string joint;                // "pin", "slider", "pin_slider", "weld"
    std::string joint_name;           // e.g. "HN", "NP" (laws attach to it)
    std::vector<std::string> locked;  // "rotation" and/or "translation"
    bool hasRotation() const;         // a free rotational coordinate after locks
    bool hasTranslation() const;      // a free translational coordinate after locks
    std::string description;
    // Parameters of this body live in ModelSpec::params under
    // "<body>.mass", "<body>.com", "<body>.inertia" (principal Ixx Iyy Izz
    // about the com), "<body>.p_parent" (joint in the parent frame),
    // "<body>.p_child" (joint in this body's frame), "<body>.q0".
    std::vector<std::string> points;  // named points: "<body>.point.<name>"
};

struct JointLawSpec {
    JointLawSpec() = default;
    JointLawSpec(std::string joint_, std::string type_, std::string coordinate_ = "")
        : joint(std::move(joint_)), type(std::move(type_)), coordinate(std::move(coordinate_)) {}
    // joint_name of a body; for a "relative_rotation" law (a contact between
    // two bodies, e.g. rotational_stop) the law's own name, which its
    // parameters are filed under ("<name>.<param>").
    std::string joint;
    std::string type;  // an entry of getJointLawTable() (model/force_laws.h)
    // The coordinate it acts on when the joint has several of its kind: ""
    // (the law's own: a bushing6's flexion phi_y for a rotation law),
    // "rotation_x" (a bushing6's lateral bending phi_x) or "rotation_z" (its
    // axial rotation phi_z).
    std::string coordinate;
    // A relative_rotation law: the body that turns and the body it turns
    // relative to (its rotation is the law's angle). Empty otherwise.
    std::string body, relative_to;
    // The axis (of relative_to's frame) the angle turns about: "y" (the
    // first Bryant angle of the order y, z, x, as the rotation_bryant
    // channel), "z" (order z, x, y: a planar model) or "x" (order x, y, z).
    std::string axis = "y";
    bool isBodyPair() const { return !body.empty(); }
    // Parameters under "<joint>.<name>", the list fixed by the type.
};

// A two-point passive muscle of seed 002 (model/builder_spatial.h), from a
// point on origin_body to a point on insertion_body; parameters
// "muscle.<name>.origin", ".insertion" (m, in each body's frame), ".area".
struct MuscleSpec {
    std::string name, origin_body, insertion_body;
};

struct ModelSpec {
    std::string id, title, description, path;
    std::string frame_convention;  // words: what world x, y, z are
    std::vector<BodySpec> bodies;
    std::vector<JointLawSpec> laws;
    // Seed 002's spatial parts (model/builder_spatial.h): the joints of kind
    // "bushing6" that carry a 6x6 element (parameters "<joint>.<name>" of
    // intervertebralParamInfo()), and the muscles ("muscle.k", "muscle.a",
    // "muscle.cap_fraction" shared).
    std::vector<std::string> elements6;
    std::vector<MuscleSpec> muscles;
    ParamMap params;  // includes "gravity" (vector, m/s^2)

    const BodySpec& body(const std::string& name) const;
    const BodySpec* bodyByJoint(const std::string& joint_name) const;
    // Sets a scalar parameter in SI; throws naming the parameter if unknown.
    void setParam(const std::string& name, double value_si, const Provenance& why);
};

// One further prescribed base motion ([[input.extra]]). motion
// "translation": a second slide along the lab `axis` (after the main
// slide; the column is its kinematic acceleration, zero at rest);
// "rotation_y" / "rotation": a turn about lab y (a pitch) or about the lab
// `axis` through the rest origin of body `pivot` (the base or a body welded
// to it; the column is the angular acceleration), at most one per variant.
// All integrated exactly as the main pulse (model/drive.h).
struct InputExtraSpec {
    std::string motion, file, column, pivot, sign_convention;
    std::vector<double> axis;           // translation: unit vector, lab frame
    std::vector<std::string> variants;  // the variants it applies to (empty: all)
    Provenance origin;
    std::vector<double> t, accel;  // loaded at case load: s, m/s^2 or rad/s^2
    bool appliesTo(const std::string& variant) const {
        if (variants.empty()) return true;
        for (const auto& v : variants)
            if (v == variant) return true;
        return false;
    }
};

// How the base (first body) is driven by the input pulse.
// Kinds: "pendulum_tangential": dOmega/dt = -dir*a(t)/r, the base on a pin.
// "translational": the base on a slider from ground; the column is the
// base's acceleration along the slider axis, either kinematic (d2x/dt2)
// or what an accelerometer reads (a - g: measure = "accelerometer", the
// drive adds g's component along the axis, so free fall reads 0).
struct InputSpec {
    std::string file;                   // CSV relative to the case folder
    std::string column;                 // e.g. "pendulum_accel"
    std::string kind;                   // "pendulum_tangential" or "translational"
    std::string drives;                 // body name
    double radius = 0;                  // m, accelerometer radius r (pendulum only)
    double initial_speed = 0;           // m/s, speed at t = 0 (pendulum: of the accelerometer point)
    double direction = 1;               // sign of the base's velocity at t = 0 (about z, or along the axis)
    std::string measure = "kinematic";  // translational: "kinematic" or "accelerometer"
    std::string sign_convention;
    Provenance origin;
    // Further prescribed motions of the base, after the main slide (a
    // translational input only): the measured T1 z translation and T1
    // rotation of a sled test (issue 14), each on the variants it names.
    std::vector<InputExtraSpec> extra;
    // [input.held]: a body the rig holds fixed in the lab in its initial
    // pose (Kang 2018 twist: the head in a halo), a weld constraint to
    // ground; empty if none.
    std::string held_body;
    Provenance held_origin;
};

// The rest origin of `body` in the base's (first body's) frame: the base
// itself (0) or a body welded to it with p_child = 0. False otherwise.
bool findRestOriginInBase(const ModelSpec& m, const std::string& body, std::vector<double>* p);

// One output channel computed from the state.
struct ChannelSpec {
    std::string name, unit;  // display unit (e.g. "deg", "g", "in")
    std::string si_unit;
    std::string quantity;  // an entry of getChannelQuantityTable() (model/channel_quantities.h)
    std::string body, relative_to, point, joint, component;
    std::string measure;  // point_acceleration: "kinematic" (also if empty) or "accelerometer"
    std::string cut;      // section loads: "below_body" (the default), "above_body", or either + "_spine"; empty otherwise
    double sign = 1;
    bool compare = true;     // scored against the reference
    std::string convention;  // words: what positive means
};

// A published requirement checked pass/fail. Kinds: peak_within,
// peak_at_most, crossing_time and value_at_crossing (at the first rising
// crossing of `level`, or with direction "falling" the first crossing back
// down after the channel's maximum), peak_time (the maximum at time +/-
// time_tol), value_at_peak (the channel's value when other_channel peaks),
// peak_target (the
// extremum with the sign of `value` lies within value +/- value_tol at
// time +/- time_tol: a published peak reproduced), hic_target (HIC of an
// acceleration channel, max window `window`, within value +/- value_tol),
// pulse_rise / pulse_dwell / pulse_fall / pulse_mean (a deceleration
// pulse's t1..t4 at `low_level` and `high_level`, 49 CFR 572.7(c)(3)),
// no_reversal_before_return (the channel, a speed, does not turn negative
// before other_channel has come back down to `level`: 572.7(b)'s pendulum
// rule). model/requirement_kinds.cpp says what each passes on.
struct RequirementSpec {
    std::string id, kind, channel, other_channel, text;
    double level = 0, time = 0, time_tol = 0, value = 0, value_tol = 0, lo = 0, hi = 0;
    double window = 0;                     // s, hic_target's maximum window (0.015, 0.036, ...)
    double low_level = 0, high_level = 0;  // pulse_*: the two levels (SI; 572.7(c): 5 g and 20 g)
    double cfc = 0;                        // pulse_*: the channel class it is read at (0: as simulated)
    std::string direction = "rising";      // crossing_time, value_at_crossing: rising | falling
    // The variants it applies to (empty: all); a published model result
    // belongs to the configuration it was computed for.
    std::vector<std::string> variants;
    // What a pass means (docs/case-format.md, "Requirement roles"):
    // "gating" (an independent check the model must pass), "calibration"
    // (met by construction: an input or parameter was tuned on it or on its
    // neighbour; never counted as a pass), "informational" (monitored: a
    // stated finding, an assumed criterion, a different population).
    std::string role;
    std::string role_reason;  // why this role (required for calibration)
    bool appliesTo(const std::string& variant) const {
        if (variants.empty()) return true;
        for (const auto& v : variants)
            if (v == variant) return true;
        return false;
    }
    Provenance origin;
};

struct CorridorFileSpec {
    std::string file;    // CSV with <channel>_lower, <channel>_upper columns
    std::string method;  // how it was built, e.g. "mean +/- 1 SD (n-1), 5 runs"
};

// An x-y plot of two channels (e.g. moment against angle, head lag).
struct XYPlotSpec {
    std::string name, x, y, title;
};

// Another model's published scores on the same data ([[peer]]): the peer's
// ISO/TS 18571 R and sub-scores per data channel (a model result, not a
// measurement), scored beside ours on the peer's window, 0 to
// window_factor x the time of the reference's absolute peak.
struct PeerChannelSpec {
    std::string channel, data;                                            // our channel; the data's (and the peer's) channel name
    double corridor = 0, phase = 0, magnitude = 0, slope = 0, total = 0;  // the peer's published scores
};
struct PeerSpec {
    std::string name, file, label;
    Provenance origin;
    double window_factor = 1.2;
    std::vector<PeerChannelSpec> channels;
};

struct ReferenceSpec {
    std::string file;  // CSV, columns named like channels; may be empty
    Provenance origin;
    std::string label;  // shown on plots, e.g. "sim2 model result (stand-in)"
    // The variant whose own output the reference is (BioSID: sim2 made the
    // stand-in): its scores are a self-check, never validation.
    std::string self_variant;
    std::vector<std::string> runs;            // individual runs (CSV, same columns), plotted thin
    std::vector<CorridorFileSpec> corridors;  // scored: fraction of time inside
    // Each run's own input (`run_inputs`): files matched to `runs` by stem,
    // holding every input column ([input] and [[input.extra]]) of that run.
    // The variants in run_input_variants are also simulated driven by each
    // run's own input and scored against that run.
    std::vector<std::string> run_inputs;  // parallel to runs ("" where a run has none)
    std::vector<std::string> run_input_variants;
};

// A parameter-set file applied to a variant (io/param_set.h): what the
// report says about the result's parameters.
struct AppliedParamSet {
    std::string file, name, fitted_on, code_version, created;
    std::vector<std::string> values;  // "joint_stiffness_scale = 1.23 +/- 0.02 (1)"
};

// A free parameter of the diagnosis/calibration: one number that sets one or
// more model parameters. mode "scale": each listed parameter becomes its
// nominal value times x (x dimensionless); mode "value": each becomes x
// (SI, same unit for all).
struct FreeParamSpec {
    std::string name, mode, si_unit, unit;
    std::vector<std::string> params;
    double lo = 0, hi = 0;  // SI (or factor)
};

struct VariantSpec {
    std::string name, description;
    std::map<std::string, Param> set;  // replaces the model's parameter of that name
    // "<joint>.rotation" / "<joint>.translation": coordinates to lock or free.
    std::vector<std::string> lock, unlock;
    std::string params_file;                   // `params = "..."`, relative to the case folder
    std::optional<AppliedParamSet> param_set;  // its values are in `set`
    // [[variant.NAME.free]]: free parameters this variant adds to
    // [[diagnosis.free]] when it is calibrated (e.g. the active muscles'
    // bracing level and reflex delay, which the passive variants lack).
    std::vector<FreeParamSpec> free;
    // [[variant.NAME.add_law]]: joint laws this variant adds to the model's
    // (e.g. a neutral zone on every level), and their parameters as read;
    // `set` and a parameter-set file may change these like any other.
    std::vector<JointLawSpec> laws;
    std::map<std::string, Param> law_params;
};

struct SimulationSettings {
    double t_end = 0.2, output_dt = 1e-4;
    std::string integrator = "rk-merson";  // rk-merson, rk3, cpodes
    double accuracy = 1e-6;
    double max_steps = 2e5;  // guard against chattering: a run past this fails
};

struct ScoringSettings {
    double t_start = 0, t_end = 0.2;
    int cfc = 0;  // 0: no filter
    std::string filter_variant = "SAE J211";
};


// What the diagnosis may change in this case ([diagnosis] in case.toml).
struct DiagnosisSpec {
    std::vector<FreeParamSpec> free;                            // calibrated parameters
    std::vector<std::string> joints;                            // joints that effects act on (empty: all with laws)
    std::vector<std::string> stiffness_params, damping_params;  // explicit targets (empty: by law type)
    std::string upper_joint;                                    // joint of the head (upper_joint_compliance)
    std::string head_body = "head";                             // body for added_head_mass
    // The axis the input bends the neck about, in the 6x6 elements' frames:
    // "x" (lateral bending), "y" (flexion), "z" (axial rotation) or "" (not stated: the effect
    // segment_end_stiffening does not apply).
    std::string bending_axis;
    double noise_db = 30;  // the case's noise model: white, SNR in dB
    // The smallest change an effect must add to the recalibrated curves
    // (RMS, relative to each channel's reference RMS) to be named: below it
    // the effect may be fitting the record's systematic errors (zero offset,
    // drift), which the likelihood does not model. Assumed default 2 %.
    double min_change = 0.02;
    std::string structural_axial;              // variant that adds a slip joint (axial_compliance)
    std::vector<std::string> structural_free;  // its free parameters (model parameter names)
    // base_rotation: a measured rotation of the base about lab y, as an
    // angular acceleration (SI) on its own time grid, about the origin of
    // `base_rotation_pivot` (a body rigidly fixed to the base).
    std::vector<double> base_rotation_t, base_rotation_accel;
    std::string base_rotation_pivot, base_rotation_source;
};

// [injury]: the channels injury outputs are computed from
// (pipeline/injury_outputs.h): model predictions, informational, never a
// requirement. Every named channel carries SAE J211's sign already (its
// `sign` maps the model's axes): head-fixed x forward, y right, z down; the
// upper-neck load is the one the neck applies to the head.
struct InjurySpec {
    bool present = false;
    std::vector<std::string> head_accel;                        // 1 resultant or 2-3 components (m/s^2) of the head cg acceleration
    std::string force_x, force_y, force_z, moment_x, moment_y;  // upper neck (N, N m); empty: not given
    std::string nij;                                            // "" (no Nij) or "hybrid3-50m-inposition"
    std::string nij_label;                                      // what the intercepts mean on this model
    double condyle_offset = 0;                                  // m, Moc = My - d Fx (0: the moment is about the OC)
    Provenance condyle_offset_origin;
    std::string note;  // what is not computed and why (e.g. no Nij for a lateral case)
};

struct CaseSpec {
    std::string id, title, description, dir, path, seed;
    // A series of cases of one experiment at several severities (NBDL
    // frontal 8, 12, 15 g): the report puts them side by side, with the
    // peaks of `series_peaks` channels against the measured runs' range.
    std::string series, severity;
    std::vector<std::string> series_peaks;
    std::string model_file;  // relative to the case dir
    ModelSpec model;
    InputSpec input;
    ReferenceSpec reference;
    std::vector<ChannelSpec> channels;
    std::vector<RequirementSpec> requirements;
    std::vector<VariantSpec> variants;
    std::string default_variant;
    SimulationSettings sim;
    ScoringSettings scoring;
    DiagnosisSpec diagnosis;
    std::vector<XYPlotSpec> xy_plots;
    std::vector<PeerSpec> peers;  // [[peer]]: other models' published scores (io/peer_scores.h)
    InjurySpec injury;            // [injury]: optional

    const VariantSpec& variant(const std::string& name) const;
    // The model with a variant's parameter values applied (and the
    // [[input.extra]] motions that apply to it, as the base's tables).
    ModelSpec modelFor(const std::string& variant_name) const;
    void applyInputExtras(ModelSpec& m, const std::string& variant_name) const;
};

}  // namespace neckval
