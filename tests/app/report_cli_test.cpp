// SPDX-License-Identifier: Apache-2.0
// amlfc report through the binary: simulating, and reading a compare --out folder back; its
// ride-log section against amlfc log fit and log margin of the same log.
#include <gtest/gtest.h>

#include <algorithm>

#include <cstdlib>

#include <nlohmann/json.hpp>

#include "app/cli_support.hpp"

using amlfc::test::Cli;
using amlfc::test::slurp;

namespace {

nlohmann::json data_of(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"data\">";
  const auto a = html.find(open);
  if (a == std::string::npos) return nullptr;
  const auto b = html.find("</script>", a);
  return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
}

TEST_F(Cli, ReportFromAFolderShowsWhatCompareWroteThere) {
  const auto folder = dir_ / "cmp", page_a = dir_ / "a.html", page_b = dir_ / "b.html";
  const std::string set = "--scenarios balance,move_forward --controllers amlfc,pid";
  const auto c = run("compare " + set + " --json --out '" + folder.string() + "'");
  ASSERT_EQ(c.code, 0) << c.err;
  ASSERT_TRUE(fs::exists(folder / "comparison.json"));
  EXPECT_EQ(nlohmann::json::parse(slurp(folder / "comparison.json")), nlohmann::json::parse(c.out));
  const auto a = run("report --from '" + folder.string() + "' --out '" + page_a.string() + "'");
  ASSERT_EQ(a.code, 0) << a.err;
  const auto b = run("report " + set + " --no-sweep --out '" + page_b.string() + "'");
  ASSERT_EQ(b.code, 0) << b.err;
  const auto ja = data_of(slurp(page_a)), jb = data_of(slurp(page_b));
  ASSERT_FALSE(ja.is_null());
  ASSERT_FALSE(jb.is_null());
  EXPECT_EQ(ja["comparison"], nlohmann::json::parse(c.out)); // the table's numbers are compare's
  EXPECT_EQ(ja["comparison"], jb["comparison"]);
  EXPECT_EQ(ja["scenarios"], jb["scenarios"]);
  EXPECT_EQ(ja["plots"].size(), jb["plots"].size());
  EXPECT_EQ(ja["source"], folder.string());
  // The CSV carries 10 digits: the runs and the sets are drawn the same; the slowly drifting set
  // parameters may keep another of two nearly equal samples, so there only the lines must agree.
  for (std::size_t i = 0; i < ja["plots"].size(); ++i) {
    const auto &pa = ja["plots"][i], &pb = jb["plots"][i];
    const std::string id = pa["id"];
    if (id.rfind("run-", 0) == 0 || id.rfind("mf-", 0) == 0) {
      EXPECT_EQ(pa, pb) << id;
      continue;
    }
    EXPECT_EQ(pa["id"], pb["id"]);
    ASSERT_EQ(pa["series"].size(), pb["series"].size()) << id;
    for (std::size_t k = 0; k < pa["series"].size(); ++k) {
      EXPECT_EQ(pa["series"][k]["name"], pb["series"][k]["name"]) << id;
      // The simplified line keeps a point where the set moved by more than its tolerance, so a
      // set that the robust law's leakage moves all the time keeps a few more of the near ties.
      const auto &ya = pa["series"][k]["y"], &yb = pb["series"][k]["y"];
      const double n = static_cast<double>(ya.size());
      EXPECT_NEAR(n, static_cast<double>(yb.size()), std::max(5.0, 0.05 * n)) << id;
    }
  }
}

TEST_F(Cli, ReportRefusesBadInputWithCode2AndNoPage) {
  const auto page = dir_ / "never.html";
  const auto none = run("report --from '" + (dir_ / "nope").string() + "' --out '" + page.string() + "'");
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("nope: not a folder"), std::string::npos) << none.err;
  const auto folder = dir_ / "cmp";
  fs::create_directories(folder);
  file("cmp/comparison.json", R"({"scenarios": {"balance": {"pid": {"rmse_deg": 1, "fell": false}}}})");
  file("cmp/balance_pid.csv", "t_s,theta_deg\n0,1\n");
  const auto bad = run("report --from '" + folder.string() + "' --out '" + page.string() + "'");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("balance_pid.csv:1: no column 'rate_dps'"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(page));
  EXPECT_EQ(run("report --from '" + folder.string() + "' --seeds 3").code, 2); // one or the other
  EXPECT_EQ(run("report --controllers pidd").code, 2);
}

/// The text of the table cell of (scenario, controller, key), or "" if there is none.
std::string cell_text(const std::string& html, const std::string& scenario, const std::string& controller,
                      const std::string& key) {
  const std::string attrs =
      "data-scenario=\"" + scenario + "\" data-controller=\"" + controller + "\" data-key=\"" + key + "\">";
  const auto a = html.find(attrs);
  if (a == std::string::npos) return "";
  const auto b = a + attrs.size();
  return html.substr(b, html.find("</td>", b) - b);
}

