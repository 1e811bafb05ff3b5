// `tridem lab`: numerical laboratory tests of the bonded cover (dem/lab.hpp, docs/lab.md):
// uniaxial tension and biaxial compression of bonded samples per breaking strain x resolution x
// seed; Young's modulus, tensile strength, UCS and friction angle, their ratios to k = 1, in
// model and physical units.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "commands/commands.hpp"
#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "common/format.hpp"
#include "config/dem_params.hpp"
#include "dem/lab.hpp"
#include "plot/lab_figure.hpp"

namespace tridem::app {

namespace {

namespace fs = std::filesystem;

struct LabOptions {
  std::vector<double> breaking_strains = {0.01, 0.025, 0.05, 0.10};
  std::vector<double> resolutions = {1.0, 1.41, 2.0};
  int seeds = 3;
  std::vector<double> confining = {0.1, 0.2};  // s3 / (K eps_b)
  double width = 20, height = 40;
  double K = 20, viscosity = 3, dt = 0.05, density = 1, bond_gap = 0.05;
  std::string equilibrium = "contact";
  double gravity = 0.032;  // g_model of the unit conversion (the run's)
  double rock_density = 2400, metres_per_unit = 250;
  double drag_fraction = 0.02, velocity_factor = 1;
  int threads = 1;
  fs::path output;
  bool quiet = false;
};

// One test of one sample: a row of lab.csv.
struct Row {
  double eps_b, k;
  int seed;
  dem::LabResult r;
  double width, height, packing_fraction;
};

double to_mpa(const LabOptions& o, double sigma, double packing_fraction) {
  return dem::physical_stress_pa(sigma, o.density * packing_fraction, o.gravity, o.metres_per_unit,
                                 o.rock_density) *
         1e-6;
}

void check_options(const LabOptions& o) {
  for (double e : o.breaking_strains)
    if (!(e > 0) || !std::isfinite(e))
      throw input_error("--breaking-strain", fmt::shortest(e), "must be a finite number > 0");
  for (double k : o.resolutions)
    if (!(k >= 1 && k <= 8))
      throw input_error("--resolution", fmt::shortest(k), "must lie in [1, 8]");
  if (o.seeds < 1) throw input_error("--seeds", o.seeds, "must be >= 1");
  for (double c : o.confining)
    if (!(c > 0) || !std::isfinite(c))
      throw input_error("--confining", fmt::shortest(c),
                        "must be a finite number > 0 (a fraction of K eps_b; s3 = 0 always runs)");
  auto positive = [](const std::string& flag, double v) {
    if (!(v > 0) || !std::isfinite(v))
      throw input_error(flag, fmt::shortest(v), "must be a finite number > 0");
  };
  positive("--width", o.width);
  positive("--height", o.height);
  if (o.width < 8)
    throw input_error("--width", fmt::shortest(o.width), "must be >= 8 (8 large radii)");
  if (o.height < 8)
    throw input_error("--height", fmt::shortest(o.height), "must be >= 8 (two grips and a gauge)");
  positive("--K", o.K);
  positive("--dt", o.dt);
  positive("--density", o.density);
  positive("--gravity", o.gravity);
  positive("--rock-density", o.rock_density);
  positive("--metres-per-unit", o.metres_per_unit);
  positive("--drag-fraction", o.drag_fraction);
  positive("--velocity-factor", o.velocity_factor);
  if (!(o.viscosity >= 0) || !std::isfinite(o.viscosity))
    throw input_error("--viscosity", fmt::shortest(o.viscosity), "must be a finite number >= 0");
  if (o.threads < 1) throw input_error("--threads", o.threads, "must be >= 1");
}

dem::Params model_params(const LabOptions& o, double eps_b, int seed) {
  dem::Params p;
  p.spring_constant = o.K;
  p.viscosity = o.viscosity;
  p.dt = o.dt;
  p.density = o.density;
  p.bond_gap = o.bond_gap;
  for (const auto& [name, value] : dem::kEquilibriumNames)
    if (name == o.equilibrium) p.equilibrium = value;
  p.breaking_strain = eps_b;
  p.seed = static_cast<std::uint64_t>(seed);
  p.threads = o.threads;
  return p;
}

std::string test_name(const dem::LabResult& r) {
  return r.test == dem::LabTest::tension ? "tension" : "compression";
}

void write_file(const fs::path& path, const std::string& text) {
  AtomicOutput out(path, "-o");
  {
    std::ofstream f(out.temp_path());
    f << text;
    if (!f) throw std::runtime_error("cannot write " + path.string());
  }
  out.commit();
}

std::string curve_name(const Row& w) {
  return "curve-eps" + fmt::shortest(w.eps_b) + "-k" + fmt::shortest(w.k) + "-seed" +
         std::to_string(w.seed) + "-" + test_name(w.r) + "-s3_" + fmt::general(w.r.confining, 4) +
         ".csv";
}

struct Stat {
  double mean = NAN, sd = NAN;
  int n = 0;
};
Stat stat_of(const std::vector<double>& v) {
  Stat s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double m = 0;
  for (double x : v) m += x;
  m /= v.size();
  double q = 0;
  for (double x : v) q += (x - m) * (x - m);
  s.mean = m;
  s.sd = v.size() > 1 ? std::sqrt(q / (v.size() - 1)) : NAN;
  return s;
}

// Per breaking strain x resolution: E, T, UCS, phi (the envelope of each seed) over seeds.
struct Cell {
  Stat E, T, UCS, phi, E_mpa, T_mpa, UCS_mpa;
};

void run_lab(const LabOptions& o) {
  check_options(o);
  std::error_code ec;
  fs::create_directories(o.output, ec);
  AtomicOutput::check_target(o.output / "lab.csv", "-o");
  std::vector<Row> rows;
  std::map<std::pair<double, double>, Cell> cells;
  for (double eps : o.breaking_strains)
    for (double k : o.resolutions) {
      std::vector<double> E, T, UCS, phi, E_mpa, T_mpa, UCS_mpa, all_s3, all_s1;
      for (int seed = 1; seed <= o.seeds; ++seed) {
        const dem::Params model = model_params(o, eps, seed);
        const dem::LabSample sample = dem::make_lab_sample(model, k, o.width, o.height);
        dem::LabLoading load;
        load.threads = o.threads;
        load.velocity =
            o.velocity_factor * dem::quasi_static_velocity(
                                    model, sample.height, sample.packing_fraction, o.drag_fraction);
        auto add = [&](dem::LabResult r) {
          rows.push_back(
              {eps, k, seed, std::move(r), sample.width, sample.height, sample.packing_fraction});
          if (!o.quiet)
            std::cerr << "tridem lab: eps_b " << fmt::shortest(eps) << " k " << fmt::shortest(k)
                      << " seed " << seed << " " << test_name(rows.back().r) << " s3 "
                      << fmt::general(rows.back().r.confining, 4) << ": peak "
                      << fmt::general(rows.back().r.peak_stress, 4) << " E "
                      << fmt::general(rows.back().r.elastic.slope, 4) << " (" << rows.back().r.steps
                      << " steps, " << rows.back().r.particles << " discs)\n";
          return rows.back().r;
        };
        const dem::LabResult t = add(dem::tension_test(sample, load));
        std::vector<double> s3 = {0.0}, s1;
        for (double c : o.confining) s3.push_back(c * o.K * eps);
        double E_comp = 0;
        for (double c3 : s3) {
          const dem::LabResult c = add(dem::compression_test(sample, c3, load));
          s1.push_back(c.peak_stress);
          if (c3 == 0) E_comp = c.elastic.slope;
        }
        (void)E_comp;
        E.push_back(t.elastic.slope);
        T.push_back(t.peak_stress);
        UCS.push_back(s1.front());
        if (s3.size() >= 2) phi.push_back(dem::fit_mohr_coulomb(s3, s1).phi_deg);
        all_s3.insert(all_s3.end(), s3.begin(), s3.end());
        all_s1.insert(all_s1.end(), s1.begin(), s1.end());
        E_mpa.push_back(to_mpa(o, t.elastic.slope, sample.packing_fraction));
        T_mpa.push_back(to_mpa(o, t.peak_stress, sample.packing_fraction));
        UCS_mpa.push_back(to_mpa(o, s1.front(), sample.packing_fraction));
      }
      Cell cell{stat_of(E),     stat_of(T),     stat_of(UCS),    stat_of(phi),
                stat_of(E_mpa), stat_of(T_mpa), stat_of(UCS_mpa)};
      // phi: the envelope through every seed's peaks at once (the seeds' own envelopes scatter
      // by more than phi itself on small samples); its sd is the seeds' envelopes' spread
      if (o.confining.size() >= 1) cell.phi.mean = dem::fit_mohr_coulomb(all_s3, all_s1).phi_deg;
      cells[{eps, k}] = cell;
    }

  // lab.csv and the curves
  std::string csv =
      "breaking_strain,resolution,seed,test,confining,peak_stress,strain_at_peak,youngs_modulus,"
      "elastic_r2,peak_stress_mpa,youngs_modulus_mpa,confining_mpa,velocity,steps,particles,"
      "grip_particles,bonds,broken_at_peak,width,height,packing_fraction,gauge_length,"
      "bonds_per_free_disc\n";
  for (const Row& w : rows) {
    const dem::LabResult& r = w.r;
    csv += fmt::shortest(w.eps_b) + "," + fmt::shortest(w.k) + "," + std::to_string(w.seed) + "," +
           test_name(r) + "," + fmt::shortest(r.confining) + "," + fmt::shortest(r.peak_stress) +
           "," + fmt::shortest(r.strain_at_peak) + "," + fmt::shortest(r.elastic.slope) + "," +
           fmt::shortest(r.elastic.r2) + "," +
           fmt::shortest(to_mpa(o, r.peak_stress, w.packing_fraction)) + "," +
           fmt::shortest(to_mpa(o, r.elastic.slope, w.packing_fraction)) + "," +
           fmt::shortest(to_mpa(o, r.confining, w.packing_fraction)) + "," +
           fmt::shortest(r.velocity) + "," + std::to_string(r.steps) + "," +
           std::to_string(r.particles) + "," + std::to_string(r.grip_particles) + "," +
           std::to_string(r.bonds) + "," + std::to_string(r.broken_at_peak) + "," +
           fmt::shortest(w.width) + "," + fmt::shortest(w.height) + "," +
           fmt::shortest(w.packing_fraction) + "," + fmt::shortest(r.gauge_length) + "," +
           fmt::shortest(r.bonds_per_free_disc) + "\n";
    std::string curve = "strain,stress,stress_mpa,broken_bonds\n";
    for (std::size_t i = 0; i < r.curve.strain.size(); ++i)
      curve += fmt::shortest(r.curve.strain[i]) + "," + fmt::shortest(r.curve.stress[i]) + "," +
               fmt::shortest(to_mpa(o, r.curve.stress[i], w.packing_fraction)) + "," +
               std::to_string(r.curve.broken[i]) + "\n";
    fs::create_directories(o.output / "curves", ec);
    write_file(o.output / "curves" / curve_name(w), curve);
  }
  write_file(o.output / "lab.csv", csv);
  std::vector<plot::LabCurve> figure;
  for (const Row& w : rows) {
    if (w.seed != 1 || w.r.confining != 0) continue;
    plot::LabCurve c{w.eps_b, w.k, w.r.test == dem::LabTest::tension, {}, {}};
    for (std::size_t i = 0; i < w.r.curve.strain.size(); ++i) {
      c.strain.push_back(w.r.curve.strain[i] / w.eps_b);
      c.stress.push_back(w.r.curve.stress[i] / (o.K * w.eps_b));
    }
    figure.push_back(std::move(c));
  }
  plot::write_lab_figure(o.output / "lab-curves.png", figure, o.resolutions);

  // summaries
  std::string sum =
      "breaking_strain,resolution,seeds,E_mean,E_sd,E_ratio,T_mean,T_sd,T_ratio,UCS_mean,UCS_sd,"
      "UCS_ratio,phi_mean,phi_sd,phi_ratio,E_mpa,T_mpa,UCS_mpa\n";
  std::string md =
      "| eps_b | k | E | T | UCS | phi (deg) | E/E1 | T/T1 | UCS/UCS1 | phi/phi1 | E (MPa) | T "
      "(MPa) | UCS (MPa) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [key, c] : cells) {
    const auto ref = cells.find({key.first, o.resolutions.front()});
    const Cell& c1 = ref->second;
    auto ratio = [](const Stat& a, const Stat& b) { return a.mean / b.mean; };
    sum += fmt::shortest(key.first) + "," + fmt::shortest(key.second) + "," +
           std::to_string(c.E.n) + "," + fmt::shortest(c.E.mean) + "," + fmt::shortest(c.E.sd) +
           "," + fmt::shortest(ratio(c.E, c1.E)) + "," + fmt::shortest(c.T.mean) + "," +
           fmt::shortest(c.T.sd) + "," + fmt::shortest(ratio(c.T, c1.T)) + "," +
           fmt::shortest(c.UCS.mean) + "," + fmt::shortest(c.UCS.sd) + "," +
           fmt::shortest(ratio(c.UCS, c1.UCS)) + "," + fmt::shortest(c.phi.mean) + "," +
           fmt::shortest(c.phi.sd) + "," + fmt::shortest(ratio(c.phi, c1.phi)) + "," +
           fmt::shortest(c.E_mpa.mean) + "," + fmt::shortest(c.T_mpa.mean) + "," +
           fmt::shortest(c.UCS_mpa.mean) + "\n";
    auto pm = [](const Stat& s, int d) { return fmt::plus_minus(s.mean, s.sd, d); };
    md += "| " + fmt::shortest(key.first) + " | " + fmt::shortest(key.second) + " | " + pm(c.E, 2) +
          " | " + pm(c.T, 3) + " | " + pm(c.UCS, 3) + " | " + pm(c.phi, 1) + " | " +
          fmt::fixed(ratio(c.E, c1.E), 2) + " | " + fmt::fixed(ratio(c.T, c1.T), 2) + " | " +
          fmt::fixed(ratio(c.UCS, c1.UCS), 2) + " | " + fmt::fixed(ratio(c.phi, c1.phi), 2) +
          " | " + fmt::general(c.E_mpa.mean, 3) + " | " + fmt::general(c.T_mpa.mean, 3) + " | " +
          fmt::general(c.UCS_mpa.mean, 3) + " |\n";
  }
  const std::string head =
      "# tridem lab summary\n\nMean ± sd over " + std::to_string(o.seeds) +
      " seeds (phi: the envelope through all seeds' peaks at once, ± the sd of the seeds' own "
      "envelopes); stresses in model units (force per length) and in MPa at " +
      fmt::shortest(o.metres_per_unit) + " m per unit, rock density " +
      fmt::shortest(o.rock_density) + " kg/m^3, g_model " + fmt::shortest(o.gravity) +
      "; confining s3 = {0, " +
      [&] {
        std::string s;
        for (double c : o.confining) s += (s.empty() ? "" : ", ") + fmt::shortest(c);
        return s;
      }() +
      "} x K eps_b; ratios to k = " + fmt::shortest(o.resolutions.front()) + ".\n\n";
  write_file(o.output / "lab-summary.csv", sum);
  write_file(o.output / "lab-summary.md", head + md);
  if (!o.quiet) std::cout << head << md;
}

}  // namespace

