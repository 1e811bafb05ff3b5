#include "io/run_file.hpp"

#include <hdf5.h>

#include <charconv>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "common/errors.hpp"

namespace tridem::app {

namespace {

// ---- minimal RAII over the HDF5 C API (only what the run file needs) -------------------------

class Hid {
 public:
  Hid() = default;
  Hid(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Hid(Hid&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Hid& operator=(Hid&& o) noexcept {
    std::swap(id_, o.id_);
    std::swap(close_, o.close_);
    return *this;
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  ~Hid() {
    if (id_ >= 0 && close_ != nullptr) close_(id_);
  }
  [[nodiscard]] hid_t get() const { return id_; }
  [[nodiscard]] bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

// Failures while reading are the input's fault (truncated, foreign, incomplete layout): they
// become InputError with the file's path; the reader catches ReadFailure and rethrows.
struct ReadFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void write_check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5 write failed: " + what);
}
hid_t write_check_id(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5 write failed: " + what);
  return id;
}

template <class T> hid_t native_type();
template <> hid_t native_type<double>() { return H5T_NATIVE_DOUBLE; }
template <> hid_t native_type<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> hid_t native_type<std::uint64_t>() { return H5T_NATIVE_UINT64; }
template <> hid_t native_type<std::int32_t>() { return H5T_NATIVE_INT32; }
template <> hid_t native_type<std::int8_t>() { return H5T_NATIVE_INT8; }
template <> hid_t native_type<std::uint8_t>() { return H5T_NATIVE_UINT8; }

// Standard (little-endian) file types so the file reads the same on any machine.
template <class T> hid_t file_type();
template <> hid_t file_type<double>() { return H5T_IEEE_F64LE; }
template <> hid_t file_type<std::int64_t>() { return H5T_STD_I64LE; }
template <> hid_t file_type<std::uint64_t>() { return H5T_STD_U64LE; }
template <> hid_t file_type<std::int32_t>() { return H5T_STD_I32LE; }
template <> hid_t file_type<std::int8_t>() { return H5T_STD_I8LE; }
template <> hid_t file_type<std::uint8_t>() { return H5T_STD_U8LE; }

// Object creation properties without modification times: the same run gives the same bytes.
Hid untimed_dataset_props() {
  Hid p(write_check_id(H5Pcreate(H5P_DATASET_CREATE), "property list"), H5Pclose);
  write_check(H5Pset_obj_track_times(p.get(), 0), "track times");
  return p;
}
Hid untimed_group_props() {
  Hid p(write_check_id(H5Pcreate(H5P_GROUP_CREATE), "property list"), H5Pclose);
  write_check(H5Pset_obj_track_times(p.get(), 0), "track times");
  return p;
}

Hid create_group(hid_t loc, const std::string& name) {
  Hid props = untimed_group_props();
  return Hid(write_check_id(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, props.get(), H5P_DEFAULT), name),
             H5Gclose);
}

Hid string_type() {
  Hid t(write_check_id(H5Tcopy(H5T_C_S1), "string type"), H5Tclose);
  write_check(H5Tset_size(t.get(), H5T_VARIABLE), "string size");
  write_check(H5Tset_cset(t.get(), H5T_CSET_UTF8), "string cset");
  return t;
}

void write_attr_string(hid_t loc, const std::string& name, const std::string& value) {
  Hid type = string_type();
  Hid space(write_check_id(H5Screate(H5S_SCALAR), name), H5Sclose);
  Hid attr(write_check_id(H5Acreate2(loc, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), name),
           H5Aclose);
  const char* text = value.c_str();
  write_check(H5Awrite(attr.get(), type.get(), &text), name);
}

template <class T>
void write_attr(hid_t loc, const std::string& name, T value) {
  Hid space(write_check_id(H5Screate(H5S_SCALAR), name), H5Sclose);
  Hid attr(write_check_id(H5Acreate2(loc, name.c_str(), file_type<T>(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                          name),
           H5Aclose);
  write_check(H5Awrite(attr.get(), native_type<T>(), &value), name);
}

// rows x cols dataset (cols == 0: one-dimensional) from row-major data.
template <class T>
void write_dataset(hid_t loc, const std::string& name, const T* data, std::size_t rows, std::size_t cols = 0) {
  const hsize_t dims[2] = {rows, cols};
  Hid space(write_check_id(H5Screate_simple(cols == 0 ? 1 : 2, dims, nullptr), name), H5Sclose);
  Hid props = untimed_dataset_props();
  Hid set(write_check_id(H5Dcreate2(loc, name.c_str(), file_type<T>(), space.get(), H5P_DEFAULT, props.get(),
                                    H5P_DEFAULT),
                         name),
          H5Dclose);
  if (rows * std::max<std::size_t>(cols, 1) > 0)
    write_check(H5Dwrite(set.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), name);
}

template <class T>
void write_vector(hid_t loc, const std::string& name, const std::vector<T>& v) {
  write_dataset(loc, name, v.data(), v.size());
}
void write_vector(hid_t loc, const std::string& name, const Eigen::VectorXd& v) {
  write_dataset(loc, name, v.data(), static_cast<std::size_t>(v.size()));
}
// Matrix2Xd is column-major 2 x N: its memory is exactly a row-major N x 2 array.
void write_points(hid_t loc, const std::string& name, const Eigen::Matrix2Xd& m) {
  write_dataset(loc, name, m.data(), static_cast<std::size_t>(m.cols()), 2);
}

// ---- reading --------------------------------------------------------------------------------

Hid open_group(hid_t loc, const std::string& name) {
  hid_t g = -1;
  H5E_BEGIN_TRY { g = H5Gopen2(loc, name.c_str(), H5P_DEFAULT); }
  H5E_END_TRY;
  if (g < 0) throw ReadFailure("group " + name + " is missing");
  return Hid(g, H5Gclose);
}

bool has_link(hid_t loc, const std::string& name) {
  htri_t r = -1;
  H5E_BEGIN_TRY { r = H5Lexists(loc, name.c_str(), H5P_DEFAULT); }
  H5E_END_TRY;
  return r > 0;
}

std::string read_attr_string(hid_t loc, const std::string& name) {
  hid_t a = -1;
  H5E_BEGIN_TRY { a = H5Aopen(loc, name.c_str(), H5P_DEFAULT); }
  H5E_END_TRY;
  if (a < 0) throw ReadFailure("attribute " + name + " is missing");
  Hid attr(a, H5Aclose);
  Hid type(H5Aget_type(attr.get()), H5Tclose);
  if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING)
    throw ReadFailure("attribute " + name + " is not a string");
  Hid space(H5Aget_space(attr.get()), H5Sclose);
  if (!space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1)
    throw ReadFailure("attribute " + name + " is not a scalar");
  herr_t status = -1;
  if (H5Tis_variable_str(type.get()) > 0) {
    Hid mem = string_type();
    char* text = nullptr;
    H5E_BEGIN_TRY { status = H5Aread(attr.get(), mem.get(), &text); }
    H5E_END_TRY;
    if (status < 0 || text == nullptr) throw ReadFailure("attribute " + name + " is unreadable");
    std::string out(text);
    H5free_memory(text);
    return out;
  }
  const std::size_t size = H5Tget_size(type.get());
  std::string out(size, '\0');
  Hid mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem.get(), size);
  H5E_BEGIN_TRY { status = H5Aread(attr.get(), mem.get(), out.data()); }
  H5E_END_TRY;
  if (status < 0) throw ReadFailure("attribute " + name + " is unreadable");
  out.resize(std::strlen(out.c_str()));
  return out;
}

template <class T>
T read_attr(hid_t loc, const std::string& name) {
  hid_t a = -1;
  H5E_BEGIN_TRY { a = H5Aopen(loc, name.c_str(), H5P_DEFAULT); }
  H5E_END_TRY;
  if (a < 0) throw ReadFailure("attribute " + name + " is missing");
  Hid attr(a, H5Aclose);
  Hid space(H5Aget_space(attr.get()), H5Sclose);
  if (!space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1)
    throw ReadFailure("attribute " + name + " is not a scalar");
  T value{};
  herr_t status = -1;
  H5E_BEGIN_TRY { status = H5Aread(attr.get(), native_type<T>(), &value); }
  H5E_END_TRY;
  if (status < 0) throw ReadFailure("attribute " + name + " is unreadable or not a number");
  return value;
}

// Reads a 1-D (cols == 0) or rows x cols dataset; `rows` < 0 accepts any row count.
template <class T>
std::vector<T> read_dataset(hid_t loc, const std::string& name, long rows, std::size_t cols, long* rows_out = nullptr) {
  hid_t d = -1;
  H5E_BEGIN_TRY { d = H5Dopen2(loc, name.c_str(), H5P_DEFAULT); }
  H5E_END_TRY;
  if (d < 0) throw ReadFailure("dataset " + name + " is missing");
  Hid set(d, H5Dclose);
  Hid space(H5Dget_space(set.get()), H5Sclose);
  const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  const int want_rank = cols == 0 ? 1 : 2;
  if (rank != want_rank) throw ReadFailure("dataset " + name + " has rank " + std::to_string(rank) +
                                           ", expected " + std::to_string(want_rank));
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  if (cols != 0 && dims[1] != cols)
    throw ReadFailure("dataset " + name + " has " + std::to_string(dims[1]) + " columns, expected " +
                      std::to_string(cols));
  if (rows >= 0 && dims[0] != static_cast<hsize_t>(rows))
    throw ReadFailure("dataset " + name + " has " + std::to_string(dims[0]) + " rows, expected " +
                      std::to_string(rows));
  std::vector<T> out(dims[0] * std::max<std::size_t>(cols, 1));
  if (!out.empty()) {
    herr_t status = -1;
    H5E_BEGIN_TRY { status = H5Dread(set.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()); }
    H5E_END_TRY;
    if (status < 0) throw ReadFailure("dataset " + name + " is unreadable (truncated file?)");
  }
  if (rows_out) *rows_out = static_cast<long>(dims[0]);
  return out;
}

Eigen::Matrix2Xd read_points(hid_t loc, const std::string& name, long rows) {
  long n = 0;
  std::vector<double> v = read_dataset<double>(loc, name, rows, 2, &n);
  Eigen::Matrix2Xd m(2, n);
  std::copy(v.begin(), v.end(), m.data());
  return m;
}

Eigen::VectorXd read_eigen_vector(hid_t loc, const std::string& name, long rows) {
  std::vector<double> v = read_dataset<double>(loc, name, rows, 0);
  return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

std::vector<std::string> member_names(hid_t group) {
  H5G_info_t info;
  if (H5Gget_info(group, &info) < 0) throw ReadFailure("group listing unreadable");
  std::vector<std::string> names;
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t len = H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (len < 0) throw ReadFailure("group listing unreadable");
    std::string name(static_cast<std::size_t>(len) + 1, '\0');
    H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), name.size(), H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(len));
    names.push_back(name);
  }
  return names;
}

long parse_step(const std::string& text, const std::string& where) {
  long v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size())
    throw ReadFailure(where + "/" + text + " is not named by a step number");
  return v;
}

Hid open_file_for_reading(const std::filesystem::path& path, const std::string& field) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw input_error(field, path.string(), "file does not exist");
  hid_t f = -1;
  H5E_BEGIN_TRY { f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT); }
  H5E_END_TRY;
  if (f < 0) throw input_error(field, path.string(), "not a readable HDF5 file (truncated or another format)");
  return Hid(f, H5Fclose);
}

