#include "io/lammps_model.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/errors.hpp"
#include "common/format.hpp"

namespace tridem::app {

namespace fs = std::filesystem;

namespace {

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out.flush()) throw std::runtime_error("cannot write " + path.string());
}

// Atom types: one per distinct radius, ascending (1-based), each with its disc mass.
struct AtomTypes {
  std::vector<double> radius, mass;
  std::vector<int> type_of_disc;
};

AtomTypes atom_types(const Eigen::VectorXd& radius, const Eigen::VectorXd& mass) {
  AtomTypes t;
  std::set<double> radii(radius.data(), radius.data() + radius.size());
  t.radius.assign(radii.begin(), radii.end());
  t.mass.assign(t.radius.size(), NAN);
  for (Eigen::Index i = 0; i < radius.size(); ++i) {
    const int k = static_cast<int>(std::lower_bound(t.radius.begin(), t.radius.end(), radius[i]) -
                                   t.radius.begin());
    if (std::isnan(t.mass[k])) t.mass[k] = mass[i];
    if (t.mass[k] != mass[i])  // LAMMPS's atom_style bond holds one mass per type
      throw input_error("mass", mass[i],
                        "discs of radius " + fmt::shortest(radius[i]) + " must share one mass");
    t.type_of_disc.push_back(k + 1);
  }
  return t;
}

std::string data_file(const dem::Simulation& sim, const AtomTypes& types,
                      const RestLengthClasses& classes) {
  const Eigen::Matrix2Xd x = sim.positions();
  const Eigen::VectorXd r = sim.radii();
  const std::vector<dem::Kind> kind = sim.kinds();
  const dem::Bonds bonds = sim.bonds();
  const double lo_x = (x.row(0).transpose() - r).minCoeff() - 1,
               hi_x = (x.row(0).transpose() + r).maxCoeff() + 1;
  const double lo_y = (x.row(1).transpose() - r).minCoeff() - 1,
               hi_y = (x.row(1).transpose() + r).maxCoeff() + 1;
  std::ostringstream d;
  d << "tridem export lammps: " << x.cols() << " discs, " << bonds.i.size() << " bonds\n\n"
    << x.cols() << " atoms\n"
    << bonds.i.size() << " bonds\n"
    << types.radius.size() << " atom types\n"
    << classes.rest_length.size() << " bond types\n\n"
    << fmt::shortest(lo_x) << ' ' << fmt::shortest(hi_x) << " xlo xhi\n"
    << fmt::shortest(lo_y) << ' ' << fmt::shortest(hi_y) << " ylo yhi\n"
    << "-0.5 0.5 zlo zhi\n\nMasses\n\n";
  for (std::size_t k = 0; k < types.mass.size(); ++k)
    d << k + 1 << ' ' << fmt::shortest(types.mass[k]) << '\n';
  // atom-ID molecule-ID atom-type x y z; the molecule ID is the run file's kind (0 free, 1 welded
  // footwall, 2 welded hanging wall), the atom ID the tridem id + 1.
  d << "\nAtoms # bond\n\n";
  for (Eigen::Index i = 0; i < x.cols(); ++i)
    d << i + 1 << ' ' << static_cast<int>(kind[i]) << ' ' << types.type_of_disc[i] << ' '
      << fmt::shortest(x(0, i)) << ' ' << fmt::shortest(x(1, i)) << " 0\n";
  d << "\nBonds\n\n";
  for (std::size_t b = 0; b < bonds.i.size(); ++b)
    d << b + 1 << ' ' << classes.type_of_bond[b] << ' ' << bonds.i[b] + 1 << ' ' << bonds.j[b] + 1
      << '\n';
  return d.str();
}

// The contact of unbonded and broken pairs, F = K (r_i + r_j - r) while r < r_i + r_j (paper
// eq. 1), tabulated on [0.3 d, d] (linear in r: LAMMPS's linear interpolation is exact).
constexpr int kTablePoints = 2000;
std::string table_name(int a, int b) {
  return "C_" + std::to_string(a) + "_" + std::to_string(b);
}

