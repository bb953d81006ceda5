#pragma once
// The table of configuration keys: name, type, allowed range, where the value goes in
// BenchConfig. Private to server/src.
#include <functional>
#include <string>
#include <vector>

#include "hilbench/server/bench_config.hpp"

namespace hilbench::server::schema {

struct Field {
  std::string key;
  std::string type_text;  ///< "number in (0, 100]", "one of lqr|lqr_rc", ...
  std::string description;
  std::function<void(BenchConfig&, const ConfigEntry&)> apply;
  std::function<std::string(const BenchConfig&)> show;
};

const std::vector<Field>& fields();

/// "<where>: <key>: <what>" as a ConfigError.
[[noreturn]] void fail(const ConfigEntry& entry, const std::string& key, const std::string& what);

}  // namespace hilbench::server::schema