// ---- the layout -----------------------------------------------------------------------------

void write_layout(hid_t file, const RunData& d) {
  write_attr_string(file, "version", d.version);
  write_attr_string(file, "config", d.config);
  write_attr_string(file, "units", d.units);
  write_attr<std::int64_t>(file, "seed", static_cast<std::int64_t>(d.seed));
  write_attr(file, "fault_dip_deg", d.fault_dip_deg);
  write_attr(file, "breaking_strain", d.breaking_strain);
  write_attr(file, "slip_per_step", d.slip_per_step);
  write_attr(file, "tip_x", d.tip_x);
  write_attr(file, "tip_y", d.tip_y);
  write_attr(file, "basement_top_y", d.basement_top_y);
  write_attr(file, "width", d.width);
  write_attr<std::int64_t>(file, "particles", d.particles);
  write_attr<std::int64_t>(file, "steps", d.steps);
  write_attr(file, "mean_bonds_per_particle", d.mean_bonds_per_particle);
  write_attr<std::int32_t>(file, "complete", d.complete ? 1 : 0);

  {
    Hid g = create_group(file, "particles");
    write_vector(g.get(), "radius", d.radius);
    write_vector(g.get(), "mass", d.mass);
    write_vector(g.get(), "kind", d.kind);
    write_vector(g.get(), "bed", d.bed);
    write_points(g.get(), "initial_position", d.initial_position);
    // 0..N-1: the XDMF sidecar's Polyvertex connectivity (one point cell per disc).
    std::vector<std::int32_t> id(static_cast<std::size_t>(d.particles));
    for (std::size_t k = 0; k < id.size(); ++k) id[k] = static_cast<std::int32_t>(k);
    write_vector(g.get(), "id", id);
  }
  {
    Hid g = create_group(file, "bonds");
    std::vector<std::int32_t> pairs(2 * d.bond_i.size());
    for (std::size_t k = 0; k < d.bond_i.size(); ++k) {
      pairs[2 * k] = d.bond_i[k];
      pairs[2 * k + 1] = d.bond_j[k];
    }
    write_dataset(g.get(), "pairs", pairs.data(), d.bond_i.size(), 2);
    write_vector(g.get(), "rest_length", d.rest_length);
    write_vector(g.get(), "break_step", d.break_step);
  }
  {
    Hid g = create_group(file, "frames");
    for (const auto& [step, f] : d.frames) {
      Hid fg = create_group(g.get(), std::to_string(step));
      write_attr<std::int64_t>(fg.get(), "step", f.step);
      write_attr(fg.get(), "slip", f.slip);
      write_attr(fg.get(), "time", f.time);
      write_attr<std::int64_t>(fg.get(), "broken_bonds", f.broken_bonds);
      write_points(fg.get(), "position", f.position);
      write_points(fg.get(), "velocity", f.velocity);
      write_points(fg.get(), "hanging_wall_outline", f.hanging_wall_outline);
      write_points(fg.get(), "footwall_outline", f.footwall_outline);
      write_vector(fg.get(), "bond_intact", f.bond_intact);
    }
  }
  {
    Hid g = create_group(file, "displacement");
    for (const auto& [window, disp] : d.displacement) {
      const std::string name = std::to_string(window.first) + "_" + std::to_string(window.second);
      write_points(g.get(), name, disp);
    }
  }
  {
    Hid g = create_group(file, "tip");
    write_vector(g.get(), "step", d.tip.step);
    write_vector(g.get(), "slip", d.tip.slip);
    write_vector(g.get(), "x", d.tip.x);
    write_vector(g.get(), "y", d.tip.y);
  }
  {
    Hid g = create_group(file, "surface");
    for (const auto& [step, s] : d.surface) {
      std::vector<double> xy(2 * s.x.size());
      for (std::size_t k = 0; k < s.x.size(); ++k) {
        xy[2 * k] = s.x[k];
        xy[2 * k + 1] = s.y[k];
      }
      const std::string name = std::to_string(step);
      write_dataset(g.get(), name, xy.data(), s.x.size(), 2);
      Hid set(H5Dopen2(g.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
      write_attr(set.get(), "forelimb_dip_deg", s.forelimb_dip_deg);
    }
  }
}

RunData read_layout(hid_t file) {
  RunData d;
  d.version = read_attr_string(file, "version");
  if (d.version.rfind("tridem-run ", 0) != 0)
    throw ReadFailure("root attribute version = \"" + d.version + "\" is not a tridem run file");
  d.config = read_attr_string(file, "config");
  d.units = read_attr_string(file, "units");
  d.seed = static_cast<std::uint64_t>(read_attr<std::int64_t>(file, "seed"));
  d.fault_dip_deg = read_attr<double>(file, "fault_dip_deg");
  d.breaking_strain = read_attr<double>(file, "breaking_strain");
  d.slip_per_step = read_attr<double>(file, "slip_per_step");
  d.tip_x = read_attr<double>(file, "tip_x");
  d.tip_y = read_attr<double>(file, "tip_y");
  d.basement_top_y = read_attr<double>(file, "basement_top_y");
  d.width = read_attr<double>(file, "width");
  d.particles = read_attr<std::int64_t>(file, "particles");
  d.steps = read_attr<std::int64_t>(file, "steps");
  d.mean_bonds_per_particle = read_attr<double>(file, "mean_bonds_per_particle");
  d.complete = read_attr<std::int32_t>(file, "complete") == 1;
  const long n = static_cast<long>(d.particles);

  {
    Hid g = open_group(file, "particles");
    d.radius = read_eigen_vector(g.get(), "radius", n);
    d.mass = read_eigen_vector(g.get(), "mass", n);
    d.kind = read_dataset<std::int8_t>(g.get(), "kind", n, 0);
    d.bed = read_dataset<std::int32_t>(g.get(), "bed", n, 0);
    d.initial_position = read_points(g.get(), "initial_position", n);
  }
  long m = 0;
  {
    Hid g = open_group(file, "bonds");
    std::vector<std::int32_t> pairs = read_dataset<std::int32_t>(g.get(), "pairs", -1, 2, &m);
    d.bond_i.resize(static_cast<std::size_t>(m));
    d.bond_j.resize(static_cast<std::size_t>(m));
    for (long k = 0; k < m; ++k) {
      d.bond_i[k] = pairs[2 * k];
      d.bond_j[k] = pairs[2 * k + 1];
    }
    d.rest_length = read_dataset<double>(g.get(), "rest_length", m, 0);
    d.break_step = read_dataset<std::int64_t>(g.get(), "break_step", m, 0);
  }
  {
    Hid g = open_group(file, "frames");
    for (const std::string& name : member_names(g.get())) {
      const long step = parse_step(name, "/frames");
      Hid fg = open_group(g.get(), name);
      RunFrame f;
      f.step = static_cast<long>(read_attr<std::int64_t>(fg.get(), "step"));
      f.slip = read_attr<double>(fg.get(), "slip");
      f.time = read_attr<double>(fg.get(), "time");
      f.broken_bonds = static_cast<long>(read_attr<std::int64_t>(fg.get(), "broken_bonds"));
      f.position = read_points(fg.get(), "position", n);
      f.velocity = read_points(fg.get(), "velocity", n);
      f.hanging_wall_outline = read_points(fg.get(), "hanging_wall_outline", -1);
      f.footwall_outline = read_points(fg.get(), "footwall_outline", -1);
      f.bond_intact = read_dataset<std::uint8_t>(fg.get(), "bond_intact", m, 0);
      d.frames.emplace(step, std::move(f));
    }
  }
  {
    Hid g = open_group(file, "displacement");
    for (const std::string& name : member_names(g.get())) {
      const auto sep = name.find('_');
      if (sep == std::string::npos) throw ReadFailure("/displacement/" + name + " is not named <a>_<b>");
      const long a = parse_step(name.substr(0, sep), "/displacement");
      const long b = parse_step(name.substr(sep + 1), "/displacement");
      d.displacement.emplace(std::make_pair(a, b), read_points(g.get(), name, n));
    }
  }
  {
    Hid g = open_group(file, "tip");
    long k = 0;
    d.tip.step = read_dataset<std::int64_t>(g.get(), "step", -1, 0, &k);
    d.tip.slip = read_dataset<double>(g.get(), "slip", k, 0);
    d.tip.x = read_dataset<double>(g.get(), "x", k, 0);
    d.tip.y = read_dataset<double>(g.get(), "y", k, 0);
  }
  {
    Hid g = open_group(file, "surface");
    for (const std::string& name : member_names(g.get())) {
      const long step = parse_step(name, "/surface");
      long k = 0;
      std::vector<double> xy = read_dataset<double>(g.get(), name, -1, 2, &k);
      SurfaceSample s;
      s.x.resize(static_cast<std::size_t>(k));
      s.y.resize(static_cast<std::size_t>(k));
      for (long i = 0; i < k; ++i) {
        s.x[i] = xy[2 * i];
        s.y[i] = xy[2 * i + 1];
      }
      Hid set(H5Dopen2(g.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
      s.forelimb_dip_deg = read_attr<double>(set.get(), "forelimb_dip_deg");
      d.surface.emplace(step, std::move(s));
    }
  }
  return d;
}

Hid create_file(const std::filesystem::path& path) {
  return Hid(write_check_id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), path.string()),
             H5Fclose);
}

}  // namespace

void write_run_file(const std::filesystem::path& path, const RunData& data) {
  Hid file = create_file(path);
  write_layout(file.get(), data);
  write_check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "flush " + path.string());
}

