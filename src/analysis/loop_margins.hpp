#pragma once
// The loop transfer function of the rate (and position) loop opened at a break
// point, and its stability margins with every crossover (MATLAB allmargin's
// quantities). Negative-feedback convention: the loop closes as u = r - L u, so the
// closed loop is stable when every eigenvalue of A - B C has a negative real part,
// and the critical point of the Nyquist plot is -1.
//
// Break points (docs/linear-model.md, section "Loop transfer"):
//   valve         opened between the rate-loop compensation's output and the valve
//                 input (the report's u = Q/V, motor rad/s):
//                   L(s) = (K_r / omega_m^2) F(s) B(s) P_t(s)
//                 with F(s) = (s + Z2)/(s + P2), B(s) = (s + Z1)/(s + P1) and
//                 P_t(s) = x3(s)/u(s) the open-loop plant at the tachometer
//                 (Hill 1987, closed-rate-loop equations restated in rate_loop_model.hpp).
//   rate-command  the position loop opened at the rate command (the rate loop closed):
//                   L(s) = B(0) (kp + ki/s) (1/s) T_sensor(s)
//                 with T_sensor(s) the closed rate loop from the rate command r
//                 (tachometer units) to the sensor's rate (encoder or autocollimator,
//                 motor rad/s) and B(0) = Z1/P1, the scaling of a commanded axis rate
//                 into tachometer units (as analytic_reference does for the machine).
#include <Eigen/Dense>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "linear/lumped_axis.hpp"
#include "linear/state_space.hpp"

namespace antservo::analysis {

enum class LoopBreak { Valve, RateCommand };
const char* to_string(LoopBreak b);
/// "valve" or "rate-command"; std::invalid_argument otherwise.
LoopBreak parse_loop_break(const std::string& s);

/// The position loop closed around the rate loop (rate-command break).
struct PositionLoopGains {
  double kp = 1.0;  ///< 1/s (the designed value of docs/position-loop.md)
  double ki = 0.0;  ///< 1/s^2; 0: a P loop
  linear::Output sensor = linear::Output::Encoder;
  /// Empty when valid, else the field, its value and the rule.
  std::string validate() const;
};

/// L(s) = C (sI - A)^-1 B (no direct term), SISO.
struct LoopTransfer {
  LoopBreak at = LoopBreak::Valve;
  Eigen::MatrixXd A;
  Eigen::VectorXd B;
  Eigen::RowVectorXd C;
  std::vector<std::string> state_names;
  std::string input_name, output_name;  ///< the signal injected and the one returned (with its sign)
  std::complex<double> at_s(std::complex<double> s) const;  ///< by a dense LU solve
};

LoopTransfer loop_transfer(const linear::LumpedAxis& axis, LoopBreak at, const PositionLoopGains& position = {});

struct LoopMargins {
  /// Every gain crossover |L(j w)| = 1 and every phase crossover arg L(j w) = -180 deg
  /// (mod 360), rad/s, ascending; each located by bisection to 1e-12 relative.
  std::vector<double> gain_crossings, phase_crossings;
  std::vector<double> phase_margins_deg;  ///< 180 + arg L at each gain crossover, wrapped to (-180, 180]
  std::vector<double> gain_margins_dB;    ///< -20 log10 |L| at each phase crossover
  std::vector<double> delay_margins_s;    ///< each phase margin (taken in [0, 360) deg) over its crossover frequency
  /// The headline figures, as MATLAB's margin and python-control's margin choose
  /// them: the phase margin nearest 0 deg and its frequency; the gain margin nearest
  /// 0 dB and its frequency (none without a phase crossover); the smallest delay
  /// margin (none without a gain crossover).
  std::optional<double> phase_margin_deg, phase_margin_frequency_rad_s;
  std::optional<double> gain_margin_dB, gain_margin_frequency_rad_s;
  std::optional<double> delay_margin_s;
  /// No eigenvalue of A - B C with a real part above 1e-10 of the largest |lambda|:
  /// an undamped structural mode (damping 0) the loop does not reach keeps a real
  /// part of rounding size and counts as stable, with `marginal` set.
  bool stable = false;
  bool marginal = false;              ///< the largest real part is zero to that rounding
  double closed_loop_max_real = 0.0;  ///< 1/s
  double omega_min = 0.0, omega_max = 0.0;  ///< the band searched, rad/s
};

/// The margins of L: its frequency response on a log grid over [omega_min,
/// omega_max] (by default 1e-3 of the smallest and 1e3 times the largest nonzero
/// pole magnitude) densified around every lightly damped pole, each sign change of
/// log|L| and of Im L (with Re L < 0) refined by bisection.
LoopMargins loop_margins(const LoopTransfer& L, double omega_min = 0.0, double omega_max = 0.0);

/// The root locus of the loop over a gain factor g on L (g = 1: the model as given;
/// on the valve loop g scales K_r): the closed-loop poles, eigenvalues of A - g B C,
/// at each g.
std::vector<std::vector<std::complex<double>>> root_locus(const LoopTransfer& L, const std::vector<double>& gains);
/// The gain factors in [g_lo, g_hi] where the closed loop's largest real part changes
/// sign (stability boundaries), each located by bisection to 1e-10 relative, with the
/// imaginary part of the crossing pole (rad/s), from a scan of `count` log-spaced
/// factors.
struct StabilityBoundary {
  double gain = 0.0, frequency_rad_s = 0.0;
  bool becomes_unstable = true;  ///< stable below, unstable above
};
std::vector<StabilityBoundary> stability_boundaries(const LoopTransfer& L, double g_lo, double g_hi, int count = 400);

/// `count` log-spaced frequencies over [from, to], rad/s, and 80 more around every
/// lightly damped pole of L inside it (a quarter of its half-power bandwidth apart),
/// sorted: the grid the margins are searched on, and the plots' grid.
std::vector<double> loop_grid(const LoopTransfer& L, double from, double to, int count);

/// The phase of L(j w), deg, unwrapped by its roots: arg k + sum arg(j w - z) -
/// sum arg(j w - p), each term continuous in w, a root on the axis (damping 0) taken
/// as the limit from the left half-plane (its phase turns by -180 deg at a pole, +180
/// at a zero). Each value is arg L(j w[i]) of `y` (the response on the grid) plus the
/// multiple of 360 deg that puts it on that continuous branch.
std::vector<double> unwrapped_phase_deg(const LoopTransfer& L, const std::vector<double>& w, const std::vector<std::complex<double>>& y);

}  // namespace antservo::analysis
