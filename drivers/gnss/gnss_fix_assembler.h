// Turns a receiver's parsed messages, NMEA and UBX in any mix, into GnssFix records on the
// dataset clock: t = UTC [unix s] - start_time_utc [unix s], the dataset's `start_time_utc`.
//
// NMEA and UBX epochs are grouped separately (NmeaEpochBuilder, UbxEpochBuilder). A receiver
// configured for both reports each epoch twice; once the stream has carried a NAV-PVT the fixes
// come from UBX alone (1e-7 deg and mm rather than NMEA's 1e-5 minutes and 0.1 m): an NMEA
// epoch that completes after it is dropped, and so is any fix whose UTC equals the one before.
// Epochs without a fix are passed on with mode 0 and quality 0, so that outages are visible.
#pragma once

#include <cstdint>
#include <vector>

#include "drivers/gnss/nmea_epoch_builder.h"
#include "drivers/gnss/ubx_epoch_builder.h"

namespace galio {

struct GnssAssemblyCounters {
  uint64_t fixes = 0;                // passed on with a position
  uint64_t no_fix_epochs = 0;        // passed on without one
  uint64_t epochs_without_date = 0;  // NMEA epochs before any RMC date: no UTC, dropped
  uint64_t epochs_without_time = 0;  // UBX epochs without a valid UTC: dropped
  uint64_t duplicate_epochs = 0;     // NMEA beside UBX, or the UTC of the fix before: dropped
};

class GnssFixAssembler {
 public:
  explicit GnssFixAssembler(double start_time_utc_unix_s = 0.0)
      : start_time_utc_(start_time_utc_unix_s) {}

  // Each appends the fixes of the epochs the message completes to `out`, in stream order.
  void Add(const NmeaMessage& message, std::vector<GnssFix>* out);
  void Add(const UbxMessage& message, std::vector<GnssFix>* out);
  // End of stream: the last open epochs.
  void Finish(std::vector<GnssFix>* out);

  GnssAssemblyCounters counters() const;

 private:
  void Emit(std::vector<GnssFix>* fixes, bool from_ubx, std::vector<GnssFix>* out);

  double start_time_utc_;
  NmeaEpochBuilder nmea_;
  UbxEpochBuilder ubx_;
  std::vector<GnssFix> pending_;  // scratch
  bool seen_pvt_ = false;
  bool have_last_ = false;
  double last_utc_ = 0;
  GnssAssemblyCounters counters_;
};

}  // namespace galio
