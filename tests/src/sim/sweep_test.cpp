#include "sim/sweep.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/io.hpp"

namespace amlfc::sim {
namespace {

using K = ControllerKind;

/// The message of the io::InputError that `f` throws; "" if it throws none.
template <typename F> std::string error_of(F&& f) {
  try {
    f();
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

SweepSpec spec(std::vector<std::string> vary, std::size_t samples = 0, std::vector<std::string> sets = {}) {
  SweepSpec s;
  s.scenario = "balance";
  s.controllers = {K::amlfc, K::pid};
  s.sets = std::move(sets);
  s.samples = samples;
  for (const auto& v : vary) s.vary.push_back(parse_vary(v, samples > 0));
  return s;
}

// --- parsing --------------------------------------------------------------------------------

TEST(SweepParse, VaryReadsAGridAndAMonteCarloRange) {
  const auto g = parse_vary("vehicle.rider_mass_kg=50:150:5", false);
  EXPECT_EQ(g.key, "vehicle.rider_mass_kg");
  EXPECT_EQ(g.lo, 50);
  EXPECT_EQ(g.hi, 150);
  EXPECT_EQ(g.points, 5);
  const auto m = parse_vary("initial.theta_deg=-2.5:1e1", true);
  EXPECT_EQ(m.lo, -2.5);
  EXPECT_EQ(m.hi, 10);
  EXPECT_EQ(m.points, 0);
  EXPECT_EQ(parse_vary("vehicle.rider_mass_kg=80:80:1", false).points, 1); // one point, lo == hi
}

TEST(SweepParse, VaryRefusesMalformedSpecsWithTheReason) {
  struct Case {
    const char* text;
    bool monte_carlo;
    const char* phrase;
  };
  for (const Case& c : {Case{"vehicle.rider_mass_kg=150:50:3", false, "lo 150 is above hi 50"},
                        Case{"vehicle.rider_mass_kg=50:150:0", false, "n must be at least 1"},
                        Case{"vehicle.rider_mass_kg=50:150:-2", false, "n must be at least 1"},
                        Case{"vehicle.rider_mass_kg=50:150:2.5", false, "whole number"},
                        Case{"vehicle.rider_mass_kg=50:150", false, "needs its number of points"},
                        Case{"vehicle.rider_mass_kg=50:150:3", true, "a number of points is for a grid"},
                        Case{"vehicle.rider_mass_kg=50-150", false, "expected KEY=LO:HI:N"},
                        Case{"vehicle.rider_mass_kg", false, "expected KEY=LO:HI:N"},
                        Case{"rider_mass_kg=50:150:3", false, "expected KEY=LO:HI:N"},
                        Case{"vehicle.rider_mass_kg=50:abc:3", false, "'abc' is not a finite number"},
                        Case{"vehicle.rider_mass_kg=nan:1:3", false, "'nan' is not a finite number"},
                        Case{"vehicle.rider_mass_kg=1:2:3:4", false, "expected KEY=LO:HI:N"}}) {
    const auto msg = error_of([&] { parse_vary(c.text, c.monte_carlo); });
    EXPECT_NE(msg.find(std::string("--vary ") + c.text), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.phrase), std::string::npos) << c.text << ": " << msg;
  }
}

TEST(SweepParse, ShardIsIOfNWithIBelowN) {
  const auto s = parse_shard("2/5");
  EXPECT_EQ(s.index, 2u);
  EXPECT_EQ(s.count, 5u);
  EXPECT_EQ(parse_shard("0/1").count, 1u);
  EXPECT_NE(error_of([] { parse_shard("3/2"); }).find("shard index 3 must be below the count 2"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_shard("2/2"); }).find("below the count"), std::string::npos);
  for (const char* bad : {"1/0", "a/b", "1", "-1/2", "1/-2", "/2", "1/", "1.5/3", " 1/2"})
    EXPECT_NE(error_of([&] { parse_shard(bad); }), "") << bad;
}

// --- the plan and its rows ------------------------------------------------------------------

TEST(SweepPlan, GridIsTheFullFactorialLastKeyFastestWithExactEnds) {
  const auto p = plan_sweep(spec({"vehicle.rider_mass_kg=50:150:3", "vehicle.rider_com_height_m=0.7:1.1:2"}));
  ASSERT_EQ(p.rows, 6u);
  const double mass[] = {50, 50, 100, 100, 150, 150}, height[] = {0.7, 1.1, 0.7, 1.1, 0.7, 1.1};
  for (std::size_t r = 0; r < 6; ++r) {
    const auto s = row_scenario(p, r);
    EXPECT_EQ(s.wip.rider_mass_kg, mass[r]) << r;
    EXPECT_EQ(s.wip.rider_com_height_m, height[r]) << r;
  }
  EXPECT_EQ(row_point(p, 5).values[1], 1.1); // hi itself, not lo + (hi - lo) * 1
  EXPECT_EQ(plan_sweep(spec({})).rows, 1u);  // no --vary: the scenario once
  EXPECT_EQ(plan_sweep(spec({"vehicle.rider_mass_kg=60:90:1"})).rows, 1u);
  EXPECT_EQ(row_scenario(plan_sweep(spec({"vehicle.rider_mass_kg=60:90:1"})), 0).wip.rider_mass_kg, 60);
}

TEST(SweepPlan, MonteCarloDrawsAreUniformInTheRangeAndReproducible) {
  constexpr std::size_t n = 4000;
  const auto p = plan_sweep(spec({"vehicle.rider_mass_kg=50:150", "initial.theta_deg=-2:2"}, n));
  ASSERT_EQ(p.rows, n);
  std::vector<double> mass;
  double sum_theta = 0;
  for (std::size_t r = 0; r < n; ++r) {
    const auto pt = row_point(p, r);
    ASSERT_GE(pt.values[0], 50);
    ASSERT_LT(pt.values[0], 150);
    mass.push_back(pt.values[0]);
    sum_theta += pt.values[1];
  }
  // Kolmogorov-Smirnov against U(50, 150): the 99.9 % critical value is 1.95 / sqrt(n).
  std::sort(mass.begin(), mass.end());
  double d = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double cdf = (mass[i] - 50) / 100;
    d = std::max(
        {d, std::abs(cdf - static_cast<double>(i) / n), std::abs(cdf - static_cast<double>(i + 1) / n)});
  }
  EXPECT_LT(d, 1.95 / std::sqrt(static_cast<double>(n)));
  // The mean of U(-2, 2) is 0 with standard error 4 / sqrt(12 n) = 0.018.
  EXPECT_LT(std::abs(sum_theta / n), 4 * 0.018);
  // The same (seed, row) gives the same values whatever else is planned.
  auto other = spec({"vehicle.rider_mass_kg=50:150", "initial.theta_deg=-2:2"}, 10);
  const auto q = plan_sweep(other);
  EXPECT_EQ(row_point(q, 7).values, row_point(p, 7).values);
  EXPECT_EQ(row_point(q, 7).seed, row_point(p, 7).seed);
  other.seed = 2;
  EXPECT_NE(row_point(plan_sweep(other), 7).values, row_point(p, 7).values);
}

TEST(SweepPlan, EveryRowGetsItsOwnSeedUnlessScenarioSeedIsSetOrVaried) {
  const auto p = plan_sweep(spec({}, 500));
  std::set<std::uint64_t> seeds;
  for (std::size_t r = 0; r < p.rows; ++r) {
    const auto s = row_scenario(p, r);
    EXPECT_LT(s.seed, std::uint64_t{1} << 53); // exact in any JSON reader
    seeds.insert(s.seed);
  }
  EXPECT_EQ(seeds.size(), p.rows);
  const auto pinned = plan_sweep(spec({}, 3, {"scenario.seed=7"}));
  for (std::size_t r = 0; r < 3; ++r) EXPECT_EQ(row_scenario(pinned, r).seed, 7u);
  const auto varied = plan_sweep(spec({"scenario.seed=3:5:3"}));
  for (std::size_t r = 0; r < 3; ++r) EXPECT_EQ(row_scenario(varied, r).seed, 3 + r);
}

TEST(SweepPlan, CrossFieldChecksSeeEachRowsFullSetOfValues) {
  // beta_init 0.3 is above the default beta_max 0.2 on its own, but not with the row's beta_max.
  const auto ok = plan_sweep(spec({"controller.beta_init=0.1:0.3:2", "controller.beta_max=0.35:0.5:2"}));
  for (std::size_t r = 0; r < ok.rows; ++r) {
    const auto s = row_scenario(ok, r);
    EXPECT_GE(s.amlfc.beta_max, s.amlfc.beta_init);
  }
  EXPECT_EQ(row_scenario(ok, 2).amlfc.beta_init, 0.3);
  EXPECT_EQ(row_scenario(ok, 2).amlfc.beta_max, 0.35);
  // Row 2 is (0.3, 0.15): refused, naming the row and its values.
  const auto bad = plan_sweep(spec({"controller.beta_init=0.1:0.3:2", "controller.beta_max=0.15:0.5:2"}));
  const std::vector<std::size_t> rows = {0, 1, 2, 3};
  const auto msg = error_of([&] { check_rows(bad, rows); });
  EXPECT_NE(msg.find("row 2 (controller.beta_init=0.3, controller.beta_max=0.15)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("beta_max"), std::string::npos) << msg;
  EXPECT_EQ(error_of([&] { check_rows(bad, std::vector<std::size_t>{0, 1, 3}); }), "");
}

TEST(SweepPlan, BadKeysFailAtThePlanNamingTheVarySpec) {
  const auto unknown = error_of([] { plan_sweep(spec({"vehicle.rider_mas_kg=50:150:3"})); });
  EXPECT_NE(unknown.find("--vary vehicle.rider_mas_kg=50:150:3: 'vehicle.rider_mas_kg': unknown key"),
            std::string::npos)
      << unknown;
  EXPECT_NE(error_of([] {
              plan_sweep(spec({"vehicle.rider_mass_kg=-10:100:3"}));
            }).find("-10 is out of range [0, 250] kg"),
            std::string::npos);
  EXPECT_NE(
      error_of([] { plan_sweep(spec({"vehicle.rider_mass_kg=10:300:3"})); }).find("300 is out of range"),
      std::string::npos);
  EXPECT_NE(error_of([] { plan_sweep(spec({"vehicle.model=1:2:2"})); }).find("expected a string"),
            std::string::npos);
  EXPECT_NE(error_of([] { plan_sweep(spec({"events.t_s=1:2:2"})); }).find("events cannot be set"),
            std::string::npos);
  EXPECT_NE(error_of([] { plan_sweep(spec({"nosection.x=1:2:2"})); }).find("unknown section"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              plan_sweep(spec({"vehicle.rider_mass_kg=50:150:3", "vehicle.rider_mass_kg=60:70:2"}));
            }).find("varied twice"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              plan_sweep(spec({"vehicle.rider_mass_kg=50:150:1000", "initial.theta_deg=-1:1:1000",
                               "initial.rate_dps=-1:1:1000"}));
            }).find("more than 100000000 rows"),
            std::string::npos);
  auto twice = spec({});
  twice.controllers = {K::amlfc, K::amlfc};
  EXPECT_NE(error_of([&] { plan_sweep(twice); }).find("'amlfc' is given twice"), std::string::npos);
}

TEST(SweepPlan, TheFingerprintFollowsWhatDefinesTheRows) {
  const auto a = plan_sweep(spec({"vehicle.rider_mass_kg=50:150:3"}));
  EXPECT_EQ(a.fingerprint.size(), 16u);
  EXPECT_EQ(plan_sweep(spec({"vehicle.rider_mass_kg=50.0:1.5e2:3"})).fingerprint, a.fingerprint);
  EXPECT_NE(plan_sweep(spec({"vehicle.rider_mass_kg=50:150:4"})).fingerprint, a.fingerprint);
  EXPECT_NE(plan_sweep(spec({"vehicle.rider_mass_kg=50:150:3"}, 0, {"scenario.duration_s=5"})).fingerprint,
            a.fingerprint);
  auto s = spec({"vehicle.rider_mass_kg=50:150:3"});
  s.seed = 9;
  EXPECT_NE(plan_sweep(s).fingerprint, a.fingerprint);
  s = spec({"vehicle.rider_mass_kg=50:150:3"});
  s.scenario = "move_forward";
  EXPECT_NE(plan_sweep(s).fingerprint, a.fingerprint);
  const auto h = nlohmann::json::parse(a.header);
  EXPECT_EQ(h["fingerprint"], a.fingerprint);
  EXPECT_EQ(h["rows"], 3);
  EXPECT_EQ(h["scenario"], "balance");
}

TEST(SweepPlan, ShardsPartitionTheRows) {
  const auto p = plan_sweep(spec({"vehicle.rider_mass_kg=50:150:10"}));
  std::vector<std::size_t> all;
  for (std::size_t i = 0; i < 3; ++i)
    for (auto r : shard_rows(p, {i, 3})) {
      EXPECT_EQ(r % 3, i);
      all.push_back(r);
    }
  std::sort(all.begin(), all.end());
  ASSERT_EQ(all.size(), 10u);
  for (std::size_t r = 0; r < 10; ++r) EXPECT_EQ(all[r], r);
}

// --- running --------------------------------------------------------------------------------

SweepSpec short_spec(std::size_t samples) {
  auto s =
      spec({"vehicle.rider_mass_kg=60:140"}, samples, {"scenario.duration_s=1", "scenario.rmse_samples=200"});
  return s;
}

TEST(SweepRun, RowsAreTheSameWhateverTheThreadCount) {
  const auto p = plan_sweep(short_spec(7));
  const auto rows = shard_rows(p, {});
  std::map<std::size_t, std::string> one, three;
  run_rows(p, rows, 1, [&](std::size_t r, const std::string& line) { one[r] = line; });
  run_rows(p, rows, 3, [&](std::size_t r, const std::string& line) { three[r] = line; });
  ASSERT_EQ(one.size(), 7u);
  EXPECT_EQ(one, three);
  EXPECT_EQ(one.at(4), row_line(p, 4));
  // The line is the scenario of its row, run alone.
  const auto j = nlohmann::json::parse(one.at(4));
  EXPECT_EQ(j["row"], 4);
  EXPECT_EQ(j["sweep"], p.fingerprint);
  EXPECT_EQ(j["seed"], row_scenario(p, 4).seed);
  EXPECT_EQ(j["params"]["vehicle.rider_mass_kg"].get<double>(), row_point(p, 4).values[0]);
  EXPECT_EQ(j["results"]["pid"]["rmse_deg"].get<double>(),
            run(row_scenario(p, 4), K::pid, false).metrics.rmse_deg);
}

TEST(SweepRun, MonteCarloRowsSeeDifferentNoise) {
  auto s = spec({}, 3, {"scenario.duration_s=1"});
  s.controllers = {K::fuzzy};
  const auto p = plan_sweep(s);
  std::set<double> rmse;
  for (std::size_t r = 0; r < 3; ++r)
    rmse.insert(nlohmann::json::parse(row_line(p, r))["results"]["fuzzy"]["rmse_deg"].get<double>());
  EXPECT_EQ(rmse.size(), 3u);
}

TEST(SweepRun, AFailingSinkStopsTheThreadsAndIsRethrown) {
  const auto p = plan_sweep(short_spec(40));
  const auto rows = shard_rows(p, {});
  std::size_t calls = 0;
  EXPECT_THROW(run_rows(p, rows, 2,
                        [&](std::size_t, const std::string&) {
                          if (++calls == 3) throw std::runtime_error("disk full");
                        }),
               std::runtime_error);
  EXPECT_EQ(calls, 3u); // no row reaches the sink after the failed one, whatever the scheduling
}

// --- files ----------------------------------------------------------------------------------

std::string file_of(const SweepPlan& p, const std::vector<std::size_t>& rows) {
  std::string text = p.header + "\n";
  for (auto r : rows) text += row_line(p, r) + "\n";
  return text;
}

TEST(SweepFiles, ReadingDropsATruncatedLastLineOnly) {
  const auto p = plan_sweep(short_spec(4));
  const std::string full = file_of(p, {2, 0, 1});
  auto f = parse_sweep_file(full, "r.jsonl");
  EXPECT_EQ(f.fingerprint, p.fingerprint);
  EXPECT_EQ(f.total_rows, 4u);
  EXPECT_EQ(f.rows.size(), 3u);
  EXPECT_FALSE(f.dropped_tail);
  EXPECT_EQ(f.kept_bytes, full.size());
  EXPECT_EQ(f.line_of.at(0), 3);
  // A crash cut the last write short: the row is dropped and the bytes before it kept.
  const std::string cut = full + row_line(p, 3).substr(0, 40);
  f = parse_sweep_file(cut, "r.jsonl");
  EXPECT_TRUE(f.dropped_tail);
  EXPECT_EQ(f.kept_bytes, full.size());
  EXPECT_EQ(f.rows.count(3), 0u);
  EXPECT_TRUE(parse_sweep_file("", "e.jsonl").header.empty());
  EXPECT_TRUE(parse_sweep_file(p.header.substr(0, 10), "e.jsonl").header.empty());
}

TEST(SweepFiles, ACorruptLineThatIsNotTheLastIsAnErrorNamingIt) {
  const auto p = plan_sweep(short_spec(4));
  const std::string h = p.header + "\n", r0 = row_line(p, 0) + "\n", r1 = row_line(p, 1) + "\n";
  struct Case {
    std::string text, phrase;
  };
  auto other = short_spec(4);
  other.seed = 5;
  const auto q = plan_sweep(other);
  std::string r0_changed = r0;
  r0_changed.replace(r0_changed.find("\"rmse_deg\":") + 11, 1, "9");
  for (const Case& c : {Case{h + r0.substr(0, 30) + "\n" + r1, "r.jsonl:2: a corrupt line (not JSON)"},
                        Case{h + "\n" + r1, "r.jsonl:2: a corrupt line"},
                        Case{h + "[1,2]\n" + r1, "r.jsonl:2: a corrupt line: not a sweep row"},
                        Case{h + row_line(q, 0) + "\n", "r.jsonl:2: a row of another sweep"},
                        Case{r0 + r1, "r.jsonl:1: not an amlfc sweep file"},
                        Case{"hello\n", "r.jsonl:1: not an amlfc sweep file"},
                        Case{h + r0 + r0_changed, "r.jsonl:3: row 0 differs from its copy on line 2"}}) {
    const auto msg = error_of([&] { parse_sweep_file(c.text, "r.jsonl"); });
    EXPECT_NE(msg.find(c.phrase), std::string::npos) << "expected: " << c.phrase << "\ngot: " << msg;
  }
  auto row9 = nlohmann::json::parse(row_line(p, 1));
  row9["row"] = 9;
  EXPECT_NE(error_of([&] {
              parse_sweep_file(h + row9.dump() + "\n", "r.jsonl");
            }).find("row 9 is outside the sweep's 4 rows"),
            std::string::npos);
  auto no_pid = nlohmann::json::parse(row_line(p, 1));
  no_pid["results"].erase("pid");
  EXPECT_NE(error_of([&] {
              parse_sweep_file(h + no_pid.dump() + "\n", "r.jsonl");
            }).find("lacks the results of pid"),
            std::string::npos);
  EXPECT_EQ(parse_sweep_file(h + r0 + r0, "r.jsonl").duplicates, 1u); // an identical copy is harmless
}

TEST(SweepFiles, MergeSortsDedupesAndRefusesToMixSweeps) {
  const auto p = plan_sweep(short_spec(5));
  const auto a = parse_sweep_file(file_of(p, {4, 0, 2}), "a.jsonl");
  const auto b = parse_sweep_file(file_of(p, {3, 1, 2}), "b.jsonl");
  const auto m = merge_sweep_files({a, b});
  EXPECT_EQ(m.text, file_of(p, {0, 1, 2, 3, 4}));
  EXPECT_EQ(m.rows, 5u);
  EXPECT_EQ(m.duplicates, 1u);
  auto other = short_spec(5);
  other.seed = 3;
  const auto q = plan_sweep(other);
  const auto c = parse_sweep_file(file_of(q, {1}), "c.jsonl");
  EXPECT_NE(error_of([&] {
              merge_sweep_files({a, c});
            }).find("c.jsonl:1: a different sweep from a.jsonl"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              merge_sweep_files({a, parse_sweep_file("", "e.jsonl")});
            }).find("e.jsonl: empty"),
            std::string::npos);
  auto changed = nlohmann::json::parse(row_line(p, 2));
  changed["results"]["pid"]["rmse_deg"] = 1.0;
  const auto d = parse_sweep_file(p.header + "\n" + changed.dump() + "\n", "d.jsonl");
  EXPECT_NE(error_of([&] {
              merge_sweep_files({a, d});
            }).find("d.jsonl:2: row 2 differs from its copy in a.jsonl:4"),
            std::string::npos);
}

