// The 'wsr' command on real files: schema, figures against the published results, compat anchors,
// and clear failures on bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "run_command.hpp"
#include "test_data.hpp"
#include "wsr/core/statistics.hpp"

namespace fs = std::filesystem;
using wsr::Median;
using wsr::test::RunCommand;

namespace {

const std::string kWsr = WSR_CLI_PATH;
const char* kL1 = "/Dataset/2D-Displacement_raw_data/LOS_Set_A/0627_2D-multi-link_A_L1/";

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST_CASE("wsr eval on the dev data: schema, every sample, and better than the published toolbox") {
  const std::string root = wsr::test::RequireDevDataset();
  const std::string out = wsr::test::MakeTempDir("wsr_eval");
  const auto r = RunCommand(kWsr + " eval --dataset " + root + " --displacement t265 --format wsr-json --out " + out);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("LOS (pooled)") != std::string::npos);
  CHECK(r.out.find("published") != std::string::npos);
  const auto res = ReadJson(out + "/results.json");
  REQUIRE(res["samples"].size() == 72);
  CHECK(res["localizations"].size() == 24);
  for (const char* key :
       {"set", "location", "run", "neighbour", "mac", "rx_id", "groundtruth_azimuth_deg", "estimated_azimuth_deg",
        "estimated_elevation_deg", "azimuth_error_deg", "profile_variance", "rejected", "top_peaks", "packets_forward",
        "packets_reverse", "packets_used", "compute_ms"}) {
    CHECK(res["samples"][0].contains(key));
  }
  for (const char* key : {"set", "location", "run", "rx_true", "rx_est", "error_m", "rays_used"}) {
    CHECK(res["localizations"][0].contains(key));
  }
  // Same samples as the published results: the median |error| must be lower, LOS and NLOS.
  const auto ref = ReadJson(root + "/reference_results_dev.json");
  std::map<std::string, double> published;
  for (const auto& s : ref) {
    published[s["location_dir"].get<std::string>() + s["run_timestamp"].get<std::string>() +
              s["tx"].get<std::string>()] = std::abs(s["ref_azimuth_error_t265"].get<double>());
  }
  for (const bool nlos : {false, true}) {
    std::vector<double> ours, theirs;
    for (const auto& s : res["samples"]) {
      if ((s["set"].get<std::string>().find("NLOS") != std::string::npos) != nlos) continue;
      REQUIRE(s["status"] == "ok");
      ours.push_back(std::abs(s["azimuth_error_deg"].get<double>()));
      theirs.push_back(published.at(s["location"].get<std::string>() + s["run"].get<std::string>() +
                                    s["neighbour"].get<std::string>()));
      // The ground truth is the published one (bearing from the mocap start pose).
    }
    REQUIRE(ours.size() == 36);
    INFO((nlos ? "NLOS" : "LOS") << " median ours " << Median(ours) << " published " << Median(theirs));
    CHECK(Median(ours) < Median(theirs));
  }
  for (const auto& s : ref) {
    // Ground truth equals the published ground truth for the same sample.
    for (const auto& o : res["samples"]) {
      if (o["location"] == s["location_dir"] && o["run"] == s["run_timestamp"] && o["neighbour"] == s["tx"]) {
        CHECK(o["groundtruth_azimuth_deg"].get<double>() ==
              Approx(s["groundtruth_azimuth"].get<double>()).margin(1e-6));
      }
    }
  }
  // The published schema too.
  const std::string wsr_json = out + "/wsr_json/LOS_Set_A/0627_2D-multi-link_A_L1/2021-06-27_202550_t265.json";
  REQUIRE(fs::exists(wsr_json));
  const auto pub = ReadJson(wsr_json);
  CHECK(pub["1"].contains("a_INFO_Transmitting_robot"));
  CHECK(pub["1"]["d_INFO_AOA_profile"].contains("Top_N_peaks"));
  CHECK(fs::file_size(out + "/error_cdf.png") > 1000);
  fs::remove_all(out);
}

