// Neck loads of a multibody model: the load carried across a cut below a
// body, and a mobilizer's reaction.
//
// Section load (Newton-Euler on the bodies above the cut): the cut is
// below `body`; the section is `body` and every body outboard of it. The
// load the rest of the system (everything below the cut: the base, the
// potting, muscles reaching below it) applies to the section, excluding
// gravity, is
//     F = sum_i m_i (a_i - g)
//     M_P = sum_i [ (c_i - P) x m_i (a_i - g) + I_i alpha_i + w_i x I_i w_i ]
// with c_i, a_i each body's mass centre and its acceleration, I_i its
// central inertia in ground axes, and P a point of `body` (default its
// origin). It is what a six-axis load cell at P under the section reads as
// the force and moment it applies to the section (Kang 2018's base cell:
// the loads on the specimen). "zeroed" subtracts the load at rest in the
// initial pose (-sum m_i g and its moment), as a cell zeroed before the
// test. A channel's cut = above_body leaves `body` out (its outboard bodies
// only, moments still about a point of `body`): a cell whose reading
// excludes the inertia of the body it holds (Kang 2018's T1 in the potting,
// whose mass rides with the sled). Limits: the inverse dynamics is exact for
// rigid bodies; the cut is the whole interface (a force that crosses it
// elsewhere is counted in), except for a *_spine cut: it passes through the
// spine only, so the pull of each muscle with one end in the section and
// the other below is taken out at its section end (and, zeroed, its pull in
// the initial pose put back): a cell whose specimen's muscles are held by
// something else (Kang 2018: their cut ends on the pretension ring).
//
// Mobilizer reaction (SimbodyMatterSubsystem::calcMobilizerReactionForces):
// the force and moment the parent applies to the child across `joint`'s
// mobilizer, at the origin of the child's mobilizer frame M, ground axes.
// A 6-dof mobilizer (bushing6) carries none: its load is the element's
// (element6_force).
#pragma once
#include <Simbody.h>

#include <map>
#include <string>
#include <vector>

#include "model/spec.h"

namespace neckval {

// The bodies of the section above the cut below `body`: it and its
// outboard bodies (by the model's parent names).
std::vector<std::string> findSectionBodies(const ModelSpec& spec, const std::string& body);

// (moment about p_G, force), ground axes; p_G a point in ground.
SimTK::SpatialVec calcSectionLoad(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s,
                                  const std::vector<SimTK::MobilizedBodyIndex>& bodies, const SimTK::Vec3& gravity,
                                  const SimTK::Vec3& p_G);

// The load at rest (accelerations zero) of bodies whose mass centres are at
// c0_G (same order), about p0_G: (sum (c0_i - p0) x (-m_i g), -sum m_i g).
SimTK::SpatialVec calcRestSectionLoad(const std::vector<double>& masses, const std::vector<SimTK::Vec3>& c0_G,
                                      const SimTK::Vec3& gravity, const SimTK::Vec3& p0_G);

// The reaction on the child of mobilized body `mbx`, at its M origin,
// ground axes (moment, force).
SimTK::SpatialVec calcMobilizerReaction(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s,
                                        SimTK::MobilizedBodyIndex mbx);

}  // namespace neckval
