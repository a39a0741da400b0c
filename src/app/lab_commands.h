#pragma once
// `whitted check` and `whitted bench`: the accelerator laboratory's commands.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace whitted {

struct CheckArgs {
  std::string scene;
  std::string accel = "all";
  size_t rays = 200000;
  uint64_t seed = 1;
  std::string json;
  std::vector<std::string> accel_opts;
};

struct BenchArgs {
  std::vector<std::string> scenes;
  std::string accel = "all";
  std::string rays = "standard";
  int size = 1024;
  int repetitions = 5;
  int threads = 0;
  std::string json, csv;
  std::vector<std::string> accel_opts;
};

CLI::App* add_check_command(CLI::App& app, CheckArgs& args);
CLI::App* add_bench_command(CLI::App& app, BenchArgs& args);

/// Exit 0 when every in-house structure is identical to list and Embree agrees
/// on enough rays, 1 otherwise.
int run_check(const CheckArgs& args);
int run_bench(const BenchArgs& args);

}  // namespace whitted