std::string contact_table(const AtomTypes& types, double K) {
  std::ostringstream t;
  t << "# tridem export lammps: contact law K (d - r), d = r_i + r_j, K = " << fmt::shortest(K)
    << "\n";
  for (std::size_t a = 0; a < types.radius.size(); ++a)
    for (std::size_t b = a; b < types.radius.size(); ++b) {
      const double d = types.radius[a] + types.radius[b];
      t << '\n'
        << table_name(static_cast<int>(a + 1), static_cast<int>(b + 1)) << "\nN " << kTablePoints
        << " R " << fmt::shortest(0.3 * d) << ' ' << fmt::shortest(d) << "\n\n";
      for (int k = 0; k < kTablePoints; ++k) {
        const double r = k == kTablePoints - 1 ? d : 0.3 * d + 0.7 * d * k / (kTablePoints - 1);
        t << k + 1 << ' ' << fmt::shortest(r) << ' ' << fmt::shortest(0.5 * K * (d - r) * (d - r))
          << ' ' << fmt::shortest(K * (d - r)) << '\n';
      }
    }
  return t.str();
}

std::string input_file(const dem::Simulation& sim, const AtomTypes& types,
                       const RestLengthClasses& classes, const std::vector<long>& dump_steps,
                       const LammpsExportOptions& o) {
  const dem::Params& p = sim.params();
  const dem::Geometry& g = sim.geometry();
  const double c = std::cos(g.fault_dip_rad), s = std::sin(g.fault_dip_rad);
  const double speed = p.slip_per_step / p.dt;
  std::ostringstream in;
  in << "# tridem bonded-disc model (Finch et al. 2003, section 2) written by `tridem export "
        "lammps`;\n"
        "# docs/lammps.md. In this directory:  mpirun -n N lmp -in in.tridem\n"
        "units lj\ndimension 2\nboundary s s p\natom_style bond\n"
        "processors * 1 1                    # the cover is wide and thin: slabs along x\n"
        "special_bonds lj 0.0 1.0 1.0        # bonded pairs: the bond only; broken ones: the "
        "contact law\n"
        "read_data discs.data\n\n"
        "# contacts of unbonded and broken pairs: K (r_i + r_j - r) while r < r_i + r_j (eq. 1)\n"
     << "pair_style table linear " << kTablePoints << '\n';
  for (std::size_t a = 0; a < types.radius.size(); ++a)
    for (std::size_t b = a; b < types.radius.size(); ++b)
      in << "pair_coeff " << a + 1 << ' ' << b + 1 << " contact.table "
         << table_name(static_cast<int>(a + 1), static_cast<int>(b + 1)) << ' '
         << fmt::shortest(types.radius[a] + types.radius[b]) << '\n';
  in << "\n# bonds: E = (K/2) (r - R)^2, F = K (R - r) (eq. 1; LAMMPS's coefficient is K/2), one "
        "type per\n"
        "# rest-length class (largest rest-length error "
     << fmt::shortest(classes.max_relative_error) << " of R)\nbond_style harmonic\n";
  for (std::size_t k = 0; k < classes.rest_length.size(); ++k)
    in << "bond_coeff " << k + 1 << ' ' << fmt::shortest(0.5 * p.spring_constant) << ' '
       << fmt::shortest(classes.rest_length[k]) << '\n';
  in << "\nneighbor " << fmt::shortest(p.skin)
     << " bin\nneigh_modify every 1 delay 0 check yes\n"
        "comm_modify cutoff 6.5                # ghosts out to 1-4 bond partners (fix "
        "bond/break)\n\n"
        "group free molecule 0\ngroup footwall molecule 1\ngroup hanging_wall molecule 2\n";
  for (std::size_t k = 0; k < types.radius.size(); ++k)
    in << "group radius" << k + 1 << " type " << k + 1 << "\ngroup free" << k + 1
       << " intersect free radius" << k + 1 << '\n';
  in << "\n# eq. 3: F = pair forces - nu v + m g; velocity Verlet (eq. 4) for the free discs\n"
        "fix integrate free nve\n"
     << "fix damping free viscous " << fmt::shortest(p.viscosity) << '\n'
     << "fix weight free gravity " << fmt::shortest(p.gravity) << " vector 0 -1 0\n"
     << "# welded discs: the hanging wall moves up-dip at the slip rate, the footwall stays (not "
        "integrated)\n"
     << "fix hanging_wall hanging_wall move linear " << fmt::shortest(speed * c) << ' '
     << fmt::shortest(speed * s) << " 0\n"
     << "fix plane all enforce2d\n\n"
     << "# the hanging-wall block (its top and its fault face, moving with it) repels free discs "
        "as a\n"
        "# contact with R = r_i: F = K (r_i - d), d the distance to the block (tridem's basement "
        "wall)\n"
     << "variable hw_dx equal step*" << fmt::shortest(p.slip_per_step * c) << '\n'
     << "variable hw_dy equal step*" << fmt::shortest(p.slip_per_step * s) << '\n'
     << "region hw_top plane 0 " << fmt::shortest(g.basement_top_y)
     << " 0 0 1 0 move v_hw_dx v_hw_dy NULL units box\n"
     << "region hw_face plane " << fmt::shortest(g.tip_x) << ' ' << fmt::shortest(g.tip_y) << " 0 "
     << fmt::shortest(s) << ' ' << fmt::shortest(-c) << " 0 move v_hw_dx v_hw_dy NULL units box\n"
     << "region outside_hanging_wall union 2 hw_top hw_face\n";
  for (std::size_t k = 0; k < types.radius.size(); ++k)
    in << "fix wall" << k + 1 << " free" << k + 1 << " wall/region outside_hanging_wall harmonic "
       << fmt::shortest(0.5 * p.spring_constant) << " 1.0 " << fmt::shortest(types.radius[k])
       << '\n';
  in << "\n# bonds break for good when r > (1 + eps_b) R (eq. 1), eps_b = "
     << fmt::shortest(p.breaking_strain)
     << "; types whose R is a contact sum every step,\n# the others every " << o.grouped_check_every
     << " steps\n";
  for (std::size_t k = 0; k < classes.rest_length.size(); ++k)
    in << "fix break" << k + 1 << " all bond/break "
       << (classes.anchored[k] ? 1 : o.grouped_check_every) << ' ' << k + 1 << ' '
       << fmt::shortest((1 + p.breaking_strain) * classes.rest_length[k]) << '\n';
  in << "\ntimestep " << fmt::shortest(p.dt)
     << "\nthermo 10000\nthermo_style custom step atoms bonds ke pe cpu\nthermo_modify flush yes\n"
        "compute bond_list all property/local batom1 batom2 btype\n"
        "shell mkdir dumps\n"
        "# dumps at the frames and the window ends: the next one after `step`\n"
     << "variable dump_next equal \"" << dump_steps.at(0);
  for (std::size_t k = 1; k < dump_steps.size(); ++k)
    in << "+(step>=" << dump_steps[k - 1] << ")*" << dump_steps[k] - dump_steps[k - 1];
  in << "+(step>=" << dump_steps.back() << ")*" << dump_steps.back() << "\"\n"
     << "dump discs all custom 1 dumps/discs.*.txt id x y vx vy\n"
        "dump_modify discs sort id every v_dump_next format float %.17g\n"
        "dump bonds all local 1 dumps/bonds.*.txt c_bond_list[1] c_bond_list[2] c_bond_list[3]\n"
        "dump_modify bonds every v_dump_next\n"
     << "run " << p.steps << '\n';
  return in.str();
}

}  // namespace

