#pragma once
// The rendezvous problem: planar double integrators that meet at a point or take up
// the vertices of a regular polygon, without coming closer than a safety distance.
// It exists to show that skein's concepts are not shaped around UAVs.
#include <memory>

#include "skein/scenario/plugin.hpp"

namespace skein::rendezvous {

std::shared_ptr<const ProblemPlugin> make_rendezvous_plugin();

}  // namespace skein::rendezvous
