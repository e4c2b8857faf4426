#include "closed_loop/verdict.h"

#include <cstdio>
#include <stdexcept>

#include "report/json_text.h"

namespace galio {
namespace {

std::string Number(double x) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f", x);
  return text;
}

std::string Bool(bool b) { return b ? "true" : "false"; }

}  // namespace

std::vector<Criterion> Judge(const PassCriteria& p, const DriveSummary& s) {
  std::vector<Criterion> out;
  const auto flag = [&](const char* name, const std::optional<bool>& want, bool got) {
    if (want) out.push_back({name, Bool(*want), Bool(got), got == *want});
  };
  const auto at_most = [&](const char* name, const std::optional<double>& limit, double got) {
    if (limit) out.push_back({name, "<= " + Number(*limit), Number(got), got <= *limit});
  };
  const auto at_least = [&](const char* name, const std::optional<double>& limit, double got) {
    if (limit) out.push_back({name, ">= " + Number(*limit), Number(got), got >= *limit});
  };
  flag("completes", p.completes, s.completed);
  flag("safe_stop", p.safe_stop, s.safe_stop);
  flag("no_collision", p.no_collision, !s.collision);
  at_most("cross_track_max_m", p.cross_track_max_m, s.cross_track_max_m);
  at_most("cross_track_mean_m", p.cross_track_mean_m, s.cross_track_mean_m);
  at_most("localization_max_m", p.localization_max_m, s.localization_max_m);
  at_least("route_fraction_min", p.route_fraction_min, s.route_fraction);
  at_least("clearance_min_m", p.clearance_min_m, s.clearance_min_m);
  if (p.detects_faults) {
    int expected = 0, detected = 0;
    for (const FaultReport& f : s.faults) {
      if (!f.expects_event) continue;
      ++expected;
      if (f.detected) ++detected;
    }
    out.push_back({"detects_faults", Bool(*p.detects_faults),
                   std::to_string(detected) + " of " + std::to_string(expected),
                   (detected == expected) == *p.detects_faults});
  }
  return out;
}

bool AllPass(const std::vector<Criterion>& criteria) {
  for (const Criterion& c : criteria) {
    if (!c.pass) return false;
  }
  return true;
}

void WriteVerdictJson(const std::string& path, const Scenario& sc, const DriveSummary& s,
                      const std::vector<Criterion>& criteria) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot create '" + path + "'");
  std::fprintf(f, "{\n  \"scenario\": %s,\n  \"file\": %s,\n  \"scene\": %s,\n  \"seed\": %llu,\n",
               JsonString(sc.name).c_str(), JsonString(sc.file).c_str(),
               JsonString(sc.scene).c_str(), static_cast<unsigned long long>(sc.seed));
  std::fprintf(f, "  \"pass\": %s,\n  \"criteria\": [", AllPass(criteria) ? "true" : "false");
  for (size_t i = 0; i < criteria.size(); ++i) {
    const Criterion& c = criteria[i];
    std::fprintf(f, "%s\n    {\"name\": %s, \"expected\": %s, \"measured\": %s, \"pass\": %s}",
                 i ? "," : "", JsonString(c.name).c_str(), JsonString(c.expected).c_str(),
                 JsonString(c.measured).c_str(), c.pass ? "true" : "false");
  }
  std::fprintf(f, "\n  ],\n  \"faults\": [");
  for (size_t i = 0; i < s.faults.size(); ++i) {
    const FaultReport& r = s.faults[i];
    std::fprintf(f,
                 "%s\n    {\"type\": %s, \"t0_s\": %s, \"duration_s\": %s, \"detected\": %s, "
                 "\"reported_t_s\": %s, \"event\": %s, \"action\": %s, \"detail\": %s}",
                 i ? "," : "", JsonString(DeviceFaultName(r.fault.kind)).c_str(),
                 JsonNumber(r.fault.t0_s).c_str(), JsonNumber(r.fault.duration_s).c_str(),
                 !r.expects_event ? "null"
                 : r.detected     ? "true"
                                  : "false",
                 r.detected ? JsonNumber(r.reported_t).c_str() : "null", JsonString(r.kind).c_str(),
                 JsonString(r.action).c_str(), JsonString(r.detail).c_str());
  }
  std::fprintf(f, "\n  ]\n}\n");
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("write failed for '" + path + "'");
}

}  // namespace galio