RestLengthClasses rest_length_classes(const std::vector<double>& rest_length,
                                      const std::vector<double>& contact_sum, double tolerance) {
  if (!(tolerance > 0 && tolerance < 0.5))
    throw input_error("--rest-length-tolerance", tolerance, "must lie in (0, 0.5)");
  std::set<double> anchors;
  for (std::size_t b = 0; b < rest_length.size(); ++b)
    if (rest_length[b] == contact_sum[b]) anchors.insert(rest_length[b]);
  // value -> (anchored, bonds)
  std::map<double, std::pair<bool, std::vector<std::size_t>>> members;
  std::vector<std::size_t> rest;
  for (std::size_t b = 0; b < rest_length.size(); ++b) {
    const double R = rest_length[b];
    auto a = anchors.upper_bound(R);
    if (a != anchors.begin() && R - *std::prev(a) <= tolerance * R) {
      auto& m = members[*std::prev(a)];
      m.first = true;
      m.second.push_back(b);
    } else {
      rest.push_back(b);
    }
  }
  std::sort(rest.begin(), rest.end(),
            [&](std::size_t a, std::size_t b) { return rest_length[a] < rest_length[b]; });
  for (std::size_t k = 0; k < rest.size();) {
    const double lo = rest_length[rest[k]];
    std::size_t end = k;
    while (end < rest.size() && rest_length[rest[end]] <= lo * (1 + 2 * tolerance)) ++end;
    const double mid = 0.5 * (lo + rest_length[rest[end - 1]]);
    auto& m = members[mid];
    m.second.insert(m.second.end(), rest.begin() + static_cast<long>(k),
                    rest.begin() + static_cast<long>(end));
    k = end;
  }
  RestLengthClasses c;
  c.type_of_bond.assign(rest_length.size(), 0);
  double sum_sq = 0;
  for (const auto& [value, m] : members) {
    c.rest_length.push_back(value);
    c.anchored.push_back(m.first);
    for (std::size_t b : m.second) {
      c.type_of_bond[b] = static_cast<int>(c.rest_length.size());
      const double e = std::abs(value - rest_length[b]) / rest_length[b];
      c.exact_bonds += e == 0;
      c.max_relative_error = std::max(c.max_relative_error, e);
      sum_sq += e * e;
    }
  }
  if (!rest_length.empty())
    c.rms_relative_error = std::sqrt(sum_sq / static_cast<double>(rest_length.size()));
  return c;
}

