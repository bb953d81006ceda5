// ConfigTree: merging YAML files and campaign blocks into a flat map of dotted keys, --set
// assignments, source tracking (file:line) and the copy-aliasing regression.
#include "hilbench/server/config_tree.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <utility>

#include "server_test_support.hpp"

namespace hilbench::server {
namespace {

using namespace hilbench::server::testing;

// A fresh directory under the system temp dir, removed with the fixture.
class ConfigTreeTest : public TempDirTest {
 protected:
  template <typename F>
  static std::string error_of(F&& f) {
    return config_error_of(std::forward<F>(f));
  }
};

TEST(ConfigSourceTest, DescribeIsFileColonLineOrJustTheOrigin) {
  EXPECT_EQ((ConfigSource{"config/bench.yaml", 12}.describe()), "config/bench.yaml:12");
  EXPECT_EQ((ConfigSource{"a.yaml", 1}.describe()), "a.yaml:1");
  EXPECT_EQ((ConfigSource{"--set controller.rate_hz=500", 0}.describe()),
            "--set controller.rate_hz=500");
}

TEST_F(ConfigTreeTest, MergeFileFlattensNestedMapsWithLines) {
  const std::string path = write("a.yaml",
                                 "# comment\n"
                                 "controller:\n"
                                 "  rate_hz: 500\n"
                                 "  lqr:\n"
                                 "    pitch: {q_diag: [1, 2, 3], pi: 4}\n"
                                 "bench:\n"
                                 "  start: ground\n");
  ConfigTree tree;
  tree.merge_file(path);
  ASSERT_EQ(tree.entries().size(), 4u);
  const ConfigEntry* rate = tree.find("controller.rate_hz");
  ASSERT_NE(rate, nullptr);
  EXPECT_EQ(rate->value.as<double>(), 500.0);
  EXPECT_EQ(rate->source.file, path);
  EXPECT_EQ(rate->source.line, 3);
  EXPECT_EQ(rate->source.describe(), path + ":3");

  const ConfigEntry* q = tree.find("controller.lqr.pitch.q_diag");
  ASSERT_NE(q, nullptr);
  ASSERT_TRUE(q->value.IsSequence());  // sequences are leaves
  ASSERT_EQ(q->value.size(), 3u);
  EXPECT_EQ(q->value[2].as<double>(), 3.0);
  EXPECT_EQ(q->source.line, 5);
  ASSERT_NE(tree.find("controller.lqr.pitch.pi"), nullptr);
  EXPECT_EQ(tree.find("controller.lqr.pitch.pi")->value.as<double>(), 4.0);
  ASSERT_NE(tree.find("bench.start"), nullptr);
  EXPECT_EQ(tree.find("bench.start")->value.Scalar(), "ground");
  EXPECT_EQ(tree.find("bench.start")->source.line, 7);
  EXPECT_EQ(tree.find("controller"), nullptr);  // maps are not leaves
  EXPECT_EQ(tree.find("controller.lqr"), nullptr);
  EXPECT_EQ(tree.find("no.such.key"), nullptr);
}

TEST_F(ConfigTreeTest, LaterFilesOverrideEarlierOnes) {
  const std::string first = write("first.yaml",
                                  "controller:\n"
                                  "  rate_hz: 500\n"
                                  "  mode: lqr\n");
  const std::string second = write("second.yaml",
                                   "bench:\n"
                                   "  seed: 7\n"
                                   "controller:\n"
                                   "  rate_hz: 250\n");
  ConfigTree tree;
  tree.merge_file(first);
  tree.merge_file(second);
  ASSERT_EQ(tree.entries().size(), 3u);
  const ConfigEntry* rate = tree.find("controller.rate_hz");
  ASSERT_NE(rate, nullptr);
  EXPECT_EQ(rate->value.as<double>(), 250.0);
  EXPECT_EQ(rate->source.describe(), second + ":4");
  const ConfigEntry* mode = tree.find("controller.mode");
  ASSERT_NE(mode, nullptr);  // untouched by the second file
  EXPECT_EQ(mode->value.Scalar(), "lqr");
  EXPECT_EQ(mode->source.describe(), first + ":3");
  ASSERT_NE(tree.find("bench.seed"), nullptr);
  EXPECT_EQ(tree.find("bench.seed")->value.as<int>(), 7);
}

TEST_F(ConfigTreeTest, EmptyFileChangesNothing) {
  ConfigTree tree;
  tree.apply_assignment("controller.rate_hz=500");
  tree.merge_file(write("empty.yaml", "# nothing here\n"));
  ASSERT_EQ(tree.entries().size(), 1u);
  EXPECT_EQ(tree.find("controller.rate_hz")->value.as<double>(), 500.0);
}

TEST_F(ConfigTreeTest, MissingFileIsAConfigErrorNamingThePath) {
  ConfigTree tree;
  const std::string path = (dir_ / "does_not_exist.yaml").string();
  const std::string message = error_of([&] { tree.merge_file(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
}

TEST_F(ConfigTreeTest, YamlSyntaxErrorNamesFileAndLine) {
  // Line 3 maps a key at the wrong indentation inside a block map: yaml-cpp stops there.
  const std::string path = write("broken.yaml",
                                 "controller:\n"
                                 "  rate_hz: 500\n"
                                 "  mode: [lqr\n"
                                 "bench:\n"
                                 "  seed: 1\n");
  ConfigTree tree;
  const std::string message = error_of([&] { tree.merge_file(path); });
  EXPECT_EQ(message.rfind(path + ":", 0), 0u) << message;
  EXPECT_NE(message.find("YAML syntax error"), std::string::npos) << message;

  const std::string bad_colon = write("bad_colon.yaml",
                                      "controller:\n"
                                      "  rate_hz: 500\n"
                                      "  mode: lqr: lqr_rc\n");
  const std::string colon_message = error_of([&] { tree.merge_file(bad_colon); });
  EXPECT_NE(colon_message.find(bad_colon + ":3: YAML syntax error"), std::string::npos)
      << colon_message;
}

TEST_F(ConfigTreeTest, TopLevelMustBeAMap) {
  const std::string path = write("list.yaml", "- 1\n- 2\n");
  ConfigTree tree;
  const std::string message = error_of([&] { tree.merge_file(path); });
  EXPECT_NE(message.find(path + ":1:"), std::string::npos) << message;
}

TEST_F(ConfigTreeTest, KeyWithoutValueNamesFileLineAndKey) {
  const std::string path = write("null.yaml",
                                 "controller:\n"
                                 "  mode: lqr\n"
                                 "  rate_hz:\n");
  ConfigTree tree;
  const std::string message = error_of([&] { tree.merge_file(path); });
  EXPECT_NE(message.find(path + ":3:"), std::string::npos) << message;
  EXPECT_NE(message.find("controller.rate_hz"), std::string::npos) << message;
}

TEST_F(ConfigTreeTest, DuplicateKeyIsAnErrorNotASilentOverride) {
  const std::string path = write("dup.yaml",
                                 "controller:\n"
                                 "  rate_hz: 500\n"
                                 "  rate_hz: 1000\n");
  ConfigTree tree;
  const std::string message = error_of([&] { tree.merge_file(path); });
  EXPECT_NE(message.find(path + ":3:"), std::string::npos) << message;
  EXPECT_NE(message.find("controller.rate_hz"), std::string::npos) << message;
  EXPECT_NE(message.find("twice"), std::string::npos) << message;
}

TEST(ConfigTreeNodeTest, MergeNodeAcceptsDottedKeysAndNestedMaps) {
  const YAML::Node set = YAML::Load(
      "controller.rate_hz: 50\n"
      "controller.lqr:\n"
      "  yaw: {q_diag: [800, 1, 20], pi: 1000}\n"
      "perturbation.effectiveness_delta: {pitch: 0.8, roll: -0.8}\n");
  ConfigTree tree;
  tree.merge_node(set, "campaign.yaml");
  ASSERT_EQ(tree.entries().size(), 5u);
  const ConfigEntry* rate = tree.find("controller.rate_hz");
  ASSERT_NE(rate, nullptr);
  EXPECT_EQ(rate->value.as<double>(), 50.0);
  EXPECT_EQ(rate->source.describe(), "campaign.yaml:1");
  const ConfigEntry* q = tree.find("controller.lqr.yaw.q_diag");
  ASSERT_NE(q, nullptr);
  ASSERT_TRUE(q->value.IsSequence());
  EXPECT_EQ(q->value[0].as<double>(), 800.0);
  EXPECT_EQ(q->value[2].as<double>(), 20.0);
  EXPECT_EQ(q->source.describe(), "campaign.yaml:3");
  ASSERT_NE(tree.find("controller.lqr.yaw.pi"), nullptr);
  EXPECT_EQ(tree.find("controller.lqr.yaw.pi")->value.as<double>(), 1000.0);
  ASSERT_NE(tree.find("perturbation.effectiveness_delta.pitch"), nullptr);
  EXPECT_EQ(tree.find("perturbation.effectiveness_delta.pitch")->value.as<double>(), 0.8);
  ASSERT_NE(tree.find("perturbation.effectiveness_delta.roll"), nullptr);
  EXPECT_EQ(tree.find("perturbation.effectiveness_delta.roll")->value.as<double>(), -0.8);
  EXPECT_EQ(tree.find("controller.lqr"), nullptr);
}

TEST(ConfigTreeNodeTest, MergeNodeOverridesAndRejectsNonMaps) {
  ConfigTree tree;
  tree.apply_assignment("controller.rate_hz=500");
  tree.merge_node(YAML::Load("controller: {rate_hz: 250}"), "c.yaml");
  EXPECT_EQ(tree.find("controller.rate_hz")->value.as<double>(), 250.0);
  EXPECT_EQ(tree.find("controller.rate_hz")->source.file, "c.yaml");

  EXPECT_THROW(tree.merge_node(YAML::Load("[1, 2]"), "c.yaml"), ConfigError);
  EXPECT_THROW(tree.merge_node(YAML::Load("5"), "c.yaml"), ConfigError);
  // An empty map is fine and changes nothing.
  tree.merge_node(YAML::Node(YAML::NodeType::Map), "c.yaml");
  EXPECT_EQ(tree.entries().size(), 1u);
}

TEST(ConfigTreeAssignmentTest, ParsesNumbersListsAndText) {
  ConfigTree tree;
  tree.apply_assignment("controller.rate_hz=500");
  tree.apply_assignment("bench.initial_euler_deg=[1,2,3]");
  tree.apply_assignment("controller.mode=lqr_rc");
  tree.apply_assignment("vehicle.rotor.inertia_kg_m2=2.5e-5");

  const ConfigEntry* rate = tree.find("controller.rate_hz");
  ASSERT_NE(rate, nullptr);
  ASSERT_TRUE(rate->value.IsScalar());
  EXPECT_EQ(rate->value.as<double>(), 500.0);
  EXPECT_EQ(rate->source.line, 0);
  EXPECT_EQ(rate->source.describe(), "--set controller.rate_hz=500");

  const ConfigEntry* euler = tree.find("bench.initial_euler_deg");
  ASSERT_NE(euler, nullptr);
  ASSERT_TRUE(euler->value.IsSequence());
  ASSERT_EQ(euler->value.size(), 3u);
  EXPECT_EQ(euler->value[0].as<double>(), 1.0);
  EXPECT_EQ(euler->value[1].as<double>(), 2.0);
  EXPECT_EQ(euler->value[2].as<double>(), 3.0);

  const ConfigEntry* mode = tree.find("controller.mode");
  ASSERT_NE(mode, nullptr);
  ASSERT_TRUE(mode->value.IsScalar());
  EXPECT_EQ(mode->value.Scalar(), "lqr_rc");

  EXPECT_DOUBLE_EQ(tree.find("vehicle.rotor.inertia_kg_m2")->value.as<double>(), 2.5e-5);

  tree.apply_assignment("controller.rate_hz=250", "campaign override");
  EXPECT_EQ(tree.find("controller.rate_hz")->value.as<double>(), 250.0);
  EXPECT_EQ(tree.find("controller.rate_hz")->source.describe(),
            "campaign override controller.rate_hz=250");
}

TEST(ConfigTreeAssignmentTest, ValueMayContainEqualsSigns) {
  ConfigTree tree;
  tree.apply_assignment("bench.note=a=b");
  ASSERT_NE(tree.find("bench.note"), nullptr);
  EXPECT_EQ(tree.find("bench.note")->value.Scalar(), "a=b");
}

TEST(ConfigTreeAssignmentTest, MalformedAssignmentsAreConfigErrors) {
  struct Case {
    const char* assignment;
    const char* expected_in_message;
  };
  for (const Case& c : {Case{"noequals", "noequals"}, Case{"=5", "=5"},
                        Case{"controller.rate_hz=", "controller.rate_hz"},
                        Case{"controller.lqr={pitch: 1}", "controller.lqr"},
                        Case{"controller.lqr=pitch: 1", "controller.lqr"},
                        Case{"bench.initial_euler_deg=[1, 2", "bench.initial_euler_deg"}}) {
    ConfigTree tree;
    try {
      tree.apply_assignment(c.assignment);
      ADD_FAILURE() << c.assignment << ": expected a ConfigError";
    } catch (const ConfigError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind("--set ", 0), 0u) << message;
      EXPECT_NE(message.find(c.expected_in_message), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
    EXPECT_TRUE(tree.entries().empty()) << c.assignment;
  }
}

// Regression: ConfigEntry holds a YAML::Node, and YAML::Node::operator= writes through to the
// node it refers to, which a copied tree shares. Overriding a key in one tree must not change
// the value another tree copied earlier.
TEST_F(ConfigTreeTest, CopiedTreeIsNotChangedByLaterOverridesOfTheOriginal) {
  ConfigTree original;
  original.merge_file(write("base.yaml",
                            "controller:\n"
                            "  rate_hz: 500\n"
                            "  mode: lqr\n"
                            "bench:\n"
                            "  initial_euler_deg: [1, 2, 3]\n"));
  const ConfigTree copy = original;

  original.apply_assignment("controller.rate_hz=250");
  original.merge_node(YAML::Load("controller.mode: lqr_rc"), "override.yaml");
  original.merge_file(write("over.yaml", "bench:\n  initial_euler_deg: [7, 8, 9]\n"));

  EXPECT_EQ(original.find("controller.rate_hz")->value.as<double>(), 250.0);
  EXPECT_EQ(original.find("controller.mode")->value.Scalar(), "lqr_rc");
  EXPECT_EQ(original.find("bench.initial_euler_deg")->value[0].as<double>(), 7.0);

  ASSERT_NE(copy.find("controller.rate_hz"), nullptr);
  EXPECT_EQ(copy.find("controller.rate_hz")->value.as<double>(), 500.0);
  EXPECT_EQ(copy.find("controller.rate_hz")->source.line, 2);
  EXPECT_EQ(copy.find("controller.mode")->value.Scalar(), "lqr");
  EXPECT_EQ(copy.find("bench.initial_euler_deg")->value[0].as<double>(), 1.0);

  // And the other way round: overriding the copy leaves the original alone.
  ConfigTree second = copy;
  second.apply_assignment("controller.mode=lqr");
  second.apply_assignment("controller.rate_hz=100");
  EXPECT_EQ(copy.find("controller.rate_hz")->value.as<double>(), 500.0);
  EXPECT_EQ(original.find("controller.rate_hz")->value.as<double>(), 250.0);
}

}  // namespace
}  // namespace hilbench::server
