// Measurement tool for docs/dem.md: builds an assembly, reports its statistics, measures the
// gravitational compaction strain of the bonded cover and the stepping speed. Prints to stdout
// (this is a tool, not library code).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "dem/assembly.hpp"
#include "dem/bench.hpp"
#include "dem/observers.hpp"
#include "dem/run.hpp"
#include "dem/simulation.hpp"

using namespace tridem::dem;

int main(int argc, char** argv) {
  Params p;
  long bench_steps = 2000;
  int repeats = 3;
  long relax = 20000;
  std::string cache;
  int only_threads = 0;
  long full = 0;   // > 0: run that many steps of the fault model with run() and report
  for (int k = 1; k + 1 < argc; k += 2) {
    const std::string key = argv[k];
    if (key == "--cache") { cache = argv[k + 1]; continue; }
    if (key == "--threads") { only_threads = std::atoi(argv[k + 1]); continue; }
    if (key == "--full") { full = std::atol(argv[k + 1]); continue; }
    const double v = std::atof(argv[k + 1]);
    if (key == "--particles") p.particles = int(v);
    else if (key == "--seed") p.seed = std::uint64_t(v);
    else if (key == "--gravity") p.gravity = v;
    else if (key == "--dt") p.dt = v;
    else if (key == "--skin") p.skin = v;
    else if (key == "--bond-gap") p.bond_gap = v;
    else if (key == "--bench-steps") bench_steps = long(v);
    else if (key == "--repeats") repeats = int(v);
    else if (key == "--relax") relax = long(v);
    else if (key == "--dip") p.fault_dip = radians_from_degrees(v);
    else if (key == "--slip-per-step") p.slip_per_step = v;
    else if (key == "--breaking-strain") p.breaking_strain = v;
    else { std::fprintf(stderr, "unknown %s\n", key.c_str()); return 2; }
  }
  AssemblyStats st;
  const auto t0 = std::chrono::steady_clock::now();
  Assembly a;
  std::ifstream in(cache, std::ios::binary);
  if (!cache.empty() && in) {   // raw dump: n, width, thickness, positions, radii
    int n = 0;
    in.read(reinterpret_cast<char*>(&n), sizeof n);
    a.position.resize(2, n);
    a.radius.resize(n);
    in.read(reinterpret_cast<char*>(&a.width), sizeof(double));
    in.read(reinterpret_cast<char*>(&a.thickness), sizeof(double));
    in.read(reinterpret_cast<char*>(a.position.data()), sizeof(double) * 2 * n);
    in.read(reinterpret_cast<char*>(a.radius.data()), sizeof(double) * n);
    a.seed = p.seed;
  } else {
    a = build_assembly(p, &st);
    if (!cache.empty()) {
      std::ofstream out(cache, std::ios::binary);
      const int n = int(a.radius.size());
      out.write(reinterpret_cast<const char*>(&n), sizeof n);
      out.write(reinterpret_cast<const char*>(&a.width), sizeof(double));
      out.write(reinterpret_cast<const char*>(&a.thickness), sizeof(double));
      out.write(reinterpret_cast<const char*>(a.position.data()), sizeof(double) * 2 * n);
      out.write(reinterpret_cast<const char*>(a.radius.data()), sizeof(double) * n);
    }
  }
  const double t_asm = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("assembly: %d discs, width %.3f, thickness %.3f, packing %.4f, settle %ld + relax %ld steps, %.2f s\n",
              int(a.radius.size()), a.width, a.thickness, st.packing_fraction, st.settle_steps,
              st.relax_steps, t_asm);
  Simulation sim(p, a);
  int welded = 0;
  for (Kind k : sim.kinds()) welded += k != Kind::free;
  std::printf("bonds: %zu, mean per disc %.3f, max %d, welded discs %d, critical dt %.4f (dt %.4f)\n",
              sim.bond_count(), sim.mean_bonds_per_particle(), sim.max_coordination(), welded,
              sim.critical_dt(), p.dt);
  if (relax > 0) {
  // Gravitational compaction of the bonded cover (R_ij = settled distance carries no load at
  // first, so the cover compacts until the bonds hold its weight).
  {
    Params q = p;
    q.slip_per_step = 0;   // basement at rest: pure compaction
    Simulation g(q, a);
    g.advance(relax);
    const Bonds b = g.bonds();
    const Eigen::Matrix2Xd x = g.positions();
    double sum = 0, vsum = 0; int cnt = 0, vcnt = 0;
    for (std::size_t k = 0; k < b.i.size(); ++k) {
      const Eigen::Vector2d m = 0.5 * (x.col(b.i[k]) + x.col(b.j[k]));
      if (m.y() < 2.0 || m.y() > 6.0) continue;
      const Eigen::Vector2d d = x.col(b.j[k]) - x.col(b.i[k]);
      const double strain = (d.norm() - b.rest_length[k]) / b.rest_length[k];
      sum += strain; ++cnt;
      if (std::abs(d.y()) > 0.7 * d.norm()) { vsum += strain; ++vcnt; }
    }
    const Eigen::Matrix2Xd x0 = sim.positions();
    double top0 = 0, top1 = 0; int nt = 0;
    for (int i = 0; i < x.cols(); ++i)
      if (x0(1, i) > a.thickness - 5) { top0 += x0(1, i); top1 += x(1, i); ++nt; }
    std::printf("compaction after %ld steps: base bond strain mean %.5f (near-vertical %.5f), top "
                "settles %.5f units = column strain %.5f; broken %zu; max speed %.3g\n",
                relax, sum / cnt, vsum / vcnt, (top0 - top1) / nt, (top0 - top1) / nt / (top0 / nt),
                g.broken_bond_count(), g.max_free_speed());
    // vertical strain of near-vertical bonds per 5-unit layer
    for (double y0 = 0; y0 < a.thickness; y0 += 5) {
      double e = 0; int c = 0;
      for (std::size_t k = 0; k < b.i.size(); ++k) {
        const Eigen::Vector2d m = 0.5 * (x.col(b.i[k]) + x.col(b.j[k]));
        const Eigen::Vector2d d = x.col(b.j[k]) - x.col(b.i[k]);
        if (m.y() < y0 || m.y() >= y0 + 5 || std::abs(d.y()) < 0.7 * d.norm()) continue;
        e += (d.norm() - b.rest_length[k]) / b.rest_length[k]; ++c;
      }
      std::printf("  layer %4.0f-%4.0f: near-vertical bond strain %.5f (%d bonds)\n", y0, y0 + 5, c ? e / c : 0.0, c);
    }
  }
  }
  if (bench_steps > 0) {
    for (int threads : {1, 2}) {
      if (only_threads && threads != only_threads) continue;
      const BenchResult r = benchmark(sim, threads, bench_steps, repeats);
      std::printf("bench: %d thread(s), %ld steps x %d: best %.3f s, median %.3f s, %.3e particle-steps/s\n",
                  threads, bench_steps, repeats, r.best_seconds, r.median_seconds,
                  r.particle_steps_per_second);
    }
  }
  if (full > 0) {
    Params q = p;
    q.steps = full;
    q.threads = only_threads ? only_threads : 1;
    q.frame_steps.clear();
    q.displacement_windows.clear();
    q.tip_every = std::max(1L, full / 8);
    Simulation run_sim(q, a);
    struct Sink : RunSink {
      void on_tip(const TipSample& t) override {
        std::printf("  tip step %ld slip %.3f at (%.2f, %.2f)\n", t.step, t.slip, t.x, t.y);
      }
    } sink;
    const auto r0 = std::chrono::steady_clock::now();
    run(run_sim, RunSchedule{0, 0}, sink);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
    std::printf("full run: %ld steps, %d thread(s), %.1f s = %.3e particle-steps/s; broken %zu of %zu; "
                "forelimb dip %.1f deg; rebuilds %ld\n", full, q.threads, secs,
                double(a.radius.size()) * full / secs, run_sim.broken_bond_count(), run_sim.bond_count(),
                forelimb_dip_deg(surface_profile(run_sim)), run_sim.neighbour_rebuilds());
    if (const char* out = std::getenv("DEM_PROBE_PROFILE")) {   // final surface profile, x y
      std::FILE* f = std::fopen(out, "w");
      const SurfaceProfile sp = surface_profile(run_sim);
      for (std::size_t k = 0; k < sp.x.size(); ++k) std::fprintf(f, "%g %g\n", sp.x[k], sp.y[k]);
      std::fclose(f);
    }
  }
  return 0;
}
