#pragma once
// LaneBlock: a block of candidate plans side by side, one SIMD lane each, so that a
// model and its cost terms evaluate `lanes` candidates with one instruction stream.
//
// Layout (structure of arrays): value e of candidate l is at data[e * lanes + l], so the
// `lanes` values of one state component at one step are contiguous and load as one
// vector. Controls follow the decision's own order (e = q m + i, u_i at step q);
// states the rollout's (e = q n + r, x_r at step q, q = 0 .. N, column 0 the current
// state in every lane). `lanes` is lane_count() (lane_math.hpp) for the running machine.
namespace skein {

struct LaneBlock {
  int lanes = 1;
  int state_dim = 0;
  int control_dim = 0;
  int steps = 0;                     // N
  const double* controls = nullptr;  // control_dim x N per lane
  double* states = nullptr;          // state_dim x (N + 1) per lane

  const double* control(int i, int q) const { return controls + (q * control_dim + i) * lanes; }
  double* state(int r, int q) const { return states + (q * state_dim + r) * lanes; }
};

}  // namespace skein
