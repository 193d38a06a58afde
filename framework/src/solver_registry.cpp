#include "skein/framework/optimization/solver_registry.hpp"

#include "skein/framework/error.hpp"

namespace skein {

void SolverRegistry::add(SolverInfo info, Factory factory) {
  const std::string name = info.name;
  if (entries_.count(name) != 0) {
    throw Error("solver " + quote_input(name) +
                " registered twice (it is built in or was added by an earlier plugin); give the "
                "new backend a name of its own");
  }
  entries_.emplace(name, Entry{std::move(info), std::move(factory)});
}

bool SolverRegistry::contains(const std::string& name) const { return entries_.count(name) != 0; }

const SolverRegistry::Entry& SolverRegistry::find(const std::string& name) const {
  const auto it = entries_.find(name);
  if (it == entries_.end()) {
    throw InputError("unknown solver " + quote_input(name) + "; valid solvers: " + join(names()));
  }
  return it->second;
}

const SolverInfo& SolverRegistry::info(const std::string& name) const { return find(name).info; }

std::vector<SolverInfo> SolverRegistry::list() const {
  std::vector<SolverInfo> out;
  for (const auto& [name, entry] : entries_) out.push_back(entry.info);
  return out;
}

std::vector<std::string> SolverRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, entry] : entries_) out.push_back(name);
  return out;
}

std::unique_ptr<Solver> SolverRegistry::make(const std::string& name,
                                             const OptionMap& options) const {
  const Entry& entry = find(name);
  if (!entry.info.available) {
    throw InputError("solver '" + name + "' is " + entry.info.unavailable_reason);
  }
  return entry.factory(options);
}

}  // namespace skein
