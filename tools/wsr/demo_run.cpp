#include "demo_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "wsr/core/clock.hpp"
#include "wsr/dds/codes.hpp"
#include "wsr/dds/conversions.hpp"
#include "wsr/dds/topics.hpp"

namespace wsr::cli {
namespace {

// Every consumer must be up within this (at least 30 s; 3 s per robot: a 20-robot team on one 2-core
// host starts 100 participants that all discover each other).
double StartupTimeoutS(std::size_t robots) { return std::max(30.0, 3.0 * static_cast<double>(robots)); }

double SecondsSince(int64_t start_ns) { return (MonotonicNs() - start_ns) * 1e-9; }

std::string Requester() { return "wsr-cli-" + std::to_string(::getpid()); }

// The answer through the one Bearing conversion (dds::FromBearingMsg validates it); the status name and the
// latency come from the wire fields that conversion does not carry.
DemoAnswer AnswerOf(const wsr_msgs::msg::Bearing& b, int64_t rx_ns) {
  DemoAnswer a;
  a.status_name = dds::ToString(static_cast<dds::BearingCode>(b.status()));
  a.latency_ms = (rx_ns - dds::TimeToNs(b.last_packet_received())) * 1e-6;
  std::string error;
  const std::optional<localization::LinkBearing> bearing = dds::FromBearingMsg(b, &error);
  if (!bearing) {
    a.status_message = "malformed Bearing: " + error;
    return a;
  }
  a.ok = bearing->ok;
  a.status_message = bearing->status_message;
  a.azimuth_deg = bearing->azimuth_deg;
  a.elevation_deg = bearing->elevation_deg;
  a.profile_variance = bearing->profile_variance;
  a.accepted = bearing->accepted;
  a.packets_used = bearing->packets_used;
  return a;
}

DemoLocalization LocalizationOf(const wsr_msgs::msg::Localization& l) {
  return {l.ok(), l.status_message(), static_cast<int>(l.rays_used()), l.x_m(), l.y_m()};
}

class DemoTeamRun {
 public:
  DemoTeamRun(const DemoTeam& team, const DemoPlan& plan, ProcessSupervisor& procs,
              const std::function<void(const std::string&)>& say)
      : team_(team),
        plan_(plan),
        procs_(procs),
        say_(say),
        participant_(plan.participant),
        statuses_(participant_.CreateReader<wsr_msgs::msg::ServiceStatus, wsr_msgs::msg::ServiceStatusPubSubType>(
            dds::kStatusTopic, dds::TopicKind::kStatus, 100000, &notifier_)),
        requests_(participant_.CreateWriter<wsr_msgs::msg::BearingRequest, wsr_msgs::msg::BearingRequestPubSubType>(
            dds::kBearingRequestTopic, dds::TopicKind::kBearingRequest)) {
    // Bearings and localizations are on each robot's own topics: those of the robots asked.
    for (const DemoRobot& r : team_.robots) {
      if (!r.moving) continue;
      bearings_.push_back(participant_.CreateReader<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
          dds::BearingTopic(r.name), dds::TopicKind::kBearing, 10000, &notifier_));
      localizations_.push_back(
          participant_.CreateReader<wsr_msgs::msg::Localization, wsr_msgs::msg::LocalizationPubSubType>(
              dds::LocalizationTopic(r.name), dds::TopicKind::kLocalization, 10000, &notifier_));
    }
  }

  DemoOutcome Run() {
    const int64_t t_start_ns = MonotonicNs();
    for (const DemoRobot& r : team_.robots) {
      const std::string cfg = WriteConfig(r, /*producers=*/false, 0);
      for (const char* svc : kDemoConsumers) Launch(r, svc, cfg);
    }
    WaitForConsumers();
    const double consumers_up_s = SecondsSince(t_start_ns);
    say_("consumers up after " + std::to_string(consumers_up_s) + " s; requesting bearings");
    // The producers start together, once they can have met their readers: 1.5 s from now, or three times
    // what the consumers took to come up if longer. The producers' participants hold most endpoints (a
    // csi-capture writes one topic per link), so a large team's discovery takes them longer: at 20 robots
    // the consumers were up after 5 s and the last csi-capture met its readers 14 s after its start. A frame
    // due before that is written late (the source catches up), but a requester's window may close without it.
    const double lead_s = std::max(1.5, 3.0 * consumers_up_s);
    run_s_ = team_.duration_s / std::max(plan_.settings.speed, 0.01);
    // A given timeout bounds everything; by default the lead, the run's length and 30 s more (a 20-robot
    // team whose robots drive in turn runs for minutes).
    const double run_and_margin_s = lead_s + run_s_ + 30.0;
    const double limit_s = plan_.timeout_s > 0 ? plan_.timeout_s : run_and_margin_s;
    const double timeout_s = plan_.repeat ? limit_s : std::min(run_and_margin_s, limit_s);
    // A request waits for its window at most the run's length, within the engine's limit.
    request_timeout_s_ = std::min({run_and_margin_s, limit_s, dds::kMaxRequestTimeoutS});
    Request();

    replay_start_ns_ = WallClockNs() + static_cast<int64_t>(lead_s * 1e9);
    const int64_t start_ms = replay_start_ns_ / 1000000;
    for (const DemoRobot& r : team_.robots) {
      const std::string cfg = WriteConfig(r, /*producers=*/true, start_ms);
      for (const char* svc : kDemoProducers) Launch(r, svc, cfg);
    }
    const bool live = !plan_.settings.scenario_file.empty();
    say_(std::string(live ? "simulating live (" : "replaying (") + std::to_string(run_s_) + " s, starting in " +
         std::to_string(lead_s) + " s)...");
    Collect(timeout_s);
    return outcome_;
  }

