// The hilbench executable end to end: help, exit statuses, one-line errors on stderr, the JSON
// of `analyze`, the stability warning, and a short `sim` campaign writing its outputs.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>

#include "server_test_support.hpp"

namespace {

using namespace hilbench::server::testing;

const std::string kSourceDir = HILBENCH_SOURCE_DIR;
const std::string kConfigDir = kSourceDir + "/config";
const std::string kExecutable = HILBENCH_EXECUTABLE;

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::size_t line_count(const std::string& text) {
  std::size_t n = 0;
  for (char ch : text) n += ch == '\n' ? 1 : 0;
  if (!text.empty() && text.back() != '\n') ++n;
  return n;
}

struct CliResult {
  int status = -1;  ///< exit status, -1 when the process did not exit normally
  std::string out;
  std::string err;
};

class CliTest : public TempDirTest {
 protected:
  // Runs `hilbench <args>` in `cwd` (default: the temp dir), capturing stdout and stderr.
  CliResult run(const std::string& args, const std::string& cwd = "") {
    const int n = calls_++;
    const fs::path out = dir_ / ("stdout_" + std::to_string(n) + ".txt");
    const fs::path err = dir_ / ("stderr_" + std::to_string(n) + ".txt");
    const std::string command = "cd '" + (cwd.empty() ? dir_.string() : cwd) + "' && '" +
                                kExecutable + "' " + args + " > '" + out.string() + "' 2> '" +
                                err.string() + "' < /dev/null";
    const int status = std::system(command.c_str());
    CliResult r;
    r.status = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
    r.out = read_file(out);
    r.err = read_file(err);
    return r;
  }
  int calls_ = 0;
};

TEST_F(CliTest, HelpExitsZero) {
  const CliResult top = run("--help");
  EXPECT_EQ(top.status, 0) << top.err;
  EXPECT_TRUE(contains(top.out, "sim")) << top.out;
  EXPECT_TRUE(contains(top.out, "analyze")) << top.out;
  EXPECT_TRUE(contains(top.out, "config")) << top.out;

  const CliResult sim = run("sim --help");
  EXPECT_EQ(sim.status, 0) << sim.err;
  EXPECT_TRUE(contains(sim.out, "--campaign")) << sim.out;
  EXPECT_TRUE(contains(sim.out, "--no-plots")) << sim.out;
  EXPECT_TRUE(contains(sim.out, "--set")) << sim.out;

  const CliResult analyze = run("analyze --help");
  EXPECT_EQ(analyze.status, 0) << analyze.err;
  EXPECT_TRUE(contains(analyze.out, "--json")) << analyze.out;
  EXPECT_TRUE(contains(analyze.out, "--delta-steps")) << analyze.out;

  const CliResult config = run("config --help");
  EXPECT_EQ(config.status, 0) << config.err;
  EXPECT_TRUE(contains(config.out, "--keys")) << config.out;
  EXPECT_TRUE(contains(config.out, "--config-dir")) << config.out;
}

TEST_F(CliTest, UsageErrorsExitNonZeroWithOneLine) {
  for (const char* args : {"", "--bogus-flag", "frobnicate", "config --bogus-flag",
                           "analyze --delta-steps 1", "sim --campaign"}) {
    SCOPED_TRACE(std::string("hilbench ") + args);
    const CliResult r = run(args);
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.status, -1);
    EXPECT_EQ(line_count(r.err), 1u) << r.err;
    EXPECT_TRUE(contains(r.err, "hilbench: error:")) << r.err;
  }
  // Inside a subcommand the message names the offending argument. (At the top level CLI11
  // reports "A subcommand is required" for "--bogus-flag" and "frobnicate" alike.)
  EXPECT_TRUE(contains(run("config --bogus-flag").err, "--bogus-flag"));
  EXPECT_TRUE(contains(run("sim --no-plots --bogus-flag").err, "--bogus-flag"));
}

