// Benchmark of the trishear forward model: 10,000 points on flat beds through 26.4 units of
// slip (the DEM's total) with the default increments on one thread; prints the best of
// several repeats. `bench_trishear accuracy` also prints the largest difference from a run
// with 16x the increments and 1/4 of the relative substep (a converged reference).
//
// Usage: bench_trishear [repeats=7] [accuracy|speed] [increments=default]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "trishear/angles.hpp"
#include "trishear/trishear.hpp"

int main(int argc, char** argv) {
  using namespace tridem::trishear;
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  const bool accuracy = argc > 2 && std::strcmp(argv[2], "accuracy") == 0;
  omp_set_num_threads(1);

  // The case of docs/trishear.md "Speed": dip 45, p/s 2, apex 60, slip 26.4; ten beds through a
  // 40-unit cover, 1,000 points each over 100 units.
  const Params<double> p{radians_from_degrees(45), radians_from_degrees(60), 2.0, 1.0, 0.0, 0.0};
  const double slip = 26.4;
  std::vector<double> elevations;
  for (int b = 0; b < 10; ++b) elevations.push_back(2.0 + 4.0 * b);
  const PointSet beds = flat_beds(elevations, -50.0, 50.0, 100.0 / 999.0);
  Integration integration{};
  if (argc > 3) integration.increments = std::max(1, std::atoi(argv[3]));

  double best = 1e300;
  Eigen::Matrix2Xd out;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    out = forward(p, slip, beds.xy, integration);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, dt);
  }
  std::printf("bench_trishear: %ld points, slip %.1f, %d increments, 1 thread: best %.4f s of %d\n",
              static_cast<long>(beds.xy.cols()), slip, integration.increments, best, repeats);
  if (accuracy) {
    const Eigen::Matrix2Xd fine =
        forward(p, slip, beds.xy, Integration{16 * integration.increments});
    const Eigen::Matrix2Xd back = backward(p, slip, out, integration);
    std::printf("max |default - 16x increments| = %.3g; max |backward(forward) - start| = %.3g\n",
                (out - fine).colwise().norm().maxCoeff(),
                (back - beds.xy).colwise().norm().maxCoeff());
  }
  return 0;
}
