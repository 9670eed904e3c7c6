#include "model/units.hpp"

#include <stdexcept>

namespace antservo::units {

double inertia_to_si(const std::string& unit) {
  if (unit == "ft-lb-s^2" || unit == "slug-ft^2") return kFtLbS2ToKgM2;
  if (unit == "kg-m^2") return 1.0;
  throw std::invalid_argument("expected an inertia unit: ft-lb-s^2, slug-ft^2 or kg-m^2");
}

double frequency_to_si(const std::string& unit) {
  if (unit == "rad/s") return 1.0;
  if (unit == "Hz") return 2.0 * kPi;
  throw std::invalid_argument("expected a frequency unit: rad/s or Hz");
}

}  // namespace antservo::units
