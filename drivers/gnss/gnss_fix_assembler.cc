#include "drivers/gnss/gnss_fix_assembler.h"

#include <cmath>

namespace galio {
namespace {

constexpr double kSameEpochS = 1e-3;

}  // namespace

void GnssFixAssembler::Add(const NmeaMessage& message, std::vector<GnssFix>* out) {
  pending_.clear();
  nmea_.Add(message, &pending_);
  Emit(&pending_, false, out);
}

void GnssFixAssembler::Add(const UbxMessage& message, std::vector<GnssFix>* out) {
  if (std::holds_alternative<UbxNavPvt>(message)) seen_pvt_ = true;
  pending_.clear();
  ubx_.Add(message, &pending_);
  Emit(&pending_, true, out);
}

void GnssFixAssembler::Finish(std::vector<GnssFix>* out) {
  pending_.clear();
  ubx_.Finish(&pending_);
  Emit(&pending_, true, out);
  pending_.clear();
  nmea_.Finish(&pending_);
  Emit(&pending_, false, out);
}

GnssAssemblyCounters GnssFixAssembler::counters() const {
  GnssAssemblyCounters c = counters_;
  c.epochs_without_date = nmea_.epochs_without_date();
  c.epochs_without_time = ubx_.epochs_without_time();
  return c;
}

void GnssFixAssembler::Emit(std::vector<GnssFix>* fixes, bool from_ubx, std::vector<GnssFix>* out) {
  for (GnssFix& fix : *fixes) {
    if ((!from_ubx && seen_pvt_) || (have_last_ && std::abs(fix.utc - last_utc_) < kSameEpochS)) {
      ++counters_.duplicate_epochs;
      continue;
    }
    have_last_ = true;
    last_utc_ = fix.utc;
    fix.t = fix.utc - start_time_utc_;
    ++(fix.mode > 0 ? counters_.fixes : counters_.no_fix_epochs);
    out->push_back(fix);
  }
}

}  // namespace galio