void add_lab_command(CLI::App& root) {
  auto o = std::make_shared<LabOptions>();
  CLI::App* cmd = root.add_subcommand(
      "lab",
      "numerical laboratory tests of the bonded cover: tension and biaxial compression "
      "(docs/lab.md)");
  cmd->add_option("--breaking-strain", o->breaking_strains, "breaking strains, comma list")
      ->delimiter(',');
  cmd->add_option("--resolution", o->resolutions,
                  "resolutions k, comma list (the first is the ratios' reference)")
      ->delimiter(',');
  cmd->add_option("--seeds", o->seeds, "samples (assembly seeds 1..N) per cell");
  cmd->add_option("--confining", o->confining,
                  "confining stresses of the envelope as fractions of K eps_b, comma list (s3 = 0, "
                  "the UCS, always runs)")
      ->delimiter(',');
  cmd->add_option("--width", o->width, "sample width [length]");
  cmd->add_option("--height", o->height, "sample height [length]");
  cmd->add_option("--K", o->K, "spring constant K");
  cmd->add_option("--viscosity", o->viscosity, "damping nu (given at k = 1)");
  cmd->add_option("--dt", o->dt, "time step (given at k = 1)");
  cmd->add_option("--density", o->density, "areal density of the discs");
  cmd->add_option("--bond-gap", o->bond_gap, "bond neighbours with gap < bond-gap (r_i + r_j)");
  cmd->add_option("--equilibrium", o->equilibrium, "bond rest length: settled | radii | contact")
      ->check(CLI::IsMember({"settled", "radii", "contact"}));
  cmd->add_option("--gravity", o->gravity,
                  "the run's gravity g_model of the unit conversion (the test runs at g = 0)");
  cmd->add_option("--rock-density", o->rock_density, "rock bulk density [kg/m^3]");
  cmd->add_option("--metres-per-unit", o->metres_per_unit, "metres per length unit");
  cmd->add_option("--drag-fraction", o->drag_fraction,
                  "quasi-static grip velocity: the sample's drag as a fraction of K eps_b");
  cmd->add_option("--velocity-factor", o->velocity_factor,
                  "grip velocity x this (0.5: the quasi-static check)");
  cmd->add_option("--threads", o->threads, "OpenMP threads per simulation");
  cmd->add_option("-o,--output", o->output, "output directory")->required();
  cmd->add_flag("-q,--quiet", o->quiet, "no progress lines");
  cmd->callback([o] { run_lab(*o); });
}

}  // namespace tridem::app
