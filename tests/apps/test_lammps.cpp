// tridem export lammps / import lammps (docs/lammps.md): the exported data file and input against
// the model (atoms, bonds, rest lengths within the stated error, groups, masses), the rest-length
// classes, and the importer on dumps written here in LAMMPS's format: a good set reads back bit
// for bit, and each kind of bad input exits 2 naming the file, the line and the rule. The runs
// under LAMMPS itself are in lammps/lammps_run.sh (skipped where lmp is absent).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "io/lammps_model.hpp"
#include "io/run_file.hpp"
#include "simulate_test_util.hpp"

namespace fs = std::filesystem;
using tridem_test::run_tridem;
using tridem_test::slurp;
using tridem_test::TempDir;

namespace {

const std::string kModel =
    "export lammps --particles 300 --cover-thickness 10 --steps 200 --frames 100,200 "
    "--windows 100_200 -q -o model";

// The exported model in `dir`/model (300 discs, 200 steps), its assembly cached in `dir`.
tridem::app::RunData export_model(const fs::path& dir, const std::string& extra = "") {
  const auto r = run_tridem(dir, kModel + " --assembly-cache '" + dir.string() + "'" + extra);
  INFO(r.err);
  REQUIRE(r.status == 0);
  return tridem::app::read_run_file(dir / "model" / tridem::app::kLammpsModel);
}

// The lines of a data-file section ("Atoms # bond", "Bonds", ...), split into words.
std::vector<std::vector<std::string>> section(const std::string& text, const std::string& title) {
  std::istringstream in(text.substr(text.find("\n" + title + "\n") + title.size() + 2));
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // the blank line after the title
  while (std::getline(in, line) && !line.empty()) {
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string s; words >> s;) w.push_back(s);
    rows.push_back(w);
  }
  return rows;
}

// The input's "bond_coeff <type> ..." lines, or its "fix breakK all bond/break <every> <type>
// <Rmax>" lines ("fix"), by bond type.
std::map<int, std::vector<std::string>> input_lines(const std::string& text,
                                                    const std::string& first) {
  std::map<int, std::vector<std::string>> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string s; words >> s;) w.push_back(s);
    if (first == "fix") {
      if (w.size() > 6 && w[0] == "fix" && w[3] == "bond/break") out[std::stoi(w[5])] = w;
    } else if (w.size() > 2 && w[0] == first) {
      out[std::stoi(w[1])] = w;
    }
  }
  return out;
}

// Dumps in LAMMPS's layout for `run`'s step-0 positions (every bond intact) at `step`.
void write_dumps(const fs::path& dir, const tridem::app::RunData& run, long step) {
  fs::create_directories(dir / "dumps");
  std::ofstream d(tridem::app::lammps_disc_dump(dir, step));
  d << "ITEM: TIMESTEP\n"
    << step << "\nITEM: NUMBER OF ATOMS\n"
    << run.particles
    << "\nITEM: BOX BOUNDS ss ss pp\n0 1\n0 1\n-0.5 0.5\nITEM: ATOMS id x y vx vy\n";
  char buf[128];
  for (long i = 0; i < run.particles; ++i) {
    std::snprintf(buf, sizeof buf, "%ld %.17g %.17g 0 0\n", i + 1, run.initial_position(0, i),
                  run.initial_position(1, i));
    d << buf;
  }
  std::ofstream b(tridem::app::lammps_bond_dump(dir, step));
  b << "ITEM: TIMESTEP\n"
    << step << "\nITEM: NUMBER OF ENTRIES\n"
    << run.bond_i.size()
    << "\nITEM: BOX BOUNDS ss ss pp\n0 1\n0 1\n-0.5 0.5\nITEM: ENTRIES c_bond_list[1] "
       "c_bond_list[2] c_bond_list[3] \n";
  for (std::size_t k = 0; k < run.bond_i.size(); ++k)
    b << run.bond_j[k] + 1 << ' ' << run.bond_i[k] + 1 << " 1 \n";
}

// Replaces line `line` (1-based) of `path` by `text`.
void replace_line(const fs::path& path, int line, const std::string& text) {
  std::istringstream in(slurp(path));
  std::ostringstream out;
  int k = 0;
  for (std::string l; std::getline(in, l);) out << (++k == line ? text : l) << '\n';
  std::ofstream(path, std::ios::binary) << out.str();
}

}  // namespace

