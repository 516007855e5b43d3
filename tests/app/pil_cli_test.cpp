// SPDX-License-Identifier: Apache-2.0
// amlfc pil through the binary: JSON and CSV like amlfc run, and clear errors without QEMU or image.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <map>
#include <sstream>
#include <vector>

#include "app/cli_support.hpp"
#include "pil/link_client.hpp"

#ifndef AMLFC_FIRMWARE_IMAGE
#define AMLFC_FIRMWARE_IMAGE ""
#endif

using amlfc::test::Cli;
using amlfc::test::slurp;

namespace {

bool have_target() {
  return !amlfc::pil::find_program("qemu-system-arm").empty() && std::string(AMLFC_FIRMWARE_IMAGE) != "";
}

TEST_F(Cli, PilWithoutTheImageSaysSoAndExits2) {
  const auto r = run("pil --scenario balance --image /nonexistent/fw.elf");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("firmware image '/nonexistent/fw.elf' not found"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST_F(Cli, PilWithoutQemuSaysSoAndExits2) {
  const auto r = run("pil --scenario balance --qemu /nonexistent/qemu-system-arm");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("qemu-system-arm"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not found"), std::string::npos) << r.err;
}

TEST_F(Cli, PilRefusesTheRobustLawsSlopeBoundNamingItAndExits2) {
  // The image builds the robust law without its slope bound (docs/FIRMWARE.md): refused before
  // QEMU starts, on either board, and the robust law without it is not.
  for (const char* board : {"mps2", "vesc"}) {
    const auto r = run(std::string("pil --board ") + board +
                       " --controller amlfc --set controller.law=robust --set controller.slope_max=3 --json");
    EXPECT_EQ(r.code, 2) << board;
    EXPECT_NE(r.err.find("slope_max"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << board;
  }
  const auto ok = run("pil --controller amlfc --set controller.law=robust --set controller.sigma_per_s=0.2 "
                      "--image /nonexistent/fw.elf");
  EXPECT_EQ(ok.err.find("slope_max"), std::string::npos) << ok.err;
  EXPECT_NE(ok.err.find("not found"), std::string::npos) << ok.err;
}

TEST_F(Cli, PilWritesTheCsvAndJsonOfRunPlusTheComparison) {
  if (!have_target()) GTEST_SKIP() << "qemu-system-arm or the firmware image is missing";
  const auto csv = dir_ / "pil.csv", host = dir_ / "host.csv";
  const auto r =
      run("pil --scenario move_forward --controller pid --set scenario.duration_s=2 --json --out '" +
          csv.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scenario"], "move_forward");
  EXPECT_EQ(j["controller"], "pid");
  EXPECT_TRUE(j.contains("rmse_deg"));
  EXPECT_LE(j["pil"]["vs_host_float"]["delta_rmse_deg"].get<double>(), 1e-3);
  EXPECT_EQ(j["pil"]["target"]["steps"], 401);
  EXPECT_EQ(j["pil"]["qemu_exit"], 0);
  // The same columns as amlfc run.
  ASSERT_EQ(run("run --scenario move_forward --controller pid --set scenario.duration_s=2 --out '" +
                host.string() + "'")
                .code,
            0);
  const std::string a = slurp(csv), b = slurp(host);
  EXPECT_EQ(a.substr(0, a.find('\n')), b.substr(0, b.find('\n')));
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), std::count(b.begin(), b.end(), '\n'));
}

TEST_F(Cli, PilRefusesThresholdsThatRoundToAnInconsistentSetInFloatNamingTheRule) {
  if (!have_target()) GTEST_SKIP() << "qemu-system-arm or the firmware image is missing";
  // In double the duty warning (0.75) is below its pushback; in float the two are equal, which the
  // target would refuse with bad_config alone.
  const auto r = run("pil --set scenario.duration_s=0.2 --set supervisor.pushback_duty=0.7500000001");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("break the rule warn_duty < pushback_duty"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(Cli, PilReportJsonHasEveryFigureOfTheTableAndAVerdictPerBudget) {
  if (!have_target()) GTEST_SKIP() << "qemu-system-arm or the firmware image is missing";
  const std::string args = "pil --report --set scenario.duration_s=0.5";
  const auto text = run(args), json = run(args + " --json");
  ASSERT_EQ(text.code, 0) << text.err;
  ASSERT_EQ(json.code, 0) << json.err;
  const auto j = nlohmann::json::parse(json.out); // one object, nothing else on stdout
  EXPECT_EQ(j["scenario"], "balance");
  EXPECT_EQ(j["budget"]["control_flash_bytes"], 24576);
  EXPECT_EQ(j["budget"]["control_ram_bytes"], 3072);
  EXPECT_EQ(j["budget"]["whole_step_instructions"], 5000);
  const auto flash = j["control_flash_bytes"].get<unsigned>(), ram = j["control_ram_bytes"].get<unsigned>();
  EXPECT_EQ(j["within"]["control_flash_bytes"], flash <= 24576);
  EXPECT_EQ(j["within"]["control_ram_bytes"], ram <= 3072);
  EXPECT_EQ(j["total_flash_bytes"].get<unsigned>(), flash + j["rest_flash_bytes"].get<unsigned>());
  // The table's rows, read back: the same figures (the counts repeat run after run; the stack,
  // painted and read at the end, moves with where interrupts land, so it is only checked present).
  std::istringstream lines(text.out);
  std::map<std::string, std::vector<std::string>> rows;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| ", 0) != 0) continue;
    std::vector<std::string> cells;
    std::istringstream l(line.substr(2));
    for (std::string c; std::getline(l, c, '|');) {
      const auto a = c.find_first_not_of(' '), b = c.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : c.substr(a, b - a + 1));
    }
    rows[cells[0]] = cells;
  }
  ASSERT_TRUE(rows.count("control code (control*.cpp + libm)")) << text.out;
  EXPECT_EQ(rows["control code (control*.cpp + libm)"][1], std::to_string(flash));
  EXPECT_EQ(rows["control code (control*.cpp + libm)"][2], std::to_string(ram));
  ASSERT_EQ(j["controllers"].size(), 5u);
  for (const auto& c : j["controllers"]) {
    const std::string name = c["name"];
    ASSERT_TRUE(rows.count(name)) << name << "\n" << text.out;
    const auto& r = rows[name];
    auto fig = [](const nlohmann::json& v) {
      char b[32];
      std::snprintf(b, sizeof b, "%.0f", v.get<double>());
      return std::string(b);
    };
    EXPECT_EQ(r[1], fig(c["controller_step"]["mean"])) << name;
    EXPECT_EQ(r[2], fig(c["controller_step"]["min"])) << name;
    EXPECT_EQ(r[3], fig(c["controller_step"]["max"])) << name;
    EXPECT_EQ(r[4], fig(c["whole_step"]["mean"])) << name;
    EXPECT_EQ(r[5], fig(c["whole_step"]["min"])) << name;
    EXPECT_EQ(r[6], fig(c["whole_step"]["max"])) << name;
    const bool within = c["whole_step"]["max"].get<double>() <= 5000;
    EXPECT_EQ(c["within"]["whole_step_instructions"], within) << name;
    EXPECT_EQ(r[7], within ? "within" : "OVER") << name;
    EXPECT_GT(c["stack_used_bytes"].get<unsigned>(), 0u) << name;
    EXPECT_EQ(c["delta_rmse_deg"].get<double>(), 0.0) << name << ": the target matches its float twin";
    EXPECT_GT(c["whole_step"]["min"].get<double>(), c["controller_step"]["max"].get<double>()) << name;
  }
}

} // namespace
