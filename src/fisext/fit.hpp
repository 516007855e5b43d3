#pragma once
/// From any two-input controller to AMLFC's form (`amlfc fis fit`): Gaussian sets and singleton
/// outputs (a zero-order Takagi-Sugeno system, docs/CONTROLLER.md) fitted by linear least squares
/// to what fuzzylite computes for the file. Host-only.
///
/// The sets are placed as the default system's are: n means evenly over each input's declared
/// range, from its low end to its high end, widths 0.6 x the spacing (neighbours cross near 0.5);
/// one rule per cell with weight 1. With the sets fixed, U is linear in the n_e x n_de singletons
/// (eq. 4: U = sum_k phi_k u_k, phi_k the normalised strengths), so they solve a least-squares
/// problem on a grid of points over the ranges (Eigen's column-pivoting QR). Points where the file
/// has no output (no rule fires) are left out and counted.

#include <cstddef>

#include "fis/fis.hpp"
#include "fisext/fisext.hpp"

namespace amlfc::fisext {

struct FitResult {
  fis::FisModel model; // AMLFC's form: read back by fis::read_fis, usable as AMLFC's initial system
  double rms = 0;      // [output's unit] RMS of fitted - file's U on the check grid
  double max_abs = 0;  // [output's unit] largest |fitted - file's U| there
  double worst_x1 = 0, worst_x2 = 0; // where
  std::size_t points = 0;            // points of the check grid with an output
  std::size_t skipped = 0;           // points of the fit and check grids where the file has none
};

/// Fits n_e x n_de sets (fis::kMinSets..kMaxSets each) on a fit_points x fit_points grid; the errors
/// are measured on a grid of 2 fit_points - 1 per input (the fit points and the midpoints between
/// them). Throws io::InputError(sys.file(), 0, ...) if the set counts are out of range or the file
/// gives no output at too many points to fit.
FitResult fit(System& sys, std::size_t n_e, std::size_t n_de, std::size_t fit_points = 101);

} // namespace amlfc::fisext