TEST_CASE(
    "export lammps: the data file and input hold the model's discs, bonds, rest lengths and groups",
    "[apps][lammps]") {
  TempDir dir("lammps-export");
  const tridem::app::RunData model = export_model(dir.path);
  const std::string data = slurp(dir.path / "model" / "discs.data");
  const std::string input = slurp(dir.path / "model" / "in.tridem");
  REQUIRE(model.particles == 300);
  REQUIRE(data.find("\n300 atoms\n") != std::string::npos);
  REQUIRE(data.find("\n" + std::to_string(model.bond_i.size()) + " bonds\n") != std::string::npos);

  // atoms: id, molecule = kind, type by radius with the disc's mass, the exported position
  const auto atoms = section(data, "Atoms # bond");
  const auto masses = section(data, "Masses");
  REQUIRE(atoms.size() == 300);
  std::map<std::string, double> radius_of_type;
  for (const auto& a : atoms) {
    const int id = std::stoi(a[0]) - 1;
    REQUIRE(std::stoi(a[1]) == model.kind[id]);
    REQUIRE(std::stod(masses.at(std::stoi(a[2]) - 1)[1]) == model.mass[id]);
    if (radius_of_type.count(a[2]) == 0) radius_of_type[a[2]] = model.radius[id];
    REQUIRE(radius_of_type[a[2]] == model.radius[id]);
    REQUIRE(std::stod(a[3]) == model.initial_position(0, id));
    REQUIRE(std::stod(a[4]) == model.initial_position(1, id));
  }
  // groups by molecule: free, welded footwall, welded hanging wall
  REQUIRE(
      input.find(
          "group free molecule 0\ngroup footwall molecule 1\ngroup hanging_wall molecule 2\n") !=
      std::string::npos);
  REQUIRE(input.find("fix integrate free nve\n") != std::string::npos);
  REQUIRE(input.find("fix hanging_wall hanging_wall move linear ") != std::string::npos);

  // bonds: the model's pairs; each type's rest length within the tolerance (0.0025) of the bond's,
  // its breaking distance (1 + eps_b) R_type, checked every step where R_type is a contact sum
  const auto bonds = section(data, "Bonds");
  const auto coeff = input_lines(input, "bond_coeff");
  const auto breaks = input_lines(input, "fix");
  REQUIRE(bonds.size() == model.bond_i.size());
  REQUIRE(coeff.size() == breaks.size());
  double worst = 0;
  long exact = 0;
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    REQUIRE(std::stoi(bonds[b][2]) == model.bond_i[b] + 1);
    REQUIRE(std::stoi(bonds[b][3]) == model.bond_j[b] + 1);
    const int type = std::stoi(bonds[b][1]);
    REQUIRE(std::stod(coeff.at(type)[2]) == 10.0);  // K/2
    const double R = std::stod(coeff.at(type)[3]);
    const double error = std::abs(R - model.rest_length[b]) / model.rest_length[b];
    worst = std::max(worst, error);
    exact += error == 0;
    REQUIRE(std::stod(breaks.at(type)[6]) == Approx((1 + 0.05) * R).epsilon(1e-15));
    const bool contact_sum = R == model.radius[model.bond_i[b]] + model.radius[model.bond_j[b]];
    if (contact_sum) REQUIRE(breaks.at(type)[4] == "1");
  }
  REQUIRE(worst <= 0.0025);
  REQUIRE(exact >
          static_cast<long>(bonds.size()) / 2);  // `contact`: most bonds have R = r_i + r_j exactly
  // dumps at the frames and the window ends; the run length
  REQUIRE(input.find("variable dump_next equal \"100+(step>=100)*100+(step>=200)*200\"\n") !=
          std::string::npos);
  REQUIRE(input.find("\nrun 200\n") != std::string::npos);
  REQUIRE(fs::exists(dir.path / "model" / "contact.table"));
  REQUIRE(slurp(dir.path / "model" / "README").find("mpirun -n 2 lmp -in in.tridem") !=
          std::string::npos);
}

