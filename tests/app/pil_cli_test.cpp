// amlfc pil through the binary: JSON and CSV like amlfc run, and clear errors without QEMU or image.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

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

} // namespace
