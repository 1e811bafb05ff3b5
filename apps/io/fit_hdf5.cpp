#include "io/fit_hdf5.hpp"

#include <cstdint>

#include "common/errors.hpp"
#include "io/fit_schema.hpp"

namespace tridem::app {

namespace {

using namespace fit_schema;

template <class T>
constexpr bool kAttribute = std::is_same_v<T, double> || std::is_same_v<T, long> ||
                            std::is_same_v<T, bool> || std::is_same_v<T, std::string>;

template <class T>
constexpr const char* shape_text() {
  if constexpr (std::is_same_v<T, double>)
    return "a double attribute";
  else if constexpr (std::is_same_v<T, long>)
    return "an integer attribute";
  else if constexpr (std::is_same_v<T, bool>)
    return "an integer attribute 0 or 1";
  else if constexpr (std::is_same_v<T, std::string>)
    return "a string attribute";
  else if constexpr (std::is_same_v<T, Reals>)
    return "a 1-D double dataset";
  else if constexpr (std::is_same_v<T, Integers>)
    return "a 1-D integer dataset";
  else if constexpr (std::is_same_v<T, std::vector<bool>>)
    return "a 1-D int8 dataset of 0 and 1";
  else if constexpr (std::is_same_v<T, Texts>)
    return "a 1-D string dataset";
  else if constexpr (std::is_same_v<T, Eigen::MatrixXd>)
    return "a 2-D double dataset";
  else if constexpr (std::is_same_v<T, ParamNodes> || std::is_same_v<T, Minima>)
    return "a group of groups 0, 1, ...";
  else
    return "a group";
}

// ---- values ----------------------------------------------------------------------------------

void put(h5::Group& g, const std::string& name, double v) {
  g.set_attr(name, v);
}
void put(h5::Group& g, const std::string& name, long v) {
  g.set_attr(name, static_cast<std::int64_t>(v));
}
void put(h5::Group& g, const std::string& name, bool v) {
  g.set_attr(name, std::int64_t{v ? 1 : 0});
}
void put(h5::Group& g, const std::string& name, const std::string& v) {
  g.set_attr(name, v);
}
void put(h5::Group& g, const std::string& name, const Reals& v) {
  g.write(name, v);
}
void put(h5::Group& g, const std::string& name, const Integers& v) {
  g.write(name, std::vector<std::int64_t>(v.begin(), v.end()));
}
void put(h5::Group& g, const std::string& name, const std::vector<bool>& v) {
  g.write(name, std::vector<std::int8_t>(v.begin(), v.end()));
}
void put(h5::Group& g, const std::string& name, const Texts& v) {
  g.write(name, v);
}
void put(h5::Group& g, const std::string& name, const Eigen::MatrixXd& m) {
  g.write(name, m);
}
void put(h5::Group& g, const std::string& name, const ParamNodes& n) {
  h5::Group nodes = g.create_group(name);
  for (std::size_t k = 0; k < n.nodes.size(); ++k) {
    h5::Group node = nodes.create_group(std::to_string(k));
    for (int i = 0; i < fit::kParamCount; ++i)
      if (i != fit::kPs) node.set_attr(std::string(kParamKey[i]), n.nodes[k][i]);
  }
}
void put(h5::Group& g, const std::string& name, const Minima& m) {
  h5::Group list = g.create_group(name);
  for (std::size_t k = 0; k < m.list.size(); ++k) {
    h5::Group e = list.create_group(std::to_string(k));
    const FitMinimumRecord& x = m.list[k];
    for (auto [key, v] :
         {std::pair{"ps", x.ps}, std::pair{"apex_deg", x.apex_deg}, std::pair{"tip_x", x.tip_x},
          std::pair{"tip_y", x.tip_y}, std::pair{"slip", x.slip}, std::pair{"rms", x.rms}})
      e.set_attr(key, v);
    e.set_attr("converged", std::int64_t{x.converged ? 1 : 0});
  }
}
void put(h5::Group& g, const std::string& name, Object) {
  (void)g.require_group(name);
}

// Whether `name` in `g` holds a value of the shape; h5::Error for what HDF5 cannot read as one.
bool get(const h5::Group& g, const std::string& name, double& v) {
  const h5::AttrInfo a = g.attr_info(name);
  if (a.is_string || a.elements != 1) return false;
  v = g.attr_double(name);
  return true;
}
bool get(const h5::Group& g, const std::string& name, long& v) {
  const h5::AttrInfo a = g.attr_info(name);
  if (a.is_string || a.elements != 1) return false;
  v = static_cast<long>(g.attr_int64(name));
  return true;
}
bool get(const h5::Group& g, const std::string& name, bool& v) {
  long n = 0;
  if (!get(g, name, n) || (n != 0 && n != 1)) return false;
  v = n == 1;
  return true;
}
bool get(const h5::Group& g, const std::string& name, std::string& v) {
  const h5::AttrInfo a = g.attr_info(name);
  if (!a.is_string || a.elements != 1) return false;
  v = g.attr_string(name);
  return true;
}
bool get(const h5::Group& g, const std::string& name, Reals& v) {
  v = g.read_doubles(name);
  return true;
}
bool get(const h5::Group& g, const std::string& name, Integers& v) {
  const std::vector<std::int64_t> n = g.read_int64(name);
  v.assign(n.begin(), n.end());
  return true;
}
bool get(const h5::Group& g, const std::string& name, std::vector<bool>& v) {
  for (std::int8_t c : g.read_int8(name)) {
    if (c != 0 && c != 1) return false;
    v.push_back(c == 1);
  }
  return true;
}
bool get(const h5::Group& g, const std::string& name, Texts& v) {
  v = g.read_strings(name);
  return true;
}
bool get(const h5::Group& g, const std::string& name, Eigen::MatrixXd& m) {
  m = g.read_matrix(name);
  return true;
}
bool get(const h5::Group& g, const std::string& name, ParamNodes& n) {
  const h5::Group nodes = g.open_group(name);
  const std::size_t count = nodes.children().size();
  for (std::size_t k = 0; k < count; ++k) {
    const std::string node_name = std::to_string(k);
    if (!nodes.exists(node_name)) return false;
    const h5::Group node = nodes.open_group(node_name);
    fit::Vector v;
    v.fill(NAN);
    for (int i = 0; i < fit::kParamCount; ++i) {
      const std::string key(kParamKey[i]);
      if (i != fit::kPs && node.has_attr(key) && !get(node, key, v[i])) return false;
    }
    n.nodes.push_back(v);
  }
  return true;
}
bool get(const h5::Group& g, const std::string& name, Minima& m) {
  const h5::Group list = g.open_group(name);
  const std::size_t count = list.children().size();
  for (std::size_t k = 0; k < count; ++k) {
    if (!list.exists(std::to_string(k))) return false;
    const h5::Group e = list.open_group(std::to_string(k));
    FitMinimumRecord x;
    for (auto [key, slot] :
         {std::pair{"ps", &x.ps}, std::pair{"apex_deg", &x.apex_deg}, std::pair{"tip_x", &x.tip_x},
          std::pair{"tip_y", &x.tip_y}, std::pair{"slip", &x.slip}, std::pair{"rms", &x.rms}})
      if (e.has_attr(key) && !get(e, key, *slot)) return false;
    if (e.has_attr("converged") && !get(e, "converged", x.converged)) return false;
    m.list.push_back(x);
  }
  return true;
}
bool get(const h5::Group& g, const std::string& name, Object&) {
  (void)g.open_group(name);
  return true;
}

// ---- the walk --------------------------------------------------------------------------------

template <class T>
void write_field(h5::Group& root, const FitField<T>& f, const FitRecord& r) {
  if (!f.stored(r)) return;
  const std::string leaf(f.key.leaf());
  if (f.key.depth() == 1) return put(root, leaf, f.access.get(r));
  h5::Group parent = root.require_group(f.key.path('/', f.key.depth() - 1));
  put(parent, leaf, f.access.get(r));
}

struct Source {
  const std::string& where;
  const std::string& field;
  [[noreturn]] void fail(const std::string& rule) const {
    throw input_error(field, where, "fit group " + rule);
  }
};

template <class T>
void read_field(const h5::Group& root, const FitField<T>& f, FitRecord& r, const Source& src) {
  const std::string key = f.key.path('/');
  const std::string leaf(f.key.leaf());
  auto read = [&](const h5::Group& g) {
    const bool attribute = g.has_attr(leaf);
    const bool object = g.exists(leaf);
    if (!attribute && !object) {
      if (f.need == Need::required) src.fail("has no " + key + " (" + shape_text<T>() + ")");
      return;
    }
    T value{};
    bool ok = attribute == kAttribute<T>;
    std::string why;
    try {
      ok = ok && get(g, leaf, value);
    } catch (const h5::Error& e) {
      if (e.damaged()) throw;
      ok = false;
      why = std::string(" (") + e.what() + ")";
    }
    if (!ok) src.fail(key + " must be " + shape_text<T>() + why);
    if constexpr (std::is_same_v<T, double>)
      if (f.need == Need::required && std::isnan(value)) src.fail("has no number " + key);
    f.access.set(r, std::move(value));
  };
  if (f.key.depth() == 1) return read(root);
  const std::string parent = f.key.path('/', f.key.depth() - 1);
  if (!root.exists(parent)) return;  // the object is absent: so is the field
  try {
    read(root.open_group(parent));
  } catch (const h5::Error& e) {
    if (e.damaged()) throw;
    src.fail(parent + " must be a group (" + e.what() + ")");
  }
}

// Groups written before the field table keep free, at_bound and frames as comma-list attributes
// and the map and profile in misfit_* and profile_* datasets (docs/fit.md "Output", "before").
bool old_layout(const h5::Group& g) {
  for (const char* list : {"free", "at_bound", "frames"})
    if (g.has_attr(list)) return true;
  return g.exists("misfit_rms") || g.exists("profile_ps");
}

}  // namespace

void write_fit_group(h5::Group& g, const FitRecord& r) {
  for_each_fit_field([&](const auto& f) { write_field(g, f, r); });
}

FitRecord read_group(const h5::Group& g, const std::string& where, const std::string& field) {
  const Source src{where, field};
  if (old_layout(g))
    src.fail(
        "in the layout before tridem's one fit schema (comma-list attributes free, at_bound, "
        "frames): rerun tridem fit to write it anew (docs/fit.md \"Output\")");
  FitRecord r = empty_fit_record();
  r.source = where;
  for_each_fit_field([&](const auto& f) { read_field(g, f, r, src); });
  if (const std::string problem = shape_problem(r, '/'); !problem.empty()) src.fail(problem);
  return r;
}

}  // namespace tridem::app
