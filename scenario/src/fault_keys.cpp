#include "skein/scenario/fault_keys.hpp"

namespace skein {

namespace {

// The scenario's top level as far as faults go: `faults` and its keys, declared once
// in FaultSettings::visit.
struct FaultSection {
  FaultSettings faults;
  template <class V>
  void visit(V& v) {
    v.map("faults", faults,
          "injected faults: message loss and delay, dropouts, leader loss, solver failures",
          KeyRules::defaults_to("none"));
  }
};

}  // namespace

FaultSettings read_faults(const ScenarioNode& faults) {
  FaultSettings settings = read_keys<FaultSettings>(faults);
  if (const auto list = faults.find("dropouts")) {
    for (std::size_t i = 0; i < settings.dropouts.size(); ++i) {
      settings.dropouts[i].where = list->at(i)["agent"].where();
    }
  }
  if (const auto leader_loss = faults.find("leader_loss_s")) {
    settings.leader_loss_where = leader_loss->where();
  }
  return settings;
}

std::vector<ScenarioKey> fault_keys() { return describe_keys<FaultSection>(); }

}  // namespace skein
