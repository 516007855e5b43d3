// SPDX-License-Identifier: Apache-2.0
// The VESC package in its loader stand-in on QEMU's netduinoplus2 (STM32F405): the package placed
// in flash and started at base + 4 | 1, its slots backed by the host twin over the serial link
// (docs/FIRMWARE.md, "The VESC package"). Each run is compared with the same target code run on the
// host in float (LocalTarget): dRMSE, falls, and the supervisor's verdict at every step.
// The whole set (every paper scenario and ride under AMLFC, the LQG and PID, the faults at speed) is
// DISABLED_ here, for time: `make pil-vesc` runs it, in shards side by side, without -icount.
#include <gtest/gtest.h>

#include <cctype>
#include <chrono>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "firmware/verdict_recorder.hpp"
#include "pil/link_client.hpp"
#include "pil/pil.hpp"
#include "sim/faults.hpp"
#include "sim/runner.hpp"
#include "sim/scenario.hpp"

#ifndef AMLFC_VESC_STANDIN_IMAGE
#define AMLFC_VESC_STANDIN_IMAGE ""
#endif

using namespace amlfc;
using namespace amlfc::pil;

namespace {

const std::string kImage = AMLFC_VESC_STANDIN_IMAGE;

bool have_standin() { return !find_program("qemu-system-arm").empty() && !kImage.empty(); }

#define REQUIRE_STANDIN()                                                                                    \
  if (!have_standin())                                                                                       \
  GTEST_SKIP() << "qemu-system-arm or the VESC stand-in image is missing (make deps installs the tools)"

QemuOptions options(const std::string& image = kImage, int icount_shift = 7) {
  QemuOptions o;
  o.image = image;
  o.machine = "netduinoplus2";
  o.icount_shift = icount_shift;
  return o;
}

using test::Recorder;
using test::Verdict;

struct Side {
  sim::RunResult run;
  std::vector<Verdict> verdicts;
  link::StatsMsg stats{};
  link::HelloMsg hello{};
};

Side run_side(const sim::Scenario& s, sim::ControllerKind kind, Transport& t, bool stop) {
  Side side;
  LinkClient client(t, {});
  side.hello = client.wait_hello();
  send_setup(client, make_setup(s, kind));
  Recorder rec(client);
  side.run = sim::run(s, kind, true, &rec);
  side.verdicts = rec.verdicts;
  side.stats = client.query_stats();
  if (stop) client.stop();
  return side;
}

/// The scenario on the package in the stand-in and on the host float twin, held to each other.
void expect_as_the_host_float_twin(const sim::Scenario& s, sim::ControllerKind kind, int icount_shift = 7) {
  const std::string what = s.name + " under " + sim::to_string(kind);
  LocalTarget local;
  const Side host = run_side(s, kind, local, false);
  QemuTarget q(options(kImage, icount_shift));
  const Side pkg = run_side(s, kind, q, true);
  EXPECT_EQ(q.finish(5), 0) << what << ": the stand-in stops the package and exits 0";
  const RunDelta d = compare_runs(pkg.run, host.run);
  EXPECT_LE(d.delta_rmse_deg, 1e-3) << what;
  EXPECT_EQ(pkg.run.metrics.fell, host.run.metrics.fell) << what;
  EXPECT_EQ(pkg.run.metrics.fault, host.run.metrics.fault) << what;
  ASSERT_EQ(pkg.verdicts.size(), host.verdicts.size()) << what;
  for (std::size_t i = 0; i < host.verdicts.size(); ++i)
    ASSERT_TRUE(pkg.verdicts[i] == host.verdicts[i]) << what << ": the supervisor parts at step " << i;
  // The package's control thread: its stack's high-water mark within the 2 KB it asked for.
  EXPECT_EQ(pkg.hello.stack_bytes, 2048u);
  EXPECT_GT(pkg.stats.stack_used_bytes, 0u) << what;
  EXPECT_LT(pkg.stats.stack_used_bytes, pkg.hello.stack_bytes) << what;
  EXPECT_EQ(pkg.stats.timeouts, 0u) << what << ": the link watchdog switched the motor off";
  std::printf(
      "%s: dRMSE %.3g deg, fell %d (host %d), %zu verdicts alike, %u watchdog timeouts, thread stack %u "
      "of %u B\n",
      what.c_str(), d.delta_rmse_deg, pkg.run.metrics.fell ? 1 : 0, host.run.metrics.fell ? 1 : 0,
      host.verdicts.size(), pkg.stats.timeouts, pkg.stats.stack_used_bytes, pkg.hello.stack_bytes);
}

sim::Scenario shortened(const std::string& name, double seconds) {
  auto s = sim::load_scenario(name);
  s.run.duration_s = seconds;
  s.run.rmse_samples = seconds / s.run.control_period_s;
  return s;
}

} // namespace

TEST(VescStandin, BalanceUnderAmlfcLqgAndPidMatchesTheHostFloatTwinStepByStep) {
  REQUIRE_STANDIN();
  for (const auto kind : {sim::ControllerKind::amlfc, sim::ControllerKind::lqg, sim::ControllerKind::pid})
    expect_as_the_host_float_twin(shortened("balance", 2), kind);
}

TEST(VescStandin, ATiltPastTheLimitFaultsInThePackageAtTheHostsStep) {
  REQUIRE_STANDIN();
  // Starts at 30 deg: the supervisor's verdicts (the fault, the motor off) step by step as the host's.
  expect_as_the_host_float_twin(shortened("faults/tilt_30deg", 1), sim::ControllerKind::amlfc);
}