TEST_CASE("wsr eval --compat reproduces the reference's AOA_max and packet counts with the dataset's channel 108") {
  const std::string root = wsr::test::RealRunsDir();
  const std::string out = wsr::test::MakeTempDir("wsr_eval_compat");
  const auto r = RunCommand(kWsr + " eval --compat --dataset " + root + " --displacement mocap --out " + out);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto res = ReadJson(out + "/results.json");
  // docs/reference-algorithm.md §13: LOS 2021-06-27_202550 (unchanged by channel 108), NLOS tx3 −70.696 with 108.
  const std::map<std::string, std::pair<double, int>> anchors = {
      {"2021-06-27_202550tx3", {-36.6016713, 874}},  {"2021-06-27_202550tx2", {132.8690808, 873}},
      {"2021-06-27_202550tx4", {-167.9665738, 872}}, {"2021-06-28_193409tx3", {-70.696, -1}},
      {"2021-06-28_193409tx2", {54.652, -1}},        {"2021-06-28_193409tx4", {32.591, -1}}};
  int found = 0;
  for (const auto& s : res["samples"]) {
    const auto it = anchors.find(s["run"].get<std::string>() + s["neighbour"].get<std::string>());
    if (it == anchors.end()) continue;
    ++found;
    CHECK(s["estimated_azimuth_deg"].get<double>() == Approx(it->second.first).margin(1.5e-3));
    if (it->second.second > 0) CHECK(s["packets_used"].get<int>() == it->second.second);
  }
  CHECK(found == 6);
  fs::remove_all(out);
}

TEST_CASE("wsr aoa --compat with the shipped config's settings gives the regression variance") {
  const std::string root = wsr::test::RealRunsDir();
  const std::string dir = root + kL1;
  const std::string cfg = wsr::test::MakeTempDir("wsr_cfg") + "/shipped.yaml";
  std::ofstream(cfg) << "bearing:\n  polar_bins: 90\n  max_packets: 2500\n";
  const auto r = RunCommand(kWsr + " aoa --compat --channel 104 --config " + cfg + " --rx-csi " + dir +
                            "csi_rx_2021-06-27_202550.dat --tx-csi tx3=" + dir + "csi_tx3_2021-06-27_202550.dat" +
                            " --trajectory mocap:" + dir + "rx_trajectory_2021-06-27_202550_.csv --json -");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto res = nlohmann::json::parse(r.out);
  REQUIRE(res["samples"].size() == 1);
  const auto& s = res["samples"][0];
  CHECK(s["mac"] == "00:21:6A:30:D2:3C");  // inferred: no MAC was given
  CHECK(s["estimated_azimuth_deg"].get<double>() == Approx(-36.6016713).margin(1e-6));
  CHECK(s["profile_variance"].get<double>() == Approx(0.4905).margin(1e-4));
  CHECK(s["packets_used"] == 874);
  CHECK(s["packets_paired"] == 1546);  // "pairs (all)" of the table
}

