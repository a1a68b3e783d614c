// wsr-pairing-parts-bench: the cost of link window parts in the pairing-service's core. A robot with 3
// neighbours drives while each link's frames arrive at 100 Hz; every Poll that follows part_interval_s of
// new frames makes one part per link, re-pairing the whole window so far. Prints the Poll's time (3 parts)
// at about 1000 frames per link, and the release of the same window with parts on and off. Figures only.
//   wsr-pairing-parts-bench [frames_per_link]   (default 1000)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "wsr/pairing/window_assembler.hpp"

namespace {

using wsr::pairing::WindowAssembler;
constexpr int64_t kNsPerS = 1000000000;
constexpr int64_t kWall0 = 1700000000LL * kNsPerS;
constexpr double kPeriodS = 0.01;

wsr::csi::MacAddress Mac(uint8_t last) { return {0x00, 0x16, 0xEA, 0x00, 0x00, last}; }

// A 3-chain WSR record as the CSI tool gives it (30 subcarriers x 3 chains of I/Q).
wsr::csi::CsiRecord Frame(const wsr::csi::MacAddress& mac, uint32_t id) {
  wsr::csi::CsiRecord r;
  r.nrx = 3;
  r.ntx = 1;
  r.mac = mac;
  r.packet_id = id;
  const double t = 100.0 + id * kPeriodS;
  r.host_time_sec = static_cast<uint32_t>(std::floor(t));
  r.host_time_usec = static_cast<uint32_t>(std::lround((t - std::floor(t)) * 1e6));
  r.iq.resize(180);
  for (std::size_t k = 0; k < r.iq.size(); ++k) r.iq[k] = static_cast<int8_t>((id * 7 + k * 13) % 61 - 30);
  return r;
}

double Ms(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

struct Figures {
  std::vector<double> part_poll_ms;
  double release_ms = 0.0;
  std::size_t released = 0;
  std::size_t closes = 0;  // KIND_CLOSE windows on that Poll
  std::size_t parts = 0;
};

Figures Run(uint32_t frames, double part_interval_s) {
  wsr::pairing::AssemblerOptions o;
  o.part_interval_s = part_interval_s;
  wsr::pairing::RobotLinks robot{"rx", Mac(1), {{"tx2", Mac(2)}, {"tx3", Mac(3)}, {"tx4", Mac(4)}}};
  WindowAssembler a(o, robot);
  Figures fig;
  const uint32_t per_part = static_cast<uint32_t>(std::lround(part_interval_s / kPeriodS));
  int64_t now = kWall0;
  for (uint32_t id = 1; id <= frames + 50; ++id) {
    now = kWall0 + static_cast<int64_t>(id) * kNsPerS / 100;
    for (const auto& nb : robot.neighbours) {
      a.AddOwnFrame(Frame(nb.mac, id), now);
      a.AddNeighbourFrame(nb.name, Frame(robot.mac, id), now);
    }
    wsr::trajectory::PoseSample p;
    p.t_s = 100.0 + id * kPeriodS;
    p.position_m = Eigen::Vector3d(0.001 * id, 0.0, 0.0);
    a.AddPose(p, now);
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t n = a.Poll(now).size();
    const auto t1 = std::chrono::steady_clock::now();
    fig.parts += n;
    // The steady state: parts of ~part_interval_s of new pairs each, around 'frames' per link.
    if (n == 3 && per_part > 0 && id + 50 >= frames) fig.part_poll_ms.push_back(Ms(t0, t1));
  }
  // The idle close: the window closes and its 3 links are released on this Poll (reverse caught up): with
  // parts, each as its close and then its complete window.
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<wsr::pairing::LinkWindow> out = a.Poll(now + kNsPerS);
  fig.release_ms = Ms(t0, std::chrono::steady_clock::now());
  fig.released = static_cast<std::size_t>(std::count_if(out.begin(), out.end(), [](const wsr::pairing::LinkWindow& w) {
    return w.kind == wsr::pairing::LinkWindowKind::kComplete;
  }));
  fig.closes = out.size() - fig.released;
  return fig;
}

}  // namespace

int main(int argc, char** argv) {
  const uint32_t frames = argc > 1 ? static_cast<uint32_t>(std::strtoul(argv[1], nullptr, 10)) : 1000;
  std::printf("%u frames per link x 3 links (3-chain records), then 50 more and the idle close\n", frames);
  for (double interval : {0.0, 0.5, 0.1}) {
    Figures f = Run(frames, interval);
    std::printf("part_interval_s %.1f: %zu parts", interval, f.parts);
    if (!f.part_poll_ms.empty()) {
      std::sort(f.part_poll_ms.begin(), f.part_poll_ms.end());
      std::printf("; a Poll making 3 parts at %u +- 50 frames per link: median %.2f ms, max %.2f ms (%zu Polls)",
                  frames, f.part_poll_ms[f.part_poll_ms.size() / 2], f.part_poll_ms.back(), f.part_poll_ms.size());
    }
    std::printf("; the closing Poll (%zu links released, %zu closes): %.2f ms\n", f.released, f.closes, f.release_ms);
  }
  return 0;
}
