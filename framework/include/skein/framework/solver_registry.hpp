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

#include "skein/framework/options.hpp"
#include "skein/framework/solver.hpp"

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

}  // namespace skein
