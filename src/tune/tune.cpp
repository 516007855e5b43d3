// SPDX-License-Identifier: Apache-2.0
#include "tune/tune.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "sim/runner.hpp"
#include "sim/scenario.hpp"

namespace amlfc::tune {

template <std::size_t N>
NelderMeadResult<N> nelder_mead(const std::function<double(const std::array<double, N>&)>& f,
                                std::array<double, N> x0, std::array<double, N> step, int max_evals,
                                double f_tol) {
  using Point = std::array<double, N>;
  std::array<Point, N + 1> p;
  std::array<double, N + 1> v;
  int evals = 0;
  auto eval = [&](const Point& x) {
    ++evals;
    return f(x);
  };
  p[0] = x0;
  for (std::size_t i = 0; i < N; ++i) {
    p[i + 1] = x0;
    p[i + 1][i] += step[i];
  }
  for (std::size_t i = 0; i <= N; ++i) v[i] = eval(p[i]);
  auto along = [](const Point& from, const Point& to, double t) { // from + t (to - from)
    Point r;
    for (std::size_t k = 0; k < N; ++k) r[k] = from[k] + t * (to[k] - from[k]);
    return r;
  };
  while (evals < max_evals) {
    std::array<std::size_t, N + 1> order;
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return v[a] < v[b]; });
    const std::size_t best = order[0], worst = order[N], second = order[N - 1];
    if (v[worst] - v[best] < f_tol) break;
    Point centroid{};
    for (std::size_t i = 0; i <= N; ++i)
      if (i != worst)
        for (std::size_t k = 0; k < N; ++k) centroid[k] += p[i][k] / N;
    const Point refl = along(centroid, p[worst], -1);
    const double fr = eval(refl);
    if (fr < v[best]) {
      const Point exp = along(centroid, p[worst], -2);
      const double fe = eval(exp);
      p[worst] = fe < fr ? exp : refl;
      v[worst] = std::min(fe, fr);
    } else if (fr < v[second]) {
      p[worst] = refl;
      v[worst] = fr;
    } else {
      const Point con = fr < v[worst] ? along(centroid, refl, 0.5) : along(centroid, p[worst], 0.5);
      const double fc = eval(con);
      if (fc < std::min(fr, v[worst])) {
        p[worst] = con;
        v[worst] = fc;
      } else { // shrink toward the best
        for (std::size_t i = 0; i <= N; ++i)
          if (i != best) {
            p[i] = along(p[best], p[i], 0.5);
            v[i] = eval(p[i]);
          }
      }
    }
  }
  const auto it = std::min_element(v.begin(), v.end());
  return {p[static_cast<std::size_t>(it - v.begin())], *it, evals};
}

template NelderMeadResult<2> nelder_mead<2>(const std::function<double(const std::array<double, 2>&)>&,
                                            std::array<double, 2>, std::array<double, 2>, int, double);
template NelderMeadResult<3> nelder_mead<3>(const std::function<double(const std::array<double, 3>&)>&,
                                            std::array<double, 3>, std::array<double, 3>, int, double);

double pid_run_cost(const sim::Metrics& m, const PidCost& c) {
  if (m.fell) return 100.0;
  double cost = m.rmse_deg + c.ripple_weight_deg_per_a * std::max(0.0, m.current_ripple_a - c.ripple_free_a);
  if (m.riding && std::isfinite(m.ride.peak_motor_temp_c)) // NaN without the thermal model: no term
    cost += c.heat_weight_deg_per_c * std::max(0.0, m.ride.peak_motor_temp_c - c.heat_free_c);
  return cost;
}

PidTuning tune_pid(const std::vector<std::string>& scenarios, int max_evals, const PidCost& weights,
                   const core::PidParams<double>& start) {
  std::vector<sim::Scenario> loaded;
  for (const auto& s : scenarios) loaded.push_back(sim::load_scenario(s));
  auto gains = [](const std::array<double, 3>& x) {
    core::PidParams<double> p;
    p.kp = std::max(0.0, x[0]); // the simplex may step below 0: evaluate at the bound
    p.ki = std::max(0.0, x[1]);
    p.kd = std::max(0.0, x[2]);
    return p;
  };
  auto cost = [&](const std::array<double, 3>& x) {
    double sum = 0;
    for (auto s : loaded) {
      s.pid = gains(x);
      sum += pid_run_cost(sim::run(s, sim::ControllerKind::pid, false).metrics, weights);
    }
    return sum / static_cast<double>(loaded.size());
  };
  const auto r = nelder_mead<3>(cost, {start.kp, start.ki, start.kd}, {0.1, 0.05, 0.1}, max_evals, 1e-5);
  return {gains(r.x), r.f, r.evaluations};
}

std::string pid_tuning_toml(const PidTuning& t, const std::vector<std::string>& scenarios,
                            const std::string& command) {
  std::string list;
  for (const auto& s : scenarios) list += (list.empty() ? "" : ", ") + s;
  char buf[640];
  std::snprintf(
      buf, sizeof buf,
      "# PID gains tuned for the lowest mean cost (RMSE, eq. 23, + ripple and heat terms) over: %s\n"
      "# Made by: %s\n"
      "# Mean cost %.4f deg after %d evaluations (Nelder-Mead from the gains of --start).\n"
      "[pid]\nkp = %.6g\nki = %.6g\nkd = %.6g\n",
      list.c_str(), command.c_str(), t.mean_rmse_deg, t.evaluations, t.pid.kp, t.pid.ki, t.pid.kd);
  return buf;
}

} // namespace amlfc::tune
