// Parameter sweeps: the plan, the rows, the threads, and the results files; see sweep.hpp.
#include "sim/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "io/io.hpp"
#include "sim/builtin_scenarios.hpp"

namespace amlfc::sim {
namespace {

using Json = nlohmann::ordered_json;

constexpr int kFormatVersion = 1;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// SplitMix64's finaliser: a bijection of 64-bit words that mixes every bit into every other.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// SplitMix64 (Steele, Lea, Flood 2014): a Weyl sequence through the finaliser.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() { return mix64(state += 0x9e3779b97f4a7c15ULL); }
};

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

/// The shortest text that reads back as the same double (TOML accepts it as a value).
std::string shortest(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

/// A whole non-negative decimal integer, nothing else.
bool parse_count(const std::string& text, std::size_t& out) {
  if (text.empty() || text.size() > 18 || text.find_first_not_of("0123456789") != std::string::npos)
    return false;
  out = static_cast<std::size_t>(std::stoull(text));
  return true;
}

/// apply_override reports a bad key or value as "--set ASSIGNMENT: ..." and a failed cross-field
/// check (validate) as "SOURCE...: ...". Only the first depends on the key alone.
bool key_error(const io::InputError& e, const std::string& assignment, std::string* rest) {
  const std::string prefix = "--set " + assignment + ": ";
  const std::string what = e.what();
  if (what.rfind(prefix, 0) != 0) return false;
  if (rest) *rest = what.substr(prefix.size());
  return true;
}

std::string assignment(const VaryRange& v, double value) { return v.key + "=" + shortest(value); }

std::string row_context(const SweepPlan& plan, std::size_t row, const RowPoint& pt) {
  std::string s = "row " + std::to_string(row) + " (";
  for (std::size_t k = 0; k < plan.spec.vary.size(); ++k)
    s += (k ? ", " : "") + assignment(plan.spec.vary[k], pt.values[k]);
  return s + ")";
}

Json metrics_json(const Metrics& m) {
  auto num = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  return Json{{"rmse_deg", num(m.rmse_deg)},
              {"fell", m.fell},
              {"settling_s", num(m.settling_s)},
              {"peak_theta_deg", num(m.peak_theta_deg)},
              {"final_y_error_m", num(m.final_y_error_m)},
              {"rms_duty", num(m.rms_duty)},
              {"saturated_s", num(m.saturated_s)},
              {"invalid_outputs", m.invalid_outputs},
              {"simulated_s", num(m.simulated_s)}};
}

/// The text the scenario was read from, for the fingerprint.
std::string scenario_text(const std::string& name_or_path) {
  for (const auto& b : builtin_scenarios())
    if (name_or_path == b.name) return b.toml;
  return io::read_text(name_or_path);
}

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "-";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

} // namespace

VaryRange parse_vary(const std::string& text, bool monte_carlo) {
  const std::string where = "--vary " + text;
  const char* usage = monte_carlo ? "expected KEY=LO:HI with --samples, e.g. vehicle.rider_mass_kg=50:150"
                                  : "expected KEY=LO:HI:N, e.g. vehicle.rider_mass_kg=50:150:5";
  VaryRange v;
  v.text = text;
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw io::InputError(where, 0, usage);
  v.key = trim(text.substr(0, eq));
  const auto dot = v.key.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == v.key.size()) throw io::InputError(where, 0, usage);
  std::vector<std::string> fields;
  const std::string rest = text.substr(eq + 1);
  for (std::size_t start = 0;;) {
    const auto colon = rest.find(':', start);
    fields.push_back(rest.substr(start, colon == std::string::npos ? std::string::npos : colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (monte_carlo && fields.size() == 3)
    throw io::InputError(where, 0, "with --samples, give KEY=LO:HI: a number of points is for a grid");
  if (!monte_carlo && fields.size() == 2)
    throw io::InputError(where, 0, "a grid needs its number of points, KEY=LO:HI:N (or give --samples N)");
  if (fields.size() != (monte_carlo ? 2u : 3u)) throw io::InputError(where, 0, usage);
  for (int i = 0; i < 2; ++i)
    if (!io::parse_finite(fields[i], i == 0 ? v.lo : v.hi))
      throw io::InputError(where, 0, "'" + fields[i] + "' is not a finite number");
  if (v.lo > v.hi) throw io::InputError(where, 0, "lo " + shortest(v.lo) + " is above hi " + shortest(v.hi));
  if (!monte_carlo) {
    double n = 0;
    if (!io::parse_finite(fields[2], n))
      throw io::InputError(where, 0, "'" + fields[2] + "' is not a number");
    if (n != std::floor(n))
      throw io::InputError(where, 0, "n must be a whole number of points, not " + fields[2]);
    if (n < 1) throw io::InputError(where, 0, "n must be at least 1 point, not " + fields[2]);
    if (n > static_cast<double>(kMaxSweepRows))
      throw io::InputError(where, 0, "n must be at most " + std::to_string(kMaxSweepRows));
    v.points = static_cast<long>(n);
  }
  return v;
}

Shard parse_shard(const std::string& text) {
  const std::string where = "--shard " + text;
  const auto slash = text.find('/');
  Shard s;
  if (slash == std::string::npos || !parse_count(text.substr(0, slash), s.index) ||
      !parse_count(text.substr(slash + 1), s.count))
    throw io::InputError(where, 0, "expected i/N with 0 <= i < N, e.g. 0/4");
  if (s.count < 1) throw io::InputError(where, 0, "the shard count N must be at least 1");
  if (s.index >= s.count)
    throw io::InputError(where, 0,
                         "shard index " + std::to_string(s.index) + " must be below the count " +
                             std::to_string(s.count) + " (shards are 0.." + std::to_string(s.count - 1) +
                             ")");
  return s;
}

SweepPlan plan_sweep(const SweepSpec& spec) {
  SweepPlan p;
  p.spec = spec;
  if (spec.controllers.empty()) throw io::InputError("--controllers", 0, "give at least one controller");
  for (std::size_t i = 0; i < spec.controllers.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (spec.controllers[i] == spec.controllers[j])
        throw io::InputError("--controllers", 0,
                             std::string("'") + to_string(spec.controllers[i]) + "' is given twice");
  p.base = load_scenario(spec.scenario);
  for (const auto& s : spec.sets) {
    apply_override(p.base, s);
    if (trim(s.substr(0, s.find('='))) == "scenario.seed") p.seed_pinned = true;
  }
  std::set<std::string> keys;
  for (const auto& v : spec.vary) {
    const std::string where = "--vary " + v.text;
    if ((v.points == 0) != (spec.samples > 0))
      throw io::InputError(where, 0,
                           spec.samples ? "with --samples, give KEY=LO:HI" : "expected KEY=LO:HI:N");
    if (!keys.insert(v.key).second) throw io::InputError(where, 0, v.key + " is varied twice");
    if (v.key == "scenario.seed") p.seed_pinned = true;
    // The key alone, at both ends; cross-field checks wait for each row's full set of values.
    for (const double value : {v.lo, v.hi}) {
      Scenario s = p.base;
      const std::string a = assignment(v, value);
      try {
        apply_override(s, a);
      } catch (const io::InputError& e) {
        std::string why;
        if (key_error(e, a, &why)) throw io::InputError(where, 0, why);
      }
    }
  }
  if (spec.samples > 0) {
    if (spec.samples > kMaxSweepRows)
      throw io::InputError("--samples", 0, "at most " + std::to_string(kMaxSweepRows) + " rows");
    p.rows = spec.samples;
  } else {
    p.rows = 1;
    for (const auto& v : spec.vary) {
      if (static_cast<double>(p.rows) * static_cast<double>(v.points) > static_cast<double>(kMaxSweepRows))
        throw io::InputError("--vary", 0,
                             "the grid has more than " + std::to_string(kMaxSweepRows) + " rows");
      p.rows *= static_cast<std::size_t>(v.points);
    }
  }
  // What defines the rows: the scenario's text (not its name or path, which may differ between
  // the machines of a job array), the controllers, --set, --vary, the mode and the seed.
  Json def;
  def["scenario_fnv1a"] = fnv1a_hex(scenario_text(spec.scenario));
  def["controllers"] = Json::array();
  for (auto c : spec.controllers) def["controllers"].push_back(to_string(c));
  def["set"] = spec.sets;
  def["vary"] = Json::array();
  for (const auto& v : spec.vary) {
    Json j{{"key", v.key}, {"lo", v.lo}, {"hi", v.hi}};
    if (v.points) j["n"] = v.points;
    def["vary"].push_back(j);
  }
  def["samples"] = spec.samples;
  def["seed"] = spec.seed;
  def["rows"] = p.rows;
  p.fingerprint = fnv1a_hex(def.dump());
  Json header{{"amlfc_sweep", kFormatVersion}, {"fingerprint", p.fingerprint}, {"scenario", p.base.name}};
  for (auto it = def.begin(); it != def.end(); ++it) header[it.key()] = it.value();
  p.header = header.dump();
  return p;
}

RowPoint row_point(const SweepPlan& plan, std::size_t row) {
  RowPoint pt;
  SplitMix64 g{mix64(mix64(plan.spec.seed) ^ static_cast<std::uint64_t>(row))};
  pt.seed = g.next() >> 11;
  const auto& vary = plan.spec.vary;
  pt.values.resize(vary.size());
  if (plan.spec.samples > 0) {
    for (std::size_t k = 0; k < vary.size(); ++k) {
      const double u = static_cast<double>(g.next() >> 11) * 0x1.0p-53;
      pt.values[k] = vary[k].lo + (vary[k].hi - vary[k].lo) * u;
    }
  } else {
    std::size_t rest = row;
    for (std::size_t k = vary.size(); k-- > 0;) {
      const auto n = static_cast<std::size_t>(vary[k].points);
      const std::size_t i = rest % n;
      rest /= n;
      pt.values[k] = n == 1       ? vary[k].lo
                     : i + 1 == n ? vary[k].hi
                                  : vary[k].lo + (vary[k].hi - vary[k].lo) * static_cast<double>(i) /
                                                     static_cast<double>(n - 1);
    }
  }
  return pt;
}

Scenario row_scenario(const SweepPlan& plan, std::size_t row) {
  const RowPoint pt = row_point(plan, row);
  Scenario s = plan.base;
  if (!plan.seed_pinned) s.seed = pt.seed;
  // apply_override checks the whole scenario after each key, so a pair such as beta_init and
  // beta_max can be refused halfway through a valid row. Keys refused that way are applied again
  // once the others are in, until none is left or none goes in.
  std::vector<std::size_t> pending(plan.spec.vary.size());
  for (std::size_t k = 0; k < pending.size(); ++k) pending[k] = k;
  std::string last;
  while (!pending.empty()) {
    std::vector<std::size_t> refused;
    for (const std::size_t k : pending) {
      const VaryRange& v = plan.spec.vary[k];
      const std::string a = assignment(v, pt.values[k]);
      try {
        apply_override(s, a);
      } catch (const io::InputError& e) {
        std::string why;
        if (key_error(e, a, &why))
          throw io::InputError("--vary " + v.text, 0, row_context(plan, row, pt) + ": " + why);
        refused.push_back(k);
        last = e.what();
      }
    }
    if (refused.size() == pending.size())
      throw io::InputError("--vary " + plan.spec.vary[refused.front()].text, 0,
                           row_context(plan, row, pt) + ": " + last);
    pending = refused;
  }
  return s;
}

std::vector<std::size_t> shard_rows(const SweepPlan& plan, Shard shard) {
  std::vector<std::size_t> rows;
  for (std::size_t r = shard.index; r < plan.rows; r += shard.count) rows.push_back(r);
  return rows;
}

void check_rows(const SweepPlan& plan, std::span<const std::size_t> rows) {
  for (const std::size_t r : rows) (void)row_scenario(plan, r);
}

std::string row_line(const SweepPlan& plan, std::size_t row) {
  const Scenario s = row_scenario(plan, row);
  const RowPoint pt = row_point(plan, row);
  Json j{{"row", row}, {"sweep", plan.fingerprint}, {"seed", s.seed}};
  j["params"] = Json::object();
  for (std::size_t k = 0; k < plan.spec.vary.size(); ++k) j["params"][plan.spec.vary[k].key] = pt.values[k];
  j["results"] = Json::object();
  for (const auto c : plan.spec.controllers)
    j["results"][to_string(c)] = metrics_json(run(s, c, false).metrics);
  return j.dump();
}

void run_rows(const SweepPlan& plan, std::span<const std::size_t> rows, unsigned threads,
              const std::function<void(std::size_t, const std::string&)>& done) {
  if (rows.empty()) return;
  threads = std::clamp<unsigned>(threads, 1, static_cast<unsigned>(std::min<std::size_t>(rows.size(), 4096)));
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex; // serialises `done` and guards `error`
  std::exception_ptr error;
  auto work = [&] {
    while (!stop.load()) {
      const std::size_t i = next.fetch_add(1);
      if (i >= rows.size()) return;
      std::string line;
      try {
        line = row_line(plan, rows[i]);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        stop = true;
        return;
      }
      // `stop` is set before the lock is released, so no row reaches `done` after a failed one.
      const std::lock_guard<std::mutex> lock(mutex);
      if (stop) return;
      try {
        done(rows[i], line);
      } catch (...) {
        if (!error) error = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work(); // the calling thread is one of the workers
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

SweepFile parse_sweep_file(const std::string& text, const std::string& path) {
  SweepFile f;
  f.path = path;
  const auto last_newline = text.rfind('\n');
  f.kept_bytes = last_newline == std::string::npos ? 0 : last_newline + 1;
  f.dropped_tail = f.kept_bytes < text.size();
  int line_no = 0;
  for (std::size_t start = 0; start < f.kept_bytes;) {
    const std::size_t end = text.find('\n', start);
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    Json j;
    try {
      j = Json::parse(line);
    } catch (const Json::exception&) {
      throw io::InputError(path, line_no,
                           line_no == 1 ? "not an amlfc sweep file: the first line is not JSON"
                                        : "a corrupt line (not JSON); only a truncated last line is dropped");
    }
    if (line_no == 1) {
      if (!j.is_object() || !j.contains("amlfc_sweep") || !j["fingerprint"].is_string() ||
          !j["rows"].is_number_unsigned() || !j["controllers"].is_array())
        throw io::InputError(path, 1, "not an amlfc sweep file: the first line is not a sweep header");
      if (j["amlfc_sweep"] != kFormatVersion)
        throw io::InputError(path, 1,
                             "sweep format " + j["amlfc_sweep"].dump() + ", this amlfc reads " +
                                 std::to_string(kFormatVersion));
      f.header = line;
      f.fingerprint = j["fingerprint"].get<std::string>();
      f.total_rows = j["rows"].get<std::size_t>();
      for (const auto& c : j["controllers"]) {
        if (!c.is_string()) throw io::InputError(path, 1, "the header's controllers are not names");
        f.controllers.push_back(c.get<std::string>());
      }
      continue;
    }
    if (!j.is_object() || !j["row"].is_number_unsigned() || !j["sweep"].is_string() ||
        !j["results"].is_object())
      throw io::InputError(path, line_no, "a corrupt line: not a sweep row");
    if (j["sweep"] != f.fingerprint)
      throw io::InputError(path, line_no,
                           "a row of another sweep (" + j["sweep"].get<std::string>() + ", the header's is " +
                               f.fingerprint + ")");
    const auto row = j["row"].get<std::size_t>();
    if (row >= f.total_rows)
      throw io::InputError(path, line_no,
                           "row " + std::to_string(row) + " is outside the sweep's " +
                               std::to_string(f.total_rows) + " rows");
    for (const auto& c : f.controllers) {
      const auto it = j["results"].find(c);
      if (it == j["results"].end() || !it->is_object() || !(*it)["fell"].is_boolean() ||
          !((*it)["rmse_deg"].is_number() || (*it)["rmse_deg"].is_null()))
        throw io::InputError(path, line_no, "row " + std::to_string(row) + " lacks the results of " + c);
    }
    const auto [it, fresh] = f.rows.emplace(row, line);
    if (fresh) {
      f.line_of[row] = line_no;
    } else if (it->second == line) {
      ++f.duplicates;
    } else {
      throw io::InputError(path, line_no,
                           "row " + std::to_string(row) + " differs from its copy on line " +
                               std::to_string(f.line_of[row]));
    }
  }
  return f;
}

MergeResult merge_sweep_files(const std::vector<SweepFile>& files) {
  MergeResult m;
  if (files.empty()) return m;
  std::map<std::size_t, std::pair<const std::string*, const SweepFile*>> rows;
  for (const auto& f : files) {
    if (f.header.empty()) throw io::InputError(f.path, 0, "empty: not a sweep file");
    if (f.fingerprint != files.front().fingerprint)
      throw io::InputError(f.path, 1,
                           "a different sweep from " + files.front().path + " (fingerprint " + f.fingerprint +
                               ", not " + files.front().fingerprint + "): refusing to mix them");
    m.duplicates += f.duplicates;
    m.dropped_tails += f.dropped_tail;
    for (const auto& [row, line] : f.rows) {
      const auto [it, fresh] = rows.emplace(row, std::make_pair(&line, &f));
      if (fresh) continue;
      if (*it->second.first != line)
        throw io::InputError(f.path, f.line_of.at(row),
                             "row " + std::to_string(row) + " differs from its copy in " +
                                 it->second.second->path + ":" +
                                 std::to_string(it->second.second->line_of.at(row)));
      ++m.duplicates;
    }
  }
  m.text = files.front().header + "\n";
  for (const auto& [row, entry] : rows) m.text += *entry.first + "\n";
  m.rows = rows.size();
  m.total_rows = files.front().total_rows;
  return m;
}

double percentile(std::span<const double> sorted, double p) {
  if (sorted.empty()) return kNaN;
  const double pos = p / 100 * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - static_cast<double>(lo));
}

SweepSummary summarize(const SweepFile& file) {
  SweepSummary s;
  if (file.header.empty()) throw io::InputError(file.path, 0, "empty: not a sweep file");
  const Json h = Json::parse(file.header);
  s.scenario = h.value("scenario", "?");
  s.fingerprint = file.fingerprint;
  s.mode = h.value("samples", 0) > 0 ? "monte carlo" : "grid";
  s.rows = file.rows.size();
  s.total_rows = file.total_rows;
  std::vector<std::vector<double>> rmse(file.controllers.size());
  s.controllers.resize(file.controllers.size());
  for (std::size_t c = 0; c < file.controllers.size(); ++c) s.controllers[c].controller = file.controllers[c];
  for (const auto& [row, line] : file.rows) {
    const Json j = Json::parse(line);
    for (std::size_t c = 0; c < file.controllers.size(); ++c) {
      const auto& r = j["results"][file.controllers[c]];
      auto& cs = s.controllers[c];
      ++cs.runs;
      if (r["fell"].get<bool>()) {
        ++cs.falls;
      } else if (r["rmse_deg"].is_number()) {
        rmse[c].push_back(r["rmse_deg"].get<double>());
      }
    }
  }
  for (std::size_t c = 0; c < s.controllers.size(); ++c) {
    auto& v = rmse[c];
    std::sort(v.begin(), v.end());
    auto& cs = s.controllers[c];
    cs.upright = v.size();
    cs.p5 = percentile(v, 5);
    cs.p50 = percentile(v, 50);
    cs.p95 = percentile(v, 95);
    cs.max = v.empty() ? kNaN : v.back();
  }
  return s;
}

std::string summary_text(const SweepSummary& s) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "sweep %s: scenario %s, %s, %zu of %zu rows\n", s.fingerprint.c_str(),
                s.scenario.c_str(), s.mode.c_str(), s.rows, s.total_rows);
  std::string out = buf;
  std::snprintf(buf, sizeof buf, "%-10s %8s %7s %10s %14s %10s %10s %10s\n", "controller", "runs", "falls",
                "fall rate", "RMSE p5 [deg]", "p50 [deg]", "p95 [deg]", "max [deg]");
  out += buf;
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, std::isfinite(v) ? "%.4f" : "-", v);
    return std::string(b);
  };
  for (const auto& c : s.controllers) {
    const double rate = c.runs ? 100.0 * static_cast<double>(c.falls) / static_cast<double>(c.runs) : kNaN;
    char pct[32];
    std::snprintf(pct, sizeof pct, std::isfinite(rate) ? "%.1f %%" : "-", rate);
    std::snprintf(buf, sizeof buf, "%-10s %8zu %7zu %10s %14s %10s %10s %10s\n", c.controller.c_str(), c.runs,
                  c.falls, pct, num(c.p5).c_str(), num(c.p50).c_str(), num(c.p95).c_str(),
                  num(c.max).c_str());
    out += buf;
  }
  out += "RMSE (eq. 23) over the runs that stayed upright; percentiles linear between ranks.\n";
  if (s.rows < s.total_rows)
    out += "incomplete: " + std::to_string(s.total_rows - s.rows) + " rows are missing\n";
  return out;
}

std::string summary_json(const SweepSummary& s) {
  auto num = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  Json j{{"fingerprint", s.fingerprint},
         {"scenario", s.scenario},
         {"mode", s.mode},
         {"rows", s.rows},
         {"total_rows", s.total_rows}};
  j["controllers"] = Json::object();
  for (const auto& c : s.controllers) {
    const double rate = c.runs ? static_cast<double>(c.falls) / static_cast<double>(c.runs) : kNaN;
    j["controllers"][c.controller] = Json{
        {"runs", c.runs},
        {"falls", c.falls},
        {"fall_rate", num(rate)},
        {"upright", c.upright},
        {"rmse_deg", Json{{"p5", num(c.p5)}, {"p50", num(c.p50)}, {"p95", num(c.p95)}, {"max", num(c.max)}}}};
  }
  return j.dump();
}

std::string progress_text(std::size_t done, std::size_t total, std::size_t runs_per_row, double elapsed_s,
                          bool bar) {
  const double runs = static_cast<double>(done * runs_per_row);
  const double rate = elapsed_s > 0 && done > 0 ? runs / elapsed_s : kNaN;
  const double eta = std::isfinite(rate) ? static_cast<double>((total - done) * runs_per_row) / rate : kNaN;
  char rate_text[32];
  std::snprintf(rate_text, sizeof rate_text, std::isfinite(rate) ? "%.0f runs/s" : "- runs/s", rate);
  const int pct = total ? static_cast<int>(100 * done / total) : 100;
  char buf[200];
  if (bar) {
    constexpr int kWidth = 24;
    const int filled = total ? static_cast<int>(static_cast<double>(kWidth) * static_cast<double>(done) /
                                                static_cast<double>(total))
                             : kWidth;
    const std::string b = std::string(static_cast<std::size_t>(filled), '#') +
                          std::string(static_cast<std::size_t>(kWidth - filled), '.');
    std::snprintf(buf, sizeof buf, "[%s] %3d %% %zu/%zu rows  %s  elapsed %s  ETA %s", b.c_str(), pct, done,
                  total, rate_text, format_duration(elapsed_s).c_str(), format_duration(eta).c_str());
  } else {
    std::snprintf(buf, sizeof buf, "sweep: %zu/%zu rows (%d %%), %s, elapsed %s, ETA %s", done, total, pct,
                  rate_text, format_duration(elapsed_s).c_str(), format_duration(eta).c_str());
  }
  return buf;
}

} // namespace amlfc::sim
