#include "apps/run_config.h"

#include <yaml-cpp/yaml.h>

#include "apps/config_loading.h"

namespace galio {
namespace {

constexpr const char* kEstimatorPrefix = "estimator.";

// The leaves of a YAML tree as "a.b=value", with lists joined by commas as ApplyYaml reads
// them.
void Flatten(const YAML::Node& node, const std::string& prefix, std::vector<std::string>* out) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      Flatten(kv.second, prefix.empty() ? key : prefix + "." + key, out);
    }
    return;
  }
  std::string text;
  if (node.IsSequence()) {
    for (const auto& item : node) text += (text.empty() ? "" : ",") + item.as<std::string>();
  } else if (node.IsScalar()) {
    text = node.as<std::string>();
  }
  out->push_back(prefix + "=" + text);
}

}  // namespace

LoadedRunParams LoadRunParams(const std::string& config_file,
                              const std::vector<std::string>& sets) {
  LoadedRunParams loaded;
  ParamSet all = ParamSet::Of(&loaded.params);
  // Checks every key and value of both parts, naming the file or the --set.
  LoadParams(config_file, sets, &all);

  if (!config_file.empty()) {
    const YAML::Node file = YAML::LoadFile(config_file);  // parsed fine just above
    if (file.IsMap() && file["estimator"]) Flatten(file["estimator"], "", &loaded.estimator_sets);
    loaded.sim_changed = file.IsMap() && file["sim"] && !file["sim"].IsNull();
  }
  const std::string prefix = kEstimatorPrefix;
  for (const std::string& s : sets) {
    if (s.compare(0, prefix.size(), prefix) == 0) {
      loaded.estimator_sets.push_back(s.substr(prefix.size()));
    } else {
      loaded.sim_changed = true;  // LoadParams accepted it, so it is a sim.* key
    }
  }
  return loaded;
}

}  // namespace galio
