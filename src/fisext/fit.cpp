// AMLFC's form fitted to any two-input controller by least squares (fit.hpp).
#include "fisext/fit.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "io/io.hpp"

namespace amlfc::fisext {
namespace {

/// n means evenly over [lo, hi], widths 0.6 x the spacing (docs/CONTROLLER.md, default sets).
fis::Input sets(const Range& r, std::size_t n, const std::string& name, const char* prefix) {
  fis::Input in;
  in.name = name;
  in.range_lo = r.lo;
  in.range_hi = r.hi;
  const double step = (r.hi - r.lo) / static_cast<double>(n - 1);
  for (std::size_t k = 0; k < n; ++k) {
    const double width = 0.6 * step; // v of eq. 2; the .fis gaussmf takes sigma = v / sqrt(2)
    in.mfs.push_back(
        {prefix + std::to_string(k + 1), width / std::sqrt(2.0), r.lo + step * static_cast<double>(k)});
  }
  in.mfs.back().center = r.hi; // exactly the range's end, whatever the rounding of the steps
  return in;
}

/// The normalised strengths phi_k of eq. 4 at (x1, x2), cell k = i n_de + j.
void strengths(const fis::Input& a, const fis::Input& b, double x1, double x2, double* phi) {
  std::vector<double> ma(a.mfs.size()), mb(b.mfs.size());
  auto member = [](const fis::GaussMf& mf, double x) {
    const double d = (x - mf.center) / mf.sigma;
    return std::exp(-0.5 * d * d); // MATLAB's gaussmf: exp(-(x - c)^2 / (2 sigma^2)) = eq. 2
  };
  for (std::size_t i = 0; i < ma.size(); ++i) ma[i] = member(a.mfs[i], x1);
  for (std::size_t j = 0; j < mb.size(); ++j) mb[j] = member(b.mfs[j], x2);
  double sum = 0;
  for (std::size_t i = 0; i < ma.size(); ++i)
    for (std::size_t j = 0; j < mb.size(); ++j) sum += phi[i * mb.size() + j] = ma[i] * mb[j];
  for (std::size_t k = 0; k < ma.size() * mb.size(); ++k) phi[k] /= sum;
}

double grid_at(const Range& r, std::size_t i, std::size_t n) {
  return i + 1 == n ? r.hi : r.lo + (r.hi - r.lo) * static_cast<double>(i) / static_cast<double>(n - 1);
}

} // namespace

FitResult fit(System& sys, std::size_t n_e, std::size_t n_de, std::size_t fit_points) {
  for (std::size_t n : {n_e, n_de})
    if (n < fis::kMinSets || n > fis::kMaxSets)
      throw io::InputError(sys.file(), 0,
                           "--sets: " + std::to_string(n) + " sets per input; AMLFC's form takes " +
                               std::to_string(fis::kMinSets) + " to " + std::to_string(fis::kMaxSets));
  FitResult res;
  fis::FisModel& m = res.model;
  m.name = "fit";
  m.e = sets(sys.input(0), n_e, sys.input_name(0), "E");
  m.de = sets(sys.input(1), n_de, sys.input_name(1), "DE");
  const std::size_t cells = n_e * n_de;

  std::vector<double> rows, targets;
  std::vector<double> phi(cells);
  for (std::size_t i = 0; i < fit_points; ++i)
    for (std::size_t j = 0; j < fit_points; ++j) {
      const double x1 = grid_at(sys.input(0), i, fit_points), x2 = grid_at(sys.input(1), j, fit_points);
      const double u = sys.eval(x1, x2);
      if (!std::isfinite(u)) {
        ++res.skipped;
        continue;
      }
      strengths(m.e, m.de, x1, x2, phi.data());
      rows.insert(rows.end(), phi.begin(), phi.end());
      targets.push_back(u);
    }
  if (targets.size() < 4 * cells)
    throw io::InputError(sys.file(), 0,
                         "the file gives an output at " + std::to_string(targets.size()) + " of " +
                             std::to_string(fit_points * fit_points) + " grid points: too few to fit " +
                             std::to_string(cells) + " singletons");
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> a(
      rows.data(), static_cast<Eigen::Index>(targets.size()), static_cast<Eigen::Index>(cells));
  const Eigen::Map<const Eigen::VectorXd> y(targets.data(), static_cast<Eigen::Index>(targets.size()));
  const Eigen::VectorXd z = a.colPivHouseholderQr().solve(y);

  m.u.name = sys.output_name();
  m.u.range_lo = std::min(sys.output().lo, z.minCoeff());
  m.u.range_hi = std::max(sys.output().hi, z.maxCoeff());
  for (std::size_t i = 0; i < n_e; ++i)
    for (std::size_t j = 0; j < n_de; ++j) {
      const std::size_t k = i * n_de + j;
      m.u.mfs.push_back(
          {"U" + std::to_string(i + 1) + "_" + std::to_string(j + 1), z[static_cast<Eigen::Index>(k)]});
      m.rules.push_back({static_cast<int>(i + 1), static_cast<int>(j + 1), static_cast<int>(k + 1), 1.0});
    }

  // The errors on the fit points and the midpoints between them.
  const fis::Evaluator fitted(m);
  const std::size_t check = 2 * fit_points - 1;
  double sum2 = 0;
  for (std::size_t i = 0; i < check; ++i)
    for (std::size_t j = 0; j < check; ++j) {
      const double x1 = grid_at(sys.input(0), i, check), x2 = grid_at(sys.input(1), j, check);
      const double u = sys.eval(x1, x2);
      if (!std::isfinite(u)) {
        ++res.skipped;
        continue;
      }
      const double err = std::abs(fitted(x1, x2).u - u);
      sum2 += err * err;
      ++res.points;
      if (err > res.max_abs) {
        res.max_abs = err;
        res.worst_x1 = x1;
        res.worst_x2 = x2;
      }
    }
  res.rms = std::sqrt(sum2 / static_cast<double>(std::max<std::size_t>(1, res.points)));
  return res;
}

} // namespace amlfc::fisext