TEST(VescStandin, APackageWhoseFirmwareLacksASlotRefusesToStartAndNamesIt) {
  REQUIRE_STANDIN();
  // The same package in a stand-in whose table has a null mc_set_current (an older firmware).
  const std::string image = kImage.substr(0, kImage.size() - 4) + "_no_current.elf";
  try {
    QemuTarget q(options(image));
    LinkClient::Options lo;
    lo.boot_timeout_s = 5;
    LinkClient client(q, lo);
    client.wait_hello();
    FAIL() << "the stand-in said hello: the package started without mc_set_current";
  } catch (const LinkError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("the firmware has no mc_set_current"), std::string::npos) << msg;
    EXPECT_NE(msg.find("refused to start"), std::string::npos) << msg;
  }
}

// --- the whole set (make pil-vesc): one test per run, so that shards run side by side ------------------
// Without -icount: these runs compare what the package computes, not what it costs, and QEMU's
// instruction counting only slows them (the instructions are `amlfc pil --board vesc`'s run).
namespace {

struct SetRun {
  const char* scenario;
  sim::ControllerKind kind;
};
std::vector<SetRun> whole_set() {
  // The paper's five scenarios and the rides; the overspeed ride's duty and speed warnings and
  // pushback are held step by step like every other verdict.
  const char* names[] = {"balance",
                         "move_forward",
                         "nonzero_initial",
                         "parameter_uncertainty",
                         "robustness",
                         "ride/cruise_25kmh",
                         "ride/hill_10pct",
                         "ride/low_battery",
                         "ride/overspeed_ignoring_pushback"};
  std::vector<SetRun> runs;
  for (const char* n : names)
    for (const auto kind : {sim::ControllerKind::amlfc, sim::ControllerKind::lqg, sim::ControllerKind::pid})
      runs.push_back({n, kind});
  return runs;
}
void PrintTo(const SetRun& r, std::ostream* os) { *os << r.scenario << " under " << sim::to_string(r.kind); }
std::string run_name(const ::testing::TestParamInfo<SetRun>& i) {
  std::string n = std::string(i.param.scenario) + "_" + sim::to_string(i.param.kind);
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

class VescStandinSet : public ::testing::TestWithParam<SetRun> {};

TEST_P(VescStandinSet, DISABLED_MatchesTheHostFloatTwin) {
  REQUIRE_STANDIN();
  const auto t0 = std::chrono::steady_clock::now();
  expect_as_the_host_float_twin(sim::load_scenario(GetParam().scenario), GetParam().kind, -1);
  std::printf("VERDICT %s %s: %s (%.0f s)\n", GetParam().scenario, sim::to_string(GetParam().kind),
              HasFailure() ? "DISAGREES" : "as the host float twin",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}
INSTANTIATE_TEST_SUITE_P(Whole, VescStandinSet, ::testing::ValuesIn(whole_set()), run_name);

std::vector<std::string> faults_at_speed() {
  std::vector<std::string> names;
  for (const auto& n : sim::list_faults())
    if (n.find("_at_speed") != std::string::npos) names.push_back(n);
  return names;
}
std::string fault_name(const ::testing::TestParamInfo<std::string>& i) {
  std::string n = i.param;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

class VescStandinFaults : public ::testing::TestWithParam<std::string> {};

// As `amlfc faults --pil --board vesc NAME` runs it: the package's run against the host's own.
TEST_P(VescStandinFaults, DISABLED_EndsInThePackageAsOnTheHost) {
  REQUIRE_STANDIN();
  const auto t0 = std::chrono::steady_clock::now();
  PilOptions o;
  o.qemu = options(kImage, -1);
  const std::vector<std::string> names = {GetParam()};
  const auto target = sim::run_faults(names, sim::ControllerKind::amlfc,
                                      [&](const sim::Scenario& s, const sim::ControllerChoice& k) {
                                        return run_on_target(s, k.kind, o, true);
                                      });
  const auto host = sim::run_faults(names, sim::ControllerKind::amlfc);
  ASSERT_EQ(target.size(), 1u);
  ASSERT_EQ(host.size(), 1u);
  const auto &t = target[0], &h = host[0];
  EXPECT_EQ(t.outcome, h.outcome) << t.name;
  EXPECT_EQ(t.metrics.fault, h.metrics.fault) << t.name;
  EXPECT_EQ(t.metrics.fell, h.metrics.fell) << t.name;
  EXPECT_EQ(t.detected, h.detected) << t.name;
  if (t.detected && h.detected) {
    EXPECT_NEAR(t.detect_ms, h.detect_ms, 10.0) << t.name;
  }
  std::printf("VERDICT %s: %s, detected %s in %.0f ms, motor zeroed at %.0f ms (the host: %s, %s in %.0f ms, "
              "%.0f ms); %s; %s (%.0f s)\n",
              t.name.c_str(), sim::to_string(t.outcome), t.detected ? "yes" : "no", t.detect_ms,
              t.motor_zeroed_ms, sim::to_string(h.outcome), h.detected ? "yes" : "no", h.detect_ms,
              h.motor_zeroed_ms, t.as_expected ? "as its [expect]" : "NOT as its [expect]",
              HasFailure() ? "DISAGREES" : "as on the host",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}
INSTANTIATE_TEST_SUITE_P(AtSpeed, VescStandinFaults, ::testing::ValuesIn(faults_at_speed()), fault_name);

} // namespace