// --- summary --------------------------------------------------------------------------------

TEST(SweepSummary, PercentilesAreLinearBetweenRanksAsNumPys) {
  std::vector<double> v;
  for (int i = 1; i <= 101; ++i) v.push_back(i);
  EXPECT_DOUBLE_EQ(percentile(v, 5), 6);
  EXPECT_DOUBLE_EQ(percentile(v, 50), 51);
  EXPECT_DOUBLE_EQ(percentile(v, 95), 96);
  EXPECT_DOUBLE_EQ(percentile(v, 100), 101);
  const std::vector<double> four = {1, 2, 3, 4}; // numpy.percentile([1,2,3,4], [5, 50]) = [1.15, 2.5]
  EXPECT_DOUBLE_EQ(percentile(four, 5), 1.15);
  EXPECT_DOUBLE_EQ(percentile(four, 50), 2.5);
  EXPECT_EQ(percentile(std::vector<double>{7}, 95), 7);
  EXPECT_TRUE(std::isnan(percentile(std::vector<double>{}, 50)));
}

TEST(SweepSummary, CountsFallsAndTakesRmsePercentilesOverUprightRuns) {
  const auto p = plan_sweep(short_spec(4));
  std::string text = p.header + "\n";
  const double rmse[] = {0.4, 0.1, 0.3, 0.2};
  for (std::size_t r = 0; r < 4; ++r) {
    auto j = nlohmann::json::parse(row_line(p, r));
    j["results"]["amlfc"]["rmse_deg"] = rmse[r];
    j["results"]["amlfc"]["fell"] = r == 0; // the fall's 0.4 is left out
    j["results"]["pid"]["fell"] = true;
    text += j.dump() + "\n";
  }
  const auto s = summarize(parse_sweep_file(text, "s.jsonl"));
  ASSERT_EQ(s.controllers.size(), 2u);
  EXPECT_EQ(s.rows, 4u);
  const auto& a = s.controllers[0];
  EXPECT_EQ(a.controller, "amlfc");
  EXPECT_EQ(a.runs, 4u);
  EXPECT_EQ(a.falls, 1u);
  EXPECT_EQ(a.upright, 3u);
  EXPECT_DOUBLE_EQ(a.p50, 0.2);
  EXPECT_DOUBLE_EQ(a.max, 0.3);
  EXPECT_DOUBLE_EQ(a.p5, 0.11);
  EXPECT_EQ(s.controllers[1].falls, 4u);
  EXPECT_TRUE(std::isnan(s.controllers[1].p50));
  const auto j = nlohmann::json::parse(summary_json(s));
  EXPECT_EQ(j["controllers"]["amlfc"]["fall_rate"].get<double>(), 0.25);
  EXPECT_TRUE(j["controllers"]["pid"]["rmse_deg"]["p50"].is_null());
  const auto t = summary_text(s);
  EXPECT_NE(t.find("25.0 %"), std::string::npos) << t;
  EXPECT_NE(t.find("p95 [deg]"), std::string::npos) << t;
  EXPECT_NE(t.find("4 of 4 rows"), std::string::npos) << t;
}

TEST(SweepProgress, ReportsRateAndTimeLeft) {
  // 50 of 100 rows of 2 runs in 10 s: 10 runs/s, 100 runs left, 10 s.
  const auto plain = progress_text(50, 100, 2, 10, false);
  EXPECT_NE(plain.find("50/100 rows (50 %)"), std::string::npos) << plain;
  EXPECT_NE(plain.find("10 runs/s"), std::string::npos) << plain;
  EXPECT_NE(plain.find("ETA 0:10"), std::string::npos) << plain;
  const auto bar = progress_text(50, 100, 2, 4000, true);
  EXPECT_NE(bar.find("[############............]"), std::string::npos) << bar;
  EXPECT_NE(bar.find("elapsed 1:06:40"), std::string::npos) << bar;
  EXPECT_NE(progress_text(0, 100, 2, 0, false).find("ETA -"), std::string::npos);
}

} // namespace
} // namespace amlfc::sim
