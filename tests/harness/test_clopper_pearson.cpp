// The exact binomial interval, the incomplete beta function behind it, and the pooling of the
// split benches (harness/split_bench.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "ades/harness/clopper_pearson.hpp"
#include "ades/harness/input_error.hpp"
#include "ades/harness/split_bench.hpp"

namespace fs = std::filesystem;

namespace ades::harness {
namespace {

// P(X >= k) for X ~ Binomial(n, p), summed term by term (independent of the beta function).
double upperTail(long k, long n, double p) {
  double sum = 0.0;
  for (long i = k; i <= n; ++i)
    sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) +
                    i * std::log(p) + (n - i) * std::log1p(-p));
  return sum;
}

TEST(IncompleteBeta, ClosedForms) {
  for (double x : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
    EXPECT_NEAR(regularizedIncompleteBeta(1, 1, x), x, 1e-14) << x;  // uniform
    EXPECT_NEAR(regularizedIncompleteBeta(3, 1, x), x * x * x, 1e-14) << x;
    EXPECT_NEAR(regularizedIncompleteBeta(1, 4, x), 1 - std::pow(1 - x, 4), 1e-14) << x;
  }
  for (double a : {0.5, 2.0, 7.0, 300.0})
    EXPECT_NEAR(regularizedIncompleteBeta(a, a, 0.5), 0.5, 1e-12);
  EXPECT_NEAR(regularizedIncompleteBeta(2, 3, 0.4), 0.5248, 1e-12);  // 1 - (0.6^4 + 4*0.4*0.6^3)
  EXPECT_TRUE(std::isnan(regularizedIncompleteBeta(0, 1, 0.5)));
  EXPECT_TRUE(std::isnan(regularizedIncompleteBeta(1, 1, 1.5)));
}

TEST(IncompleteBeta, QuantileInvertsIt) {
  for (double a : {0.5, 1.0, 3.0, 40.0, 2500.0})
    for (double b : {0.5, 2.0, 11.0, 900.0})
      for (double p : {0.001, 0.025, 0.5, 0.975, 0.999}) {
        const double x = betaQuantile(p, a, b);
        EXPECT_NEAR(regularizedIncompleteBeta(a, b, x), p, 1e-9) << a << " " << b << " " << p;
      }
  EXPECT_NEAR(betaQuantile(0.975, 1, 10), 1 - std::pow(0.025, 0.1), 1e-13);
}

TEST(ClopperPearson, KnownValues) {
  struct Case {
    long k, n;
    double low, high;
  };
  // Values of R's binom.test(k, n)$conf.int.
  for (const Case& c : {Case{0, 10, 0.0, 0.3084971}, Case{5, 10, 0.1870860, 0.8129140},
                        Case{10, 10, 0.6915029, 1.0}, Case{3, 7, 0.0989883, 0.8159484},
                        Case{50, 100, 0.3983211, 0.6016789}, Case{1, 1000, 0.0000253, 0.0055589}}) {
    const ProportionInterval ci = clopperPearson(c.k, c.n);
    EXPECT_NEAR(ci.low, c.low, 5e-7) << c.k << "/" << c.n;
    EXPECT_NEAR(ci.high, c.high, 5e-7) << c.k << "/" << c.n;
  }
}

TEST(ClopperPearson, EachEndLeavesTwoAndAHalfPercentInItsTail) {
  for (long n : {1L, 4L, 17L, 60L})
    for (long k = 0; k <= n; ++k) {
      const ProportionInterval ci = clopperPearson(k, n);
      ASSERT_LE(ci.low, double(k) / n);
      ASSERT_GE(ci.high, double(k) / n);
      if (k > 0) {
        EXPECT_NEAR(upperTail(k, n, ci.low), 0.025, 1e-9) << k << "/" << n;
      }
      if (k < n) {
        EXPECT_NEAR(1 - upperTail(k + 1, n, ci.high), 0.025, 1e-9) << k << "/" << n;
      }
    }
  // A larger sample: the interval narrows around the share.
  const ProportionInterval big = clopperPearson(9000, 10000);
  EXPECT_LT(big.high - big.low, 0.013);
  EXPECT_GT(big.low, 0.89);
  EXPECT_LT(big.high, 0.91);
}

