// The channel-quantity table's entries, one per quantity: the function that
// computes it, then its descriptor (model/channel_quantities.h:
// ChannelQuantityInfo: name, SI unit, meaning, stage, body, relative_to,
// point, joint, components, measures, notes, cuts). An X-macro list, no include
// guard: model/channel_quantities.cpp includes it for the descriptors (the
// loader, the stages, docs/case-format.md), model/builder_channels.cpp for
// the functions (each returns the channel's reader, PreparedChannel in
// model/builder_impl.h), so that io and the docs stay free of Simbody and a
// quantity is still one entry. U, O, R: FieldUse unused, optional, required.
// The planar quantities' functions are in builder_channels.cpp; seed 002's
// 3-D ones are spatial::SpatialParts' calc functions (builder_spatial.cpp),
// read through spatialQuantity.
//
// NECKVAL_CHANNEL_QUANTITY(function, {name, SI unit, meaning, stage, body, relative_to, point, joint, components, measures, notes, cuts})
NECKVAL_CHANNEL_QUANTITY(prepareRelativeAngle, {"relative_angle", "rad", "rotation of `body` relative to `relative_to` about z", 0, R, R, U, U, {}, {}, "", {}})
NECKVAL_CHANNEL_QUANTITY(prepareBodyAngle, {"body_angle", "rad", "rotation of `body` about world z", 0, R, U, U, U, {}, {}, "", {}})
NECKVAL_CHANNEL_QUANTITY(prepareJointAngle, {"joint_angle", "rad", "the joint's pin angle (its initial value if locked)", -1, U, U, U, R, {}, {}, "", {}})
NECKVAL_CHANNEL_QUANTITY(prepareJointSlide, {"joint_slide", "m", "the joint's slide (its initial value if locked)", -1, U, U, U, R, {}, {}, "", {}})
NECKVAL_CHANNEL_QUANTITY(prepareJointMoment, {"joint_moment", "N m", "the joint laws' resistive torque (positive opposes positive joint angle; 0 if locked)", -1, U, U, U, R, {}, {}, "", {}})
NECKVAL_CHANNEL_QUANTITY(prepareContactMoment, {"contact_moment", "N m", "the torque of the relative_rotation law (rotational_stop) named by `joint`, >= 0 (0 while the contact is open)", 1, U, U, U, R, {}, {}, "", {}})
NECKVAL_CHANNEL_QUANTITY(prepareJointForce, {"joint_force", "N", "the joint laws' resistive force along the slide (positive opposes positive slide)", -1, U, U, U, R, {}, {}, "", {}})
NECKVAL_CHANNEL_QUANTITY(preparePointAcceleration, {"point_acceleration", "m/s^2", "acceleration of `point` of `body`", 2, R, O, O, U, kXyzr, kMeasures,
                                                    "`point` default com; `relative_to` the frame of the components (default world); `measure` kinematic "
                                                    "(d2p/dt2) or accelerometer (a - g, what a sensor reads)",
                                                    {}})
