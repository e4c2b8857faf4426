// The few pieces of JSON text the report needs (no JSON library in the dependencies).
#pragma once

#include <string>

namespace galio {

// A quoted JSON string with '"', '\' and control characters escaped.
std::string JsonString(const std::string& s);
// A number with 10 significant digits; non-finite values become null.
std::string JsonNumber(double x);

}  // namespace galio