TEST_CASE("lammps rest-length classes: contact sums exact, the others within the tolerance",
          "[apps][lammps]") {
  using tridem::app::rest_length_classes;
  // three bonds at the contact sum 1.0, one 0.1 % above it, two near 1.5 with gaps, one alone
  const std::vector<double> R{1.0, 1.0, 1.0, 1.001, 1.52, 1.525, 1.9};
  const std::vector<double> sum{1.0, 1.0, 1.0, 1.0, 1.5, 1.5, 1.8};
  const auto c = rest_length_classes(R, sum, 0.0025);
  REQUIRE(c.rest_length == std::vector<double>{1.0, 0.5 * (1.52 + 1.525), 1.9});
  REQUIRE(c.anchored == std::vector<bool>{true, false, false});
  REQUIRE(c.type_of_bond == std::vector<int>{1, 1, 1, 1, 2, 2, 3});
  REQUIRE(c.exact_bonds == 4);
  REQUIRE(c.max_relative_error == Approx((1.5225 - 1.52) / 1.52));  // the span's lower end
  REQUIRE(c.max_relative_error <= 0.0025);
  REQUIRE_THROWS_WITH(rest_length_classes(R, sum, 0),
                      "--rest-length-tolerance = 0: must lie in (0, 0.5)");
}

TEST_CASE(
    "import lammps: dumps read back bit for bit, bad dumps exit 2 with the file, line and rule",
    "[apps][lammps]") {
  TempDir dir("lammps-import");
  const tridem::app::RunData model = export_model(dir.path);
  const fs::path m = dir.path / "model";
  for (long step : {100L, 200L}) write_dumps(m, model, step);
  {
    const auto r = run_tridem(dir.path, "import lammps model -o run.h5");
    INFO(r.err);
    REQUIRE(r.status == 0);
    const tridem::app::RunData run = tridem::app::read_run_file(dir.path / "run.h5");
    REQUIRE(run.complete);
    REQUIRE(run.config == model.config);
    REQUIRE(run.frames.size() == 2);
    REQUIRE(run.frames.at(200).position == model.initial_position);
    REQUIRE(run.frames.at(200).slip == 200 * 2.5e-5);  // the default slip per step
    REQUIRE(run.frames.at(200).broken_bonds == 0);
    REQUIRE(run.displacement.at({100, 200}).isZero(0));
    REQUIRE(run.surface.size() == 2);
    REQUIRE(run.break_step == std::vector<std::int64_t>(model.bond_i.size(), -1));
  }
  const std::string discs = "model/dumps/discs.200.txt", bonds = "model/dumps/bonds.200.txt";
  struct Bad {
    std::string file;
    int line;  // 0: remove the file
    std::string text;
    std::string expect;
  };
  const std::vector<Bad> cases{
      {discs, 0, "", discs + " = (missing): no such dump: did the LAMMPS run reach this step?"},
      {discs, 9, "ITEM: ATOMS id x y",
       discs + ":9 = \"ITEM: ATOMS id x y\": expected \"ITEM: ATOMS id x y vx vy\" (the columns "
               "in.tridem dumps)"},
      {discs, 10, "1 abc 2 0 0", discs + ":10 = \"abc\": x must be a number"},
      {discs, 10, "1 1 2 0", discs + ":10 = \"1 1 2 0\": expected 5 columns"},
      {discs, 10, "301 1 2 0 0", discs + ":10 = \"301\": the atom id must lie in [1, 300]"},
      {discs, 11, "1 1 2 0 0", discs + ":11 = \"1\": the atom id appears twice"},
      {discs, 2, "150", discs + ":2 = \"150\": the timestep must be 200 (the file's name)"},
      {bonds, 10, "1 x 1", bonds + ":10 = \"x\": the second atom id must be an integer"},
      {bonds, 10, "0 2 1", bonds + ":10 = \"0\": the first atom id must lie in [1, 300]"},
      {bonds, 10, "1 300 1", bonds + ":10 = \"1 300\": not a bond of the exported model"},
  };
  for (const Bad& c : cases) {
    INFO(c.expect);
    write_dumps(m, model, 200);
    if (c.line == 0)
      fs::remove(dir.path / c.file);
    else
      replace_line(dir.path / c.file, c.line, c.text);
    const auto r = run_tridem(dir.path, "import lammps model -o bad.h5");
    CHECK(r.status == 2);
    CHECK(r.err == "tridem: error: " + c.expect + "\n");
    CHECK_FALSE(fs::exists(dir.path / "bad.h5"));
  }
}
