#include "skein/framework/local_problem.hpp"

#include "skein/framework/error.hpp"

namespace skein {

double LocalProblem::evaluate_with_gradient(const Eigen::Ref<const Eigen::VectorXd>&,
                                            Eigen::Ref<Eigen::VectorXd>) const {
  throw Error(label() + " offers no gradient");
}

double LocalProblem::evaluate_with_hessian(const Eigen::Ref<const Eigen::VectorXd>&,
                                           Eigen::Ref<Eigen::VectorXd>,
                                           Eigen::Ref<Eigen::MatrixXd>) const {
  throw Error(label() + " offers no Hessian");
}

}  // namespace skein
