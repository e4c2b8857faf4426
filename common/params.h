// Named, typed, range-checked parameters for config structs.
//
// A config struct lists its fields once, with unit, range and meaning:
//   template <class V> void VisitParams(V& v) {
//     v.Double("rpm", &rpm, "rev/min", 300, 1200, "rotation rate");
//   }
// ParamSet collects those fields under dotted keys ("lidar.rpm") so one struct tree can be
// loaded from YAML, overridden by `--set key=value`, printed with its defaults, and checked:
// an unknown key, a malformed value or a value out of range is a ConfigError naming the key.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/input_error.h"

namespace galio {

// A bad parameter: one kind of bad input (exit status 2).
class ConfigError : public InputError {
 public:
  using InputError::InputError;
};

class ParamSet {
 public:
  struct Entry {
    std::string key;
    std::string unit;
    std::string doc;
    std::string range;                            // human-readable range or choices
    std::function<void(const std::string&)> set;  // parses, checks, assigns; throws ConfigError
    std::function<std::string()> get;             // current value as text
  };

  ParamSet() = default;

  // Collects the parameters of a config struct (and its nested groups).
  template <class Config>
  static ParamSet Of(Config* config) {
    ParamSet set;
    config->VisitParams(set);
    return set;
  }

  // Field registration, called from VisitParams.
  void Double(const std::string& key, double* value, const std::string& unit, double lo, double hi,
              const std::string& doc);
  void Int(const std::string& key, int* value, const std::string& unit, int lo, int hi,
           const std::string& doc);
  void Bool(const std::string& key, bool* value, const std::string& doc);
  void String(const std::string& key, std::string* value, const std::vector<std::string>& choices,
              const std::string& doc);  // empty choices: any string
  // An enum chosen by name, as Ceres chooses its LinearSolverType: `choices` pairs each accepted
  // text with its value, and that text is what YAML, --set and Describe() use. The text is
  // parsed once, here; a name not in `choices` is a ConfigError naming the key, the text and
  // the choices. A value outside `choices` (a cast integer) prints as its number, which fails
  // to parse back, so CheckConfigRanges rejects it.
  template <class E>
  void Enum(const std::string& key, E* value, const std::vector<std::pair<std::string, E>>& choices,
            const std::string& doc) {
    std::vector<std::string> names;
    for (const auto& choice : choices) names.push_back(choice.first);
    AddChoice(
        key, names, doc, [value, choices](size_t i) { *value = choices[i].second; },
        [value, choices] {
          for (const auto& choice : choices) {
            if (choice.second == *value) return choice.first;
          }
          return std::to_string(static_cast<long long>(*value));
        });
  }
  void Vec3(const std::string& key, Eigen::Vector3d* value, const std::string& unit,
            const std::string& doc);
  // Nested config struct under "prefix.".
  template <class Config>
  void Group(const std::string& prefix, Config* config) {
    prefixes_.push_back(prefix);
    config->VisitParams(*this);
    prefixes_.pop_back();
  }

  // Sets one parameter from text; throws ConfigError for unknown keys or bad values. A vector's
  // component is a key of its own (`extrinsics.lidar_translation_m.z=0.6`).
  void Set(const std::string& key, const std::string& value);
  // Parses "key=value" as given on the command line.
  void SetAssignment(const std::string& assignment);
  bool Has(const std::string& key) const { return entries_.count(key) > 0; }
  std::string Get(const std::string& key) const;

  const std::map<std::string, Entry>& entries() const { return entries_; }
  // One line per parameter: key = value [unit] (range) doc.
  std::string Describe() const;

 private:
  void Add(Entry entry);
  // A parameter that takes one of `names`; select(i) assigns the i-th choice.
  void AddChoice(const std::string& key, const std::vector<std::string>& names,
                 const std::string& doc, std::function<void(size_t)> select,
                 std::function<std::string()> get);
  std::string FullKey(const std::string& key) const;

  std::vector<std::string> prefixes_;
  std::map<std::string, Entry> entries_;
};

}  // namespace galio
