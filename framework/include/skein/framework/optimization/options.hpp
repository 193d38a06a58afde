#pragma once
// Options of a backend: a typed struct with defaults, and a string map on top of it for
// scenario files and the command line.
//
// A backend's options struct lists its fields once, in a `visit` member:
//
//   struct MyOptions {
//     int population_size = 30;
//     template <class Visitor> void visit(Visitor& v) {
//       v("population", population_size, "individuals per generation");
//     }
//     void validate() const;  // throws InputError naming the option and what is valid
//                             // (or validate(owner), for a struct several backends share)
//   };
//
// From that one list, parse_options() fills the struct from a map (rejecting unknown
// keys with the list of valid ones, and values of the wrong type) and
// describe_options() lists every option with its type, default and meaning.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace skein {

using OptionMap = std::map<std::string, std::string, std::less<>>;

struct OptionInfo {
  std::string name;
  std::string type;  // "int", "real", "bool", "string"
  std::string default_value;
  std::string description;
};

// Text forms used for defaults and parsing ("inf" and "-inf" are valid reals).
std::string format_option_value(double value);
std::string format_option_value(long long value);
std::string format_option_value(bool value);

// Fills typed fields from a map; `owner` names the backend in error messages.
class OptionReader {
 public:
  OptionReader(const OptionMap& values, std::string owner);

  void operator()(std::string_view name, int& field, std::string_view description);
  void operator()(std::string_view name, long long& field, std::string_view description);
  void operator()(std::string_view name, double& field, std::string_view description);
  void operator()(std::string_view name, bool& field, std::string_view description);
  void operator()(std::string_view name, std::string& field, std::string_view description);

  // Throws InputError for every key no field claimed, listing the valid names.
  void finish() const;

 private:
  const std::string* take(std::string_view name);
  [[noreturn]] void bad_value(std::string_view name, const std::string& text,
                              std::string_view expected) const;

  const OptionMap& values_;
  std::string owner_;
  std::vector<std::string> known_;
};

// Collects the name, type, default and meaning of every field.
class OptionDescriber {
 public:
  void operator()(std::string_view name, const int& field, std::string_view description);
  void operator()(std::string_view name, const long long& field, std::string_view description);
  void operator()(std::string_view name, const double& field, std::string_view description);
  void operator()(std::string_view name, const bool& field, std::string_view description);
  void operator()(std::string_view name, const std::string& field, std::string_view description);

  const std::vector<OptionInfo>& infos() const { return infos_; }

 private:
  std::vector<OptionInfo> infos_;
};

// "option 'population' of solver 'de' must be >= 4 (got 2)" — the shape of every
// validate() failure.
[[noreturn]] void reject_option(std::string_view owner, std::string_view name,
                                std::string_view requirement, std::string_view got);

template <class Options>
Options parse_options(const OptionMap& values, const std::string& owner) {
  Options options;
  OptionReader reader(values, owner);
  options.visit(reader);
  reader.finish();
  // A struct shared by several backends takes the owner, so its messages name the
  // backend that was asked for.
  if constexpr (requires { options.validate(owner); }) {
    options.validate(owner);
  } else {
    options.validate();
  }
  return options;
}

template <class Options>
std::vector<OptionInfo> describe_options() {
  Options options;
  OptionDescriber describer;
  options.visit(describer);
  return describer.infos();
}

}  // namespace skein
