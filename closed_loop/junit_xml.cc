#include "closed_loop/junit_xml.h"

#include <cstdio>

namespace galio {

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // XML 1.0 allows tab, newline and carriage return below 0x20, nothing else.
        if (u >= 0x20 || c == '\t' || c == '\n' || c == '\r') out += c;
    }
  }
  return out;
}

std::string JunitXml(const std::string& suite_name, const std::vector<SuiteCase>& cases) {
  int failures = 0, errors = 0;
  double total_s = 0;
  for (const SuiteCase& c : cases) {
    failures += c.outcome == SuiteCase::Outcome::kFail;
    errors += c.outcome == SuiteCase::Outcome::kError;
    total_s += c.time_s;
  }
  char head[256];
  std::snprintf(head, sizeof(head), "tests=\"%zu\" failures=\"%d\" errors=\"%d\" time=\"%.3f\"",
                cases.size(), failures, errors, total_s);
  const std::string name = XmlEscape(suite_name);
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  xml += "<testsuites name=\"" + name + "\" " + head + ">\n";
  xml += "  <testsuite name=\"" + name + "\" " + head + ">\n";
  for (const SuiteCase& c : cases) {
    char time[32];
    std::snprintf(time, sizeof(time), "%.3f", c.time_s);
    xml += "    <testcase classname=\"" + XmlEscape(c.classname) + "\" name=\"" +
           XmlEscape(c.name) + "\" time=\"" + time + "\">\n";
    if (c.outcome != SuiteCase::Outcome::kPass) {
      const char* tag = c.outcome == SuiteCase::Outcome::kFail ? "failure" : "error";
      xml += std::string("      <") + tag + " message=\"" + XmlEscape(c.message) + "\">" +
             XmlEscape(c.message) + "</" + tag + ">\n";
    }
    if (!c.output.empty()) {
      xml += "      <system-out>" + XmlEscape(c.output) + "</system-out>\n";
    }
    xml += "    </testcase>\n";
  }
  xml += "  </testsuite>\n</testsuites>\n";
  return xml;
}

}  // namespace galio
