// Where VLP-16 packets come from: a pcap capture or the live UDP ports. Both sort datagrams by
// destination port into data (2368) and position (8308) packets and count, then skip,
// datagrams for other ports; sizes and contents are checked later by the packet parsers.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drivers/velodyne/udp_pcap_reader.h"

namespace galio {

struct VelodyneNetworkConfig {
  // Local IPv4 address to listen on (0.0.0.0: every interface; the sensor broadcasts). A
  // pcap source ignores it.
  std::string address = "0.0.0.0";
  int data_port = 2368;      // the VLP-16's default; 0 (UDP source): any free port, for tests
  int position_port = 8308;  // the VLP-16's default

  template <class V>
  void VisitParams(V& v) {
    v.String("address", &address, {}, "local IPv4 address to listen on");
    v.Int("data_port", &data_port, "", 0, 65535, "UDP port of the data packets");
    v.Int("position_port", &position_port, "", 0, 65535, "UDP port of the position packets");
  }
};

struct VelodyneDatagram {
  enum class Kind { kData, kPosition };
  Kind kind = Kind::kData;
  double receive_time_s = 0;  // [s] unix time of capture or reception
  std::vector<uint8_t> payload;
};

struct VelodyneSourceCounters {
  uint64_t data = 0, position = 0;  // delivered
  uint64_t foreign_port = 0;        // UDP datagrams for other ports, skipped
};

// Packets of a pcap capture, in file order.
class VelodynePcapSource {
 public:
  // Throws std::runtime_error naming the file (see UdpPcapReader) or ConfigError for ports
  // outside 1..65535.
  VelodynePcapSource(const std::string& path, const VelodyneNetworkConfig& config);

  // The next data or position packet; false at the end of the file.
  bool Next(VelodyneDatagram* out);
  const VelodyneSourceCounters& counters() const { return counters_; }
  const UdpPcapCounters& pcap_counters() const { return reader_.counters(); }

 private:
  UdpPcapReader reader_;
  VelodyneNetworkConfig config_;
  VelodyneSourceCounters counters_;
  UdpDatagram datagram_;
};

// Packets received on the two UDP ports of a live sensor. Non-blocking sockets; Next waits at
// most the given time for either.
class VelodyneUdpSource {
 public:
  // Binds both ports. Throws ConfigError for an unparsable address and std::runtime_error
  // naming the address and port when a socket cannot be bound.
  explicit VelodyneUdpSource(const VelodyneNetworkConfig& config);
  ~VelodyneUdpSource();
  VelodyneUdpSource(const VelodyneUdpSource&) = delete;
  VelodyneUdpSource& operator=(const VelodyneUdpSource&) = delete;

  // The next datagram to arrive on either port within `timeout_s` [s] (0: only what is
  // already queued); nullopt when none arrived. Throws std::runtime_error on a socket error.
  std::optional<VelodyneDatagram> Next(double timeout_s);

  // The ports actually bound (differ from the config's when it asked for 0).
  int data_port() const { return data_port_; }
  int position_port() const { return position_port_; }
  const VelodyneSourceCounters& counters() const { return counters_; }

 private:
  std::optional<VelodyneDatagram> Receive(int fd, VelodyneDatagram::Kind kind);

  int data_fd_ = -1, position_fd_ = -1;
  int data_port_ = 0, position_port_ = 0;
  bool prefer_position_ = false;  // alternates which socket is read first
  VelodyneSourceCounters counters_;
};

}  // namespace galio
