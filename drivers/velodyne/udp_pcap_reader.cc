#include "drivers/velodyne/udp_pcap_reader.h"

#include <pcap/pcap.h>

#include <algorithm>
#include <stdexcept>

namespace galio {
namespace {

constexpr int kLinkEthernet = 1;    // DLT_EN10MB
constexpr int kLinkRaw = 101;       // LINKTYPE_RAW (libpcap maps DLT_RAW to it)
constexpr int kLinkRawDlt = 12;     // DLT_RAW as some writers store it
constexpr int kLinkLinuxSll = 113;  // DLT_LINUX_SLL
constexpr uint16_t kEtherIpv4 = 0x0800;
constexpr uint16_t kEtherVlan = 0x8100;
constexpr uint16_t kEtherQinQ = 0x88A8;
constexpr uint8_t kIpProtocolUdp = 17;

uint16_t Be16(const uint8_t* p) { return static_cast<uint16_t>((p[0] << 8) | p[1]); }
uint32_t Be32(const uint8_t* p) {
  return (static_cast<uint32_t>(p[0]) << 24) | (static_cast<uint32_t>(p[1]) << 16) |
         (static_cast<uint32_t>(p[2]) << 8) | p[3];
}

}  // namespace

UdpPcapReader::UdpPcapReader(const std::string& path) : path_(path) {
  char errbuf[PCAP_ERRBUF_SIZE] = {0};
  pcap_ = pcap_open_offline(path.c_str(), errbuf);
  if (!pcap_) throw std::runtime_error("cannot read pcap file '" + path + "': " + errbuf);
  link_type_ = pcap_datalink(pcap_);
  if (link_type_ != kLinkEthernet && link_type_ != kLinkRaw && link_type_ != kLinkRawDlt &&
      link_type_ != kLinkLinuxSll) {
    pcap_close(pcap_);
    pcap_ = nullptr;
    throw std::runtime_error("pcap file '" + path + "' has link type " +
                             std::to_string(link_type_) +
                             "; supported: Ethernet, Linux cooked, raw IPv4");
  }
}

UdpPcapReader::~UdpPcapReader() {
  if (pcap_) pcap_close(pcap_);
}

bool UdpPcapReader::Next(UdpDatagram* out) {
  while (true) {
    pcap_pkthdr* header = nullptr;
    const u_char* data = nullptr;
    const int status = pcap_next_ex(pcap_, &header, &data);
    if (status == PCAP_ERROR_BREAK) return false;  // end of file
    if (status < 0) {
      counters_.file_truncated = true;
      return false;
    }
    if (status == 0) continue;  // live captures only
    ++counters_.frames;
    if (ParseFrame(data, header->caplen, header->len, out)) {
      out->capture_time_s = header->ts.tv_sec + header->ts.tv_usec * 1e-6;
      ++counters_.datagrams;
      return true;
    }
  }
}

bool UdpPcapReader::ParseFrame(const uint8_t* frame, size_t caplen, size_t len, UdpDatagram* out) {
  if (caplen < len) {
    ++counters_.truncated;  // the capture's snap length cut it
    return false;
  }
  size_t offset = 0;
  uint16_t ether_type = kEtherIpv4;
  if (link_type_ == kLinkEthernet) {
    if (caplen < 14) return ++counters_.truncated, false;
    ether_type = Be16(frame + 12);
    offset = 14;
    while (ether_type == kEtherVlan || ether_type == kEtherQinQ) {
      if (caplen < offset + 4) return ++counters_.truncated, false;
      ether_type = Be16(frame + offset + 2);
      offset += 4;
    }
  } else if (link_type_ == kLinkLinuxSll) {
    if (caplen < 16) return ++counters_.truncated, false;
    ether_type = Be16(frame + 14);
    offset = 16;
  }
  if (ether_type != kEtherIpv4) return ++counters_.not_udp, false;

  const uint8_t* ip = frame + offset;
  const size_t ip_available = caplen - offset;
  if (ip_available < 20) return ++counters_.truncated, false;
  if ((ip[0] >> 4) != 4) return ++counters_.not_udp, false;
  const size_t ihl = static_cast<size_t>(ip[0] & 0x0F) * 4;
  // The IPv4 total length should cover the datagram, but the VLP-16's early firmware writes
  // 1234 (its data packets' length) into its 554-byte position frames too: when the frame was
  // captured whole, the UDP length decides.
  const size_t total = std::min<size_t>(Be16(ip + 2), ip_available);
  if (ihl < 20 || total < ihl + 8) return ++counters_.truncated, false;
  if (ip[9] != kIpProtocolUdp) return ++counters_.not_udp, false;
  const uint16_t fragment = Be16(ip + 6);
  if ((fragment & 0x2000) != 0 || (fragment & 0x1FFF) != 0) return ++counters_.fragments, false;

  const uint8_t* udp = ip + ihl;
  const size_t udp_length = Be16(udp + 4);
  if (udp_length < 8 || udp_length > total - ihl) return ++counters_.truncated, false;
  out->src_ip = Be32(ip + 12);
  out->dst_ip = Be32(ip + 16);
  out->src_port = Be16(udp);
  out->dst_port = Be16(udp + 2);
  out->payload.assign(udp + 8, udp + udp_length);
  return true;
}

}  // namespace galio
