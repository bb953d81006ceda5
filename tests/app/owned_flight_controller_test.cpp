#include "owned_flight_controller.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace hilbench::server {
namespace {

namespace fs = std::filesystem;

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

/// The pid in "name (pid N)"; -1 without one.
int pid_of(const std::string& description) {
  const auto at = description.find("(pid ");
  return at == std::string::npos ? -1 : std::stoi(description.substr(at + 5));
}

bool alive(int pid) { return pid > 0 && ::kill(pid, 0) == 0; }

class OwnedFlightControllerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("owned_fc_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    // A stand-in named hexa-fc: it writes its arguments to a file, then stays up.
    fake_ = dir_ / "hexa-fc";
    std::ofstream(fake_) << "#!/bin/sh\necho \"$@\" >> " << (dir_ / "argv.txt").string()
                         << "\nexec sleep 30\n";
    fs::permissions(fake_, fs::perms::owner_all);
  }
  void TearDown() override { fs::remove_all(dir_); }
  /// The stand-in's argument lines once there are `lines` of them (it writes them after its
  /// start: on a loaded host, later than restart() returns), or what there is after 10 s.
  std::string argv_lines(std::size_t lines) const {
    std::string text;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    do {
      std::ifstream in(dir_ / "argv.txt");
      std::stringstream s;
      s << in.rdbuf();
      text = s.str();
      if (static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) >= lines) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    } while (std::chrono::steady_clock::now() < until);
    return text;
  }
  fs::path dir_;
  fs::path fake_;
};

TEST_F(OwnedFlightControllerTest, StartsAndRestartsWithTheStagedKeysAfterItsOwnArguments) {
  OwnedFlightController fc({fake_.string(), "--bus", "mcast:9"}, /*takes_config=*/true);
  EXPECT_FALSE(fc.running());
  ASSERT_EQ(fc.restart({}), "");
  EXPECT_TRUE(fc.running());
  const int first = pid_of(fc.describe());
  EXPECT_TRUE(contains(fc.describe(), "hexa-fc (pid ")) << fc.describe();
  EXPECT_TRUE(alive(first));
  EXPECT_TRUE(fc.running_assignments().empty());
  EXPECT_TRUE(fc.takes_config());
  EXPECT_EQ(argv_lines(1), "--bus mcast:9\n");  // written before it is stopped

  const std::vector<std::string> keys = {"controller.mode=lqr", "controller.rate_hz=50"};
  ASSERT_EQ(fc.restart(keys), "");
  const int second = pid_of(fc.describe());
  EXPECT_NE(second, first);
  EXPECT_TRUE(alive(second));
  EXPECT_FALSE(alive(first));  // stopped (and reaped) before the new one started
  EXPECT_EQ(fc.running_assignments(), keys);
  EXPECT_EQ(argv_lines(2),
            "--bus mcast:9\n"
            "--bus mcast:9 --set controller.mode=lqr --set controller.rate_hz=50\n");
}

TEST_F(OwnedFlightControllerTest, AnotherProgramTakesNoKeys) {
  OwnedFlightController fc({"/bin/sleep", "30"}, /*takes_config=*/false);
  ASSERT_EQ(fc.restart({}), "");
  const int pid = pid_of(fc.describe());
  const std::string refused = fc.restart({"controller.mode=lqr"});
  EXPECT_TRUE(contains(refused, "is not hexa-fc")) << refused;
  EXPECT_TRUE(contains(refused, "controller.mode=lqr")) << refused;
  EXPECT_EQ(pid_of(fc.describe()), pid);  // left running as it was
  EXPECT_TRUE(alive(pid));
}

TEST_F(OwnedFlightControllerTest, AProgramThatExitsAtStartIsAnErrorSayingHow) {
  OwnedFlightController fc({"/bin/false"}, /*takes_config=*/false);
  const std::string failure = fc.restart({});
  EXPECT_TRUE(contains(failure, "/bin/false exited 1 at start")) << failure;
  EXPECT_FALSE(fc.running());
  OwnedFlightController missing({(dir_ / "no-such-program").string()}, false);
  EXPECT_TRUE(contains(missing.restart({}), "exited 127 at start"));
}

TEST_F(OwnedFlightControllerTest, AKilledProcessIsNoticedAndTheDestructorStopsALiveOne) {
  int pid = -1;
  {
    OwnedFlightController fc({"/bin/sleep", "30"}, false);
    ASSERT_EQ(fc.restart({}), "");
    pid = pid_of(fc.describe());
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    while (fc.running() && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_FALSE(fc.running());  // the supervisor looks every 0.5 s
    ASSERT_EQ(fc.restart({}), "");
    pid = pid_of(fc.describe());
    EXPECT_TRUE(alive(pid));
  }
  EXPECT_FALSE(alive(pid));
}

}  // namespace
}  // namespace hilbench::server
