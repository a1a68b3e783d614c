#pragma once
// Robots on the loopback air and the channel that gives the CSI of a frame between two of them.
// PlaneWaveLosChannel is this radio's own simple model (one line-of-sight plane wave per link,
// fixed direction, no multipath): it gives a bearing ground truth that is exact by construction,
// which is what the protocol test needs. The simulator's geometric model (wsr/sim) is the one to
// use for accuracy studies.

#include <cstdint>
#include <random>
#include <string>

#include <Eigen/Core>

#include "wsr/csi/csi_record.hpp"

namespace wsr::csi_capture {

// Antenna motion: stand at start_m, wait wait_s, then drive an arc of radius_m sweeping sweep_deg
// (+ = CCW, starting along heading_deg) at speed_mps, then stop. radius 0 or sweep 0 = static.
struct RobotMotion {
  Eigen::Vector3d start_m{0, 0, 0};
  double heading_deg = 0.0;
  double wait_s = 0.0;
  double radius_m = 0.0;
  double sweep_deg = 0.0;
  double speed_mps = 0.2;
  Eigen::Vector3d PositionAt(double t_s) const;
  double EndTimeS() const;
};

struct AirRobot {
  std::string name;
  csi::MacAddress mac{};
  uint32_t ack_len = 0;  // its kernel's ack_len (0 = never replies)
  uint16_t port = 0;     // its UDP port on 127.0.0.1
  RobotMotion motion;
  uint32_t nic_clock_offset_us = 0;  // its NIC's timestamp_low offset
};

struct ChannelParams {
  int channel = 108;           // 5 GHz channel: f_c = 5000 + 5·ch MHz
  double snr_db = 30.0;        // per subcarrier, signal chain
  double iq_rms = 40.0;        // AGC target of the signal chain, int8 units
  double delay_std_ns = 10.0;  // per-frame detection delay → linear phase over subcarriers
  double tx_power_dbm = 5.0;
  int receive_chains = 3;  // Nrx (chain A carries the signal, B/C noise, as in the dataset)
};

class AirChannel {
 public:
  virtual ~AirChannel() = default;
  // A 0xBB record (Nrx×1) for a frame from 'tx' to 'rx' at scenario time 't_s', with common phase
  // offset 'common_phase_rad' (+φ one direction, −φ the other). Time, MAC, id, NIC counters and
  // the format are left to the caller.
  virtual csi::CsiRecord Synthesize(const AirRobot& tx, const AirRobot& rx, double t_s, double common_phase_rad,
                                    std::mt19937_64& rng) const = 0;
  virtual std::string Name() const = 0;
};

class PlaneWaveLosChannel : public AirChannel {
 public:
  explicit PlaneWaveLosChannel(ChannelParams params) : params_(params) {}
  // Path length d = |s_rx − s_tx| + u·((p_rx − s_rx) − (p_tx − s_tx)), u = unit(s_rx − s_tx), s = start
  // positions: a plane wave whose direction is the start-to-start bearing.
  double PathLengthM(const AirRobot& tx, const AirRobot& rx, double t_s) const;
  csi::CsiRecord Synthesize(const AirRobot& tx, const AirRobot& rx, double t_s, double common_phase_rad,
                            std::mt19937_64& rng) const override;
  std::string Name() const override { return "plane-wave LOS"; }

 private:
  ChannelParams params_;
};

}  // namespace wsr::csi_capture
