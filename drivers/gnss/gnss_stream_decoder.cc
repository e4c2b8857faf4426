#include "drivers/gnss/gnss_stream_decoder.h"

#include <sstream>

namespace galio {

std::string GnssDecodeCounters::Summary() const {
  const GnssFramerCounters& f = framer;
  std::ostringstream o;
  o << "frames: " << f.nmea_sentences << " NMEA, " << f.ubx_frames << " UBX; skipped "
    << f.garbage_bytes << " garbage bytes, NMEA " << f.nmea_bad_checksum << " bad checksum / "
    << f.nmea_malformed << " malformed / " << f.nmea_truncated << " truncated / " << f.nmea_overlong
    << " overlong, UBX " << f.ubx_bad_checksum << " bad checksum / " << f.ubx_truncated
    << " truncated / " << f.ubx_overlong << " overlong\n";
  o << "messages: " << nmea_parsed << " NMEA parsed (" << nmea_unsupported << " other types, "
    << nmea_malformed << " malformed), " << ubx_parsed << " UBX parsed (" << ubx_unsupported
    << " other types, " << ubx_malformed << " malformed)\n";
  o << "epochs: " << assembly.fixes << " fixes, " << assembly.no_fix_epochs << " without fix, "
    << assembly.epochs_without_date << " without date, " << assembly.epochs_without_time
    << " without time, " << assembly.duplicate_epochs << " duplicates\n";
  if (!last_error.empty()) o << "last malformed message: " << last_error << "\n";
  return o.str();
}

void GnssStreamDecoder::Feed(const uint8_t* data, size_t size, std::vector<GnssFix>* out) {
  frames_.clear();
  framer_.Feed(data, size, &frames_);
  for (const GnssFrame& frame : frames_) Handle(frame, out);
}

void GnssStreamDecoder::Finish(std::vector<GnssFix>* out) {
  frames_.clear();
  framer_.Finish(&frames_);
  for (const GnssFrame& frame : frames_) Handle(frame, out);
  assembler_.Finish(out);
}

GnssDecodeCounters GnssStreamDecoder::counters() const {
  GnssDecodeCounters c = counters_;
  c.framer = framer_.counters();
  c.assembly = assembler_.counters();
  return c;
}

void GnssStreamDecoder::Handle(const GnssFrame& frame, std::vector<GnssFix>* out) {
  std::string error;
  if (frame.kind == GnssFrame::Kind::kNmea) {
    NmeaMessage message;
    switch (ParseNmea(frame.nmea, &message, &error)) {
      case NmeaParseStatus::kOk:
        ++counters_.nmea_parsed;
        assembler_.Add(message, out);
        return;
      case NmeaParseStatus::kUnsupported:
        ++counters_.nmea_unsupported;
        return;
      case NmeaParseStatus::kMalformed:
        ++counters_.nmea_malformed;
        counters_.last_error = frame.nmea + ": " + error;
        return;
    }
  }
  UbxMessage message;
  switch (ParseUbx(frame.ubx_class, frame.ubx_id, frame.payload, &message, &error)) {
    case UbxParseStatus::kOk:
      ++counters_.ubx_parsed;
      assembler_.Add(message, out);
      return;
    case UbxParseStatus::kUnsupported:
      ++counters_.ubx_unsupported;
      return;
    case UbxParseStatus::kMalformed:
      ++counters_.ubx_malformed;
      counters_.last_error = error;
      return;
  }
}

}  // namespace galio
