// Checkpoint of a Simulation: the state's arrays in binary, for a bitwise-exact resume; the pair
// list is rebuilt from xref / slip_ref as the run built it.
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

#include "dem/simulation.hpp"
#include "integrator.hpp"
#include "neighbours.hpp"
#include "state.hpp"

namespace tridem::dem {

namespace {

constexpr char kMagic[16] = "TRIDEM-DEM-CK01";
// Opens the per-pair block (State::per_pair: each disc's layer and K, each bond's eps_b and K),
// written before the trailer only when pairs differ, so a homogeneous run's checkpoint has the
// bytes it had before layers existed.
constexpr char kPerPairMagic[16] = "TRIDEM-DEM-PP01";

// The Effect::trajectory parameters (dem/params.hpp), the layers (none in a homogeneous run, whose
// fingerprint is unchanged) and the set-up; observers, steps and threads may differ on resume.
std::vector<double> fingerprint(const Params& p, const SetupOptions& o) {
  std::vector<double> fp = trajectory_values(p);
  if (!p.layers.empty()) {
    fp.push_back(static_cast<double>(p.layers.size()));
    for (const Layer& l : p.layers)
      fp.insert(fp.end(), {l.thickness, l.breaking_strain, l.spring_constant});
    fp.push_back(p.interface_breaking_strain);
  }
  fp.insert(fp.end(), {double(o.bond), double(o.weld), double(o.walls)});
  return fp;
}

struct Writer {
  std::ostream& os;
  template <class T>
  void pod(const T& v) {
    os.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod<std::uint64_t>(v.size());
    if (!v.empty()) os.write(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
  }
  void mat(const Eigen::Matrix2Xd& m) {
    pod<std::uint64_t>(m.cols());
    os.write(reinterpret_cast<const char*>(m.data()), sizeof(double) * m.size());
  }
  void vecd(const Eigen::VectorXd& m) {
    pod<std::uint64_t>(m.size());
    os.write(reinterpret_cast<const char*>(m.data()), sizeof(double) * m.size());
  }
};

[[noreturn]] void bad_checkpoint(const std::string& why) {
  throw std::invalid_argument("checkpoint = <stream>: " + why);
}

struct Reader {
  std::istream& is;
  std::uint64_t limit;
  template <class T>
  T pod() {
    T v{};
    is.read(reinterpret_cast<char*>(&v), sizeof(T));
    if (!is) bad_checkpoint("truncated");
    return v;
  }
  std::uint64_t size() {
    const auto n = pod<std::uint64_t>();
    if (n > limit) bad_checkpoint("corrupt (array size " + std::to_string(n) + ")");
    return n;
  }
  template <class T>
  std::vector<T> vec() {
    std::vector<T> v(size());
    if (!v.empty()) is.read(reinterpret_cast<char*>(v.data()), sizeof(T) * v.size());
    if (!is) bad_checkpoint("truncated");
    return v;
  }
  Eigen::Matrix2Xd mat() {
    Eigen::Matrix2Xd m(2, size());
    is.read(reinterpret_cast<char*>(m.data()), sizeof(double) * m.size());
    if (!is) bad_checkpoint("truncated");
    return m;
  }
  Eigen::VectorXd vecd() {
    Eigen::VectorXd m(size());
    is.read(reinterpret_cast<char*>(m.data()), sizeof(double) * m.size());
    if (!is) bad_checkpoint("truncated");
    return m;
  }
};

}  // namespace

void Simulation::save_checkpoint(std::ostream& os) const {
  const State& s = *s_;
  Writer w{os};
  os.write(kMagic, sizeof kMagic);
  w.vec(fingerprint(s.p, s.opt));
  w.pod(s.n);
  w.pod(s.step);
  w.pod(s.thickness);
  w.pod(s.geo);
  w.mat(s.x);
  w.mat(s.v);
  w.mat(s.a);
  w.mat(s.x0);
  w.mat(s.xref);
  w.vecd(s.r);
  w.vecd(s.m);
  w.vec(s.kind);
  w.vec(s.bed);
  w.vec(s.orig);
  w.vec(s.bi);
  w.vec(s.bj);
  w.vec(s.brest);
  w.vec(s.bbreak);
  w.pod(s.nbroken);
  w.pod(s.max_bonds);
  w.pod(s.slip_ref);
  w.pod(s.rebuilds);
  if (grows(s.p)) {  // a run without growth keeps the format of the runs before growth
    w.vec(s.deposited_step);
    w.vec(s.bond_formed_step);
    w.vec(s.growth_beds);
  }
  w.pod<std::uint64_t>(s.window_starts.size());
  for (const auto& [step, pos] : s.window_starts) {
    w.pod(step);
    w.mat(pos);
  }
  if (s.per_pair) {
    os.write(kPerPairMagic, sizeof kPerPairMagic);
    w.vec(s.layer);
    w.vecd(s.disc_K);
    w.vec(s.bstrain);
    w.vec(s.bK);
  }
  os.write(kMagic, sizeof kMagic);  // trailer: detects truncation at the very end
  if (!os) throw std::runtime_error("checkpoint: write failed");
}

Simulation Simulation::load_checkpoint(std::istream& is, const Params& p) {
  p.validate();
  char magic[sizeof kMagic];
  is.read(magic, sizeof magic);
  if (!is || std::memcmp(magic, kMagic, sizeof magic) != 0)
    bad_checkpoint("not a tridem DEM checkpoint");
  Reader rd{is, 1ull << 32};
  const std::vector<double> fp = rd.vec<double>();
  // SetupOptions are the last three entries of the fingerprint.
  if (fp.size() < 3) bad_checkpoint("corrupt header");
  SetupOptions opt{fp[fp.size() - 3] != 0, fp[fp.size() - 2] != 0, fp[fp.size() - 1] != 0};
  if (fp != fingerprint(p, opt))
    bad_checkpoint("written with other parameters than the ones given");
  Simulation sim;
  State& s = *sim.s_;
  s.p = p;
  s.opt = opt;
  s.n = rd.pod<int>();
  s.step = rd.pod<long>();
  s.thickness = rd.pod<double>();
  s.geo = rd.pod<Geometry>();
  s.x = rd.mat();
  s.v = rd.mat();
  s.a = rd.mat();
  s.x0 = rd.mat();
  s.xref = rd.mat();
  s.r = rd.vecd();
  s.m = rd.vecd();
  s.kind = rd.vec<std::int8_t>();
  s.bed = rd.vec<int>();
  s.orig = rd.vec<int>();
  s.bi = rd.vec<int>();
  s.bj = rd.vec<int>();
  s.brest = rd.vec<double>();
  s.bbreak = rd.vec<long>();
  s.nbroken = rd.pod<long>();
  s.max_bonds = rd.pod<int>();
  s.slip_ref = rd.pod<double>();
  s.rebuilds = rd.pod<long>();
  if (grows(p)) {
    s.deposited_step = rd.vec<long>();
    s.bond_formed_step = rd.vec<long>();
    s.growth_beds = rd.vec<GrowthBed>();
  }
  const auto nw = rd.pod<std::uint64_t>();
  if (nw > 100000) bad_checkpoint("corrupt window count");
  for (std::uint64_t k = 0; k < nw; ++k) {
    const long step = rd.pod<long>();
    s.window_starts[step] = rd.mat();
  }
  is.read(magic, sizeof magic);
  s.per_pair = is && std::memcmp(magic, kPerPairMagic, sizeof magic) == 0;
  if (s.per_pair) {
    s.layer = rd.vec<int>();
    s.disc_K = rd.vecd();
    s.bstrain = rd.vec<double>();
    s.bK = rd.vec<double>();
    is.read(magic, sizeof magic);
  }
  if (!is || std::memcmp(magic, kMagic, sizeof magic) != 0) bad_checkpoint("truncated");
  const auto n = static_cast<long>(s.n);
  if (!s.per_pair) {  // a homogeneous run: every disc and bond of Params' K and eps_b
    s.layer.assign(s.n, 0);
    s.disc_K = Eigen::VectorXd::Constant(s.n, p.spring_constant);
    s.bstrain.assign(s.bi.size(), p.breaking_strain);
    s.bK.assign(s.bi.size(), p.spring_constant);
  }
  if (long(s.layer.size()) != n || s.disc_K.size() != n || s.bstrain.size() != s.bi.size() ||
      s.bK.size() != s.bi.size())
    bad_checkpoint("inconsistent per-pair strengths");
  if (n <= 0 || s.x.cols() != n || s.v.cols() != n || s.a.cols() != n || s.x0.cols() != n ||
      s.xref.cols() != n || s.r.size() != n || s.m.size() != n || long(s.kind.size()) != n ||
      long(s.bed.size()) != n || long(s.orig.size()) != n || s.bi.size() != s.bj.size() ||
      s.bi.size() != s.brest.size() || s.bi.size() != s.bbreak.size() ||
      !(s.deposited_step.empty() || long(s.deposited_step.size()) == n) ||
      !(s.bond_formed_step.empty() || s.bond_formed_step.size() == s.bi.size()))
    bad_checkpoint("inconsistent array sizes");
  s.cur.assign(n, -1);
  for (int k = 0; k < s.n; ++k) {
    if (s.orig[k] < 0 || s.orig[k] >= s.n || s.cur[s.orig[k]] != -1)
      bad_checkpoint("corrupt permutation");
    s.cur[s.orig[k]] = k;
  }
  for (std::size_t b = 0; b < s.bi.size(); ++b)
    if (s.bi[b] < 0 || s.bj[b] < 0 || s.bi[b] >= s.n || s.bj[b] >= s.n)
      bad_checkpoint("corrupt bond");
  // tridem checkpoints only finite states (dem::run checks before every event): anything else is
  // damaged or foreign, and the list build below would take cell indices from it
  if (!(s.x.allFinite() && s.v.allFinite() && s.a.allFinite() && s.x0.allFinite() &&
        s.xref.allFinite() && s.r.allFinite() && s.m.allFinite()))
    bad_checkpoint("positions, velocities or masses not finite");
  s.inv_m = s.m.cwiseInverse();
  set_damping(s);
  index_kinds(s);
  build_list(s);
  --s.rebuilds;  // restoring the list is not a rebuild of the run
  return sim;
}

}  // namespace tridem::dem
