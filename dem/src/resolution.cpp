#include "dem/resolution.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tridem::dem {
namespace {

long scaled_steps(long steps, double k) {
  return std::lround(static_cast<double>(steps) * k);
}

void refuse(double k, const std::string& rule) {
  std::ostringstream v;
  v.precision(17);
  v << k;
  throw std::invalid_argument("resolution = " + v.str() + ": " + rule);
}

}  // namespace

// 2D bonded discs of radius r -> r / k (N -> k^2 N in the same area); what each parameter does:
//  - K held: the modulus of a bonded packing is a force per length ~ K whatever r (a triangular
//    lattice of springs K has E = 2 K / sqrt(3)); breaking strain held: a bond breaks at the force
//    K eps_b R (eq. 1) and about one bond per R crosses a unit length, so the tensile strength
//    ~ K eps_b is held too.
//  - areal density held (mass = density pi r^2 falls by k^2) and gravity held: the cover's weight
//    per width, and so G = (M g / W) / (K eps_b) (docs/calibration.md), is unchanged.
//  - viscosity nu / k^2: the damping force -nu v acts per disc (eq. 3); k^2 more discs per area
//    with nu / k^2 each keep the damping per unit area and the rate nu / m of every disc. The
//    deposition's settle_viscosity is the same kind of coefficient (the integrator damps at
//    nu / m), so it scales alike: held, it damped a k = 2 deposition 4 x harder than k = 1's.
//  - dt / k: the critical step 2 / sqrt(z K / m_min) falls as sqrt(m) ~ 1 / k; dt keeps its
//    fraction of it. slip_per_step / k: the loading velocity slip_per_step / dt is held, and
//    with it the ratio of the slip rate to the wave speed sqrt(E / density).
//  - steps, frames, displacement windows, tip_every and growth_settle_steps times k: the same
//    slips and the same physical times.
//  - skin and tip_link / k: grain-scale lengths; cover thickness, weld distance, tip_band, bed
//    and layer thicknesses, growth_layer and growth_rate held: the geometry.
//  - Not held: the fracture energy. A bond stores K (eps_b R)^2 / 2 when it breaks and a crack
//    cuts about 1 / R bonds per length, so G_c ~ K eps_b^2 R falls as 1 / k, and so does the
//    characteristic length E G_c / sigma_t^2 ~ R: a refined cover is as strong and stiff but
//    more brittle. Holding G_c would need eps_b ~ sqrt(k) and raise the strength by sqrt(k); the
//    paper's parameter is eps_b, so the strength is what is held.
Params refined(const Params& standard, double k) {
  if (!(k >= 1 && k <= 8)) refuse(k, "must lie in [1, 8]");
  if (standard.resolution != 1.0)
    refuse(standard.resolution, "the model is already refined (give it at resolution 1)");
  Params p = standard;
  if (k == 1.0) return p;
  if (p.unit_mass) refuse(k, "a refined model holds the areal density: it needs unit-mass = false");
  p.resolution = k;
  p.particles = static_cast<int>(std::lround(standard.particles * k * k));
  p.viscosity = standard.viscosity / (k * k);
  p.settle_viscosity = standard.settle_viscosity / (k * k);
  p.dt = standard.dt / k;
  p.slip_per_step = standard.slip_per_step / k;
  p.skin = standard.skin / k;
  p.tip_link = standard.tip_link / k;
  p.steps = scaled_steps(standard.steps, k);
  p.tip_every = scaled_steps(standard.tip_every, k);
  p.growth_settle_steps = scaled_steps(standard.growth_settle_steps, k);
  for (long& f : p.frame_steps) f = scaled_steps(f, k);
  for (auto& [a, b] : p.displacement_windows) {
    a = scaled_steps(a, k);
    b = scaled_steps(b, k);
  }
  return p;
}

}  // namespace tridem::dem
