// A model spec of one muscle line between two bodies, built in a test the
// way a model file's [[muscle]] and [muscle_active] tables would give it:
// its ends at the bodies' origins, no passive tension (k = 0), Thelen's
// shape constants and time constants, no reflex step within a run (onset
// 10 s). `active` adds or overrides "muscle.active.<key>" values (SI).
// OneMuscleRig: the two bodies for it, one welded to ground and one on a
// slider along ground x (1 kg each), with SpatialParts built on them.
#pragma once
#include <initializer_list>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "model/builder_spatial.h"
#include "model/spec.h"

#include <Simbody.h>

namespace neckval::testing {

inline ModelSpec makeOneMuscleSpec(const std::string& id, const std::string& origin_body,
                                   const std::string& insertion_body, double sigma_max, double bracing,
                                   std::initializer_list<std::pair<const char*, double>> active) {
    ModelSpec spec;
    spec.id = id;
    spec.muscles.push_back({"m", origin_body, insertion_body});
    const Provenance why{"assumed", "test"};
    auto set = [&](const std::string& k, std::vector<double> x) {
        Param p;
        p.value = std::move(x);
        p.origin = why;
        spec.params[k] = p;
    };
    set("muscle.m.origin", {0, 0, 0});
    set("muscle.m.insertion", {0, 0, 0});
    set("muscle.m.area", {1e-4});
    set("muscle.k", {0});
    set("muscle.a", {0.7});
    set("muscle.cap_fraction", {0.95});
    const std::pair<const char*, double> base[] = {
        {"enabled", 1}, {"sigma_max", sigma_max}, {"gamma", 0.45}, {"v_max", 10}, {"Af", 0.25}, {"Flen", 1.8}, {"tau_act", 0.015}, {"tau_deact", 0.050}, {"bracing", bracing}, {"reflex", bracing}, {"onset", 10}, {"delay", 0}};
    for (const auto& [k, x] : base) set(std::string("muscle.active.") + k, {x});
    for (const auto& [k, x] : active) set(std::string("muscle.active.") + k, {x});
    return spec;
}

struct OneMuscleRig {
    SimTK::MultibodySystem sys;
    SimTK::SimbodyMatterSubsystem matter{sys};
    SimTK::GeneralForceSubsystem forces{sys};
    SimTK::Body::Rigid body{SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(0.01))};
    SimTK::MobilizedBody::Weld fixed{matter.Ground(), SimTK::Transform(), body, SimTK::Transform()};
    SimTK::MobilizedBody::Slider slider{matter.Ground(), SimTK::Transform(SimTK::Vec3(0.1, 0, 0)), body,
                                        SimTK::Transform()};
    std::unique_ptr<spatial::SpatialParts> parts;

    // After the slider's motion or forces are set: the muscle parts named
    // fixed_name (origin) and slider_name (insertion), the topology, the poses.
    void build(const ModelSpec& spec, const std::string& fixed_name, const std::string& slider_name) {
        parts = std::make_unique<spatial::SpatialParts>(
            matter, forces, spec,
            std::map<std::string, SimTK::MobilizedBodyIndex>{{fixed_name, fixed.getMobilizedBodyIndex()},
                                                             {slider_name, slider.getMobilizedBodyIndex()}});
        sys.realizeTopology();
        parts->initialize(sys);
    }
};

}  // namespace neckval::testing
