#pragma once
// Helpers shared by the campaign results tests: a fresh temporary directory per test, a full
// CampaignResult touching every field (NaN and infinite values, a sweep member, an error run,
// an interrupted run, notes), field-by-field comparison that treats NaN as equal to NaN, and a
// minimal XML reader for checking the JUnit output.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "hilbench/server/campaign/campaign_results.hpp"

namespace hilbench::server::campaign::testing {

namespace fs = std::filesystem;

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    std::random_device rd;
    dir_ =
        fs::temp_directory_path() / ("hilbench_campaign_test_" + std::to_string(::getpid()) + "_" +
                                     std::to_string(counter++) + "_" + std::to_string(rd()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

inline std::size_t occurrences(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

/// The message of the std::runtime_error f throws; fails the test when it throws nothing.
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a std::runtime_error";
  return {};
}

inline CheckVerdict check(std::string step, std::string name, double value, double limit,
                          bool passed, std::string message) {
  CheckVerdict c;
  c.step = std::move(step);
  c.name = std::move(name);
  c.metric = "max |e| pitch [deg]";
  c.value = value;
  c.limit = limit;
  c.comparison = "<=";
  c.passed = passed;
  c.message = std::move(message);
  return c;
}

/// Three runs: a passed sweep member, a failed plain run with NaN and infinite values, and an
/// error run; the interrupted run (kRunning) is added by tests through mark_running.
inline CampaignResult sample_campaign() {
  CampaignResult r;
  r.campaign = "gain_sweep";
  r.file = "config/campaigns/gain_sweep.yaml";
  r.file_sha256 = std::string(64, 'a');
  r.started_utc = "2025-01-01T00:00:00Z";

  RunResult a;
  a.run_id = "sweep/0";
  a.base_run = "sweep";
  a.sweep_index = 0;
  a.seed = std::numeric_limits<std::uint64_t>::max();  // above INT64_MAX on purpose
  a.parameters = {{"gain.pitch", "1.5"}, {"wind_mps", "3"}};
  a.bench_id = "b1";
  a.mode = "lockstep";
  a.run_folder = "sweep_0";
  a.status = RunStatus::kPassed;
  a.started_unix_s = 1735689600.25;
  a.duration_wall_s = 31.5;
  a.steps = {{"takeoff", 0.0, 5.0, {{"max_abs_error_deg.pitch", 0.042}, {"rms_deg", 0.01}}},
             {"step_pitch", 5.0, 12.5, {{"overshoot_pct", 3.25}}}};
  a.checks = {check("takeoff", "max_abs_error_deg.pitch", 0.042, 0.1, true, "0.042 deg <= 0.1 deg"),
              check("step_pitch", "overshoot", 3.25, 10.0, true, "3.25 % <= 10 %")};

  RunResult b;
  b.run_id = "hover";
  b.base_run = "hover";
  b.seed = 7;
  b.bench_id = "b2";
  b.run_folder = "hover";
  b.status = RunStatus::kFailed;
  b.started_unix_s = 1735689700.0;
  b.duration_wall_s = kNaN;
  b.steps = {{"hover",
              0.0,
              std::numeric_limits<double>::infinity(),
              {{"nan_metric", kNaN}, {"neg_inf", -std::numeric_limits<double>::infinity()}}}};
  CheckVerdict no_failsafe =
      check("hover", "no_failsafe", kNaN, kNaN, false, "failsafe \"battery\" at 3.2 s <&'>");
  no_failsafe.comparison = "";
  no_failsafe.metric = "failsafe events";
  b.checks = {check("hover", "max_abs_error_deg.roll", 0.5, 0.1, false, "0.5 deg > 0.1 deg"),
              no_failsafe};
  b.notes = {"re-queued: bench b1 disappeared at 3.2 s"};

  RunResult c;
  c.run_id = "lost";
  c.base_run = "lost";
  c.bench_id = "b1";
  c.run_folder = "lost";
  c.status = RunStatus::kError;
  c.error = "telemetry lost for 2 s";
  c.duration_wall_s = 4.0;

  r.runs = {a, b, c};
  return r;
}

inline void expect_same_number(double expected, double actual, const std::string& what) {
  if (std::isnan(expected)) {
    EXPECT_TRUE(std::isnan(actual)) << what << ": " << actual;
  } else {
    EXPECT_EQ(expected, actual) << what;
  }
}

inline void expect_same_run(const RunResult& e, const RunResult& a) {
  const std::string id = e.run_id;
  EXPECT_EQ(e.run_id, a.run_id);
  EXPECT_EQ(e.base_run, a.base_run) << id;
  EXPECT_EQ(e.sweep_index, a.sweep_index) << id;
  EXPECT_EQ(e.seed, a.seed) << id;
  EXPECT_EQ(e.parameters, a.parameters) << id;
  EXPECT_EQ(e.bench_id, a.bench_id) << id;
  EXPECT_EQ(e.mode, a.mode) << id;
  EXPECT_EQ(e.run_folder, a.run_folder) << id;
  EXPECT_EQ(e.status, a.status) << id;
  EXPECT_EQ(e.error, a.error) << id;
  expect_same_number(e.started_unix_s, a.started_unix_s, id + " started_unix_s");
  expect_same_number(e.duration_wall_s, a.duration_wall_s, id + " duration_wall_s");
  ASSERT_EQ(e.steps.size(), a.steps.size()) << id;
  for (std::size_t i = 0; i < e.steps.size(); ++i) {
    EXPECT_EQ(e.steps[i].name, a.steps[i].name) << id;
    expect_same_number(e.steps[i].start_s, a.steps[i].start_s, id + " start_s");
    expect_same_number(e.steps[i].end_s, a.steps[i].end_s, id + " end_s");
    ASSERT_EQ(e.steps[i].metrics.size(), a.steps[i].metrics.size()) << id;
    for (const auto& [name, value] : e.steps[i].metrics) {
      ASSERT_TRUE(a.steps[i].metrics.count(name)) << id << " " << name;
      expect_same_number(value, a.steps[i].metrics.at(name), id + " metric " + name);
    }
  }
  ASSERT_EQ(e.checks.size(), a.checks.size()) << id;
  for (std::size_t i = 0; i < e.checks.size(); ++i) {
    const CheckVerdict& x = e.checks[i];
    const CheckVerdict& y = a.checks[i];
    EXPECT_EQ(x.step, y.step) << id;
    EXPECT_EQ(x.name, y.name) << id;
    EXPECT_EQ(x.metric, y.metric) << id;
    expect_same_number(x.value, y.value, id + " check value " + x.name);
    expect_same_number(x.limit, y.limit, id + " check limit " + x.name);
    EXPECT_EQ(x.comparison, y.comparison) << id;
    EXPECT_EQ(x.passed, y.passed) << id;
    EXPECT_EQ(x.message, y.message) << id;
  }
  EXPECT_EQ(e.notes, a.notes) << id;
}

inline void expect_same_campaign(const CampaignResult& e, const CampaignResult& a) {
  EXPECT_EQ(e.campaign, a.campaign);
  EXPECT_EQ(e.file, a.file);
  EXPECT_EQ(e.file_sha256, a.file_sha256);
  EXPECT_EQ(e.started_utc, a.started_utc);
  ASSERT_EQ(e.runs.size(), a.runs.size());
  for (std::size_t i = 0; i < e.runs.size(); ++i) expect_same_run(e.runs[i], a.runs[i]);
}

// ---------------------------------------------------------------------------------------------
// A minimal XML reader: elements, attributes and text with the five predefined entities and
// numeric character references. Enough to prove the JUnit output well-formed and read it back;
// it throws std::runtime_error on anything malformed (unbalanced tags, a raw '<' or '&').

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;
  std::vector<XmlElement> children;

  std::vector<const XmlElement*> all(const std::string& tag) const {
    std::vector<const XmlElement*> found;
    collect(tag, found);
    return found;
  }

 private:
  void collect(const std::string& tag, std::vector<const XmlElement*>& found) const {
    if (name == tag) found.push_back(this);
    for (const XmlElement& c : children) c.collect(tag, found);
  }
};

class XmlReader {
 public:
  explicit XmlReader(std::string text) : s_(std::move(text)) {}

  XmlElement document() {
    if (s_.compare(0, 5, "<?xml") == 0) {
      const auto end = s_.find("?>");
      if (end == std::string::npos) fail("unterminated declaration");
      i_ = end + 2;
    }
    skip_space();
    XmlElement root = element();
    skip_space();
    if (i_ != s_.size()) fail("content after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("XML at byte " + std::to_string(i_) + ": " + what);
  }
  void skip_space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  std::string name() {
    const std::size_t from = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_' ||
                              s_[i_] == '-' || s_[i_] == '.' || s_[i_] == ':')) {
      ++i_;
    }
    if (i_ == from) fail("expected a name");
    return s_.substr(from, i_ - from);
  }
  std::string decode(const std::string& raw) const {
    std::string out;
    for (std::size_t k = 0; k < raw.size(); ++k) {
      const char c = raw[k];
      if (c == '<') fail("raw '<' in text");
      if (c != '&') {
        out += c;
        continue;
      }
      const auto end = raw.find(';', k);
      if (end == std::string::npos) fail("raw '&'");
      const std::string entity = raw.substr(k + 1, end - k - 1);
      static const std::map<std::string, char> kNamed = {
          {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
      if (auto it = kNamed.find(entity); it != kNamed.end()) {
        out += it->second;
      } else if (entity.size() > 1 && entity[0] == '#' && entity[1] != 'x') {
        const int code = std::stoi(entity.substr(1));
        if (code != 9 && code != 10 && code != 13 && (code < 0x20 || code > 0x7e)) {
          fail("character reference outside the tested range: " + entity);
        }
        out += static_cast<char>(code);
      } else {
        fail("unknown entity &" + entity + ";");
      }
      k = end;
    }
    return out;
  }
  XmlElement element() {
    if (i_ >= s_.size() || s_[i_] != '<') fail("expected '<'");
    ++i_;
    XmlElement e;
    e.name = name();
    for (;;) {
      skip_space();
      if (i_ >= s_.size()) fail("unterminated tag");
      if (s_.compare(i_, 2, "/>") == 0) {
        i_ += 2;
        return e;
      }
      if (s_[i_] == '>') {
        ++i_;
        break;
      }
      const std::string key = name();
      if (s_.compare(i_, 2, "=\"") != 0) fail("expected =\" after " + key);
      i_ += 2;
      const auto end = s_.find('"', i_);
      if (end == std::string::npos) fail("unterminated attribute " + key);
      if (e.attributes.count(key)) fail("attribute twice: " + key);
      e.attributes[key] = decode(s_.substr(i_, end - i_));
      i_ = end + 1;
    }
    for (;;) {
      const auto lt = s_.find('<', i_);
      if (lt == std::string::npos) fail("unterminated element " + e.name);
      e.text += decode(s_.substr(i_, lt - i_));
      i_ = lt;
      if (s_.compare(i_, 2, "</") == 0) {
        i_ += 2;
        if (name() != e.name) fail("mismatched end tag for " + e.name);
        if (i_ >= s_.size() || s_[i_] != '>') fail("expected '>'");
        ++i_;
        return e;
      }
      e.children.push_back(element());
    }
  }

  std::string s_;
  std::size_t i_ = 0;
};

}  // namespace hilbench::server::campaign::testing
