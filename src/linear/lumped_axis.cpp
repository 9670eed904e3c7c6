#include "linear/lumped_axis.hpp"

#include <cmath>
#include <stdexcept>

#include "input/yaml_util.hpp"

namespace antservo::linear {

LumpedAxis lump(const model::AxisModel& m, const LumpedAxisOptions& options) {
  model::throw_if_invalid(m.validate(), "model " + m.name);
  const int listed = static_cast<int>(m.modes.size());
  const int n = options.modes < 0 ? listed : options.modes;
  if (n < 1 || n > listed)
    throw input::InputError("model " + m.name, 0, "modes", std::to_string(n) + " modes asked, but the model lists " +
                            std::to_string(listed) + "; ask for 1 to " + std::to_string(listed));
  const double zeta = options.damping.value_or(m.structural_damping);
  if (!(std::isfinite(zeta) && zeta >= 0.0 && zeta < 1.0))
    throw input::InputError("model " + m.name, 0, "damping", "expected a damping ratio in [0, 1), got " + model::value_text(zeta));

  LumpedAxis L;
  L.axis = m.axis;
  L.name = m.name;
  L.modes = n;
  L.listed_modes = listed;
  L.damping = zeta;
  L.J_B_listed = m.J_B;
  L.J_B = m.J_B;
  L.a0 = 1.0;
  for (int i = 0; i < listed; ++i) {
    const auto& mode = m.modes[static_cast<std::size_t>(i)];
    const double Ji = mode.inertia_ratio * m.J_B;
    if (i < n) {
      const double Ki = mode.frequency * mode.frequency * Ji;
      L.J.push_back(Ji);
      L.K.push_back(Ki);
      L.D.push_back(2.0 * zeta * std::sqrt(Ki * Ji));
      L.omega.push_back(mode.frequency);
      L.a.push_back(mode.a);
      L.a0 -= mode.a;
    } else {
      L.J_B += Ji;  // a dropped mode moves rigidly with the bullgear
    }
  }
  L.J_m = m.J_m;
  L.K_G = m.omega_G * m.omega_G * m.J_B;
  L.omega_m = m.omega_m;
  L.D_over_C = m.D_over_C;
  if (m.alidade) {
    L.has_alidade = true;
    L.J_A1 = m.alidade->J_A1;
    L.J_A2 = m.alidade->J_A2;
    L.K_A1 = m.alidade->omega_A1 * m.alidade->omega_A1 * L.J_A1;
    L.K_A2 = m.alidade->omega_A2 * m.alidade->omega_A2 * L.J_A2;
  }
  L.rate_loop = m.rate_loop;
  L.K_r = m.rate_loop.gain_over_omega_m2 * m.omega_m * m.omega_m;
  return L;
}

}  // namespace antservo::linear