std::vector<long> lammps_dump_steps(const dem::Params& p) {
  std::set<long> steps{p.steps};
  steps.insert(p.frame_steps.begin(), p.frame_steps.end());
  for (const auto& [a, b] : p.displacement_windows) steps.insert({a, b});
  steps.erase(0);  // step 0 is the exported model itself
  return {steps.begin(), steps.end()};
}

fs::path lammps_disc_dump(const fs::path& dir, long step) {
  return dir / "dumps" / ("discs." + std::to_string(step) + ".txt");
}
fs::path lammps_bond_dump(const fs::path& dir, long step) {
  return dir / "dumps" / ("bonds." + std::to_string(step) + ".txt");
}

LammpsExportSummary write_lammps_model(const fs::path& dir, const dem::Simulation& sim,
                                       const RunData& static_data, const LammpsExportOptions& o) {
  if (o.grouped_check_every < 1)
    throw input_error("--grouped-check-every", o.grouped_check_every, "must be >= 1");
  const dem::Params& p = sim.params();
  const dem::Bonds bonds = sim.bonds();
  const Eigen::VectorXd r = sim.radii();
  std::vector<double> contact_sum(bonds.i.size());
  for (std::size_t b = 0; b < bonds.i.size(); ++b) contact_sum[b] = r[bonds.i[b]] + r[bonds.j[b]];
  const RestLengthClasses classes =
      rest_length_classes(bonds.rest_length, contact_sum, o.rest_length_tolerance);
  const AtomTypes types = atom_types(r, sim.masses());

  LammpsExportSummary s;
  s.atoms = sim.particle_count();
  s.bonds = static_cast<long>(bonds.i.size());
  s.atom_types = static_cast<long>(types.radius.size());
  s.bond_types = static_cast<long>(classes.rest_length.size());
  s.anchored_bond_types = std::count(classes.anchored.begin(), classes.anchored.end(), true);
  s.exact_bonds = classes.exact_bonds;
  for (dem::Kind k : sim.kinds()) {
    s.free += k == dem::Kind::free;
    s.welded_footwall += k == dem::Kind::welded_footwall;
    s.welded_hanging_wall += k == dem::Kind::welded_hanging_wall;
  }
  s.max_rest_length_error = classes.max_relative_error;
  s.rms_rest_length_error = classes.rms_relative_error;
  s.dump_steps = lammps_dump_steps(p);

  fs::create_directories(dir);
  write_text(dir / "discs.data", data_file(sim, types, classes));
  write_text(dir / "contact.table", contact_table(types, p.spring_constant));
  write_text(dir / kLammpsInput, input_file(sim, types, classes, s.dump_steps, o));
  write_run_file(dir / kLammpsModel, static_data);
  write_text(
      dir / "README",
      "tridem bonded-disc model for LAMMPS (docs/lammps.md). Run it here, then import the dumps:\n"
      "  mpirun -n 2 lmp -in in.tridem -log log.lammps\n"
      "  tridem import lammps " +
          dir.string() + " -o run.h5\n");
  return s;
}

}  // namespace tridem::app