TEST_CASE("wsr aoa: every neighbour of one run, profiles as JSON and PNG, and a localization") {
  const std::string root = wsr::test::RealRunsDir();
  const std::string dir = root + kL1;
  const std::string out = wsr::test::MakeTempDir("wsr_aoa");
  const auto r = RunCommand(kWsr + " aoa --rx-csi " + dir + "csi_rx_2021-06-27_202550.dat --tx-csi tx2=" + dir +
                            "csi_tx2_2021-06-27_202550.dat --tx-csi tx3=" + dir +
                            "csi_tx3_2021-06-27_202550.dat --tx-csi tx4=" + dir +
                            "csi_tx4_2021-06-27_202550.dat --trajectory mocap:" + dir +
                            "rx_trajectory_2021-06-27_202550_.csv --groundtruth " + dir + "groundtruth_positions.json" +
                            " --profile-out " + out + " --png " + out + " --json " + out + "/aoa.json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto res = ReadJson(out + "/aoa.json");
  REQUIRE(res["samples"].size() == 3);
  for (const auto& s : res["samples"]) {
    CHECK(s["status"] == "ok");
    CHECK(std::abs(s["azimuth_error_deg"].get<double>()) < 10.0);  // LOS with exact displacement
  }
  REQUIRE(res.contains("localizations"));
  CHECK(res["localizations"][0]["error_m"].get<double>() < 1.0);
  CHECK(fs::file_size(out + "/tx2_profile.png") > 1000);
  const auto png = RunCommand(kWsr + " profile-png --profile " + out + "/tx3_profile.json --out " + out + "/again.png");
  CHECK(png.exit_code == 0);
  std::ifstream f(out + "/again.png", std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  CHECK(std::string(sig + 1, 3) == "PNG");
  fs::remove_all(out);
}

TEST_CASE("wsr eval reports and skips a broken run and completes the rest") {
  const std::string root = wsr::test::RealRunsDir();
  const std::string tmp = wsr::test::MakeTempDir("wsr_broken");
  // Two runs linked into a fresh layout; one loses its motion-capture trajectory.
  const std::string good = root + kL1;
  const std::string bad = root + "/Dataset/2D-Displacement_raw_data/NLOS_Set_A/0627_2D-multi-link_NLOS_A_L1/";
  for (const auto& [src, name] : {std::pair{good, std::string("L1")}, std::pair{bad, std::string("L3")}}) {
    const fs::path dst = fs::path(tmp) / "Dataset" / "2D" / "LOS_Set_A" / name;
    fs::create_directories(dst);
    for (const auto& e : fs::directory_iterator(src)) {
      if (name == "L3" && e.path().filename().string().rfind("rx_trajectory_", 0) == 0) continue;
      fs::create_symlink(e.path(), dst / e.path().filename());
    }
  }
  const auto r = RunCommand(kWsr + " eval --dataset " + tmp + " --displacement t265 --out " + tmp + "/out");
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("skipped") != std::string::npos);
  CHECK(r.err.find("no motion-capture trajectory") != std::string::npos);
  const auto res = ReadJson(tmp + "/out/results.json");
  CHECK(res["samples"].size() == 3);
  CHECK(res["skipped_runs"].size() == 1);
  fs::remove_all(tmp);
}

TEST_CASE("wsr eval and wsr aoa report what a neighbour's damaged log lost, naming the file") {
  const std::string root = wsr::test::RealRunsDir();
  const std::string tmp = wsr::test::MakeTempDir("wsr_badlog");
  const fs::path dst = fs::path(tmp) / "Dataset" / "2D" / "LOS_Set_A" / "L1";
  fs::create_directories(dst);
  fs::path tx2;
  for (const auto& e : fs::directory_iterator(root + kL1)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("csi_tx2_", 0) == 0) {
      tx2 = dst / name;
      fs::copy_file(e.path(), tx2);
    } else {
      fs::create_symlink(e.path(), dst / name);
    }
  }
  REQUIRE(!tx2.empty());
  // Record 100's length field becomes 0xFFF0 (no record is that long): the reader reports it and resyncs.
  {
    std::fstream f(tx2, std::ios::in | std::ios::out | std::ios::binary);
    std::size_t offset = 0;
    for (int i = 0; i < 100; ++i) {
      unsigned char len[2];
      f.seekg(static_cast<std::streamoff>(offset));
      REQUIRE(f.read(reinterpret_cast<char*>(len), 2));
      offset += 2 + (static_cast<std::size_t>(len[0]) << 8 | len[1]);
    }
    f.seekp(static_cast<std::streamoff>(offset));
    const char bad[2] = {static_cast<char>(0xFF), static_cast<char>(0xF0)};
    f.write(bad, 2);
  }
  const auto r = RunCommand(kWsr + " eval --dataset " + tmp + " --displacement t265 --out " + tmp + "/out");
  CHECK(r.exit_code == 0);
  INFO(r.err);
  CHECK(r.err.find(tx2.string() + ": 1 problem skipped (1 bad length)") != std::string::npos);
  const auto res = ReadJson(tmp + "/out/results.json");
  REQUIRE(res["problems"].size() == 1);
  CHECK(res["problems"][0]["problem"].get<std::string>().find(tx2.string()) != std::string::npos);
  CHECK(res["samples"].size() == 3);  // the link still gives its bearing from the other records
  fs::remove_all(tmp);
}

TEST_CASE("Bad arguments and missing files give one clear line and a non-zero exit") {
  const auto missing = RunCommand(kWsr +
                                  " aoa --rx-csi /nonexistent/rx.dat --tx-csi tx2=/nonexistent/tx.dat"
                                  " --trajectory mocap:/nonexistent/t.csv --json -");
  CHECK(missing.exit_code != 0);
  CHECK(missing.err.find("/nonexistent/") != std::string::npos);
  const auto fmt = RunCommand(kWsr + " aoa --rx-csi a --tx-csi tx2=b --trajectory vicon:c --json -");
  CHECK(fmt.exit_code != 0);
  CHECK(fmt.err.find("unknown format 'vicon'") != std::string::npos);
  const auto no_ds = RunCommand(kWsr + " eval --dataset /nonexistent --out /tmp/wsr_x");
  CHECK(no_ds.exit_code != 0);
  CHECK(no_ds.err.find("/nonexistent") != std::string::npos);
  const auto no_cmd = RunCommand(kWsr);
  CHECK(no_cmd.exit_code != 0);
  // A bearing flag out of its range is a config error (exit 2) naming the flag and the range.
  const auto bad_bins = RunCommand(kWsr + " eval --dataset /tmp --out /tmp/wsr_x --azimuth-bins 4");
  CHECK(bad_bins.exit_code == 2);
  CHECK(bad_bins.err.find("--azimuth-bins: 4 is outside [8, 7200]") != std::string::npos);
}

