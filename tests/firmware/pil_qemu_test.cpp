// SPDX-License-Identifier: Apache-2.0
// The firmware image in QEMU (mps2-an386): one processor-in-the-loop scenario against the host
// plant, the link's error handling on the real target, and what the image costs.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "firmware/verdict_recorder.hpp"
#include "pil/link_client.hpp"
#include "pil/pil.hpp"
#include "sim/faults.hpp"
#include "sim/scenario.hpp"

#ifndef AMLFC_FIRMWARE_IMAGE
#define AMLFC_FIRMWARE_IMAGE ""
#endif

using namespace amlfc;
using namespace amlfc::pil;

namespace {

bool have_target() {
  return !find_program("qemu-system-arm").empty() && std::string(AMLFC_FIRMWARE_IMAGE) != "";
}

QemuOptions options() {
  QemuOptions o;
  o.image = AMLFC_FIRMWARE_IMAGE;
  return o;
}

#define REQUIRE_TARGET()                                                                                     \
  if (!have_target())                                                                                        \
  GTEST_SKIP() << "qemu-system-arm or the firmware image is missing (make deps installs both)"

/// Raw frames to the firmware, answers decoded.
struct Raw {
  QemuTarget q{options()};
  link::Decoder d;
  std::vector<std::pair<link::FrameType, std::vector<std::uint8_t>>> got;

  void put(const std::vector<std::uint8_t>& bytes) { q.write(bytes); }
  template <typename Msg> std::vector<std::uint8_t> frame(const Msg& m, std::uint16_t seq) {
    std::vector<std::uint8_t> b(link::kMaxFrame);
    b.resize(link::encode(m, seq, std::span<std::uint8_t>(b)));
    return b;
  }
  /// Reads until a frame of `type` arrives (true) or timeout_s passes.
  bool wait(link::FrameType type, double timeout_s) {
    const auto t0 = std::chrono::steady_clock::now();
    for (;;) {
      for (std::size_t i = 0; i < got.size(); ++i)
        if (got[i].first == type) return true;
      const double left =
          timeout_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (left <= 0) return false;
      std::array<std::uint8_t, 256> buf{};
      const std::size_t n = q.read(buf, left);
      for (std::size_t i = 0; i < n; ++i)
        d.push(buf[i], [&](const link::Frame& f) {
          got.emplace_back(f.type, std::vector<std::uint8_t>(f.payload.begin(), f.payload.end()));
        });
    }
  }
  template <typename Msg> Msg take(link::FrameType type) {
    Msg m{};
    for (std::size_t i = 0; i < got.size(); ++i)
      if (got[i].first == type) {
        EXPECT_TRUE(link::decode(std::span<const std::uint8_t>(got[i].second), m));
        got.erase(got.begin() + static_cast<long>(i));
        return m;
      }
    ADD_FAILURE() << "no frame of type " << static_cast<int>(type);
    return m;
  }
};

} // namespace

