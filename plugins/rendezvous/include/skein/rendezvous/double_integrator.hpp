#pragma once
// The rendezvous plugin's vehicles: the core's planar double integrator
// (skein/framework/mpc/models/planar_double_integrator.hpp).
#include "skein/framework/mpc/models/planar_double_integrator.hpp"

namespace skein::rendezvous {

using DoubleIntegrator = PlanarDoubleIntegrator;

}  // namespace skein::rendezvous
