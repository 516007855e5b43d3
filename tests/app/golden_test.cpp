// SPDX-License-Identifier: Apache-2.0
// The command line's results against files it wrote before a change (tests/data/golden/): the
// restructurings of the control chain, the runner and the sweep change no result. Each file was
// written by the command named in its test; a deliberate change of results rewrites it, and the
// commit says why. The bytes are those of the C math library the files were written with: on a
// machine whose library rounds otherwise, the three byte checks stand down (math_fingerprint.hpp).
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "app/cli_support.hpp"
#include "app/math_fingerprint.hpp"
#include "pil/link_client.hpp"

using amlfc::test::Cli;
using amlfc::test::slurp;

namespace {

const fs::path kGolden = fs::path(AMLFC_TEST_DATA_DIR) / "golden";

/// The fingerprint the golden files were written with. A new one goes into math_fingerprint.txt
/// only with golden files written by the same library, in the same commit.
std::string golden_fingerprint() {
  std::string want = slurp(kGolden / "math_fingerprint.txt");
  while (!want.empty() && (want.back() == '\n' || want.back() == '\r')) want.pop_back();
  return want;
}

/// Empty when this machine's math library is the golden files' one, else why the bytes cannot be
/// compared.
std::string other_math_library(const std::string& want) {
  const std::string got = amlfc::test::to_hex(amlfc::test::math_fingerprint());
  if (got == want) return "";
  return "this machine's C math library rounds otherwise than the one tests/data/golden/ was written with "
         "(fingerprint " +
         got + ", the files' " + want +
         "; glibc takes other code on a CPU without FMA): a run that crosses a threshold turns a "
         "last-bit difference into another result, so its bytes are not comparable here "
         "(docs/SIMULATOR.md)";
}

/// A missing or garbled fingerprint file fails: it must not make the byte checks stand down.
#define SKIP_ON_ANOTHER_MATH_LIBRARY()                                                                       \
  const std::string want_fingerprint = golden_fingerprint();                                                 \
  ASSERT_EQ(want_fingerprint.size(), 16u) << "tests/data/golden/math_fingerprint.txt: 16 hex digits";        \
  ASSERT_EQ(want_fingerprint.find_first_not_of("0123456789abcdef"), std::string::npos)                       \
      << "tests/data/golden/math_fingerprint.txt: 16 hex digits";                                            \
  if (const std::string why = other_math_library(want_fingerprint); !why.empty()) GTEST_SKIP() << why

TEST_F(Cli, CompareOfEightSeedsGivesTheGoldenBytes) {
  SKIP_ON_ANOTHER_MATH_LIBRARY();
  const auto r = run("compare --seeds 8 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, slurp(kGolden / "compare_seeds8.json"));
}

// The default law is the robust one; the paper's law stays selectable by name, and Table 2 with it
// gives the bytes it gave when it was the default (this file is the old compare_seeds8.json).
TEST_F(Cli, CompareOfEightSeedsWithThePapersLawGivesTheBytesOfThePapersTable2) {
  SKIP_ON_ANOTHER_MATH_LIBRARY();
  const auto r = run("compare --seeds 8 --json --set controller.law=paper");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, slurp(kGolden / "compare_seeds8_paper_law.json"));
}

TEST_F(Cli, FaultInjectionGivesTheGoldenBytes) {
  SKIP_ON_ANOTHER_MATH_LIBRARY();
  const auto r = run("faults --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, slurp(kGolden / "faults.json"));
}

TEST_F(Cli, SweepOf200RowsGivesTheGoldenBytes) {
  SKIP_ON_ANOTHER_MATH_LIBRARY();
  const fs::path raw = dir_ / "raw.jsonl", merged = dir_ / "merged.jsonl";
  const auto r =
      run("sweep --scenario balance --controllers amlfc,fuzzy,pid,pid-tuned,afsmc,lqg --samples 200 "
          "--seed 3 --vary vehicle.rider_mass_kg=50:150 --vary initial.theta_deg=-3:3 --threads 2 "
          "--quiet --out '" +
          raw.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(run("sweep merge '" + merged.string() + "' '" + raw.string() + "'").code, 0);
  EXPECT_EQ(slurp(merged), slurp(kGolden / "sweep_200.jsonl"));
  const auto summary = run("sweep summary '" + merged.string() + "' --json");
  ASSERT_EQ(summary.code, 0) << summary.err;
  EXPECT_EQ(summary.out, slurp(kGolden / "sweep_200_summary.json"));
}

/// The processor-in-the-loop run of each controller on balance. What the image itself measures
/// (wall time, stack high-water mark, instructions per step) is no result of the run and is left
/// out; the budget tests of tests/firmware/ hold those. So are the link's frame counters: on a
/// loaded machine a reply may miss its timeout and be asked for again (a resend, a replay on the
/// target, one frame more each way) with every result the same; tests/link/ and
/// tests/firmware/ check the link.
class PilGolden : public Cli, public ::testing::WithParamInterface<const char*> {};

TEST_P(PilGolden, RunGivesTheGoldenResults) {
  if (amlfc::pil::find_program("qemu-system-arm").empty() || std::string(AMLFC_FIRMWARE_IMAGE).empty())
    GTEST_SKIP() << "qemu-system-arm or the firmware image is missing (make deps installs both)";
  const std::string controller = GetParam();
  const auto r = run("pil --json --controller " + controller);
  ASSERT_EQ(r.code, 0) << r.err;
  auto strip = [](nlohmann::json j) {
    for (const char* k : {"wall_s", "instructions_per_step", "controller_instructions_per_step", "host"})
      j["pil"].erase(k);
    for (const char* k : {"stack_used_bytes", "bad_crc", "bad_header", "frames_ok", "lost", "replays",
                          "skipped_bytes", "stale", "timeouts"})
      j["pil"]["target"].erase(k);
    return j;
  };
  const auto want = strip(nlohmann::json::parse(slurp(kGolden / ("pil_" + controller + ".json"))));
  const auto got = strip(nlohmann::json::parse(r.out));
  EXPECT_EQ(got, want) << got.dump(1);
}

INSTANTIATE_TEST_SUITE_P(EveryController, PilGolden,
                         ::testing::Values("amlfc", "fuzzy", "pid", "pid-tuned", "afsmc", "lqg"),
                         [](const auto& param_info) {
                           std::string n = param_info.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

} // namespace
