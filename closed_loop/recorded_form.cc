#include "closed_loop/recorded_form.h"

#include <sstream>
#include <stdexcept>
#include <vector>

#include "drivers/dataset/dataset_tables.h"
#include "sim/dataset_writer.h"

namespace galio {

ImuSample AsRecorded(const ImuSample& sample) {
  std::istringstream in(std::string(kImuCsvHeader) + ImuCsvRow(sample));
  std::vector<RunEvent> dropped;
  const std::vector<ImuSample> rows = ParseImuCsv(in, "imu.csv", &dropped);
  // A dropped row would be a non-finite reading; the model never makes one.
  if (rows.size() != 1) throw std::logic_error("an IMU sample does not survive its own format");
  return rows.front();
}

void RecordTimes(LidarScan* scan) {
  std::istringstream in(std::string(kScanIndexHeader) +
                        ScanIndexRow(ScanFileName(0), scan->t_start, scan->t_end));
  std::vector<RunEvent> dropped;
  const std::vector<ScanIndexEntry> rows = ParseScanIndex(in, "lidar/index.csv", &dropped);
  if (rows.size() != 1) throw std::logic_error("a revolution's times do not survive their format");
  scan->t_start = rows.front().t_start;
  scan->t_end = rows.front().t_end;
}

DatasetInfo AsRecorded(const YAML::Node& meta) {
  return ParseDatasetMeta(YAML::Load(MetaYamlText(meta)), "meta.yaml");
}

}  // namespace galio
