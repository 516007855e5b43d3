#pragma once
/// Parameter sweeps over any scenario key: a full-factorial grid or Monte Carlo samples, each row
/// one parameter point run by every controller, as JSON lines that can be resumed, sharded and
/// merged. Everything here is deterministic per (seed, row): the thread count and the shard split
/// change when a row is computed, never what it contains.
///
/// Row r of a sweep with seed S: h = f(f(S) xor r), f being SplitMix64's finaliser, then a
/// SplitMix64 stream from h. Its first output >> 11 (53 bits, exact in any JSON reader) is the
/// row's scenario.seed, unless --set or --vary gives scenario.seed. In Monte Carlo, the next outputs
/// give the --vary keys in order: lo + (hi - lo) u, u = (output >> 11) / 2^53 in [0, 1). In a grid,
/// point i of n is lo + (hi - lo) i / (n - 1) (n = 1: lo), and the last --vary key varies fastest.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "sim/runner.hpp"
#include "sim/scenario.hpp"

namespace amlfc::sim {

/// One --vary KEY=LO:HI[:N]. points is N in a grid, 0 in Monte Carlo.
struct VaryRange {
  std::string text; // as given, for messages
  std::string key;  // section.key, as --set takes it
  double lo = 0, hi = 0;
  long points = 0;
};

/// Parses "section.key=lo:hi:n" (a grid: n >= 1 points, lo..hi inclusive) or, when monte_carlo,
/// "section.key=lo:hi" (uniform in [lo, hi]). lo <= hi, both finite. Throws io::InputError
/// ("--vary TEXT: ..."). The key itself is checked by plan_sweep.
VaryRange parse_vary(const std::string& text, bool monte_carlo);

/// --shard i/N: this process runs the rows with row % N == i.
struct Shard {
  std::size_t index = 0, count = 1;
};
/// "i/N" with 0 <= i < N; throws io::InputError ("--shard TEXT: ...").
Shard parse_shard(const std::string& text);

struct SweepSpec {
  std::string scenario; // built-in name or file
  std::vector<ControllerKind> controllers;
  std::vector<std::string> sets; // section.key=value, applied to every row before the --vary keys
  std::vector<VaryRange> vary;
  std::size_t samples = 0; // 0: a grid; else Monte Carlo with this many rows
  std::uint64_t seed = 1;
};

/// Rows in one sweep at most (a grid's product is checked against it before anything runs).
inline constexpr std::size_t kMaxSweepRows = 100'000'000;

struct SweepPlan {
  SweepSpec spec;
  Scenario base;            // the scenario after --set
  bool seed_pinned = false; // scenario.seed is in --set or --vary: rows do not get their own
  std::size_t rows = 0;
  std::string fingerprint; // 16 hex digits of FNV-1a over the header's sweep-defining fields
  std::string header;      // the first line of a results file (JSON, no newline)
};

/// Loads the scenario, applies --set, checks every --vary key at lo and hi (unknown keys, wrong
/// types, out-of-range values) and counts the rows. Throws io::InputError.
SweepPlan plan_sweep(const SweepSpec& spec);

/// A row's parameters: its simulation seed and one value per --vary key.
struct RowPoint {
  std::uint64_t seed = 0;
  std::vector<double> values;
};
RowPoint row_point(const SweepPlan& plan, std::size_t row);

/// The scenario of one row: the base with the row's seed and values. Cross-field checks (e.g.
/// controller.beta_max >= beta_init) apply to the row's full set of values, whatever the order of
/// the --vary keys. Throws io::InputError naming the --vary key and the row.
Scenario row_scenario(const SweepPlan& plan, std::size_t row);

/// The rows of a shard, ascending.
std::vector<std::size_t> shard_rows(const SweepPlan& plan, Shard shard);

/// Builds the scenario of every row given (without running it), so that a bad combination fails
/// before anything is written. Throws io::InputError for the first bad row.
void check_rows(const SweepPlan& plan, std::span<const std::size_t> rows);

/// Runs one row with every controller and returns its JSON line (no newline):
/// {"row":R,"sweep":FINGERPRINT,"seed":SEED,"params":{KEY:VALUE,...},
///  "results":{CONTROLLER:{"rmse_deg":...,"fell":...,...},...}}; non-finite metrics are null.
std::string row_line(const SweepPlan& plan, std::size_t row);

/// Runs `rows` on `threads` threads (std::thread; at most one per row). `done(row, line)` is called
/// once per row, one call at a time, in completion order. The first exception, from a run or from
/// `done`, stops the other threads after their current row and is rethrown.
void run_rows(const SweepPlan& plan, std::span<const std::size_t> rows, unsigned threads,
              const std::function<void(std::size_t row, const std::string& line)>& done);

/// A results file read back.
struct SweepFile {
  std::string path;
  std::string header; // its first line; empty if the file holds nothing yet
  std::string fingerprint;
  std::size_t total_rows = 0;
  std::vector<std::string> controllers;
  std::map<std::size_t, std::string> rows; // row -> its line (no newline); the first copy of a row
  std::map<std::size_t, int> line_of;      // row -> its line number in the file
  std::size_t duplicates = 0;              // further copies of a row, identical to the first
  std::size_t kept_bytes = 0;              // the bytes up to the end of the last complete line
  bool dropped_tail = false;               // a last line without its newline (a crash) was dropped
};

/// Parses a results file's text. The last line, if it lacks its newline, is dropped (a write cut
/// short by a crash); any other line that is not a row of the header's sweep is an io::InputError
/// naming the file and the line, as is a second copy of a row that differs from the first.
SweepFile parse_sweep_file(const std::string& text, const std::string& path);

/// The merge of shard files: one header, rows deduplicated and sorted by row. Throws io::InputError
/// if a file is empty, if the files belong to different sweeps (fingerprints differ), or if two
/// copies of a row differ.
struct MergeResult {
  std::string text; // header and rows, newline-terminated
  std::size_t rows = 0, total_rows = 0, duplicates = 0, dropped_tails = 0;
};
MergeResult merge_sweep_files(const std::vector<SweepFile>& files);

/// Per controller over the rows present: runs, falls, and the RMSE percentiles (eq. 23, deg) of
/// the runs that stayed upright (a fall stops the run, so its RMSE covers a shorter time).
struct ControllerSummary {
  std::string controller;
  std::size_t runs = 0, falls = 0;
  std::size_t upright = 0;                  // runs - falls
  double p5 = 0, p50 = 0, p95 = 0, max = 0; // NaN when no run stayed upright
};
struct SweepSummary {
  std::string scenario, fingerprint, mode; // mode: "grid" or "monte carlo"
  std::size_t rows = 0, total_rows = 0;
  std::vector<ControllerSummary> controllers;
};
SweepSummary summarize(const SweepFile& file);
std::string summary_text(const SweepSummary& s);
/// {"scenario":...,"rows":...,"total_rows":...,"controllers":{NAME:{"runs":...,"falls":...,
///  "fall_rate":...,"rmse_deg":{"p5":...,"p50":...,"p95":...,"max":...}}}}; NaN as null.
std::string summary_json(const SweepSummary& s);

/// The p-th percentile (0..100) of ascending `sorted`, linear between closest ranks (NumPy's
/// default); NaN if empty.
double percentile(std::span<const double> sorted, double p);

/// One progress report: rows done of total, runs per second and the time left. With `bar`, a
/// fixed-width bar for a terminal line; without, a plain sentence for a log.
std::string progress_text(std::size_t done, std::size_t total, std::size_t runs_per_row, double elapsed_s,
                          bool bar);

} // namespace amlfc::sim
