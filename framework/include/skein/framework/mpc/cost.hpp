#pragma once
// Cost: a named collection of weighted cost terms, J = sum_i w_i * term_i.
// Terms are listed, reweighted and switched off by name (scenario files do this).
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "skein/framework/mpc/cost_term.hpp"

namespace skein {

class Cost {
 public:
  struct Entry {
    std::shared_ptr<const CostTerm> term;
    double weight = 1.0;
    bool enabled = true;
  };

  // Throws Error if a term of that name is already present.
  void add(std::shared_ptr<const CostTerm> term, double weight = 1.0);

  std::vector<std::string> names() const;
  bool contains(const std::string& name) const;
  // The following throw InputError for an unknown name, listing the valid ones.
  double weight(const std::string& name) const;
  bool enabled(const std::string& name) const;
  void set_weight(const std::string& name, double weight);  // finite, >= 0
  void set_enabled(const std::string& name, bool enabled);

  // Each term's work for one local problem (CostTerm::prepare), by entry: made once
  // when the problem is built, handed to every evaluation of it.
  using Prepared = std::vector<std::shared_ptr<const PreparedTerm>>;
  Prepared prepare(const ProblemSetting& setting) const;

  // The weighted sum. `prepared` is prepare()'s answer for the problem the context
  // belongs to (each term sees its own as context.prepared), or null.
  double evaluate(const CostContext& context, const Prepared* prepared = nullptr) const;
  // The weighted sum in the first `used` lanes of a block, into totals, with evaluate()'s
  // bits: terms with a lane version (CostTerm::value_lanes) run on the block; for one
  // without, scalar_value(entry, lane) gives that entry's unweighted value at that lane's
  // plan (only for the used lanes: the others of a short last block are spare).
  using ScalarValue = std::function<double(std::size_t entry, int lane)>;
  void evaluate_lanes(const LaneCostContext& context, const Prepared* prepared, int used,
                      const ScalarValue& scalar_value, double* totals) const;
  // Entry k's unweighted value (its term's value() with its prepared work).
  double entry_value(std::size_t k, const CostContext& context, const Prepared* prepared) const;
  // True when every enabled term of non-zero weight offers derivatives.
  bool differentiable() const;
  // The weighted sum on dual numbers; only for a differentiable() cost.
  Dual evaluate_dual(const DualCostContext<Dual>& context,
                     const Prepared* prepared = nullptr) const;
  Dual2 evaluate_dual(const DualCostContext<Dual2>& context,
                      const Prepared* prepared = nullptr) const;
  // Weighted value of each enabled term, in insertion order.
  std::vector<std::pair<std::string, double>> breakdown(const CostContext& context) const;

  const std::vector<Entry>& entries() const { return entries_; }

 private:
  Entry& find(const std::string& name);
  const Entry& find(const std::string& name) const;

  std::vector<Entry> entries_;
};

}  // namespace skein
