#include "studies/pointing.hpp"

#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

#include "analysis/frequency_response.hpp"
#include "model/units.hpp"
#include "studies/linearize.hpp"

namespace antservo::studies {

SpectralPointing spectral_pointing(const multibody::AxisMachine& machine, const wind::GustSpec& gust, const wind::GustSeries& series) {
  const MachineLinearization L = linearize_machine(machine, 0.0, {});
  const auto& st = machine.state_table();
  const auto& ax = machine.parameters().axis;
  const Eigen::Index n = L.A.rows();
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2, n);  // encoder angle, RF-axis angle (motor rad)
  auto column = [&](const std::string& name) -> Eigen::Index {
    for (std::size_t i = 0; i < st.size(); ++i)
      if (st[i].name == name) return static_cast<Eigen::Index>(i);
    throw std::logic_error("spectral_pointing: no state '" + name + "'");
  };
  C(0, column("q bullgear")) += 1.0;
  if (ax.has_alidade) C(0, column("q alidade 1")) -= 1.0;
  C(1, column("q bullgear")) += ax.a0;
  for (int i = 0; i < ax.modes; ++i) C(1, column("q mode " + std::to_string(i + 1))) += ax.a[static_cast<std::size_t>(i)];
  const analysis::FrequencyResponse fr(L.A, L.B_wind, C);
  const double N = machine.parameters().gear_ratio, to_mdeg = units::kRadToMdeg / N;
  SpectralPointing out;
  // the static response (at 1e-4 rad/s: the bookkeeping integrators the wind reaches
  // are invisible at the angles but singular at s = 0)
  std::complex<double> h0[2];
  fr.evaluate(1e-4, h0);
  out.encoder_mean_mdeg = -std::real(h0[0]) * gust.mean / N * to_mdeg;
  out.rf_mean_mdeg = -std::real(h0[1]) * gust.mean / N * to_mdeg;
  std::vector<double> omega;
  for (long k = 1;; ++k) {
    const double f = static_cast<double>(k) * series.df;
    if (f > gust.max_frequency) break;
    omega.push_back(2.0 * units::kPi * f);
  }
  std::vector<std::complex<double>> y(omega.size() * 2);
  fr.evaluate_many(omega.data(), omega.size(), y.data());
  double v_enc = 0.0, v_rf = 0.0;
  for (std::size_t k = 0; k < omega.size(); ++k) {
    const double S = wind::torque_spectrum(gust, omega[k] / (2.0 * units::kPi)) * series.df / (N * N);  // (N m at the motor shaft)^2
    v_enc += std::norm(y[2 * k]) * S;
    v_rf += std::norm(y[2 * k + 1]) * S;
  }
  out.components = static_cast<long>(omega.size());
  out.encoder_sigma_mdeg = std::sqrt(v_enc) * to_mdeg;
  out.rf_sigma_mdeg = std::sqrt(v_rf) * to_mdeg;
  out.encoder_rms_mdeg = std::hypot(out.encoder_mean_mdeg, out.encoder_sigma_mdeg);
  out.rf_rms_mdeg = std::hypot(out.rf_mean_mdeg, out.rf_sigma_mdeg);
  return out;
}

void add_spectral_pointing(simulation::RunSummary& summary, const simulation::Scenario& sc, const multibody::MachineParameters& params) {
  if (sc.wind.kind != simulation::Profile::Kind::Gust) return;
  multibody::MachineParameters lp = params;
  lp.options.friction = false;
  const multibody::AxisMachine linear_machine(lp, sc.inputs());
  const SpectralPointing sp = spectral_pointing(linear_machine, sc.wind.gust, sc.wind.gust_series);
  summary.pointing_encoder_rms_linear_mdeg = sp.encoder_rms_mdeg;
  summary.pointing_rf_rms_linear_mdeg = sp.rf_rms_mdeg;
}

}  // namespace antservo::studies
