#pragma once
// The numerical stress suite of NUMERICS.md (N1-N19): each test measures counts
// or errors for the robust paths, their textbook baselines and Embree, and
// reports one row per (variant, structure) against the spec's threshold.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace whitted {

enum class StressSize { kQuick, kFull };

struct StressRow {
  std::string test;       ///< N1 ... N19
  std::string variant;    ///< robust, rtg6, textbook, mt+eps, embree, embree-robust, ...
  std::string structure;  ///< list, bvh, ... or "-" for primitive-level tests
  std::string metric;     ///< what `measured` counts
  double measured = 0.0;
  double threshold = 0.0;  ///< pass: measured <= threshold
  bool required = false;   ///< a robust-path row: `whitted stress` fails if it fails
  std::string detail;      ///< e.g. the worst (S, O) of a grid, or the sizes used
  bool pass() const { return measured <= threshold; }
};

struct StressContext {
  StressSize size = StressSize::kQuick;
  std::string image_dir;  ///< image-based tests write their marked images here (empty: none)
  std::vector<StressRow> rows;

  bool full() const { return size == StressSize::kFull; }
  /// `quick` in CI, `full` for `--size full`.
  template <class T>
  T pick(T quick, T full_size) const {
    return full() ? full_size : quick;
  }
  void add(StressRow row) { rows.push_back(std::move(row)); }
  /// A robust-path row (must pass) or a baseline row (reported only).
  void report(const std::string& test, const std::string& variant, const std::string& structure,
              const std::string& metric, double measured, double threshold, bool required,
              std::string detail = {});
};

struct StressTest {
  const char* id;
  const char* title;
  void (*run)(StressContext&);
};

/// Every test, N1 to N19 in order.
std::span<const StressTest> stress_tests();

// One function per test, each in the file of its hazard.
void stress_n1(StressContext&);
void stress_n2(StressContext&);
void stress_n3(StressContext&);
void stress_n4(StressContext&);
void stress_n5(StressContext&);
void stress_n6(StressContext&);
void stress_n7(StressContext&);
void stress_n8(StressContext&);
void stress_n9(StressContext&);
void stress_n10(StressContext&);
void stress_n11(StressContext&);
void stress_n12(StressContext&);
void stress_n13(StressContext&);
void stress_n14(StressContext&);
void stress_n15(StressContext&);
void stress_n16(StressContext&);
void stress_n17(StressContext&);
void stress_n18(StressContext&);
void stress_n19(StressContext&);

/// The fixed-width table `whitted stress` prints.
std::string format_stress_table(std::span<const StressRow> rows);

}  // namespace whitted
