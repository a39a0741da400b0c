// The numerical stress suite at its quick (CI) size: every robust-path row must
// pass, and where NUMERICS.md says a textbook or other baseline fails, it must
// still fail here, so a reduced size that no longer catches the bug it targets
// is itself a failure.

#include "stress/stress.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

namespace whitted {
namespace {

/// The tests whose baselines must show the hazard at quick size (N5, N17 and
/// N18 have robust rows only, apart from Embree, which is reported).
const std::set<std::string> kBaselineMustFail = {"N1",  "N2",  "N3",  "N4",  "N6",
                                                 "N7",  "N8",  "N9",  "N11", "N12",
                                                 "N13", "N14", "N15", "N16", "N19"};

class StressSuite : public testing::TestWithParam<StressTest> {};

}  // namespace

// Names the parameter in failure messages instead of dumping its bytes.
void PrintTo(const StressTest& t, std::ostream* os) {
  *os << t.id << " (" << t.title << ")";
}

namespace {

TEST_P(StressSuite, RobustRowsPassAndBaselinesStillFail) {
  const StressTest& test = GetParam();
  StressContext ctx;
  test.run(ctx);
  ASSERT_FALSE(ctx.rows.empty());
  size_t required = 0, baseline_failures = 0;
  for (const StressRow& r : ctx.rows) {
    EXPECT_EQ(r.test.substr(0, 1), "N");
    if (r.required) {
      ++required;
      EXPECT_TRUE(r.pass()) << r.variant << " / " << r.structure << ": " << r.metric << " = "
                            << r.measured << " > " << r.threshold << " (" << r.detail << ")";
    } else if (!r.pass()) {
      ++baseline_failures;
    }
  }
  EXPECT_GT(required, 0u) << "a test with no robust-path row checks nothing";
  if (kBaselineMustFail.count(test.id)) {
    EXPECT_GT(baseline_failures, 0u) << "no baseline row shows the hazard at this size";
  }
}

INSTANTIATE_TEST_SUITE_P(Numerics, StressSuite,
                         testing::ValuesIn(stress_tests().begin(), stress_tests().end()),
                         [](const testing::TestParamInfo<StressTest>& p) { return p.param.id; });

TEST(StressTable, MarksBaselineFailuresApartFromRobustFailures) {
  const StressRow rows[] = {{"N1", "robust", "-", "re-hits", 0, 0, true, ""},
                            {"N1", "textbook", "-", "re-hits", 5, 0, false, ""},
                            {"N1", "robust", "-", "re-hits", 2, 0, true, "worst S=1"}};
  const std::string table = format_stress_table(rows);
  EXPECT_NE(table.find("PASS"), std::string::npos);
  EXPECT_NE(table.find("fail*"), std::string::npos);
  EXPECT_NE(table.find("FAIL"), std::string::npos);
  EXPECT_NE(table.find("worst S=1"), std::string::npos);
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 4);
}

}  // namespace
}  // namespace whitted
