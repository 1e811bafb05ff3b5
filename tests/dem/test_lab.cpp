// Laboratory tests of the bonded cover (dem/lab.hpp, docs/lab.md) on tiny samples: what the
// tension test measures, and the estimators against analytic values.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "dem/lab.hpp"

using namespace tridem::dem;

namespace {

// A tiny sample: 10 x 16 units (about 70 discs), the run's defaults otherwise.
LabSample tiny_sample(double eps_b, std::uint64_t seed = 1) {
  Params model;
  model.breaking_strain = eps_b;
  model.seed = seed;
  return make_lab_sample(model, 1.0, 10.0, 16.0);
}

LabLoading loading(const LabSample& s, double eps_b) {
  LabLoading load;
  Params p = s.params;
  p.breaking_strain = eps_b;
  load.velocity = quasi_static_velocity(p, s.height, s.packing_fraction, 0.02);
  return load;
}

}  // namespace

TEST_CASE("a tiny sample's tension test gives E > 0 and T > 0") {
  const LabSample s = tiny_sample(0.05);
  const LabResult r = tension_test(s, loading(s, 0.05));
  CHECK(r.grip_particles > 0);
  CHECK(r.elastic.slope > 0);
  CHECK(r.peak_stress > 0);
  CHECK(r.broken_at_peak >= 0);
  CHECK(r.curve.strain.size() == r.curve.stress.size());
}

TEST_CASE("without bond breaking the tension curve is linear") {
  const LabSample s = tiny_sample(1e6);
  LabLoading load = loading(s, 0.05);
  load.max_strain = 0.02;
  load.strain_step = 0.0005;
  const LabResult r = tension_test(s, load);
  CHECK(r.curve.broken.back() == 0);
  // the whole curve past the first 10 % (the start-up transient of the grip's motion)
  std::vector<double> x, y;
  for (std::size_t i = 0; i < r.curve.strain.size(); ++i)
    if (r.curve.strain[i] > 0.002) {
      x.push_back(r.curve.strain[i]);
      y.push_back(r.curve.stress[i]);
    }
  const LineFit f = fit_line(x, y);
  CHECK(f.points > 10);
  CHECK(f.r2 > 0.99);
  CHECK(f.slope > 0);
}

TEST_CASE("E does not depend on eps_b and T scales with it") {
  const LabSample a = tiny_sample(0.01), b = tiny_sample(0.02);
  LabLoading la = loading(a, 0.01), lb = loading(b, 0.02);
  la.velocity = lb.velocity = std::min(la.velocity, lb.velocity);  // the same loading
  const LabResult ra = tension_test(a, la), rb = tension_test(b, lb);
  // the same springs; but the elastic window (10-40 % of the peak) lies at twice the strain,
  // and the sub-isostatic bonded network stiffens with strain (docs/lab.md): within 15 %
  // (measured 4.51 and 5.03 on this sample)
  CHECK(rb.elastic.slope == Approx(ra.elastic.slope).epsilon(0.15));
  // bonds break at K eps_b R: T ~ K eps_b
  CHECK(rb.peak_stress / ra.peak_stress == Approx(2.0).epsilon(0.15));
}

TEST_CASE("the Mohr-Coulomb fit recovers phi from exact pairs") {
  for (double phi : {10.0, 30.0, 45.0}) {
    const double rad = phi * 3.14159265358979323846 / 180.0;
    const double N = std::pow(std::tan(3.14159265358979323846 / 4 + rad / 2), 2);
    const double ucs = 1.7;
    const std::vector<double> s3 = {0.0, 0.1, 0.2}, s1 = {ucs, ucs + 0.1 * N, ucs + 0.2 * N};
    const MohrCoulomb mc = fit_mohr_coulomb(s3, s1);
    CHECK(mc.phi_deg == Approx(phi).epsilon(1e-12));
    CHECK(mc.ucs == Approx(ucs).epsilon(1e-12));
    CHECK(mc.r2 == Approx(1.0));
  }
  CHECK_THROWS_AS(fit_mohr_coulomb({0.1}, {1.0}), std::invalid_argument);
  CHECK(std::isnan(fit_mohr_coulomb({0.0, 1.0}, {1.0, 0.5}).phi_deg));
}

TEST_CASE("physical stress holds the gravity number") {
  // 1 model stress unit over rho_bulk g = 0.8 x 0.032 is 39.0625 units of cover height, at
  // 250 m a unit 9765.625 m of rock of 2400 kg/m^3 under 9.81 m/s^2: 229.921875 MPa.
  CHECK(physical_stress_pa(1.0, 0.8, 0.032, 250.0, 2400.0, 9.81) ==
        Approx(229.921875e6).epsilon(1e-12));
  CHECK_THROWS_AS(physical_stress_pa(1.0, 0.8, 0.0, 250.0, 2400.0), std::invalid_argument);
}
