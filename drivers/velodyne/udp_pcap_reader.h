// UDP datagrams from a pcap capture file (libpcap), as tcpdump or Wireshark record a
// Velodyne's traffic: Ethernet (with or without 802.1Q VLAN tags), Linux cooked (SLL) or raw
// IPv4 link types; IPv4 with options; UDP. Anything else in the file (ARP, IPv6, TCP, IPv4
// fragments, frames cut short by the capture's snap length) is skipped and counted.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

typedef struct pcap pcap_t;

namespace galio {

struct UdpDatagram {
  double capture_time_s = 0;        // [s] unix time the capture stamped
  uint32_t src_ip = 0, dst_ip = 0;  // IPv4, host byte order (192.168.1.201 = 0xC0A801C9)
  uint16_t src_port = 0, dst_port = 0;
  std::vector<uint8_t> payload;
};

struct UdpPcapCounters {
  uint64_t frames = 0;          // read from the file
  uint64_t datagrams = 0;       // delivered
  uint64_t not_udp = 0;         // other protocols
  uint64_t truncated = 0;       // frames or datagrams shorter than their headers say
  uint64_t fragments = 0;       // IPv4 fragments (a VLP-16's packets are never fragmented)
  bool file_truncated = false;  // the file ended inside a frame record
};

class UdpPcapReader {
 public:
  // Throws std::runtime_error naming the file when it cannot be opened, is not a pcap file or
  // has a link type other than the three above.
  explicit UdpPcapReader(const std::string& path);
  ~UdpPcapReader();
  UdpPcapReader(const UdpPcapReader&) = delete;
  UdpPcapReader& operator=(const UdpPcapReader&) = delete;

  // The next UDP datagram; false at the end of the file. A file cut short inside a record (a
  // capture killed while writing) ends there, with counters().file_truncated set.
  bool Next(UdpDatagram* out);
  const UdpPcapCounters& counters() const { return counters_; }

 private:
  bool ParseFrame(const uint8_t* frame, size_t caplen, size_t len, UdpDatagram* out);

  std::string path_;
  pcap_t* pcap_ = nullptr;
  int link_type_ = 0;
  UdpPcapCounters counters_;
};

}  // namespace galio
