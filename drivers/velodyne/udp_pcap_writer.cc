#include "drivers/velodyne/udp_pcap_writer.h"

#include <pcap/pcap.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace galio {
namespace {

constexpr size_t kEthernetHeader = 14, kIpv4Header = 20, kUdpHeader = 8;
// Velodyne's own MAC prefix (60:76:88), as the sensors send.
constexpr uint8_t kSourceMac[6] = {0x60, 0x76, 0x88, 0x00, 0x00, 0x01};

void PutBe16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v >> 8);
  p[1] = static_cast<uint8_t>(v & 0xFF);
}
void PutBe32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>((v >> (24 - 8 * i)) & 0xFF);
}

// RFC 791 header checksum: one's complement of the one's complement sum of 16-bit words.
uint16_t Ipv4Checksum(const uint8_t* header) {
  uint32_t sum = 0;
  for (size_t i = 0; i < kIpv4Header; i += 2)
    sum += static_cast<uint32_t>((header[i] << 8) | header[i + 1]);
  while (sum >> 16) sum = (sum & 0xFFFF) + (sum >> 16);
  return static_cast<uint16_t>(~sum & 0xFFFF);
}

}  // namespace

UdpPcapWriter::UdpPcapWriter(const std::string& path) : path_(path) {
  pcap_ = pcap_open_dead(DLT_EN10MB, 65535);
  if (!pcap_) throw std::runtime_error("cannot set up a pcap writer for '" + path + "'");
  dumper_ = pcap_dump_open(pcap_, path.c_str());
  if (!dumper_) {
    const std::string why = pcap_geterr(pcap_);
    pcap_close(pcap_);
    pcap_ = nullptr;
    throw std::runtime_error("cannot write pcap file '" + path + "': " + why);
  }
}

UdpPcapWriter::~UdpPcapWriter() {
  if (dumper_) pcap_dump_close(dumper_);
  if (pcap_) pcap_close(pcap_);
}

void UdpPcapWriter::Write(double time_s, uint32_t src_ip, uint16_t src_port, uint32_t dst_ip,
                          uint16_t dst_port, const uint8_t* payload, size_t size) {
  if (!dumper_) throw std::logic_error("UdpPcapWriter::Write after Close");
  if (size > 65535 - kIpv4Header - kUdpHeader) {
    throw std::invalid_argument("UDP payload of " + std::to_string(size) + " bytes is too large");
  }
  std::vector<uint8_t> frame(kEthernetHeader + kIpv4Header + kUdpHeader + size, 0);
  uint8_t* eth = frame.data();
  for (int i = 0; i < 6; ++i) eth[i] = 0xFF;  // broadcast, as the sensor's default
  for (int i = 0; i < 6; ++i) eth[6 + i] = kSourceMac[i];
  PutBe16(eth + 12, 0x0800);
  uint8_t* ip = eth + kEthernetHeader;
  ip[0] = 0x45;  // IPv4, 20-byte header
  PutBe16(ip + 2, static_cast<uint16_t>(kIpv4Header + kUdpHeader + size));
  PutBe16(ip + 4, ip_id_++);
  PutBe16(ip + 6, 0x4000);  // don't fragment
  ip[8] = 64;               // TTL
  ip[9] = 17;               // UDP
  PutBe32(ip + 12, src_ip);
  PutBe32(ip + 16, dst_ip);
  PutBe16(ip + 10, Ipv4Checksum(ip));
  uint8_t* udp = ip + kIpv4Header;
  PutBe16(udp, src_port);
  PutBe16(udp + 2, dst_port);
  PutBe16(udp + 4, static_cast<uint16_t>(kUdpHeader + size));
  std::copy(payload, payload + size, udp + kUdpHeader);

  pcap_pkthdr header{};
  const double seconds = std::floor(time_s);
  long micros = std::lround((time_s - seconds) * 1e6);
  long whole = static_cast<long>(seconds);
  if (micros >= 1000000) {
    micros -= 1000000;
    ++whole;
  }
  header.ts.tv_sec = whole;
  header.ts.tv_usec = micros;
  header.caplen = header.len = static_cast<bpf_u_int32>(frame.size());
  pcap_dump(reinterpret_cast<u_char*>(dumper_), &header, frame.data());
}

void UdpPcapWriter::Close() {
  if (!dumper_) return;
  FILE* file = pcap_dump_file(dumper_);
  const bool flushed = pcap_dump_flush(dumper_) == 0 && std::ferror(file) == 0;
  pcap_dump_close(dumper_);  // fclose's result is not reported by libpcap: flush checked above
  dumper_ = nullptr;
  pcap_close(pcap_);
  pcap_ = nullptr;
  if (!flushed) throw std::runtime_error("write failed for pcap file '" + path_ + "' (disk full?)");
}

}  // namespace galio