TEST(Pil, BalanceForTwentySecondsMatchesTheHostFloatRun) {
  REQUIRE_TARGET();
  const auto s = sim::load_scenario("balance");
  ASSERT_EQ(s.run.duration_s, 20);
  PilOptions o;
  o.qemu = options();
  const auto t0 = std::chrono::steady_clock::now();
  const PilResult r = run_pil(s, sim::ControllerKind::amlfc, o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(r.pil.metrics.fell);
  EXPECT_EQ(r.pil.samples.size(), 4001u);
  EXPECT_LE(r.vs_float.delta_rmse_deg, 1e-3) << "the bound of docs/FIRMWARE.md";
  EXPECT_LE(r.vs_float.max_delta_duty, 2.0 / 255) << "at most a PWM step or two apart";
  EXPECT_EQ(r.qemu_exit, 0);
  EXPECT_EQ(r.target_stats.steps, 4001u);
  EXPECT_EQ(r.target_stats.bad_crc + r.target_stats.bad_header + r.target_stats.lost, 0u);
  EXPECT_EQ(r.host_counters.decoder.bad_crc, 0u);
  EXPECT_GT(r.target_stats.stack_used_bytes, 0u);
  EXPECT_LT(r.target_stats.stack_used_bytes, r.hello.stack_bytes);
  EXPECT_GT(r.cost.min, 1000); // an AMLFC step is thousands of instructions, and counted
  RecordProperty("pil_wall_s", std::to_string(r.pil_wall_s));
  RecordProperty("delta_rmse_deg", std::to_string(r.vs_float.delta_rmse_deg));
  RecordProperty("instructions_mean", std::to_string(r.cost.mean));
  std::printf("PIL balance 20 s: dRMSE %.3g deg, max |d duty| %.3g, %.0f instructions per step (max %.0f), "
              "PIL %.1f s, test %.1f s wall\n",
              r.vs_float.delta_rmse_deg, r.vs_float.max_delta_duty, r.cost.mean, r.cost.max, r.pil_wall_s,
              wall);
}

TEST(Pil, TheRobustLawRunsOnTheTargetWithinItsStepBudgetAndMatchesTheHostFloatRun) {
  REQUIRE_TARGET();
  // The robust law as it will be the default (docs/CONTROLLER.md): its leakage moves every set
  // every step, so the target's float arithmetic is checked on all of them, not only in the
  // dead zone's pauses.
  auto s = sim::load_scenario("balance");
  s.amlfc.law = core::AdaptLaw::robust;
  s.amlfc.robust.sigma_per_s = 0.2;
  s.amlfc.robust.rate_period_s = 0.005;
  s.run.duration_s = 10;
  s.run.rmse_samples = 2000;
  PilOptions o;
  o.qemu = options();
  const PilResult r = run_pil(s, sim::ControllerKind::amlfc, o);
  auto paper_law = s;
  paper_law.amlfc.law = core::AdaptLaw::paper;
  const sim::RunResult paper = sim::run(paper_law, sim::ControllerKind::amlfc, false);
  EXPECT_FALSE(r.pil.metrics.fell);
  EXPECT_EQ(r.pil.samples.size(), 2001u);
  EXPECT_LE(r.vs_float.delta_rmse_deg, 1e-3) << "the bound of docs/FIRMWARE.md";
  EXPECT_LE(r.vs_float.max_delta_duty, 2.0 / 255) << "at most a PWM step or two apart";
  EXPECT_GT(std::abs(r.pil.metrics.rmse_deg - paper.metrics.rmse_deg), 1e-4)
      << "the target ran the paper law";
  EXPECT_LE(r.cost.max, 5000) << "the whole step's budget (docs/FIRMWARE.md)";
  EXPECT_EQ(r.qemu_exit, 0);
  EXPECT_EQ(r.target_stats.bad_crc + r.target_stats.bad_header + r.target_stats.lost, 0u);
  std::printf("PIL balance 10 s, robust law: dRMSE %.3g deg, %.0f instructions per step (max %.0f)\n",
              r.vs_float.delta_rmse_deg, r.cost.mean, r.cost.max);
}

#ifndef AMLFC_VESC_STANDIN_IMAGE
#define AMLFC_VESC_STANDIN_IMAGE ""
#endif

TEST(Pil, TheVescPackageRunsTheRobustLawAsTheHostFloatTwin) {
  // The package's chain through the netduinoplus2 stand-in (docs/FIRMWARE.md): its ConfigMsg
  // carries the law as the mps2 image's does. A short run: the stand-in is slow.
  if (find_program("qemu-system-arm").empty() || std::string(AMLFC_VESC_STANDIN_IMAGE).empty())
    GTEST_SKIP() << "qemu-system-arm or the VESC stand-in image is missing";
  auto s = sim::load_scenario("balance");
  s.amlfc.law = core::AdaptLaw::robust;
  s.amlfc.robust.sigma_per_s = 0.2;
  s.amlfc.robust.rate_period_s = 0.005;
  s.run.duration_s = 2;
  s.run.rmse_samples = 400;
  PilOptions o;
  o.qemu.image = AMLFC_VESC_STANDIN_IMAGE;
  o.qemu.machine = "netduinoplus2";
  const PilResult r = run_pil(s, sim::ControllerKind::amlfc, o);
  auto paper_law = s;
  paper_law.amlfc.law = core::AdaptLaw::paper;
  const sim::RunResult paper = sim::run(paper_law, sim::ControllerKind::amlfc, false);
  EXPECT_EQ(r.pil.samples.size(), 401u);
  EXPECT_LE(r.vs_float.delta_rmse_deg, 1e-3) << "the bound of docs/FIRMWARE.md";
  EXPECT_GT(std::abs(r.pil.metrics.rmse_deg - paper.metrics.rmse_deg), 1e-6)
      << "the package ran the paper law";
  EXPECT_EQ(r.qemu_exit, 0);
  std::printf(
      "VESC stand-in balance 2 s, robust law: dRMSE %.3g deg, %.0f instructions per step (max %.0f)\n",
      r.vs_float.delta_rmse_deg, r.cost.mean, r.cost.max);
}

TEST(Pil, ARideTo25KmhRunsTheCurrentDriveOnTheTargetAndMatchesTheHostFloatRun) {
  REQUIRE_TARGET();
  // docs/RIDING.md: the euc in current mode, its duty pushback watching the drive's needed duty,
  // which the samples carry; 12 s reach 25 km/h and cruise.
  auto s = sim::load_scenario("ride/cruise_25kmh");
  s.run.duration_s = 12;
  s.run.rmse_samples = 2400;
  PilOptions o;
  o.qemu = options();
  const PilResult r = run_pil(s, sim::ControllerKind::amlfc, o);
  EXPECT_FALSE(r.pil.metrics.fell);
  ASSERT_TRUE(r.pil.metrics.riding);
  EXPECT_GE(r.pil.metrics.ride.max_speed_kmh, 24.0);
  EXPECT_LE(r.pil.metrics.ride.peak_duty, 0.85);
  EXPECT_LE(r.vs_float.delta_rmse_deg, 1e-3) << "the bound of docs/FIRMWARE.md";
  EXPECT_LE(r.vs_float.max_delta_duty, 2.0 / 255) << "at most a PWM step or two apart";
  EXPECT_EQ(r.qemu_exit, 0);
  EXPECT_EQ(r.target_stats.bad_crc + r.target_stats.bad_header + r.target_stats.lost, 0u);
}

namespace {

using test::Recorder;
using test::Verdict;

/// The scenario with the chain on the firmware in QEMU (`qemu`) or on the host in float.
std::vector<Verdict> verdicts_on_target(const sim::Scenario& s, bool qemu) {
  const TargetSetup setup = make_setup(s, sim::ControllerKind::amlfc);
  auto run = [&](Transport& t) {
    LinkClient client(t, {});
    client.wait_hello();
    send_setup(client, setup);
    Recorder rec(client);
    sim::run(s, sim::ControllerKind::amlfc, false, &rec);
    if (qemu) client.stop();
    return rec.verdicts;
  };
  if (!qemu) {
    LocalTarget local;
    return run(local);
  }
  QemuTarget q(options());
  auto v = run(q);
  EXPECT_EQ(q.finish(5), 0);
  return v;
}

} // namespace

TEST(Pil, WarningsPushbackReasonsAndDegradedModesComeBackAsTheHostFloatTwinsSampleBySample) {
  REQUIRE_TARGET();
  // At 25 km/h on the euc the gyro drops out (its ADC at the bottom rail): the supervisor rides on
  // in the gyro-lost mode, warns, pushes the nose up to stop and then takes the motor away. Then the
  // overspeed ride, cut where the rider has passed the speed and duty warnings into the pushback.
  const auto dir =
      std::filesystem::temp_directory_path() / ("amlfc_pil_verdicts_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "gyro_dropout_cruising.toml";
  std::ofstream(file)
      << "[scenario]\nduration_s = 14\nseed = 1\nrmse_samples = 2800\n"
         "[vehicle]\npreset = \"euc\"\n"
         "[rider]\nspeed_profile = [[0, 0], [1, 0], [7, 25], [27, 25]]\nobeys_pushback = true\n"
         "[[events]]\ntype = \"sensor_fault\"\nt_s = 9\nsensor = \"gyro\"\nfault = \"dropout\"\n";
  auto overspeed = sim::load_scenario("ride/overspeed_ignoring_pushback");
  overspeed.run.duration_s = 15;
  overspeed.run.rmse_samples = 3000;
  const sim::Scenario scenarios[] = {sim::load_scenario(file.string()), overspeed};
  std::filesystem::remove_all(dir);
  std::set<core::Reason> warnings, reasons;
  std::set<core::Mode> modes;
  for (const auto& s : scenarios) {
    const auto host = verdicts_on_target(s, false), target = verdicts_on_target(s, true);
    ASSERT_EQ(target.size(), host.size()) << s.name;
    for (std::size_t i = 0; i < host.size(); ++i) {
      const Verdict &t = target[i], &h = host[i];
      ASSERT_TRUE(t == h) << s.name << " step " << i << ": target warning " << core::to_string(t.warning)
                          << " reason " << core::to_string(t.pushback_reason) << " mode "
                          << core::to_string(t.mode) << ", host " << core::to_string(h.warning) << " "
                          << core::to_string(h.pushback_reason) << " " << core::to_string(h.mode);
      warnings.insert(t.warning);
      reasons.insert(t.pushback_reason);
      modes.insert(t.mode);
    }
  }
  // The runs did say something: the comparison covers warnings, reasons and a degraded mode.
  std::string said;
  for (const auto w : warnings) said += std::string(" warning ") + core::to_string(w);
  for (const auto r : reasons) said += std::string(" reason ") + core::to_string(r);
  EXPECT_TRUE(warnings.count(core::Reason::stop) && warnings.count(core::Reason::duty)) << said;
  EXPECT_TRUE(reasons.count(core::Reason::stop) && reasons.count(core::Reason::duty)) << said;
  EXPECT_TRUE(modes.count(core::Mode::gyro_lost));
}

TEST(Pil, TheSupervisorOnTheTargetLatchesANanBurstAndStopsTheMotor) {
  REQUIRE_TARGET();
  auto s = sim::load_scenario("faults/inclinometer_nan_burst"); // NaN for 50 ms at 5 s
  s.run.duration_s = 6;
  PilOptions o;
  o.qemu = options();
  const sim::RunResult r = run_on_target(s, sim::ControllerKind::amlfc, o, true, true);
  EXPECT_EQ(r.metrics.fault, core::Fault::sensor_non_finite);
  EXPECT_NEAR(r.metrics.fault_t_s, 5, 1e-9);
  EXPECT_EQ(r.metrics.final_state, core::SafetyState::fault);
  EXPECT_EQ(sim::outcome_of(r.metrics), sim::Outcome::safe_stop);
  EXPECT_NEAR(r.metrics.motor_off_t_s, 5, 1e-9);
  long driven = 0;
  for (const auto& row : r.samples) {
    if (row.t_s < 5) driven += row.duty != 0.0; // balancing until then
    if (row.t_s >= 5) {
      ASSERT_EQ(row.duty, 0.0) << row.t_s;
    }
  }
  EXPECT_GT(driven, 100);
}

TEST(Pil, FaultsAtSpeedEndOnTheTargetAsOnTheHost) {
  REQUIRE_TARGET();
  // Two of the at-speed cases, one per kind of ending: a degraded mode (the gyro lost at 25 km/h,
  // the controlled stop) and a fault that only limits (ridden through); 75 s of riding, about 50 s
  // of PIL. `amlfc faults --pil` runs every one of them.
  std::vector<std::string> names;
  const auto all = sim::list_faults();
  for (const char* n : {"faults/gyro_dropout_at_speed", "faults/current_limit_halved_at_speed"})
    if (std::find(all.begin(), all.end(), n) != all.end()) names.push_back(n);
  ASSERT_EQ(names.size(), 2u) << "the at-speed fault scenarios of scenarios/faults/";
  PilOptions o;
  o.qemu = options();
  const auto target = sim::run_faults(names, sim::ControllerKind::amlfc,
                                      [&](const sim::Scenario& s, const sim::ControllerChoice& k) {
                                        return run_on_target(s, k.kind, o, true);
                                      });
  const auto host = sim::run_faults(names, sim::ControllerKind::amlfc);
  ASSERT_EQ(target.size(), names.size());
  for (std::size_t i = 0; i < target.size(); ++i) {
    const auto &t = target[i], &h = host[i];
    EXPECT_TRUE(t.as_expected) << t.name << ": " << core::to_string(t.metrics.fault) << ", "
                               << sim::to_string(t.outcome);
    EXPECT_EQ(t.outcome, h.outcome) << t.name;
    EXPECT_EQ(t.metrics.fault, h.metrics.fault) << t.name;
    EXPECT_EQ(t.metrics.fell, h.metrics.fell) << t.name;
    if (t.detected && h.detected) {
      EXPECT_NEAR(t.detect_ms, h.detect_ms, 10.0) << t.name;
    }
  }
}

TEST(Pil, LqrRunsTheHostsLqgOnTheTargetAndMatchesTheHostFloatRun) {
  // The LQG's 317 values go over the link in 13 blocks before the config; the target then runs
  // exactly what the host's runner runs, in float.
  REQUIRE_TARGET();
  auto s = sim::load_scenario("balance");
  s.run.duration_s = 5;
  s.run.rmse_samples = s.run.duration_s / s.run.control_period_s;
  PilOptions o;
  o.qemu = options();
  const PilResult r = run_pil(s, sim::ControllerKind::lqg, o);
  EXPECT_FALSE(r.pil.metrics.fell);
  EXPECT_EQ(r.pil.metrics.invalid_outputs, 0);
  EXPECT_LE(r.vs_float.delta_rmse_deg, 1e-3) << "the bound of docs/FIRMWARE.md";
  EXPECT_EQ(r.vs_float.differing_pwm, 0) << "every PWM register as on the host in float";
  EXPECT_LT(r.vs_double.delta_rmse_deg, 0.02 * r.host_double.metrics.rmse_deg + 1e-3);
  EXPECT_EQ(r.qemu_exit, 0);
  EXPECT_EQ(r.target_stats.steps, r.pil.samples.size());
  EXPECT_GT(r.cost.min, 1000); // a 13-state estimate and its update: counted, not the old 259
  std::printf("PIL lqr balance 5 s: dRMSE vs float %.3g, vs double %.3g deg, %.0f instructions per step "
              "(min %.0f, max %.0f)\n",
              r.vs_float.delta_rmse_deg, r.vs_double.delta_rmse_deg, r.cost.mean, r.cost.min, r.cost.max);
}

TEST(Firmware, CountsDamagedLostReplayedAndStaleFramesAndStopsTheMotorWhenSamplesStop) {
  REQUIRE_TARGET();
  Raw r;
  ASSERT_TRUE(r.wait(link::FrameType::hello, 10)) << r.q.diagnostics();
  const auto hello = r.take<link::HelloMsg>(link::FrameType::hello);
  EXPECT_EQ(hello.cycle_hz, 25'000'000u);
  link::ConfigMsg c{};
  c.controller = static_cast<std::uint8_t>(link::ControllerId::pid);
  c.link_timeout_ms = 100;
  r.put(r.frame(c, 0));
  ASSERT_TRUE(r.wait(link::FrameType::ack, 2));
  EXPECT_EQ(r.take<link::AckMsg>(link::FrameType::ack).result, 0);

  link::SampleMsg s{};
  s.tilt_counts = 2048 + 91; // leaning forward 2 deg
  s.gyro_counts = 2048;
  auto bad_crc = r.frame(s, 1);
  bad_crc[9] ^= 0x01;
  auto truncated = r.frame(s, 1);
  truncated.resize(truncated.size() - 4);
  auto bad_length = r.frame(s, 1);
  bad_length[4] = 3;
  r.put(bad_crc);
  r.put(truncated);
  r.put(bad_length);
  r.put(r.frame(s, 1)); // the good one
  ASSERT_TRUE(r.wait(link::FrameType::telemetry, 2));
  const auto t1 = r.take<link::TelemetryMsg>(link::FrameType::telemetry);
  EXPECT_EQ(t1.sample_seq, 1);
  EXPECT_GT(t1.pwm_reg, 0);
  EXPECT_EQ(t1.forward, 1);
  r.put(r.frame(s, 1)); // replay: the same answer, no step
  ASSERT_TRUE(r.wait(link::FrameType::telemetry, 2));
  EXPECT_EQ(r.take<link::TelemetryMsg>(link::FrameType::telemetry).sample_seq, 1);
  r.put(r.frame(s, 5)); // 2..4 lost: the supervisor on the target takes it as a missed deadline
  ASSERT_TRUE(r.wait(link::FrameType::telemetry, 2));
  const auto t5 = r.take<link::TelemetryMsg>(link::FrameType::telemetry);
  EXPECT_EQ(t5.safety, static_cast<std::uint8_t>(core::SafetyState::fault));
  EXPECT_EQ(t5.fault, static_cast<std::uint8_t>(core::Fault::deadline_missed));
  EXPECT_EQ(t5.pwm_reg, 0);
  r.put(r.frame(s, 4)); // late: dropped without an answer
  r.put(r.frame(link::QueryMsg{}, 6));
  ASSERT_TRUE(r.wait(link::FrameType::stats, 2));
  const auto st = r.take<link::StatsMsg>(link::FrameType::stats);
  // The truncated frame took the next frame's first bytes as its tail and failed its CRC; the
  // decoder found that frame's start again inside what it held: each damaged frame counted once.
  EXPECT_EQ(st.bad_crc, 2u);
  EXPECT_EQ(st.bad_header, 1u);
  EXPECT_EQ(st.replays, 1u);
  EXPECT_EQ(st.lost, 3u);
  EXPECT_EQ(st.stale, 1u);
  EXPECT_EQ(st.steps, 2u);
  EXPECT_GT(st.stack_used_bytes, 0u);
  EXPECT_TRUE(r.got.empty()) << "the stale sample was answered";

  // Silence: within the timeout (plus QEMU's scheduling) the target reports the motor off.
  ASSERT_TRUE(r.wait(link::FrameType::safe, 3)) << "no safe-state report" << r.q.diagnostics();
  const auto safe = r.take<link::TelemetryMsg>(link::FrameType::safe);
  EXPECT_EQ(safe.pwm_reg, 0);
  EXPECT_EQ(safe.state, static_cast<std::uint8_t>(link::TargetState::link_lost));
  EXPECT_EQ(safe.sample_seq, 5);

  r.put(r.frame(link::StopMsg{}, 7));
  ASSERT_TRUE(r.wait(link::FrameType::ack, 2));
  EXPECT_EQ(r.q.finish(5), 0) << "the firmware exits through semihosting with code 0";
}

TEST(Firmware, ImageFitsTheBudgetAndHasNoHeap) {
  REQUIRE_TARGET();
  const ImageSize z = measure_image(AMLFC_FIRMWARE_IMAGE);
  EXPECT_TRUE(z.heap_symbols.empty()) << z.heap_symbols.front();
  EXPECT_GT(z.control_text, 4000u);
  EXPECT_LE(z.control_flash(), 24u * 1024) << "control code flash";
  EXPECT_LE(z.control_ram(), 3u * 1024) << "control code RAM";
  EXPECT_GT(z.stack, 0u);
  EXPECT_LT(z.control_flash(), z.flash());
}

TEST(Firmware, MissingQemuOrImageIsAClearErrorNotAHang) {
  QemuOptions o = options();
  o.qemu = "no-such-qemu-system-arm";
  const auto t0 = std::chrono::steady_clock::now();
  try {
    QemuTarget q(o);
    FAIL() << "started a QEMU that does not exist";
  } catch (const LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("qemu-system-arm"), std::string::npos) << e.what();
  }
  o = options();
  o.image = "/nonexistent/amlfc_fw.elf";
  if (find_program(o.qemu).empty()) GTEST_SKIP() << "qemu-system-arm is missing";
  try {
    QemuTarget q(o);
    FAIL() << "started without an image";
  } catch (const LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("firmware image"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
}

TEST(Firmware, AnImageThatSaysNothingTimesOutWithItsOutput) {
  // Any ELF that is not the firmware: QEMU runs it, the hello never comes, the wait ends.
  if (find_program("qemu-system-arm").empty()) GTEST_SKIP() << "qemu-system-arm is missing";
  QemuOptions o = options();
  o.image = AMLFC_BINARY; // an x86-64 ELF: QEMU refuses it and exits
  QemuTarget q(o);
  LinkClient::Options lo;
  lo.boot_timeout_s = 3;
  LinkClient c(q, lo);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(c.wait_hello(), LinkError);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}