NECKVAL_CHANNEL_QUANTITY(prepareChordal, {"chordal_displacement", "m", "distance of `point` of `body` from its t = 0 position, both in the `relative_to` frame", 0, R, R, O, U, {}, {}, "`point` default com", {}})
NECKVAL_CHANNEL_QUANTITY(prepareAngularVelocity, {"angular_velocity", "rad/s", "angular velocity of `body` about z, minus `relative_to`'s if given", 1, R, O, U, U, {}, {}, "", {}})
NECKVAL_CHANNEL_QUANTITY(prepareAngularAcceleration, {"angular_acceleration", "rad/s^2", "angular acceleration of `body` about z, minus `relative_to`'s if given", 2, R, O, U, U, {}, {}, "", {}})
NECKVAL_CHANNEL_QUANTITY(prepareInputAcceleration, {"input_acceleration", "m/s^2", "the input pulse as the case's column gives it", -1, U, U, U, U, {}, {}, "", {}})
NECKVAL_CHANNEL_QUANTITY(prepareInputVelocity, {"input_velocity", "m/s", "the base speed the input gives", -1, U, U, U, U, {}, {}, "", {}})
// seed 002's 3-D quantities (model/builder_spatial.cpp says how each is computed)
NECKVAL_CHANNEL_QUANTITY(spatialQuantity<&spatial::SpatialParts::calcAngularVelocity3d>, {"angular_velocity_3d", "rad/s", "angular velocity of `body` in ground axes, minus `relative_to`'s", 1, R, O, U, U, kXyz, {}, "", {}})
NECKVAL_CHANNEL_QUANTITY(spatialQuantity<&spatial::SpatialParts::calcAngularAcceleration3d>, {"angular_acceleration_3d", "rad/s^2", "angular acceleration of `body` in ground axes, minus `relative_to`'s", 2, R, O, U, U, kXyz, {}, "", {}})
NECKVAL_CHANNEL_QUANTITY(spatialQuantity<&spatial::SpatialParts::calcDisplacementLab>, {"displacement_lab", "m", "`point` of `body` relative to the origin of `relative_to` (ground if empty), ground axes, minus its rest value", 0, R, O, O, U, kXyzr, {}, "`point` default com", {}})
NECKVAL_CHANNEL_QUANTITY(spatialQuantity<&spatial::SpatialParts::calcRotationAngle>, {"rotation_angle", "rad", "angle of the rotation of `body` relative to `relative_to` since rest (angle-axis, 0 to pi): the turn about whatever axis it is", 0, R, O, U, U, {}, {}, "", {}})
NECKVAL_CHANNEL_QUANTITY(spatialQuantity<&spatial::SpatialParts::calcRotationBryant>, {"rotation_bryant", "rad", "rotation of `body` relative to `relative_to` since rest; y, z: Bryant y-z-x angles, x: first x-z-y angle", 0, R, O, U, U, {"y", "z", "x"}, {}, "", {}})
NECKVAL_CHANNEL_QUANTITY(spatialQuantity<&spatial::SpatialParts::calcLineAngle>, {"line_angle", "rad", "rotation of the line from `relative_to`'s origin to `point` of `body` since rest", 0, R, O, O, U, {"y", "x"}, {}, "`point` default com", {}})
NECKVAL_CHANNEL_QUANTITY(spatialQuantity<&spatial::SpatialParts::calcLineLeadAngle>, {"line_lead_angle", "rad", "line_angle minus the body's rotation_bryant relative to ground (head lag)", 0, R, O, O, U, {"y", "x"}, {}, "`point` default com", {}})
NECKVAL_CHANNEL_QUANTITY(spatialQuantity<&spatial::SpatialParts::calcElement6Force>, {"element6_force", "N", "resistive force of `joint`'s 6x6 element, its rest frame", 1, U, U, U, R, kXyz, {}, "", {}})
NECKVAL_CHANNEL_QUANTITY(spatialQuantity<&spatial::SpatialParts::calcElement6Moment>, {"element6_moment", "N m", "resistive moment of `joint`'s 6x6 element, its rest frame", 1, U, U, U, R, kXyz, {}, "", {}})
// Neck loads (model/section_loads.h): Newton-Euler on the bodies above a cut, and Simbody's reaction.
NECKVAL_CHANNEL_QUANTITY(spatialQuantity<&spatial::SpatialParts::calcSectionForce>, {"section_force", "N", "force applied across the cut below `body` to it and its outboard bodies, gravity excluded: sum m (a - g)", 2, R, O, U, U, kXyz, kLoadMeasures,
                                                                                     "components in `relative_to`'s axes (default ground); `measure` total, or zeroed (minus the load at rest in "
                                                                                     "the initial pose, as a cell zeroed before the test); `cut` below_body (default: the section is `body` and its outboard "
                                                                                     "bodies) or above_body (`body` excluded: a cell at the top of a potting that holds `body`); below_body_spine, "
                                                                                     "above_body_spine: the same section, cut through the spine only (the forces of muscles that cross the cut are left out: "
                                                                                     "their lower ends held by something other than the cell, as Kang 2018's ring)",
                                                                                     {"below_body", "above_body", "below_body_spine", "above_body_spine"}})
NECKVAL_CHANNEL_QUANTITY(spatialQuantity<&spatial::SpatialParts::calcSectionMoment>, {"section_moment", "N m", "moment of the same load about `point` of `body`", 2, R, O, O, U, kXyz, kLoadMeasures, "`point` default the body's origin (a point of `body` also with cut = above_body); components, `measure` and `cut` as section_force", {"below_body", "above_body", "below_body_spine", "above_body_spine"}})
NECKVAL_CHANNEL_QUANTITY(spatialQuantity<&spatial::SpatialParts::calcMobilizerReactionForce>, {"mobilizer_reaction_force", "N", "force the parent applies to the child across `joint`'s mobilizer (Simbody calcMobilizerReactionForces)", 2, U, O, U, R, kXyz, {}, "components in `relative_to`'s axes (default ground); 0 for a 6-dof bushing6", {}})
NECKVAL_CHANNEL_QUANTITY(spatialQuantity<&spatial::SpatialParts::calcMobilizerReactionMoment>, {"mobilizer_reaction_moment", "N m", "moment of that reaction about the origin of the child's mobilizer frame M", 2, U, O, U, R, kXyz, {}, "as mobilizer_reaction_force", {}})
