#include "drivers/gnss/gnss_serial_source.h"

namespace galio {

GnssSerialSource::GnssSerialSource(const std::string& device, const SerialConfig& serial,
                                   double start_time_utc_unix_s)
    : port_(device, serial), decoder_(start_time_utc_unix_s), buffer_(4096) {}

std::vector<GnssFix> GnssSerialSource::Poll() {
  std::vector<GnssFix> fixes;
  const size_t n = port_.Read(buffer_.data(), buffer_.size());
  bytes_read_ += n;
  if (n > 0) decoder_.Feed(buffer_.data(), n, &fixes);
  return fixes;
}

}  // namespace galio