TEST_F(Cli, ReportsRideLogSectionShowsWhatLogFitAndLogMarginPrint) {
  const auto log = dir_ / "ride.csv", overlay = dir_ / "w.toml", page = dir_ / "r.html";
  const std::string profile = "'rider.speed_profile=[[0,0],[1,0],[8,12],[30,12],[36,22],[60,22],[66,28],"
                              "[90,28],[96,14],[120,14],[126,24],[150,24]]'";
  const auto t = run("log twin --set scenario.duration_s=150 --set " + profile +
                     " --set rider.obeys_pushback=false --out '" + log.string() + "'");
  ASSERT_EQ(t.code, 0) << t.err;
  const auto f = run("log fit '" + log.string() + "' --out '" + overlay.string() + "' --json");
  ASSERT_EQ(f.code, 0) << f.err;
  const auto fit = nlohmann::json::parse(f.out);
  const auto m = run("log margin '" + overlay.string() + "' --json");
  ASSERT_EQ(m.code, 0) << m.err;
  const std::string soc = fit["fit"]["validation"]["soc"].dump();
  const auto ml = run("log margin '" + overlay.string() + "' --soc " + soc + " --json");
  ASSERT_EQ(ml.code, 0) << ml.err;
  const auto at_log = nlohmann::json::parse(ml.out);
  const auto r = run("report --scenarios balance --controllers lqg --no-sweep --log '" + log.string() +
                     "' --out '" + page.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = slurp(page);
  const auto data = data_of(html);
  ASSERT_TRUE(data["log"].is_object());
  const auto& j = data["log"];
  EXPECT_EQ(j["summary"], fit["summary"]);
  EXPECT_EQ(j["fit"], fit["fit"]);
  EXPECT_EQ(j["margin"], nlohmann::json::parse(m.out));
  EXPECT_EQ(j["margin_at_log"], at_log);
  // The page's cells say the same numbers, to their digits.
  std::size_t cells = 0;
  for (const auto& [channel, e] : fit["fit"]["validation"]["errors"].items())
    for (const char* k : {"rms", "max", "naive_rms", "naive_max"}) {
      const std::string text = cell_text(html, "log-validation", channel, k);
      ASSERT_FALSE(text.empty()) << channel << " " << k;
      EXPECT_NEAR(std::strtod(text.c_str(), nullptr), e[k].get<double>(), 0.0005 + 1e-12) << channel << k;
      ++cells;
    }
  EXPECT_EQ(cells, 12u); // current, voltage and PWM: the twin's log carries them all
  for (const auto& row : at_log["rows"]) {
    char key[64];
    std::snprintf(key, sizeof key, "%.4f %s", row["soc"].get<double>(),
                  row["ride"].get<std::string>().c_str());
    for (const char* k : {"pushback_kmh", "limit_kmh"}) {
      const std::string text = cell_text(html, "log-margin-at-log", key, k);
      ASSERT_FALSE(text.empty()) << key << " " << k;
      EXPECT_NEAR(std::strtod(text.c_str(), nullptr), row[k].get<double>(), 0.05 + 1e-12) << key << k;
    }
  }
  for (const auto& [key, p] : fit["fit"]["params"].items()) {
    if (!p["value"].is_number()) continue;
    EXPECT_NEAR(std::strtod(cell_text(html, "log-fit", key, "value").c_str(), nullptr),
                p["value"].get<double>(), 0.00005 + 1e-12)
        << key;
  }
  // The charts: the twin against the log on three channels, and the margin's duty with its dots at
  // the speeds log margin --soc prints.
  std::size_t replay = 0;
  for (const auto& p : data["plots"]) {
    const std::string id = p["id"];
    if (id.rfind("log-replay-", 0) == 0) {
      ++replay;
      ASSERT_EQ(p["series"].size(), 2u) << id;
      EXPECT_EQ(p["series"][0]["name"], "log (measured)");
      EXPECT_EQ(p["series"][1]["name"], "twin (predicted)");
    }
    if (id == "log-margin-duty") {
      const auto& steady = at_log["rows"][0];
      ASSERT_EQ(steady["ride"], "steady");
      const auto& dots = p["series"][1];
      EXPECT_EQ(dots["name"], "steady: pushback, limit");
      const double span = p["x_domain"][1].get<double>() - p["x_domain"][0].get<double>();
      EXPECT_NEAR(dots["x"][0].get<double>(), steady["pushback_kmh"].get<double>(), span / 20000 + 1e-9);
      EXPECT_NEAR(dots["x"][1].get<double>(), steady["limit_kmh"].get<double>(), span / 20000 + 1e-9);
    }
  }
  EXPECT_EQ(replay, 3u);
  EXPECT_NE(html.find("<section id=\"log\">"), std::string::npos);
}

TEST_F(Cli, ReportRefusesAMissingOrBadLogWithCode2AndNoPage) {
  const auto page = dir_ / "never.html";
  const std::string rest = " --scenarios balance --controllers lqg --no-sweep --out '" + page.string() + "'";
  const auto none = run("report --log '" + (dir_ / "nope.csv").string() + "'" + rest);
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("nope.csv"), std::string::npos) << none.err;
  const auto bad = file("bad.csv", "time,speed,voltage\n00:00:01.000,10,60\n00:00:01.200,ten,60\n");
  const auto r = run("report --log '" + bad.string() + "'" + rest);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.csv:3: column 'speed'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(page));
  EXPECT_EQ(run("report --log-vehicle w.toml" + rest).code, 2); // only with --log
}

} // namespace
