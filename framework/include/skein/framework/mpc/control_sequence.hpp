#pragma once
// ControlSequence: the N controls u(k|k) ... u(k+N-1|k) an agent plans.
//
// Stored as an m x N matrix whose column q is u(k+q|k). Eigen is column-major, so the
// flat decision vector a solver works on is the same memory, step after step:
// [u(k)_0 .. u(k)_{m-1}, u(k+1)_0, ...].
#include <Eigen/Core>

namespace skein {

class ControlSequence {
 public:
  ControlSequence() = default;
  ControlSequence(int control_dim, int steps);  // zeros
  explicit ControlSequence(Eigen::MatrixXd values);
  // Reads a flat decision vector of length control_dim * steps.
  static ControlSequence from_flat(const Eigen::Ref<const Eigen::VectorXd>& flat, int control_dim);

  int control_dim() const { return static_cast<int>(values_.rows()); }
  int steps() const { return static_cast<int>(values_.cols()); }
  Eigen::VectorXd at(int q) const { return values_.col(q); }
  const Eigen::MatrixXd& values() const { return values_; }
  Eigen::VectorXd flat() const;

  // Drop the first control and extend by holding the last: the plan made at step k
  // re-indexed for step k+1 (eq. 3-11's g_best * A).
  ControlSequence shifted() const;

 private:
  Eigen::MatrixXd values_;
};

// The same shift on a flat decision vector.
Eigen::VectorXd shift_held(const Eigen::Ref<const Eigen::VectorXd>& flat, int control_dim);

}  // namespace skein