RunData read_run_file(const std::filesystem::path& path, const std::string& field) {
  Hid file = open_file_for_reading(path, field);
  try {
    return read_layout(file.get());
  } catch (const ReadFailure& e) {
    throw input_error(field, path.string(), std::string("not a tridem run file: ") + e.what());
  }
}

bool is_run_file(const std::filesystem::path& path) {
  try {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return false;
    hid_t f = -1;
    H5E_BEGIN_TRY { f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT); }
    H5E_END_TRY;
    if (f < 0) return false;
    Hid file(f, H5Fclose);
    return read_attr_string(file.get(), "version").rfind("tridem-run ", 0) == 0 &&
           has_link(file.get(), "particles") && has_link(file.get(), "frames");
  } catch (const std::exception&) {
    return false;
  }
}

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c) {
  Hid file = create_file(path);
  write_layout(file.get(), c.data);
  Hid g = create_group(file.get(), "checkpoint");
  write_attr_string(g.get(), "magic", kCheckpointMagic);
  write_attr<std::uint64_t>(g.get(), "config_hash", c.config_hash);
  write_attr<std::int64_t>(g.get(), "step", c.step);
  write_dataset(g.get(), "state", reinterpret_cast<const std::uint8_t*>(c.state.data()), c.state.size());
  write_check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "flush " + path.string());
}

