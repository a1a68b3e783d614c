#pragma once
// localizer: collects this robot's accepted bearings (rt/wsr/<me>/bearing) per motion window,
// casts rays from the neighbours' known positions (config, or their rt/wsr/<nb>/pose topics) and
// publishes wsr::localization::IntersectRays' position with covariance: rt/wsr/<me>/localization (with diagnostics) and
// rt/wsr/<robot>/pose_estimate (geometry_msgs/PoseWithCovarianceStamped, only when it succeeded), and
// draws the window's bearings (accepted and rejected) and the position on rt/wsr/<robot>/markers for RViz.

#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "localizer_config.hpp"
#include "wsr/dds/markers.hpp"
#include "wsr/dds/participant.hpp"
#include "wsr/dds/status.hpp"
#include "wsr/localization/ray_intersection.hpp"
#include "wsr/service/service_main.hpp"

namespace wsr::localizer {

class LocalizerApp : public service::ServiceApp {
 public:
  explicit LocalizerApp(const service::ServiceContext& context);
  int Run() override;
  void Stop() override {
    stop_ = true;
    notifier_.Notify();
  }

 private:
  struct Ray {
    double azimuth_deg = 0.0;
    double variance = 1.0;
    Eigen::Vector2d origin_offset_m{0, 0};                      // where the bearing is measured from − the start pose
    double range_m = std::numeric_limits<double>::quiet_NaN();  // horizontal, from that point; NaN: none
    double range_sigma_m = std::numeric_limits<double>::quiet_NaN();
  };
  void HandleBearing(const wsr_msgs::msg::Bearing& b);
  void Solve(uint32_t window_id);
  void Draw(uint32_t window_id, const localization::LocalizationResult* fix);
  void Prune();

  service::ServiceContext context_;
  LocalizerConfig config_;
  dds::Notifier notifier_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::StatusReporter> status_;
  std::unique_ptr<dds::Writer<wsr_msgs::msg::Localization>> localization_;
  std::unique_ptr<dds::Writer<geometry_msgs::msg::PoseWithCovarianceStamped>> pose_estimate_;
  std::unique_ptr<dds::Writer<visualization_msgs::msg::MarkerArray>> markers_;
  std::unique_ptr<dds::Reader<wsr_msgs::msg::Bearing>> bearings_;
  std::map<std::string, std::unique_ptr<dds::Reader<geometry_msgs::msg::PoseStamped>>> neighbour_poses_;
  std::map<std::string, Eigen::Vector3d> positions_m_;
  std::map<uint32_t, std::map<std::string, Ray>> windows_;               // window id → neighbour → accepted bearing
  std::map<uint32_t, double> window_start_s_;                            // window id → its start (robot clock)
  std::map<uint32_t, std::map<std::string, dds::MarkerBearing>> drawn_;  // window id → every bearing, for RViz
  // window id → when a bearing of it last arrived (a counter): the windows kept are the most recently
  // heard, never chosen by the id's value, which any sender picks.
  std::map<uint32_t, uint64_t> last_heard_;
  uint64_t heard_seq_ = 0;
  std::atomic<bool> stop_{false};
  uint64_t solved_ = 0, failed_ = 0, logged_ = 0;
};

}  // namespace wsr::localizer