TEST_F(CliTest, ConfigShowsEveryKeyWithItsSource) {
  const CliResult r = run("config --set controller.rate_hz=500");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_TRUE(contains(r.out, "controller.rate_hz: 500    # --set controller.rate_hz=500\n"))
      << r.out;
  EXPECT_TRUE(contains(
      r.out, "controller.mode: lqr_rc    # " + kConfigDir + "/controller.yaml:" +
                 std::to_string(line_starting_with(kConfigDir + "/controller.yaml", "  mode:")) +
                 "\n"))
      << r.out;

  const CliResult keys = run("config --keys");
  ASSERT_EQ(keys.status, 0) << keys.err;
  EXPECT_TRUE(contains(keys.out, "controller.rate_hz  (number in [50, 2000])")) << keys.out;
}

TEST_F(CliTest, ConfigBadSetValueIsOneLineNamingTheKey) {
  const CliResult r = run("config --set controller.rate_hz=abc");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(line_count(r.err), 1u) << r.err;
  EXPECT_TRUE(contains(r.err, "controller.rate_hz")) << r.err;
  EXPECT_TRUE(contains(r.err, "--set")) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;

  const CliResult malformed = run("config --set noequals");
  EXPECT_EQ(malformed.status, 2);
  EXPECT_EQ(line_count(malformed.err), 1u) << malformed.err;
  EXPECT_TRUE(contains(malformed.err, "noequals")) << malformed.err;
}

TEST_F(CliTest, ConfigDirWithABadFileNamesFileLineAndKey) {
  const fs::path config = dir_ / "cfg";
  fs::create_directories(config);
  fs::copy_file(kConfigDir + "/vehicle.yaml", config / "vehicle.yaml");
  fs::copy_file(kConfigDir + "/controller.yaml", config / "controller.yaml");
  fs::copy_file(kConfigDir + "/can.yaml", config / "can.yaml");
  const std::string bench = write("cfg/bench.yaml",
                                  "bench:\n"
                                  "  duration_s: 20\n"
                                  "  settle_tme_s: 5\n");
  const CliResult r = run("config --config-dir '" + config.string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(line_count(r.err), 1u) << r.err;
  EXPECT_TRUE(contains(r.err, bench + ":3: bench.settle_tme_s: unknown key")) << r.err;

  const CliResult missing = run("config --config-dir '" + (dir_ / "nowhere").string() + "'");
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(line_count(missing.err), 1u) << missing.err;
  EXPECT_TRUE(contains(missing.err, "vehicle.yaml")) << missing.err;
}

TEST_F(CliTest, AnalyzeJson) {
  const CliResult r = run("analyze --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // the shipped configuration is stable
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(r.out)) << r.out;
  EXPECT_EQ(j.at("mode"), "lqr_rc");
  EXPECT_EQ(j.at("rate_hz"), 1000.0);
  EXPECT_EQ(j.at("discretization"), "tustin");
  EXPECT_EQ(j.at("stable_everywhere"), true);
  struct Axis {
    const char* name;
    double k[3];
  };
  // docs reference gains (SciPy / Octave): the simulation set, Q = diag(100, 10, 1), pi = 1.
  for (const Axis& axis :
       {Axis{"pitch", {10.4044, 4.12588, 1}}, Axis{"roll", {10.4527, 4.62952, 1}},
        Axis{"yaw", {10.8020, 8.34151, 1}}}) {
    SCOPED_TRACE(axis.name);
    ASSERT_TRUE(j.at("axes").contains(axis.name));
    const nlohmann::json& a = j["axes"][axis.name];
    const nlohmann::json& k = a.at("K");
    ASSERT_TRUE(k.is_array());
    ASSERT_EQ(k.size(), 3u);
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(k[i].is_number());
      EXPECT_NEAR(k[i].get<double>(), axis.k[i], 1e-3) << "K[" << i << "]";
    }
    const nlohmann::json& p = a.at("P");
    ASSERT_TRUE(p.is_array());
    ASSERT_EQ(p.size(), 3u);
    for (int r = 0; r < 3; ++r) {
      ASSERT_TRUE(p[r].is_array());
      ASSERT_EQ(p[r].size(), 3u);
      for (int c = 0; c < 3; ++c) {
        ASSERT_TRUE(p[r][c].is_number());
        EXPECT_NEAR(p[r][c].get<double>(), p[c][r].get<double>(),
                    1e-9 * (1 + std::abs(p[r][c].get<double>())));
      }
      EXPECT_GT(p[r][r].get<double>(), 0.0);
    }
    const nlohmann::json& poles = a.at("continuous_closed_loop_poles");
    ASSERT_TRUE(poles.is_array());
    ASSERT_EQ(poles.size(), 3u);
    for (const auto& z : poles) {
      ASSERT_TRUE(z.is_array());
      ASSERT_EQ(z.size(), 2u);
      EXPECT_LT(z[0].get<double>(), 0.0);
    }
    for (const char* delay : {"no_delay", "one_sample_delay"}) {
      SCOPED_TRACE(delay);
      const nlohmann::json& points = a.at(delay).at("points");
      ASSERT_TRUE(points.is_array());
      EXPECT_EQ(points.size(), 33u);  // --delta-steps default
      ASSERT_FALSE(points.empty());
      EXPECT_NEAR(points.front().at("delta").get<double>(), -0.8, 1e-12);
      EXPECT_NEAR(points.back().at("delta").get<double>(), 0.8, 1e-12);
      EXPECT_TRUE(points.front().at("stable").is_boolean());
      EXPECT_TRUE(points.front().at("spectral_radius").is_number());
    }
  }
}

