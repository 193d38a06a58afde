#include "skein/framework/mpc/cost.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "skein/framework/error.hpp"

namespace skein {

void Cost::add(std::shared_ptr<const CostTerm> term, double weight) {
  SKEIN_ASSERT(term != nullptr, "Cost::add needs a term");
  if (contains(term->name())) throw Error("cost term '" + term->name() + "' added twice");
  entries_.push_back({std::move(term), weight, true});
  set_weight(entries_.back().term->name(), weight);
}

std::vector<std::string> Cost::names() const {
  std::vector<std::string> out;
  for (const auto& entry : entries_) out.push_back(entry.term->name());
  return out;
}

bool Cost::contains(const std::string& name) const {
  for (const auto& entry : entries_) {
    if (entry.term->name() == name) return true;
  }
  return false;
}

const Cost::Entry& Cost::find(const std::string& name) const {
  for (const auto& entry : entries_) {
    if (entry.term->name() == name) return entry;
  }
  throw InputError("unknown cost term " + quote_input(name) + "; valid terms: " + join(names()));
}

Cost::Entry& Cost::find(const std::string& name) {
  return const_cast<Entry&>(static_cast<const Cost&>(*this).find(name));
}

double Cost::weight(const std::string& name) const { return find(name).weight; }
bool Cost::enabled(const std::string& name) const { return find(name).enabled; }

void Cost::set_weight(const std::string& name, double weight) {
  if (!std::isfinite(weight) || weight < 0.0) {
    throw InputError("weight of cost term '" + name + "' must be finite and >= 0 (got " +
                     std::to_string(weight) + ")");
  }
  find(name).weight = weight;
}

void Cost::set_enabled(const std::string& name, bool enabled) { find(name).enabled = enabled; }

Cost::Prepared Cost::prepare(const ProblemSetting& setting) const {
  Prepared prepared;
  prepared.reserve(entries_.size());
  for (const auto& entry : entries_) {
    const bool counts = entry.enabled && entry.weight != 0.0;
    prepared.push_back(counts ? entry.term->prepare(setting) : nullptr);
  }
  return prepared;
}

namespace {

// The context as term k sees it: with what it prepared for the problem, if anything.
template <class Context>
Context for_term(const Context& context, const Cost::Prepared* prepared, std::size_t k) {
  Context term_context = context;
  term_context.prepared = prepared != nullptr ? (*prepared)[k].get() : nullptr;
  return term_context;
}

}  // namespace

double Cost::evaluate(const CostContext& context, const Prepared* prepared) const {
  SKEIN_ASSERT(prepared == nullptr || prepared->size() == entries_.size(),
               "prepared work must come from this cost's prepare()");
  double total = 0.0;
  for (std::size_t k = 0; k < entries_.size(); ++k) {
    const Entry& entry = entries_[k];
    if (entry.enabled && entry.weight != 0.0) {
      total += entry.weight * entry.term->value(for_term(context, prepared, k));
    }
  }
  return total;
}

double Cost::entry_value(std::size_t k, const CostContext& context,
                         const Prepared* prepared) const {
  return entries_[k].term->value(for_term(context, prepared, k));
}

void Cost::evaluate_lanes(const LaneCostContext& context, const Prepared* prepared, int used,
                          const ScalarValue& scalar_value, double* totals) const {
  SKEIN_ASSERT(prepared == nullptr || prepared->size() == entries_.size(),
               "prepared work must come from this cost's prepare()");
  const int lanes = context.block.lanes;
  std::fill_n(totals, lanes, 0.0);
  thread_local std::vector<double> values;
  values.resize(static_cast<std::size_t>(lanes));
  for (std::size_t k = 0; k < entries_.size(); ++k) {
    const Entry& entry = entries_[k];
    if (!entry.enabled || entry.weight == 0.0) continue;
    if (!entry.term->value_lanes(for_term(context, prepared, k), values.data())) {
      for (int l = 0; l < used; ++l) values[l] = scalar_value(k, l);
    }
    for (int l = 0; l < used; ++l) totals[l] += entry.weight * values[l];
  }
}

bool Cost::differentiable() const {
  for (const auto& entry : entries_) {
    if (entry.enabled && entry.weight != 0.0 && !entry.term->differentiable()) return false;
  }
  return true;
}

namespace {

template <class T, class Entries>
T weighted_sum(const Entries& entries, const DualCostContext<T>& context,
               const Cost::Prepared* prepared) {
  SKEIN_ASSERT(prepared == nullptr || prepared->size() == entries.size(),
               "prepared work must come from this cost's prepare()");
  T total = constant_like(context.controls(0, 0), 0.0);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const auto& entry = entries[k];
    if (entry.enabled && entry.weight != 0.0) {
      total += entry.weight * entry.term->value_dual(for_term(context, prepared, k));
    }
  }
  return total;
}

}  // namespace

Dual Cost::evaluate_dual(const DualCostContext<Dual>& context, const Prepared* prepared) const {
  return weighted_sum(entries_, context, prepared);
}

Dual2 Cost::evaluate_dual(const DualCostContext<Dual2>& context, const Prepared* prepared) const {
  return weighted_sum(entries_, context, prepared);
}

std::vector<std::pair<std::string, double>> Cost::breakdown(const CostContext& context) const {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& entry : entries_) {
    if (entry.enabled)
      out.emplace_back(entry.term->name(), entry.weight * entry.term->value(context));
  }
  return out;
}

}  // namespace skein
