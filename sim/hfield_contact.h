// A smooth sphere-on-height-field contact for MuJoCo 2.2.2.
//
// MuJoCo's own height-field collider treats every grid triangle as a convex prism and gives a
// rolling sphere a second, slightly tilted contact each time it nears a triangle edge (about
// every 25 cm at a 0.5 m grid). On a car those kicks excite the wheel-hop mode and show up as
// 0.05..0.2 m/s^2 of spurious vibration in the poses an IMU is synthesised from. This collider
// instead gives one contact per sphere against the Catmull-Rom (C1) interpolation of the
// height samples, so the contact normal and depth change smoothly as the wheel rolls.
#pragma once

#include <mujoco/mujoco.h>

namespace galio {

// Registers the collider in MuJoCo's collision table for (hfield, sphere) pairs; idempotent and
// safe to call from several threads. Affects every model in the process.
void InstallSmoothHfieldContact();

// Height [m] of the interpolated surface of hfield geom `geom` at world (x, y), and the unit
// surface normal (world frame) when `normal` is not null. Uses d->geom_xpos / geom_xmat.
double HfieldSurfaceHeight(const mjModel* m, const mjData* d, int geom, double x, double y,
                           mjtNum normal[3]);

}  // namespace galio
