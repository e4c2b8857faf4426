#include "estimator/common/params_yaml.h"

#include <sstream>

namespace galio {
namespace {

void ApplyNode(const YAML::Node& node, const std::string& prefix, const std::string& source,
               ParamSet* params) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      ApplyNode(kv.second, prefix.empty() ? key : prefix + "." + key, source, params);
    }
    return;
  }
  if (prefix.empty()) return;  // an empty document sets nothing
  if (!params->Has(prefix)) throw ConfigError(source + ": unknown parameter '" + prefix + "'");
  std::string text;
  if (node.IsSequence()) {
    for (const auto& item : node) {
      if (!item.IsScalar()) throw ConfigError(source + ": '" + prefix + "' is not a flat list");
      text += (text.empty() ? "" : ",") + item.as<std::string>();
    }
  } else if (node.IsScalar()) {
    text = node.as<std::string>();
  } else {
    throw ConfigError(source + ": parameter '" + prefix + "' has no value");
  }
  try {
    params->Set(prefix, text);
  } catch (const ConfigError& e) {
    throw ConfigError(source + ": " + e.what());
  }
}

}  // namespace

void ApplyYaml(const YAML::Node& node, const std::string& source, ParamSet* params) {
  if (!node.IsDefined() || node.IsNull()) return;
  if (!node.IsMap()) throw ConfigError(source + ": expected a map of parameters");
  ApplyNode(node, "", source, params);
}

YAML::Node ParamsToYaml(const ParamSet& params) {
  YAML::Node root;
  for (const auto& [key, entry] : params.entries()) {
    std::vector<std::string> parts;
    std::stringstream ss(key);
    std::string part;
    while (std::getline(ss, part, '.')) parts.push_back(part);
    // Walk down with fresh handles; yaml-cpp node assignment would alias otherwise.
    std::vector<YAML::Node> chain{root};
    for (size_t i = 0; i + 1 < parts.size(); ++i) chain.push_back(chain.back()[parts[i]]);
    const std::string value = entry.get();
    if (!value.empty() && value.front() == '[') {
      chain.back()[parts.back()] = YAML::Load(value);
    } else {
      chain.back()[parts.back()] = value;
    }
  }
  return root;
}

}  // namespace galio
