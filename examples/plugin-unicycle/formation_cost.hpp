#pragma once
// A robot's cost in the unicycle formation, with its default weights; a scenario's
// `costs:` reweights or switches off any term by name. p(k+q) is the planned (x, y).
//
//   unicycle.slot        skein::TrackingTerm: sum_{q=1..N} |p(k+q) - slot(t_k + q dt)|^2,
//                        the slot moving with the reference point (formation_config.hpp)
//   unicycle.separation  skein::SeparationTerm: sum_j sum_q max(0, r_a - d_j(q))^2, d_j(q)
//                        the closest approach to neighbour j's step-(k-1) prediction
//                        within the interval (q-1, q]; r_a = separation_activation_m
//   unicycle.effort      skein::EffortTerm: sum_q |u(k+q)|^2 (speed and turn rate)
//   unicycle.heading     the plugin's own (heading_term.hpp)
#include <memory>

#include <skein/framework/mpc/cost.hpp>

#include "formation_config.hpp"

namespace unicycle {

std::shared_ptr<skein::Cost> robot_cost(const FormationConfig& config, const Robot& robot);

}  // namespace unicycle
