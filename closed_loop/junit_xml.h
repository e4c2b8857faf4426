// The JUnit XML of a scenario suite (`galio drive --suite DIR --junit FILE`), the format CI
// systems (GitLab, Jenkins, GitHub's test reporters) show as tests: one <testcase> per scenario,
// a <failure> listing the criteria it missed, an <error> when it could not run.
#pragma once

#include <string>
#include <vector>

namespace galio {

struct SuiteCase {
  std::string name;       // the scenario's name
  std::string classname;  // e.g. "closed_loop.industrial"
  double time_s = 0;      // [s] wall clock
  enum class Outcome { kPass, kFail, kError } outcome = Outcome::kPass;
  std::string message;  // the failed criteria, or the error
  std::string output;   // the verdict in words
};

// The whole document.
std::string JunitXml(const std::string& suite_name, const std::vector<SuiteCase>& cases);

// Text with &, <, >, " and ' escaped, and characters XML 1.0 forbids dropped.
std::string XmlEscape(const std::string& text);

}  // namespace galio
