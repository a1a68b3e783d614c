#include "sources/pose_source_factory.hpp"

#include "sources/odometry_source.hpp"
#include "sources/simulated_pose_source.hpp"
#include "sources/static_pose_source.hpp"
#include "sources/trajectory_file_source.hpp"

namespace wsr::pose_provider {

std::unique_ptr<PoseSource> MakePoseSource(const PoseProviderConfig& config, dds::Participant& participant,
                                           const std::shared_ptr<spdlog::logger>& logger) {
  switch (config.source) {
    case PoseSourceKind::kTrajectoryFile:
      return std::make_unique<TrajectoryFileSource>(config.trajectory_file, config.antenna_offset_m);
    case PoseSourceKind::kOdometryTopic:
      return std::make_unique<OdometrySource>(config.odometry_topic, config.antenna_offset_m, participant, logger);
    case PoseSourceKind::kStatic:
      return std::make_unique<StaticPoseSource>(config.static_pose);
    case PoseSourceKind::kSimulated:
      return std::make_unique<SimulatedPoseSource>(config.simulated, config.antenna_offset_m);
  }
  return nullptr;
}

}  // namespace wsr::pose_provider
