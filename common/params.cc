#include "common/params.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>

namespace galio {
namespace {

const char kVec3Range[] = "[x, y, z]";  // how a vector parameter shows its range

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

double ParseDouble(const std::string& key, const std::string& text) {
  const std::string t = Trim(text);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE || !std::isfinite(v)) {
    throw ConfigError("parameter '" + key + "': '" + text + "' is not a number");
  }
  return v;
}

std::string JoinChoices(const std::vector<std::string>& choices) {
  std::string joined;
  for (const auto& c : choices) joined += (joined.empty() ? "" : "|") + c;
  return joined;
}

std::string NotOneOf(const std::string& key, const std::string& text, const std::string& range) {
  return "parameter '" + key + "': '" + text + "' is not one of " + range;
}

std::string FormatDouble(double v) {
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

}  // namespace

std::string ParamSet::FullKey(const std::string& key) const {
  std::string full;
  for (const auto& p : prefixes_) full += p + ".";
  return full + key;
}

void ParamSet::Add(Entry entry) { entries_[entry.key] = std::move(entry); }

void ParamSet::Double(const std::string& key, double* value, const std::string& unit, double lo,
                      double hi, const std::string& doc) {
  const std::string full = FullKey(key);
  Entry e{full, unit, doc, "[" + FormatDouble(lo) + ", " + FormatDouble(hi) + "]", {}, {}};
  e.set = [full, value, lo, hi](const std::string& text) {
    const double v = ParseDouble(full, text);
    if (v < lo || v > hi) {
      throw ConfigError("parameter '" + full + "': " + Trim(text) + " is out of range [" +
                        FormatDouble(lo) + ", " + FormatDouble(hi) + "]");
    }
    *value = v;
  };
  e.get = [value] { return FormatDouble(*value); };
  Add(std::move(e));
}

void ParamSet::Int(const std::string& key, int* value, const std::string& unit, int lo, int hi,
                   const std::string& doc) {
  const std::string full = FullKey(key);
  Entry e{full, unit, doc, "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]", {}, {}};
  e.set = [full, value, lo, hi](const std::string& text) {
    const std::string t = Trim(text);
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(t.c_str(), &end, 10);
    if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE) {
      throw ConfigError("parameter '" + full + "': '" + text + "' is not an integer");
    }
    if (v < lo || v > hi) {
      throw ConfigError("parameter '" + full + "': " + t + " is out of range [" +
                        std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    *value = static_cast<int>(v);
  };
  e.get = [value] { return std::to_string(*value); };
  Add(std::move(e));
}

void ParamSet::Bool(const std::string& key, bool* value, const std::string& doc) {
  const std::string full = FullKey(key);
  Entry e{full, "", doc, "true|false", {}, {}};
  e.set = [full, value](const std::string& text) {
    const std::string t = Trim(text);
    if (t == "true" || t == "1" || t == "yes" || t == "on") {
      *value = true;
    } else if (t == "false" || t == "0" || t == "no" || t == "off") {
      *value = false;
    } else {
      throw ConfigError("parameter '" + full + "': '" + text + "' is not true or false");
    }
  };
  e.get = [value] { return std::string(*value ? "true" : "false"); };
  Add(std::move(e));
}

void ParamSet::String(const std::string& key, std::string* value,
                      const std::vector<std::string>& choices, const std::string& doc) {
  const std::string full = FullKey(key);
  const std::string range = JoinChoices(choices);
  Entry e{full, "", doc, range, {}, {}};
  e.set = [full, value, choices, range](const std::string& text) {
    const std::string t = Trim(text);
    if (!choices.empty()) {
      bool ok = false;
      for (const auto& c : choices) ok = ok || c == t;
      if (!ok) throw ConfigError(NotOneOf(full, t, range));
    }
    *value = t;
  };
  e.get = [value] { return *value; };
  Add(std::move(e));
}

void ParamSet::AddChoice(const std::string& key, const std::vector<std::string>& names,
                         const std::string& doc, std::function<void(size_t)> select,
                         std::function<std::string()> get) {
  const std::string full = FullKey(key);
  const std::string range = JoinChoices(names);
  Entry e{full, "", doc, range, {}, std::move(get)};
  e.set = [full, names, range, select = std::move(select)](const std::string& text) {
    const std::string t = Trim(text);
    for (size_t i = 0; i < names.size(); ++i) {
      if (names[i] == t) {
        select(i);
        return;
      }
    }
    throw ConfigError(NotOneOf(full, t, range));
  };
  Add(std::move(e));
}

void ParamSet::Vec3(const std::string& key, Eigen::Vector3d* value, const std::string& unit,
                    const std::string& doc) {
  const std::string full = FullKey(key);
  Entry e{full, unit, doc, kVec3Range, {}, {}};
  e.set = [full, value](const std::string& text) {
    std::string t = Trim(text);
    if (!t.empty() && t.front() == '[' && t.back() == ']') t = t.substr(1, t.size() - 2);
    std::vector<std::string> parts;
    std::stringstream ss(t);
    std::string item;
    while (std::getline(ss, item, ',')) parts.push_back(item);
    if (parts.size() != 3) {
      throw ConfigError("parameter '" + full + "': '" + text + "' is not a list of 3 numbers");
    }
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = ParseDouble(full, parts[i]);
    *value = v;
  };
  e.get = [value] {
    return "[" + FormatDouble(value->x()) + ", " + FormatDouble(value->y()) + ", " +
           FormatDouble(value->z()) + "]";
  };
  Add(std::move(e));
}

void ParamSet::Set(const std::string& key, const std::string& value) {
  const auto it = entries_.find(key);
  if (it != entries_.end()) return it->second.set(value);
  // One component of a vector, `key.x` (a sweep's axis is a number): the other two kept.
  const size_t dot = key.rfind('.');
  const std::string base = dot == std::string::npos ? "" : key.substr(0, dot);
  const std::string axis = dot == std::string::npos ? "" : key.substr(dot + 1);
  const auto vec = entries_.find(base);
  if (vec == entries_.end() || vec->second.range != kVec3Range ||
      (axis != "x" && axis != "y" && axis != "z")) {
    throw ConfigError("unknown parameter '" + key + "'");
  }
  std::string now = vec->second.get();
  now = now.substr(1, now.size() - 2);
  std::vector<std::string> parts;
  std::stringstream ss(now);
  std::string item;
  while (std::getline(ss, item, ',')) parts.push_back(item);
  parts[static_cast<size_t>(axis[0] - 'x')] = value;
  vec->second.set(parts[0] + "," + parts[1] + "," + parts[2]);
}

void ParamSet::SetAssignment(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("'" + assignment + "' is not of the form key=value");
  }
  Set(Trim(assignment.substr(0, eq)), assignment.substr(eq + 1));
}

std::string ParamSet::Get(const std::string& key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) throw ConfigError("unknown parameter '" + key + "'");
  return it->second.get();
}

std::string ParamSet::Describe() const {
  std::ostringstream os;
  for (const auto& [key, e] : entries_) {
    os << key << " = " << e.get();
    if (!e.unit.empty()) os << " [" << e.unit << "]";
    if (!e.range.empty()) os << "  " << e.range;
    os << "  " << e.doc << "\n";
  }
  return os.str();
}

}  // namespace galio
