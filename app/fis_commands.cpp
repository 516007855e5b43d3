// amlfc fis export | eval | convert | fit: MATLAB .fis and FuzzyLite .fll files of the fuzzy system.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "amlfc/core/fuzzy_system.hpp"
#include "commands.hpp"
#include "fis/fis.hpp"
#include "fisext/fisext.hpp"
#include "fisext/fit.hpp"
#include "io/io.hpp"

namespace amlfc::app {
namespace {

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// The file's model, or the built-in default controller when no file is named.
fis::FisModel load_model(const std::string& file) {
  if (file.empty()) return fis::to_model(core::default_system<double>(), "amlfc_default");
  return fis::read_fis(file);
}

double parse_option(const std::string& name, const std::string& text) {
  double v = 0;
  if (!io::parse_finite(text, v))
    throw io::InputError("--" + name, 0, "'" + text + "' is not a finite number");
  return v;
}

void add_export(CLI::App& fis) {
  struct Opts {
    std::string out = "-", format, preset = "default";
  };
  auto o = std::make_shared<Opts>();
  auto* cmd =
      fis.add_subcommand("export", "Write the built-in controller as a MATLAB .fis (or .fll) file.\n"
                                   "Inputs e [deg] and de [deg/s], Gaussian sets, Table 1, U in [-1, 1].");
  cmd->add_option("--out", o->out, "Output file; '-' for standard output")
      ->type_name("FILE")
      ->capture_default_str();
  cmd->add_option("--format", o->format, "fis or fll (default: from the --out extension, else fis)")
      ->type_name("FORMAT")
      ->check(CLI::IsMember({"fis", "fll"}));
  cmd->add_option("--preset", o->preset,
                  "default (widths 1.5 deg, 6 deg/s) or paper-widths (the paper's printed 0.02)")
      ->type_name("NAME")
      ->check(CLI::IsMember({"default", "paper-widths"}))
      ->capture_default_str();
  cmd->callback([o] {
    const auto sys =
        o->preset == "default" ? core::default_system<double>() : core::paper_printed_widths_system<double>();
    const auto model = fis::to_model(sys, o->preset == "default" ? "amlfc_default" : "amlfc_paper_widths");
    std::string format = o->format;
    if (format.empty())
      format = o->out.size() > 4 && o->out.substr(o->out.size() - 4) == ".fll" ? "fll" : "fis";
    io::write_atomic(o->out, format == "fll" ? fis::write_fll(model) : fis::write_fis(model));
  });
}

void add_eval(CLI::App& fis) {
  struct Opts {
    std::string file, e, de, csv, out = "-", path = "grid";
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = fis.add_subcommand(
      "eval", "Evaluate U of a .fis file (or of the built-in controller) at given inputs.\n"
              "Inputs are clamped into each input's Range first (Algorithm 3, step 1).");
  cmd->add_option("FILE", o->file, "MATLAB .fis file; omitted: the built-in default controller")
      ->type_name("FILE");
  auto* e = cmd->add_option("--e", o->e, "Angle error e [deg]")->type_name("DEG");
  auto* de = cmd->add_option("--de", o->de, "Angle-error rate de [deg/s]")->type_name("DPS");
  auto* csv = cmd->add_option("--csv", o->csv,
                              "CSV of rows 'e,de' ([deg], [deg/s]; header optional); prints 'e,de,u'")
                  ->type_name("FILE");
  e->needs(de);
  de->needs(e);
  csv->excludes(e)->excludes(de);
  cmd->add_option("--out", o->out, "With --csv: output file; '-' for standard output")
      ->type_name("FILE")
      ->capture_default_str();
  cmd->add_option("--path", o->path, "grid: all rules (eq. 4); cell: Algorithm 3's active 2x2 cell")
      ->type_name("PATH")
      ->check(CLI::IsMember({"grid", "cell"}))
      ->capture_default_str();
  cmd->callback([o] {
    if (o->csv.empty() && o->e.empty())
      throw io::InputError("amlfc fis eval", 0, "give --e DEG --de DPS, or --csv FILE");
    const fis::Evaluator eval(load_model(o->file));
    const auto path = o->path == "cell" ? core::Path::active_cell : core::Path::full_grid;
    const std::string name = o->file.empty() ? "built-in controller" : o->file;
    if (o->csv.empty()) {
      const double e_deg = parse_option("e", o->e), de_dps = parse_option("de", o->de);
      const auto r = eval(e_deg, de_dps, path);
      if (r.status != core::Status::ok)
        throw io::InputError(name, 0, std::string("cannot evaluate: ") + core::to_string(r.status));
      std::printf("%s\n", format_number(r.u).c_str());
      return;
    }
    // Everything is computed before anything is written: no partial output on error. All rows
    // at once: the full grid runs vectorised across them (fis::Evaluator::evaluate_batch).
    const auto rows = io::read_numeric_csv(o->csv, 2);
    std::vector<double> e_deg(rows.size()), de_dps(rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k) e_deg[k] = rows[k][0], de_dps[k] = rows[k][1];
    std::vector<fis::Evaluation> v(rows.size());
    eval.evaluate_batch(e_deg.data(), de_dps.data(), rows.size(), v.data(), path);
    std::string text = "e,de,u\n";
    for (std::size_t k = 0; k < rows.size(); ++k) {
      if (v[k].status != core::Status::ok)
        throw io::InputError(o->csv, 0, "row " + std::to_string(k + 1) + ": " + core::to_string(v[k].status));
      text += format_number(e_deg[k]) + "," + format_number(de_dps[k]) + "," + format_number(v[k].u) + "\n";
    }
    io::write_atomic(o->out, text);
  });
}

void add_convert(CLI::App& fis) {
  struct Opts {
    std::string in, to, out = "-";
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = fis.add_subcommand("convert",
                                 "Convert a MATLAB .fis file to FuzzyLite Language (.fll) or back to .fis.");
  cmd->add_option("IN", o->in, "MATLAB .fis file")->required()->type_name("FILE");
  cmd->add_option("--to", o->to, "Target format: fll or fis")
      ->required()
      ->type_name("FORMAT")
      ->check(CLI::IsMember({"fll", "fis"}));
  cmd->add_option("--out", o->out, "Output file; '-' for standard output")
      ->type_name("FILE")
      ->capture_default_str();
  cmd->callback([o] {
    const auto model = fis::read_fis(o->in);
    fis::Evaluator check(model); // refuse what we could not evaluate before writing anything
    io::write_atomic(o->out, o->to == "fll" ? fis::write_fll(model) : fis::write_fis(model));
  });
}

/// "NxM": the sets per input of fis fit.
std::pair<std::size_t, std::size_t> parse_sets(const std::string& text) {
  unsigned a = 0, b = 0;
  char x = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%u%c%u%c", &a, &x, &b, &rest) != 3 || x != 'x')
    throw io::InputError("--sets", 0, "'" + text + "' is not N x M sets per input, e.g. 5x5");
  return {a, b};
}

void add_fit(CLI::App& fis) {
  struct Opts {
    std::string in, out, sets = "5x5";
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = fis.add_subcommand(
      "fit", "Fit AMLFC's form (Gaussian sets, singleton outputs) to any 2-input, 1-output .fis or .fll\n"
             "that fuzzylite reads, by least squares over its input ranges, and print the RMS and\n"
             "maximum error. The result is a .fis that AMLFC starts from ([controller] initial).");
  cmd->add_option("IN", o->in, "A .fis or .fll file (fuzzylite reads it)")->required()->type_name("FILE");
  cmd->add_option("--out", o->out, "The fitted system: OUT.fis (MATLAB) or OUT.fll")->required()->type_name("FILE");
  cmd->add_option("--sets", o->sets, "Gaussian sets of input 1 x input 2 (2..9 each); AMLFC runs 5x5")
      ->type_name("NxM")
      ->capture_default_str();
  cmd->callback([o] {
    const auto [n_e, n_de] = parse_sets(o->sets);
    auto sys = fisext::System::load(o->in);
    const auto r = fisext::fit(sys, n_e, n_de);
    const std::string text = o->out.ends_with(".fll") ? fis::write_fll(r.model) : fis::write_fis(r.model);
    io::write_atomic(o->out, text);
    const auto range = sys.output();
    std::printf("amlfc fis fit: %s (%s) with %zux%zu Gaussian sets: %zu singletons on %s\n", o->in.c_str(),
                sys.type().c_str(), n_e, n_de, n_e * n_de, o->out.c_str());
    std::printf("  RMS error %.3g, max error %.3g of %s (in its unit; range %g..%g), the max at %s = %g, %s = %g\n",
                r.rms,
                r.max_abs, sys.output_name().c_str(), range.lo, range.hi, sys.input_name(0).c_str(), r.worst_x1,
                sys.input_name(1).c_str(), r.worst_x2);
    std::printf("  over %zu check points (the fit grid and its midpoints)", r.points);
    if (r.skipped) std::printf("; %zu points where the file has no output left out", r.skipped);
    std::printf("\n");
  });
}

} // namespace

void add_fis_commands(CLI::App& root) {
  auto* fis = root.add_subcommand(
      "fis", "Read, write and evaluate fuzzy systems as MATLAB .fis / FuzzyLite .fll files.");
  fis->require_subcommand(1);
  add_export(*fis);
  add_eval(*fis);
  add_convert(*fis);
  add_fit(*fis);
}

} // namespace amlfc::app
