#include "drivers/velodyne/vlp16_pcap_decoding.h"

namespace galio {

std::string Vlp16Capture::Summary() const {
  std::string s = counters.Summary();
  const auto line = [&s](const char* name, uint64_t n) {
    if (n > 0) s += "  " + std::string(name) + ": " + std::to_string(n) + "\n";
  };
  line("UDP datagrams for other ports (skipped)", source.foreign_port);
  line("frames that are not UDP/IPv4 (skipped)", pcap.not_udp);
  line("frames cut short (skipped)", pcap.truncated);
  line("IPv4 fragments (skipped)", pcap.fragments);
  if (pcap.file_truncated) s += "  the file ends inside a frame: read up to there\n";
  return s;
}

Vlp16Capture DecodeVlp16Pcap(const std::string& path, const Vlp16AssemblerConfig& assembler_config,
                             const VelodyneNetworkConfig& network) {
  Vlp16RevolutionAssembler assembler(assembler_config);
  VelodynePcapSource source(path, network);
  Vlp16Capture capture;
  VelodyneDatagram datagram;
  while (source.Next(&datagram)) {
    if (datagram.kind == VelodyneDatagram::Kind::kData) {
      assembler.AddDataPacket(datagram.payload.data(), datagram.payload.size(),
                              &capture.revolutions);
    } else {
      assembler.AddPositionPacket(datagram.payload.data(), datagram.payload.size());
    }
  }
  assembler.Finish(&capture.revolutions);
  capture.counters = assembler.counters();
  capture.source = source.counters();
  capture.pcap = source.pcap_counters();
  return capture;
}

}  // namespace galio