TEST_F(CliTest, AnalyzeDeltaStepsChangesThePointCount) {
  const CliResult r = run("analyze --json --delta-steps 5");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["axes"]["roll"]["no_delay"]["points"].size(), 5u);
}

// The rates a lockstep run can use (divisors of the physics rate), each judged over the whole
// range: with the default f_l = 1000, f_s = 200, Tustin and the motor lag, 1 kHz is stable, 125 Hz
// is not (the 5 Hz-grid search puts the limit at 185 Hz).
TEST_F(CliTest, AnalyzeJudgesTheRatesThatDivideThePhysicsRate) {
  const CliResult r = run("analyze --json --delta-steps 9");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  bool saw_1000 = false;
  bool saw_125 = false;
  for (const auto& rate : j.at("rates_dividing_physics_rate")) {
    const double hz = rate.at("rate_hz").get<double>();
    EXPECT_DOUBLE_EQ(std::fmod(1000.0, hz), 0.0) << hz;
    if (hz == 1000.0) {
      saw_1000 = true;
      EXPECT_TRUE(rate.at("stable_without_delay").get<bool>());
    }
    if (hz == 125.0) {
      saw_125 = true;
      EXPECT_FALSE(rate.at("stable_without_delay").get<bool>());
    }
  }
  EXPECT_TRUE(saw_1000 && saw_125) << r.out.substr(0, 200);
}

TEST_F(CliTest, AnalyzeWarnsOnStderrWhenUnstableButExitsZero) {
  const CliResult r =
      run("analyze --set controller.discretization=euler --set controller.rate_hz=250");
  EXPECT_EQ(r.status, 0) << r.err;
  bool found = false;
  std::istringstream lines(r.err);
  for (std::string line; std::getline(lines, line);) {
    found = found || (contains(line, "WARNING") && contains(line, "UNSTABLE"));
  }
  EXPECT_TRUE(found) << r.err;
  EXPECT_TRUE(contains(r.err, "250 Hz")) << r.err;
  EXPECT_FALSE(r.out.empty());
}

