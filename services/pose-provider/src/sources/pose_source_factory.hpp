#pragma once
// Makes the PoseSource that pose_provider.source chose, from the loaded config:
//   trajectory_file  (trajectory_file_source)  pose_provider.trajectory_file.{file, format, speed_factor, ...}
//   odometry_topic   (odometry_source)         pose_provider.odometry_topic.topic
//   static           (static_pose_source)      pose_provider.static.{position_m, rate_hz}
//   simulated        (simulated_pose_source)   pose_provider.simulated.{scenario_file, robot, sensor, ...}
// The source says what it is (PoseSource::kind()).

#include <memory>

#include <spdlog/spdlog.h>

#include "pose_provider_config.hpp"
#include "sources/pose_source.hpp"
#include "wsr/dds/participant.hpp"

namespace wsr::pose_provider {

// Throws InputError for a trajectory file that cannot be read; the odometry source subscribes on
// 'participant' and logs its drops on 'logger'.
std::unique_ptr<PoseSource> MakePoseSource(const PoseProviderConfig& config, dds::Participant& participant,
                                           const std::shared_ptr<spdlog::logger>& logger);

}  // namespace wsr::pose_provider