TEST(ClopperPearson, UndefinedWithoutTrials) {
  EXPECT_TRUE(std::isnan(clopperPearson(0, 0).low));
  EXPECT_TRUE(std::isnan(clopperPearson(3, 2).high));
  EXPECT_TRUE(std::isnan(clopperPearson(-1, 2).high));
}

ScenarioRows scenario(const std::string& name, long tp, long gt, long fp, long frames) {
  return {name,
          name + ".yaml",
          frames,
          {{"ga", "overall.tpr", {RateKind::kProportion, double(tp), gt}},
           {"ga", "overall.fp_per_frame", {RateKind::kPerFrame, double(fp), frames}}}};
}

TEST(SplitBenchPooling, SumsCountsNotRates) {
  const std::vector<ScenarioRows> sc = {scenario("a", 9, 10, 2, 100),
                                        scenario("b", 10, 90, 30, 10)};
  const std::vector<BenchRow> pooled = poolRows(sc);
  ASSERT_EQ(pooled.size(), 2u);
  EXPECT_EQ(pooled[0].metric, "overall.tpr");
  EXPECT_DOUBLE_EQ(pooled[0].rate.k, 19);
  EXPECT_EQ(pooled[0].rate.n, 100);
  EXPECT_DOUBLE_EQ(pooled[0].rate.value(), 0.19);  // the mean of the rates would be 0.506
  EXPECT_EQ(pooled[1].rate.kind, RateKind::kPerFrame);
  EXPECT_DOUBLE_EQ(pooled[1].rate.value(), 32.0 / 110.0);
  // A metric one scenario lacks pools over the others.
  std::vector<ScenarioRows> uneven = sc;
  uneven[1].rows.push_back({"peer", "overall.tpr", {RateKind::kProportion, 1, 4}});
  const std::vector<BenchRow> p2 = poolRows(uneven);
  ASSERT_EQ(p2.size(), 3u);
  EXPECT_EQ(p2[2].method, "peer");
  EXPECT_EQ(p2[2].rate.n, 4);
}

TEST(SplitBenchPooling, ScenarioBootstrapIsSeededAndSpansTheScenarios) {
  const std::vector<Rate> rates = {{RateKind::kProportion, 9, 10},
                                   {RateKind::kProportion, 10, 90},
                                   {RateKind::kProportion, 30, 40}};
  const BootstrapInterval a = scenarioBootstrap(rates, 500, 7),
                          b = scenarioBootstrap(rates, 500, 7);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  EXPECT_GE(a.low, 10.0 / 90.0);  // no resample pools below the lowest scenario
  EXPECT_LE(a.high, 0.9);
  EXPECT_LT(a.low, 49.0 / 140.0);
  EXPECT_GT(a.high, 49.0 / 140.0);
  const BootstrapInterval same =
      scenarioBootstrap({{RateKind::kPerFrame, 2, 10}, {RateKind::kPerFrame, 4, 20}});
  EXPECT_DOUBLE_EQ(same.low, 0.2);
  EXPECT_DOUBLE_EQ(same.high, 0.2);
  EXPECT_TRUE(std::isnan(scenarioBootstrap({rates[0]}).low));  // one scenario: no spread
}

TEST(SplitBenchPaths, FoldersExpandToTheirSortedYamlFiles) {
  const fs::path d = fs::path(ADES_BINARY_DIR) / "test_split_bench_paths";
  fs::remove_all(d);
  fs::create_directories(d / "empty");
  fs::create_directories(d / "two" / "networks");
  for (const char* f : {"b.yaml", "a.yaml", "notes.txt", "networks/n.yaml"})
    std::ofstream(d / "two" / f) << "name: x\n";
  const auto files = expandScenarioPaths({(d / "two").string(), (d / "two" / "a.yaml").string()});
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(fs::path(files[0]).filename(), "a.yaml");
  EXPECT_EQ(fs::path(files[1]).filename(), "b.yaml");
  EXPECT_EQ(fs::path(files[2]).filename(), "a.yaml");
  EXPECT_THROW(expandScenarioPaths({(d / "empty").string()}), InputError);
  EXPECT_THROW(expandScenarioPaths({(d / "missing").string()}), InputError);
  EXPECT_THROW(expandScenarioPaths({}), InputError);
}

}  // namespace
}  // namespace ades::harness
