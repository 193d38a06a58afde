#pragma once
// SolverRegistry: backends by name. make("de", {{"population", "40"}}) builds one;
// list() describes every backend with its options and defaults. An unknown name or
// option is an InputError listing the valid ones; a backend compiled out of this build
// stays listed and says so when asked for.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "skein/framework/optimization/options.hpp"
#include "skein/framework/optimization/solver.hpp"

namespace skein {

struct SolverInfo {
  std::string name;
  std::string summary;  // one line
  std::vector<OptionInfo> options;
  bool available = true;
  std::string unavailable_reason;  // e.g. "not compiled in (SKEIN_WITH_IPOPT=OFF)"
  // What the backend declares, known without building one (so also for a backend
  // compiled out): for listings and for checking a scenario before it runs.
  SolverCapabilities capabilities;
};

class SolverRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Solver>(const OptionMap&)>;

  void add(SolverInfo info, Factory factory);
  bool contains(const std::string& name) const;
  const SolverInfo& info(const std::string& name) const;
  std::vector<SolverInfo> list() const;  // sorted by name
  std::vector<std::string> names() const;

  std::unique_ptr<Solver> make(const std::string& name, const OptionMap& options = {}) const;

 private:
  struct Entry {
    SolverInfo info;
    Factory factory;
  };
  const Entry& find(const std::string& name) const;

  std::map<std::string, Entry, std::less<>> entries_;
};

// Registers a backend from its options struct (options.hpp) and a maker taking the
// parsed options: the listing is described from the struct's `visit`, and every
// make() parses and validates the string map into it first, naming the backend in
// errors. `capabilities` is what the backend's capabilities() answers, stated for the
// listing (known without building one).
//
//   add_solver<MyOptions>(registry, "my-search", "one line for `skein solvers`",
//                         [](MyOptions o) { return std::make_unique<MySearch>(o); },
//                         SolverCapabilities{.stochastic = true});
template <class Options, class Make>
void add_solver(SolverRegistry& registry, const std::string& name, const std::string& summary,
                Make make, SolverCapabilities capabilities, bool available = true,
                std::string unavailable_reason = {}) {
  registry.add({name, summary, describe_options<Options>(), available,
                std::move(unavailable_reason), capabilities},
               [name, make](const OptionMap& values) -> std::unique_ptr<Solver> {
                 return make(parse_options<Options>(values, "solver '" + name + "'"));
               });
}

}  // namespace skein
