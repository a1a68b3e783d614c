// wsr-streaming-bench: what a window's close costs the aoa-engine, computed at the close (batch: the
// default eigen-channel profile) against summed while the window's parts arrived (pipeline::StreamingBearing).
// One real link at a time (a run directory of the dataset layout, default the repository's fixture run),
// parts every 0.5 s of pose time as the pairing-service sends them. Per link: the close's time (aperture +
// estimate) median / p99 over the repetitions, the CPU the stream spent while the window was open, and how
// many of the window's packets were summed before the close; of the close, the aperture's share (pairs
// sorted, selected, delay slope removed). Figures only, one JSON line per link.
//   wsr-streaming-bench [RUN_DIR [STAMP [REPS]]]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "wsr/channel/pairing.hpp"
#include "wsr/csi/dat_io.hpp"
#include "wsr/pipeline/streaming_bearing.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir =
      argc > 1
          ? argv[1]
          : std::string(WSR_SOURCE_DIR) +
                "/tests/data/wsr-dataset-fixture/Dataset/2D-Displacement_raw_data/LOS_Set_A/0627_2D-multi-link_A_L1";
  const std::string stamp = argc > 2 ? argv[2] : "2021-06-27_202550";
  const int reps = argc > 3 ? std::max(1, std::atoi(argv[3])) : 30;
  const wsr::csi::MacAddress rx_mac{0x00, 0x21, 0x6A, 0x53, 0x89, 0xD2};
  const std::vector<std::pair<std::string, wsr::csi::MacAddress>> links = {
      {"tx2", {0x00, 0x21, 0x6A, 0x3F, 0x17, 0x5A}},
      {"tx3", {0x00, 0x21, 0x6A, 0x30, 0xD2, 0x3C}},
      {"tx4", {0x00, 0x21, 0x6A, 0xB2, 0x6E, 0xFA}}};
  const auto rx = wsr::csi::ReadDatFile(dir + "/csi_rx_" + stamp + ".dat");
  const auto poses = wsr::trajectory::ReadTrajectoryFile(dir + "/t265_rx_trajectory_" + stamp + "_.csv",
                                                         wsr::trajectory::TrajectoryFormat::kT265);
  const wsr::pipeline::BearingConfig config;  // the aoa-engine's default
  for (const auto& [name, mac] : links) {
    const auto forward = wsr::channel::FilterByMac(rx.records, mac);
    const auto reverse =
        wsr::channel::FilterByMac(wsr::csi::ReadDatFile(dir + "/csi_" + name + "_" + stamp + ".dat").records, rx_mac);
    const std::vector<wsr::pipeline::PairedPacket> pairs =
        wsr::pipeline::PairedPackets(wsr::channel::PairByPacketId(forward, reverse), forward, reverse, poses);
    std::vector<double> batch_ms, streamed_ms, aperture_ms, open_cpu_ms;
    std::size_t summed_before = 0, used = 0;
    for (int r = 0; r < reps; ++r) {
      // The window as its parts arrive (the stream's CPU while the window is open) ...
      wsr::pipeline::StreamingBearing stream(config);
      const double cpu0 = ThreadCpuMs();
      std::size_t next_pose = 0, next_pair = 0;
      for (double cut = poses.front().t_s + 0.5; next_pose < poses.size(); cut += 0.5) {
        std::vector<wsr::trajectory::PoseSample> part_poses;
        while (next_pose < poses.size() && poses[next_pose].t_s <= cut) part_poses.push_back(poses[next_pose++]);
        stream.AddPoses(part_poses);
        std::vector<wsr::pipeline::PairedPacket> part_pairs;
        while (next_pair < pairs.size() && pairs[next_pair].t_s <= poses[next_pose - 1].t_s) {
          part_pairs.push_back(pairs[next_pair++]);
        }
        stream.AddPairs(part_pairs);
      }
      open_cpu_ms.push_back(ThreadCpuMs() - cpu0);
      summed_before = stream.added_packets();
      // ... then its close, both ways: what the engine's Compute does.
      auto t = Clock::now();
      const auto streamed_aperture = wsr::pipeline::BuildApertureFromPairs(pairs, poses, config);
      aperture_ms.push_back(MsSince(t));
      const auto streamed = stream.Finish(streamed_aperture);
      streamed_ms.push_back(MsSince(t));
      t = Clock::now();
      const auto batch =
          wsr::pipeline::EstimateBearing(wsr::pipeline::BuildApertureFromPairs(pairs, poses, config), config);
      batch_ms.push_back(MsSince(t));
      used = streamed_aperture.packets_used;
      if (streamed.azimuth_deg != batch.azimuth_deg)
        std::fprintf(stderr, "%s: the two bearings differ\n", name.c_str());
    }
    std::printf(
        "{\"link\": \"%s\", \"packets_used\": %zu, \"summed_before_close\": %zu, \"reps\": %d, "
        "\"close_batch_median_ms\": %.3f, \"close_batch_p99_ms\": %.3f, \"close_streamed_median_ms\": %.3f, "
        "\"close_streamed_p99_ms\": %.3f, \"close_aperture_median_ms\": %.3f, \"open_window_cpu_median_ms\": %.3f, "
        "\"isa\": \"%s\"}\n",
        name.c_str(), used, summed_before, reps, Percentile(batch_ms, 0.5), Percentile(batch_ms, 0.99),
        Percentile(streamed_ms, 0.5), Percentile(streamed_ms, 0.99), Percentile(aperture_ms, 0.5),
        Percentile(open_cpu_ms, 0.5), wsr::aoa::ActiveFastIsa().c_str());
  }
  return 0;
}