TEST_F(CliTest, SimRunsAShortCampaign) {
  const std::string campaign = write("short.yaml",
                                     "campaign: short\n"
                                     "description: one short run\n"
                                     "defaults:\n"
                                     "  bench.duration_s: 1\n"
                                     "  bench.settle_time_s: 0.5\n"
                                     "runs:\n"
                                     "  - name: quick_run\n"
                                     "    figure: none\n"
                                     "    set:\n"
                                     "      controller.mode: lqr\n");
  const fs::path out = dir_ / "out";
  const CliResult r =
      run("sim --campaign '" + campaign + "' --out '" + out.string() + "' --no-plots");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "quick_run")) << r.out;

  ASSERT_TRUE(fs::exists(out / "summary.json"));
  const nlohmann::json summary = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_EQ(summary.at("campaign"), "short");
  ASSERT_EQ(summary.at("runs").size(), 1u);
  EXPECT_FALSE(fs::exists(out / "plots"));

  ASSERT_TRUE(fs::exists(out / "quick_run" / "timeseries.csv"));
  ASSERT_TRUE(fs::exists(out / "quick_run" / "summary.json"));
  std::ifstream csv(out / "quick_run" / "timeseries.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("time_s,ref_pitch_deg", 0), 0u) << header;
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line);) rows += line.empty() ? 0 : 1;
  // 1 s at the 200 Hz log rate.
  EXPECT_GE(rows, 190u);
  EXPECT_LE(rows, 210u);
}

TEST_F(CliTest, SimWithAMissingCampaignFileNamesIt) {
  const std::string missing = (dir_ / "no_such_campaign.yaml").string();
  const CliResult r =
      run("sim --campaign '" + missing + "' --out '" + (dir_ / "out").string() + "' --no-plots");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(line_count(r.err), 1u) << r.err;
  EXPECT_TRUE(contains(r.err, missing)) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(CliTest, SimWithAnUnknownRunExitsTwo) {
  const CliResult r = run("sim --run nosuchrun --campaign config/campaigns/paper.yaml --out '" +
                              (dir_ / "out").string() + "' --no-plots",
                          kSourceDir);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(line_count(r.err), 1u) << r.err;
  EXPECT_TRUE(contains(r.err, "nosuchrun")) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(CliTest, SimWithABadRunSetNamesTheCampaignFileLineAndRun) {
  const std::string campaign = write("bad.yaml",
                                     "campaign: bad\n"
                                     "runs:\n"
                                     "  - name: fine\n"
                                     "  - name: broken\n"
                                     "    set:\n"
                                     "      controller.rate_hz: 10\n");
  const CliResult r =
      run("sim --campaign '" + campaign + "' --out '" + (dir_ / "out").string() + "' --no-plots");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(line_count(r.err), 1u) << r.err;
  EXPECT_TRUE(contains(r.err, campaign + ":6: controller.rate_hz:")) << r.err;
  EXPECT_TRUE(contains(r.err, "broken")) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "fine"));  // validated before the first run starts
}

}  // namespace