Checkpoint read_checkpoint(const std::filesystem::path& path, std::uint64_t expected_config_hash,
                           const std::string& field) {
  Hid file = open_file_for_reading(path, field);
  Checkpoint c;
  try {
    Hid g = open_group(file.get(), "checkpoint");
    const std::string magic = read_attr_string(g.get(), "magic");
    if (magic != kCheckpointMagic) throw ReadFailure("magic = \"" + magic + "\", expected \"" + kCheckpointMagic + "\"");
    c.config_hash = read_attr<std::uint64_t>(g.get(), "config_hash");
    c.step = static_cast<long>(read_attr<std::int64_t>(g.get(), "step"));
    std::vector<std::uint8_t> bytes = read_dataset<std::uint8_t>(g.get(), "state", -1, 0);
    c.state.assign(bytes.begin(), bytes.end());
    c.data = read_layout(file.get());
  } catch (const ReadFailure& e) {
    throw input_error(field, path.string(), std::string("not a usable tridem checkpoint: ") + e.what());
  }
  if (c.config_hash != expected_config_hash)
    throw input_error(field, path.string(),
                      "checkpoint was written for another configuration (config hash differs); resume "
                      "needs the same command line as the interrupted run");
  return c;
}

void write_assembly_file(const std::filesystem::path& path, const AssemblyFile& a) {
  Hid file = create_file(path);
  write_attr_string(file.get(), "version", "tridem-assembly 1");
  write_attr_string(file.get(), "key", a.key);
  write_attr_string(file.get(), "units", kRunUnits);
  write_attr<std::int64_t>(file.get(), "seed", static_cast<std::int64_t>(a.seed));
  write_attr(file.get(), "width", a.width);
  write_attr(file.get(), "thickness", a.thickness);
  write_points(file.get(), "position", a.position);
  write_vector(file.get(), "radius", a.radius);
  write_check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "flush " + path.string());
}

