// Writes UDP datagrams into a pcap capture file (libpcap, Ethernet link type, microsecond
// stamps), framed as a device on the LAN would send them: Ethernet broadcast, IPv4 with its
// header checksum, UDP without checksum (allowed for IPv4). tcpdump, Wireshark, VeloView and
// PCL's VLPGrabber read the result like a real capture.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

typedef struct pcap pcap_t;
typedef struct pcap_dumper pcap_dumper_t;

namespace galio {

class UdpPcapWriter {
 public:
  // Throws std::runtime_error naming the file when it cannot be created.
  explicit UdpPcapWriter(const std::string& path);
  ~UdpPcapWriter();  // closes without the checks of Close()
  UdpPcapWriter(const UdpPcapWriter&) = delete;
  UdpPcapWriter& operator=(const UdpPcapWriter&) = delete;

  // One datagram stamped `time_s` (unix seconds, >= 0). Addresses in host byte order.
  void Write(double time_s, uint32_t src_ip, uint16_t src_port, uint32_t dst_ip, uint16_t dst_port,
             const uint8_t* payload, size_t size);
  // Flushes and closes; throws std::runtime_error naming the file when anything failed to be
  // written (disk full).
  void Close();

 private:
  std::string path_;
  pcap_t* pcap_ = nullptr;
  pcap_dumper_t* dumper_ = nullptr;
  uint16_t ip_id_ = 0;
};

}  // namespace galio