TEST_CASE("wsr aoa on one dev run gives wsr eval's truth and errors for the same estimates") {
  const std::string root = wsr::test::RealRunsDir();
  const std::string tmp = wsr::test::MakeTempDir("wsr_aoa_eval");
  // wsr eval on a layout holding only this run (and the dataset's config).
  const fs::path run_dir = fs::path(tmp) / "Dataset" / "2D" / "LOS_Set_A" / "0627_2D-multi-link_A_L1";
  fs::create_directories(run_dir);
  for (const auto& e : fs::directory_iterator(root + kL1)) fs::create_symlink(e.path(), run_dir / e.path().filename());
  fs::create_directory_symlink(root + "/config_files", fs::path(tmp) / "config_files");
  const auto ev = RunCommand(kWsr + " eval --dataset " + tmp + " --displacement t265 --out " + tmp + "/eval");
  INFO(ev.err);
  REQUIRE(ev.exit_code == 0);
  const auto eval = ReadJson(tmp + "/eval/results.json");
  REQUIRE(eval["samples"].size() == 3);
  // wsr aoa as the README spells it: in the run's directory, the T265 trajectory and the ground truth.
  const std::string r = "2021-06-27_202550";
  const auto aoa = RunCommand("cd " + root + kL1 + " && " + kWsr + " aoa --rx-csi csi_rx_" + r +
                              ".dat --tx-csi tx2=csi_tx2_" + r + ".dat --tx-csi tx3=csi_tx3_" + r +
                              ".dat --tx-csi tx4=csi_tx4_" + r + ".dat --trajectory t265:t265_rx_trajectory_" + r +
                              "_.csv --groundtruth groundtruth_positions.json --json -");
  INFO(aoa.err);
  REQUIRE(aoa.exit_code == 0);
  const auto res = nlohmann::json::parse(aoa.out);
  REQUIRE(res["samples"].size() == 3);
  for (const auto& e : eval["samples"]) {
    for (const auto& a : res["samples"]) {
      if (a["neighbour"] != e["neighbour"]) continue;
      INFO(e["neighbour"]);
      CHECK(a["mac"] == e["mac"]);
      CHECK(a["estimated_azimuth_deg"].get<double>() == e["estimated_azimuth_deg"].get<double>());
      // The truth is the bearing from the mocap start pose in both (not from the T265's own start).
      CHECK(a["groundtruth_azimuth_deg"].get<double>() == e["groundtruth_azimuth_deg"].get<double>());
      CHECK(a["azimuth_error_deg"].get<double>() == e["azimuth_error_deg"].get<double>());
    }
  }
  const auto& la = res["localizations"][0];
  const auto& le = eval["localizations"][0];
  CHECK(la["rx_true"] == le["rx_true"]);
  CHECK(la["rx_est"] == le["rx_est"]);
  CHECK(la["error_m"].get<double>() == le["error_m"].get<double>());
  fs::remove_all(tmp);
}

TEST_CASE("Exit codes: 0 for help and version on stdout, 2 for usage errors with CLI11's message") {
  const auto help = RunCommand(kWsr + " --help");
  CHECK(help.exit_code == 0);
  CHECK(help.out.find("eval") != std::string::npos);
  CHECK(help.err.empty());
  const auto sub_help = RunCommand(kWsr + " aoa --help");
  CHECK(sub_help.exit_code == 0);
  CHECK(sub_help.out.find("--truth-trajectory") != std::string::npos);
  const auto version = RunCommand(kWsr + " --version");
  CHECK(version.exit_code == 0);
  CHECK(version.out.rfind("wsr ", 0) == 0);
  for (const std::string& args : {std::string(""), std::string(" nosuch"), std::string(" eval --out /tmp/x"),
                                  std::string(" eval --dataset /tmp --out /tmp/x --bogus"),
                                  std::string(" eval --dataset /tmp --out /tmp/x --displacement vicon")}) {
    const auto r = RunCommand(kWsr + args);
    INFO("wsr" << args << ": " << r.err);
    CHECK(r.exit_code == 2);
    CHECK_FALSE(r.err.empty());
  }
  // Input that cannot be read is a usage error too, naming the file.
  const auto missing = RunCommand(kWsr +
                                  " aoa --rx-csi /nonexistent/rx.dat --tx-csi tx2=/nonexistent/tx.dat"
                                  " --trajectory mocap:/nonexistent/t.csv --json -");
  CHECK(missing.exit_code == 2);
  CHECK(missing.err.find("wsr aoa: error: /nonexistent/") != std::string::npos);
}
