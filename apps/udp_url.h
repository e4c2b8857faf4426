// "udp://ADDRESS:PORT" as `galio live` and `galio stream` take a LiDAR's address.
#pragma once

#include <string>

namespace galio {

struct UdpUrl {
  std::string address;  // IPv4, dotted
  int port = 0;         // 1..65535
};

bool IsUdpUrl(const std::string& text);  // starts with udp://
// Throws ConfigError naming `option` and the text when it is not of that form.
UdpUrl ParseUdpUrl(const std::string& text, const std::string& option);

}  // namespace galio
