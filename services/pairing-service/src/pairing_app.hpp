#pragma once
// pairing-service: subscribes to this robot's CSI, each neighbour's CSI of this robot's packets (its
// link topic), this robot's poses and the status heartbeats (end-of-stream marks), converts them at the
// boundary, and the core's pairing::WindowAssembler turns them into link windows published on
// rt/wsr/<robot>/link_window for the aoa-engine.

#include <atomic>
#include <map>
#include <memory>

#include "pairing_config.hpp"
#include "wsr/dds/participant.hpp"
#include "wsr/dds/status.hpp"
#include "wsr/pairing/window_assembler.hpp"
#include "wsr/service/service_main.hpp"

namespace wsr::pairing_service {

class PairingApp : public service::ServiceApp {
 public:
  explicit PairingApp(const service::ServiceContext& context);
  int Run() override;
  void Stop() override {
    stop_ = true;
    notifier_.Notify();
  }

 private:
  void Drain();
  void HandleFrame(const std::string& stream_robot, const wsr_msgs::msg::CsiFrame& frame, int64_t rx_ns);

  service::ServiceContext context_;
  PairingConfig config_;
  pairing::WindowAssembler assembler_;
  dds::Notifier notifier_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::StatusReporter> status_;
  std::unique_ptr<dds::Writer<wsr_msgs::msg::LinkWindow>> writer_;
  std::unique_ptr<dds::Reader<wsr_msgs::msg::CsiFrame>> own_csi_;
  std::map<std::string, std::unique_ptr<dds::Reader<wsr_msgs::msg::CsiFrame>>> neighbour_csi_;
  std::unique_ptr<dds::Reader<geometry_msgs::msg::PoseStamped>> poses_;
  std::unique_ptr<dds::Reader<wsr_msgs::msg::ServiceStatus>> statuses_;
  std::atomic<bool> stop_{false};
  uint64_t logged_drops_ = 0;
  trajectory::PoseGate pose_gate_;  // this robot's pose stream
  uint64_t poses_ahead_ = 0, poses_too_fast_ = 0, frames_ahead_ = 0;
  // LinkWindow parts and closes written (the complete windows: 'published').
  uint64_t parts_published_ = 0, closes_published_ = 0;
  std::string pose_frame_id_;  // header.frame_id of this robot's poses, carried by its windows
};

}  // namespace wsr::pairing_service