AssemblyFile read_assembly_file(const std::filesystem::path& path, const std::string& field) {
  Hid file = open_file_for_reading(path, field);
  AssemblyFile a;
  try {
    const std::string version = read_attr_string(file.get(), "version");
    if (version != "tridem-assembly 1") throw ReadFailure("version = \"" + version + "\"");
    a.key = read_attr_string(file.get(), "key");
    a.seed = static_cast<std::uint64_t>(read_attr<std::int64_t>(file.get(), "seed"));
    a.width = read_attr<double>(file.get(), "width");
    a.thickness = read_attr<double>(file.get(), "thickness");
    a.position = read_points(file.get(), "position", -1);
    a.radius = read_eigen_vector(file.get(), "radius", a.position.cols());
  } catch (const ReadFailure& e) {
    throw input_error(field, path.string(), std::string("not a tridem assembly file: ") + e.what());
  }
  return a;
}

std::string xdmf_text(const RunData& d, const std::string& h5_name) {
  const long n = static_cast<long>(d.particles);
  std::ostringstream x;
  auto item = [&](const std::string& path, const char* number_type, int precision, int cols) {
    x << "        <DataItem Dimensions=\"" << n;
    if (cols > 0) x << ' ' << cols;
    x << "\" NumberType=\"" << number_type << "\" Precision=\"" << precision << "\" Format=\"HDF\">"
      << h5_name << ':' << path << "</DataItem>\n";
  };
  auto attribute = [&](const char* name, const char* type, const std::string& path, const char* number_type,
                       int precision, int cols) {
    x << "      <Attribute Name=\"" << name << "\" AttributeType=\"" << type << "\" Center=\"Node\">\n";
    item(path, number_type, precision, cols);
    x << "      </Attribute>\n";
  };
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
    << "    <Grid Name=\"frames\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& [step, f] : d.frames) {
    const std::string base = "/frames/" + std::to_string(step);
    x << "    <Grid Name=\"step_" << step << "\" GridType=\"Uniform\">\n";
    x << "      <Time Value=\"" << f.time << "\"/>\n";
    x << "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\">\n";
    item("/particles/id", "Int", 4, 0);
    x << "      </Topology>\n";
    x << "      <Geometry GeometryType=\"XY\">\n";
    item(base + "/position", "Float", 8, 2);
    x << "      </Geometry>\n";
    attribute("velocity", "Vector", base + "/velocity", "Float", 8, 2);
    attribute("radius", "Scalar", "/particles/radius", "Float", 8, 0);
    attribute("mass", "Scalar", "/particles/mass", "Float", 8, 0);
    attribute("bed", "Scalar", "/particles/bed", "Int", 4, 0);
    attribute("kind", "Scalar", "/particles/kind", "Char", 1, 0);
    x << "    </Grid>\n";
  }
  x << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  return x.str();
}

}  // namespace tridem::app
