// The measurements of a closed-loop drive as `galio estimate` would read them back from the
// drive's recording (sim/dataset_writer.h): the IMU rows and the revolutions' times printed
// with the writer's formats and parsed with the reader's parsers, and meta.yaml's values
// through its emitter and drivers/dataset's parser. The closed loop's estimator is handed these,
// so that `galio estimate RECORDING` gives the very estimate the drive steered on.
// (The points need nothing: the PCD stores their floats exactly.)
#pragma once

#include <yaml-cpp/yaml.h>

#include "common/sensor_data.h"
#include "drivers/dataset/dataset_reader.h"

namespace galio {

ImuSample AsRecorded(const ImuSample& sample);
// The revolution's t_start and t_end as lidar/index.csv holds them.
void RecordTimes(LidarScan* scan);
// meta.yaml's content as the dataset reader gets it after the writer emitted it.
DatasetInfo AsRecorded(const YAML::Node& meta);

}  // namespace galio