 private:
  std::string ConfigPath(const DemoRobot& r, bool producers) const {
    return plan_.work_dir + "/" + r.name + (producers ? "-replay" : "") + ".yaml";
  }

  std::string WriteConfig(const DemoRobot& r, bool producers, int64_t start_ms) const {
    const std::string path = ConfigPath(r, producers);
    WriteTextFile(path, DemoConfigYaml(team_, r, plan_.settings, start_ms));
    return path;
  }

  void Launch(const DemoRobot& r, const std::string& svc, const std::string& config) {
    // The config names the domain and the profiles: the services' environment must not override them.
    procs_.Start(r.name + "/" + svc, {FindService(svc), "--config", config},
                 plan_.work_dir + "/" + r.name + "-" + svc + ".log", {"WSR_DDS_DOMAIN", "WSR_DDS_PROFILES_FILE"});
  }

  // Every consumer announces itself on rt/wsr/status once it runs.
  void WaitForConsumers() {
    const std::size_t expected = team_.robots.size() * std::size(kDemoConsumers);
    std::set<std::string> up;
    const int64_t start_ns = MonotonicNs();
    const double timeout_s = StartupTimeoutS(team_.robots.size());
    while (up.size() < expected && SecondsSince(start_ns) < timeout_s) {
      notifier_.Wait(std::chrono::milliseconds(50));
      for (auto& [s, rx_ns] : statuses_->queue().TakeAll()) {
        (void)rx_ns;
        up.insert(s.robot() + "/" + s.service());
      }
      if (const auto ended = procs_.FirstEnded()) {
        throw std::runtime_error(ended->name + " exited at startup (see " + ended->log_path + ")");
      }
    }
    if (up.size() < expected) {
      throw std::runtime_error("only " + std::to_string(up.size()) + " of " + std::to_string(expected) +
                               " services came up (logs in " + plan_.work_dir + ")");
    }
  }

  void TakeLocalizations() {
    for (auto& reader : localizations_) {
      for (auto& [l, rx_ns] : reader->queue().TakeAll()) {
        (void)rx_ns;
        outcome_.located[l.robot()] = LocalizationOf(l);
      }
    }
  }

  // Every moving robot, every neighbour, the next motion window: one round. In team mode the engines
  // publish each window's bearings unasked: the round only lists what is expected.
  void Request() {
    round_ids_.clear();
    round_answers_.clear();
    for (const DemoRobot& r : team_.robots) {
      if (!r.moving) continue;
      for (const DemoRobot& nb : team_.robots) {
        if (nb.name != r.name) round_answers_[{r.name, nb.name}] = std::nullopt;
      }
      if (plan_.settings.auto_publish) continue;
      wsr_msgs::msg::BearingRequest q;
      q.header().stamp(dds::WallClockNow());
      q.request_id(next_id_);
      q.requester(Requester());
      q.robot(r.name);
      q.neighbour("");
      q.mode(static_cast<uint8_t>(dds::RequestMode::kNextMotion));
      q.timeout_s(request_timeout_s_);
      requests_->Write(q);
      round_ids_.insert(next_id_++);
    }
    if (round_ == 0) outcome_.answers = round_answers_;
  }

  bool RoundAnswered() const {
    return std::all_of(round_answers_.begin(), round_answers_.end(),
                       [](const auto& kv) { return kv.second.has_value(); });
  }

  // The answers of a round after the first, counted once the round is complete (or the run ended).
  void CountRound() {
    DemoRounds& rep = outcome_.repeats;
    ++rep.rounds;
    for (const auto& [key, answer] : round_answers_) {
      ++rep.requested;
      if (!answer) {
        ++rep.pending_at_end;
        continue;
      }
      ++rep.by_status[answer->status_name];
      rep.latency_ms.push_back(answer->latency_ms);
    }
  }

