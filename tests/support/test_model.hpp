#pragma once
// The model the framework's own tests fly, so that they need no plugin: the core's
// planar double integrator (state [x_m, y_m, vx_mps, vy_mps], control [ax_mps2,
// ay_mps2] in a box, speed capped), which stops, says when it is at rest and bounds its
// travel, as the safety scheme and neighbour culling need.
#include "skein/framework/mpc/models/planar_double_integrator.hpp"

namespace skein::testing {

using PlanarDoubleIntegrator = skein::PlanarDoubleIntegrator;

}  // namespace skein::testing
