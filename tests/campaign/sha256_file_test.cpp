// sha256_file_hex (sha256_file.hpp) against values sha256sum prints, and its error naming the
// path.
#include "hilbench/server/campaign/sha256_file.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "campaign/campaign_test_support.hpp"

namespace hilbench::server::campaign {
namespace {

using namespace hilbench::server::campaign::testing;

using Sha256FileTest = TempDirTest;

TEST_F(Sha256FileTest, KnownValues) {
  // printf 'abc\n' | sha256sum; sha256sum of an empty file.
  write_file(path("abc.txt"), "abc\n");
  EXPECT_EQ(sha256_file_hex(path("abc.txt")),
            "edeaaff3f1774ad2888673770c6d64097e391bc362d7d6fb34982ddf0efd18cb");
  write_file(path("empty"), "");
  EXPECT_EQ(sha256_file_hex(path("empty")),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST_F(Sha256FileTest, MatchesSha256sumOnALargerFile) {
  std::string data;
  for (int i = 0; i < 300000; ++i) data += static_cast<char>((i * 131 + i / 7) & 0xff);
  const std::string file = path("data.bin");
  write_file(file, data);
  FILE* pipe = ::popen(("sha256sum '" + file + "'").c_str(), "r");
  if (pipe == nullptr) GTEST_SKIP() << "cannot run sha256sum";
  char line[256] = {};
  const bool read = std::fgets(line, sizeof line, pipe) != nullptr;
  const int status = ::pclose(pipe);
  if (!read || status != 0) GTEST_SKIP() << "sha256sum not available";
  EXPECT_EQ(sha256_file_hex(file), std::string(line).substr(0, 64));
}

TEST_F(Sha256FileTest, MissingFileIsNamed) {
  const std::string missing = path("missing.yaml");
  const std::string error = error_of([&] { sha256_file_hex(missing); });
  EXPECT_TRUE(contains(error, missing)) << error;
}

}  // namespace
}  // namespace hilbench::server::campaign