namespace hilbench::server {
namespace {

TEST_F(CliTest, BadOutputAndCampaignPathsAreOneLineErrorsNamingThem) {
  const CliResult no_dir = run(
      "sim --no-plots --out /dev/null/x --set bench.duration_s=1 --set bench.settle_time_s=0.5");
  EXPECT_EQ(no_dir.status, 2);
  EXPECT_TRUE(contains(no_dir.err, "--out /dev/null/x")) << no_dir.err;
  EXPECT_EQ(line_count(no_dir.err), 1u) << no_dir.err;
  const CliResult dir_campaign = run("sim --no-plots --campaign '" + dir_.string() + "'");
  EXPECT_EQ(dir_campaign.status, 2);
  EXPECT_TRUE(contains(dir_campaign.err, "is a directory")) << dir_campaign.err;
  EXPECT_EQ(line_count(dir_campaign.err), 1u) << dir_campaign.err;
}

TEST_F(CliTest, CanDumpDecodesALogAndReportsMalformedLinesWithoutStopping) {
  // The vectors, with a broken line and a corrupted CRC byte in the middle.
  std::ifstream in(std::string(HILBENCH_SOURCE_DIR) + "/tests/can/data/vectors.log");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string v3 = "0704060A#F1E90001986CD383";
  ASSERT_NE(text.find(v3), std::string::npos);
  text.replace(text.find(v3), v3.size(), "0704060A#00E90001986CD383");
  text += "(1700000001.000000) vcan0 1F01550A#D2Z4\n";
  text += "(1700000001.000250) vcan0 1F01550A#D2040000000000C1\n";  // still decoded after it
  write("bus.log", text);
  const CliResult r = run("can dump --log bus.log --stats stats.json");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(line_count(r.out), 12u + 1u + 1u + 1u) << r.out;  // 13 transfers - V3 + errors + last
  EXPECT_TRUE(contains(r.out, "! CRC mismatch")) << r.out;
  EXPECT_TRUE(contains(r.out, "bus.log:")) << r.out;
  EXPECT_TRUE(contains(r.out,
                       "(1700000001.000250) src=10 dst=- prio=31 tid=1 "
                       "uavcan.protocol.NodeStatus uptime_sec=1234"))
      << r.out;
  const std::string stats = read_file(dir_ / "stats.json");
  EXPECT_TRUE(contains(stats, "\"crc_mismatch\":1")) << stats;
  EXPECT_TRUE(contains(stats, "\"input_errors\":1")) << stats;

  const CliResult json = run("can dump --log bus.log --json");
  EXPECT_EQ(json.status, 0) << json.err;
  EXPECT_TRUE(contains(json.out, "\"type\":\"uavcan.equipment.esc.RawCommand\"")) << json.out;
  EXPECT_TRUE(contains(json.out, "\"error\":\"crc_mismatch\"")) << json.out;
}

TEST_F(CliTest, CanDumpNeedsExactlyOneSourceAndNamesABadBus) {
  const CliResult none = run("can dump");
  EXPECT_EQ(none.status, 2);
  EXPECT_TRUE(contains(none.err, "exactly one of --bus or --log")) << none.err;
  const CliResult bad = run("can dump --bus serial:ttyUSB0");
  EXPECT_NE(bad.status, 0);
  EXPECT_TRUE(contains(bad.err, "serial:ttyUSB0")) << bad.err;
  const CliResult missing = run("can dump --log does-not-exist.log");
  EXPECT_EQ(missing.status, 2);
  EXPECT_TRUE(contains(missing.err, "does-not-exist.log")) << missing.err;
}

TEST_F(CliTest, VehicleRejectsABadBusAndAMissingOverlay) {
  const CliResult bad = run("vehicle --bus can9000");
  EXPECT_NE(bad.status, 0);
  EXPECT_TRUE(contains(bad.err, "can9000")) << bad.err;
  const CliResult overlay = run("vehicle --bus mcast:0 --overlay nope.yaml");
  EXPECT_EQ(overlay.status, 2);
  EXPECT_TRUE(contains(overlay.err, "nope.yaml: overlay file not found")) << overlay.err;
}

TEST_F(CliTest, OverlayFilesMergeOverTheConfigDirectoryBeforeSet) {
  const std::string overlay =
      std::string(HILBENCH_SOURCE_DIR) + "/config/overlays/hover-experiment.yaml";
  const CliResult r = run("config --overlay '" + overlay + "' --set controller.rate_hz=100");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "controller.feedback: estimator    # " + overlay)) << r.out;
  EXPECT_TRUE(contains(r.out, "controller.rate_hz: 100    # --set")) << r.out;
  const CliResult sim =
      run("sim --no-plots --out o --overlay '" + overlay + "' --set bench.duration_s=6");
  EXPECT_EQ(sim.status, 0) << sim.err;
  const std::string summary = read_file(dir_ / "o" / "run" / "summary.json");
  EXPECT_TRUE(contains(summary, "\"rate_hz\": 50.0")) << summary;
  EXPECT_TRUE(contains(summary, "\"link\": \"dronecan\"")) << summary;
}

}  // namespace
}  // namespace hilbench::server