  void InjectFaults(double t_s) {
    const DemoFaults& f = plan_.faults;
    if (f.restart_engine_after_s >= 0 && !engine_restarted_ && t_s >= f.restart_engine_after_s) {
      engine_restarted_ = true;
      const DemoRobot& r = team_.robots.front();
      if (procs_.Kill(r.name + "/aoa-engine")) {
        say_("fault: killed " + r.name + "/aoa-engine at " + std::to_string(t_s) + " s; restarting it");
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        Launch(r, "aoa-engine", ConfigPath(r, false));
      }
    }
    if (!f.stop_csi_robot.empty() && !csi_stopped_ && t_s >= f.stop_csi_after_s) {
      csi_stopped_ = true;
      if (procs_.Kill(f.stop_csi_robot + "/csi-capture")) {
        say_("fault: killed " + f.stop_csi_robot + "/csi-capture at " + std::to_string(t_s) + " s");
      }
    }
  }

  // Until every request is answered and the localizer has used every accepted bearing (or 2 s more),
  // or the timeout.
  // With --repeat: a new round each time one is answered, until the run has ended.
  void Collect(double timeout_s) {
    std::optional<int64_t> all_answered_ns;
    const int64_t start_ns = MonotonicNs();
    while (SecondsSince(start_ns) < timeout_s + 5.0) {
      notifier_.Wait(std::chrono::milliseconds(50));
      InjectFaults(1e-9 * static_cast<double>(WallClockNs() - replay_start_ns_));  // seconds of replay
      statuses_->queue().TakeAll();
      for (auto& reader : bearings_) {
        for (auto& [b, rx_ns] : reader->queue().TakeAll()) {
          // Team mode: the first unasked bearing (request_id 0) of each link; else the answers to this round.
          const bool ours = plan_.settings.auto_publish
                                ? b.request_id() == 0
                                : b.requester() == Requester() && round_ids_.count(b.request_id());
          if (!ours) continue;
          auto it = round_answers_.find({b.robot(), b.neighbour()});
          if (it == round_answers_.end() || it->second) continue;
          it->second = AnswerOf(b, rx_ns);
          if (round_ == 0) outcome_.answers[it->first] = it->second;
        }
      }
      if (plan_.repeat) {
        const bool run_over = WallClockNs() - replay_start_ns_ > static_cast<int64_t>((run_s_ + 5.0) * 1e9);
        if (round_ > 0 && (RoundAnswered() || run_over)) CountRound();
        if (run_over) break;
        if (RoundAnswered()) {
          ++round_;
          Request();
        }
        TakeLocalizations();
        continue;
      }
      TakeLocalizations();
      const bool done = std::all_of(outcome_.answers.begin(), outcome_.answers.end(),
                                    [](const auto& kv) { return kv.second.has_value(); });
      if (done && !all_answered_ns) all_answered_ns = MonotonicNs();
      // Each localizer solves after each accepted bearing: wait for the ones that used all of them.
      std::map<std::string, int> accepted;
      for (const auto& [k, v] : outcome_.answers) accepted[k.first] += v && v->ok && v->accepted;
      const bool located_all = std::all_of(accepted.begin(), accepted.end(), [this](const auto& kv) {
        const auto it = outcome_.located.find(kv.first);
        return it != outcome_.located.end() && it->second.ok && it->second.rays_used >= kv.second;
      });
      if (all_answered_ns && (SecondsSince(*all_answered_ns) > 2.0 || located_all)) break;
    }
  }

  const DemoTeam& team_;
  const DemoPlan& plan_;
  ProcessSupervisor& procs_;
  const std::function<void(const std::string&)>& say_;
  dds::Participant participant_;
  dds::Notifier notifier_;
  std::unique_ptr<dds::Reader<wsr_msgs::msg::ServiceStatus>> statuses_;
  std::vector<std::unique_ptr<dds::Reader<wsr_msgs::msg::Bearing>>> bearings_;            // per moving robot
  std::vector<std::unique_ptr<dds::Reader<wsr_msgs::msg::Localization>>> localizations_;  // per moving robot
  std::unique_ptr<dds::Writer<wsr_msgs::msg::BearingRequest>> requests_;
  uint32_t next_id_ = 1;
  int round_ = 0;
  std::set<uint32_t> round_ids_;
  std::map<std::pair<std::string, std::string>, std::optional<DemoAnswer>> round_answers_;
  double run_s_ = 0.0;              // the run's length in wall-clock s at the chosen speed
  double request_timeout_s_ = 0.0;  // each request's timeout_s
  int64_t replay_start_ns_ = 0;     // wall clock at which the producers' replay (or simulation) starts
  DemoOutcome outcome_;
  bool engine_restarted_ = false, csi_stopped_ = false;
};

}  // namespace

DemoOutcome RunDemoTeam(const DemoTeam& team, const DemoPlan& plan, ProcessSupervisor& procs,
                        const std::function<void(const std::string&)>& say) {
  return DemoTeamRun(team, plan, procs, say).Run();
}

}  // namespace wsr::cli