// --- hilbench campaign validate | list | show | run (bad input) --------------------------------

namespace {

TEST_F(CliTest, CampaignValidateAcceptsTheShippedCampaigns) {
  for (const char* name : {"hover", "fault_matrix", "monte_carlo"}) {
    const CliResult r = run("campaign validate '" + kConfigDir + "/campaigns/" + name + ".yaml'");
    EXPECT_EQ(r.status, 0) << name << ": " << r.err;
    EXPECT_TRUE(contains(r.out, "is valid")) << r.out;
    EXPECT_FALSE(contains(r.out, "not runnable")) << r.out;
  }
}

TEST_F(CliTest, CampaignValidateNamesFileLineAndKeyAndExits2) {
  const std::string file = write("bad.yaml",
                                 "campaign: bad\n"
                                 "runs:\n"
                                 "  - name: r\n"
                                 "    steps:\n"
                                 "      - name: s\n"
                                 "        duration_s: 1\n"
                                 "        faults: [{fault: motor_loss, motor: 9}]\n");
  const CliResult r = run("campaign validate '" + file + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, file + ":7: runs[0].steps[0].faults[0].motor: 9 is outside [1, 6]"))
      << r.err;
  EXPECT_EQ(line_count(r.err), 1u) << r.err;
}

TEST_F(CliTest, CampaignFilesCannotRunCommands) {
  // Nothing in a campaign names a program or a file: a field for one is an unknown field.
  const std::string file = write("shell.yaml",
                                 "campaign: sneaky\n"
                                 "runs:\n"
                                 "  - name: r\n"
                                 "    exec: rm -rf /\n"
                                 "    steps: [{name: s, duration_s: 1}]\n");
  const CliResult r = run("campaign validate '" + file + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, file + ":4: runs[0].exec: unknown field")) << r.err;
}

TEST_F(CliTest, CampaignListShowsEveryShippedCampaign) {
  const CliResult r = run("campaign list");
  EXPECT_EQ(r.status, 0) << r.err;
  for (const char* name : {"hover", "fault_matrix", "monte_carlo", "paper"}) {
    EXPECT_TRUE(contains(r.out, name)) << name << " in " << r.out;
  }
  EXPECT_TRUE(contains(r.out, "8 runs")) << r.out;  // monte_carlo's 8 samples
}

TEST_F(CliTest, CampaignShowListsStepsFaultsAndChecks) {
  const CliResult r = run("campaign show '" + kConfigDir + "/campaigns/fault_matrix.yaml'");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "fault imu_silent at 0.2 s")) << r.out;
  EXPECT_TRUE(contains(r.out, "check failsafe_within_s")) << r.out;
  EXPECT_TRUE(contains(r.out, "(recorded only)")) << r.out;
}

TEST_F(CliTest, CampaignRunRefusesARunTheBenchCannotConfigure) {
  const CliResult r =
      run("campaign run '" + kConfigDir + "/campaigns/paper.yaml' --bench-wait 0.1 --out x");
  EXPECT_EQ(r.status, 2);
  // controller.* keys are for a bench that owns its flight controller (serve --fc); can.link
  // is no bench's, and a run without steps is hilbench sim's.
  EXPECT_TRUE(contains(r.err, "sets can.link")) << r.err;
  EXPECT_FALSE(contains(r.err, "controller.mode")) << r.err;
  EXPECT_TRUE(contains(r.err, "has no steps")) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "x")) << "nothing may be written before the campaign is valid";
}

}  // namespace
