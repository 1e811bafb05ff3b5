// `tridem trishear`: forward-model (or restore) marker points through a trishear fold and write
// CSV (bed,x0,y0,x,y; with growth beds also growth,deposition_slip) or HDF5, optionally with a
// figure. Angles in degrees at this interface.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands/commands.hpp"
#include "commands/trishear_model.hpp"
#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "common/format.hpp"
#include "common/limits.hpp"
#include "config/dem_params.hpp"
#include "io/csv.hpp"
#include "io/fit_input.hpp"
#include "io/hdf5.hpp"
#include "plot/canvas.hpp"
#include "plot/trishear_figure.hpp"
#include "trishear/angles.hpp"
#include "trishear/trishear.hpp"
#include "version.hpp"

namespace tridem::app {

namespace {

// The values as a flag list (printf's %g each), as messages and the HDF5 file quote them.
std::string join(const std::vector<double>& v) {
  std::string s;
  for (double x : v) {
    if (!s.empty()) s += ',';
    s += fmt::general(x, 6);
  }
  return s;
}

void require_finite(const std::string& flag, double v) {
  if (!std::isfinite(v)) throw input_error(flag, v, "must be a finite number");
}

// A coordinate or length flag: finite, and within +-kMaxCoordinate (common/limits.hpp).
void require_coordinate(const std::string& flag, double v, const std::string& shown) {
  if (!std::isfinite(v)) throw input_error(flag, shown, "must be finite numbers");
  if (std::abs(v) > kMaxCoordinate) {
    std::ostringstream rule;
    rule << "must lie within +-" << kMaxCoordinate << " length units";
    throw input_error(flag, shown, rule.str());
  }
}

// Flags first, with the CLI's names and units, so messages quote what the user typed.
trishear::Params<double> validated_params(const TrishearOptions& o) {
  require_finite("--dip", o.dip_deg);
  require_finite("--apex", o.apex_deg);
  require_finite("--ps", o.ps);
  require_finite("--s", o.s);
  require_finite("--slip", o.slip);
  require_coordinate("--slip", o.slip, join({o.slip}));
  if (!(o.dip_deg > 0 && o.dip_deg <= 90))
    throw input_error("--dip", o.dip_deg, "must lie in (0, 90] degrees");
  if (!(o.apex_deg > 0 && o.apex_deg < 180))
    throw input_error("--apex", o.apex_deg, "must lie in (0, 180) degrees");
  if (!(o.ps >= 0)) throw input_error("--ps", o.ps, "the propagation-to-slip ratio must be >= 0");
  if (!(o.s > 0)) throw input_error("--s", o.s, "the concentration factor must be > 0");
  if (o.tip.size() != 2) throw input_error("--tip", join(o.tip), "must be two numbers x,y");
  for (double v : o.tip) require_coordinate("--tip", v, join(o.tip));
  // More increments than this only cost time: 1000 already integrate to 1e-10 (docs/trishear.md).
  if (o.increments < 1) throw input_error("--increments", o.increments, "must be at least 1");
  if (o.increments > 10'000)
    throw input_error("--increments", o.increments, "must be at most 10000");
  // p/s x slip is the tip's propagation, a length; s beyond 1e6 is a step function already.
  if (std::abs(o.ps * o.slip) > kMaxCoordinate)
    throw input_error("--ps", o.ps,
                      "p/s x |--slip| (the tip's propagation) must lie within 1e6 length units");
  if (o.s > kMaxCoordinate)
    throw input_error("--s", o.s, "the concentration factor must be <= 1e6");
  trishear::Params<double> p{trishear::radians_from_degrees(o.dip_deg),
                             trishear::radians_from_degrees(o.apex_deg),
                             o.ps,
                             o.s,
                             o.tip[0],
                             o.tip[1]};
  trishear::validate(p);  // the library's own check, a backstop
  return p;
}

// --x-range and --dx: the sampling of --beds and of growth beds.
void check_sampling(const TrishearOptions& o) {
  if (o.x_range.size() != 2)
    throw input_error("--x-range", join(o.x_range), "must be two numbers min,max");
  for (double v : o.x_range) require_coordinate("--x-range", v, join(o.x_range));
  if (!(o.x_range[1] > o.x_range[0]))
    throw input_error("--x-range", join(o.x_range), "needs min < max");
  require_finite("--dx", o.dx);
  if (!(o.dx > 0)) throw input_error("--dx", o.dx, "must be > 0");
  if ((o.x_range[1] - o.x_range[0]) / o.dx > 1e7)
    throw input_error("--dx", o.dx, "gives more than 1e7 points per bed");
}

trishear::PointSet input_points(const TrishearOptions& o) {
  if (!o.points.empty()) {
    const CsvTable t = read_csv(o.points, {"x", "y"}, "--points", {"deposition_slip"});
    if (t.rows() == 0) throw input_error("--points", o.points, "holds a header but no points");
    check_coordinates(t, {"x", "y"}, o.points, "--points");
    trishear::PointSet ps;
    ps.xy.resize(2, static_cast<Eigen::Index>(t.rows()));
    const auto& x = t.column("x");
    const auto& y = t.column("y");
    for (std::size_t i = 0; i < t.rows(); ++i)
      ps.xy.col(static_cast<Eigen::Index>(i)) << x[i], y[i];
    ps.bed.assign(t.rows(), 0);
    if (t.has("bed")) {
      const auto& b = t.column("bed");
      for (std::size_t i = 0; i < t.rows(); ++i) {
        if (b[i] != std::round(b[i]) || std::abs(b[i]) > 1e9)
          throw input_error(
              "--points", o.points,
              "line " + std::to_string(t.line_of_row[i]) + ", column bed: must be an integer");
        ps.bed[i] = static_cast<int>(b[i]);
      }
    }
    return ps;
  }
  if (o.beds.empty())
    throw input_error("--points/--beds", "(none)", "give --points FILE or --beds LIST");
  for (double b : o.beds) require_finite("--beds", b);
  for (double b : o.beds) require_coordinate("--beds", b, join(o.beds));
  check_sampling(o);
  return trishear::flat_beds(o.beds, o.x_range[0], o.x_range[1], o.dx);
}

std::string growth_source(const TrishearOptions& o) {
  if (!o.growth_beds.empty()) return "--growth-beds " + o.growth_beds;
  return "--growth-rate " + join({o.growth_rate.value_or(0)}) + " --growth-every " +
         join({o.growth_every.value_or(0)});
}

// The growth beds of --growth-beds S:Y,... or --growth-rate R --growth-every DS (levels from the
// top of the pre-growth points `pre`), with `o.slip` already signed. Slips of --growth-beds are
// signed like --slip, or magnitudes with --sense.
std::vector<trishear::GrowthBed> growth_beds(const TrishearOptions& o,
                                             const trishear::PointSet& pre) {
  if (!o.growth()) return {};
  const std::string flag = o.growth_beds.empty() ? "--growth-rate" : "--growth-beds";
  const std::string shown =
      o.growth_beds.empty() ? join({o.growth_rate.value_or(NAN)}) : o.growth_beds;
  if (o.backward)
    throw input_error(flag, shown, "growth beds are forward-modelled only (not with --backward)");
  check_sampling(o);
  if (!o.growth_beds.empty()) {
    if (o.growth_rate || o.growth_every)
      throw input_error("--growth-beds", o.growth_beds,
                        "give either --growth-beds or --growth-rate with --growth-every");
    const double sign = o.sense ? dem::slip_sign(*o.sense) : 1.0;
    std::vector<trishear::GrowthBed> out;
    std::stringstream list(o.growth_beds);
    std::string item;
    while (std::getline(list, item, ',')) {
      const auto colon = item.find(':');
      if (colon == std::string::npos)
        throw input_error("--growth-beds", o.growth_beds,
                          "expected SLIP:LEVEL pairs, e.g. 3:10,6:11.5 (\"" + item + "\")");
      const double slip = parse_number(item.substr(0, colon), "--growth-beds");
      const double level = parse_number(item.substr(colon + 1), "--growth-beds");
      require_coordinate("--growth-beds", slip, o.growth_beds);
      require_coordinate("--growth-beds", level, o.growth_beds);
      const double deposition = sign * slip;
      if (deposition * o.slip < 0 || std::abs(deposition) > std::abs(o.slip))
        throw input_error(
            "--growth-beds", o.growth_beds,
            "each deposition slip must lie between 0 and --slip " + join({o.slip}) +
                (o.sense ? " (magnitudes, with --sense)" : " (the same sign, no larger)"));
      out.push_back({deposition, level});
    }
    if (out.empty())
      throw input_error("--growth-beds", o.growth_beds,
                        "expected SLIP:LEVEL pairs, e.g. 3:10,6:11.5");
    return out;
  }
  if (!o.growth_rate)
    throw input_error("--growth-every", join({*o.growth_every}), "needs --growth-rate");
  if (!o.growth_every)
    throw input_error("--growth-rate", join({*o.growth_rate}), "needs --growth-every");
  const double rate = *o.growth_rate, every = *o.growth_every;
  if (!(rate >= 0) || !std::isfinite(rate))
    throw input_error("--growth-rate", rate, "must be a finite number >= 0");
  if (rate > kMaxCoordinate)
    throw input_error("--growth-rate", rate, "must be <= 1e6 (level rise per unit slip)");
  if (!(every > 0) || !std::isfinite(every))
    throw input_error("--growth-every", every, "must be a finite number > 0");
  if (std::abs(o.slip) / every > 10'000)
    throw input_error("--growth-every", every, "gives more than 10000 growth beds");
  return trishear::growth_schedule(o.slip, pre.xy.row(1).maxCoeff(), rate, every);
}

enum class OutKind { csv, hdf5 };

OutKind output_kind(const std::string& out) {
  std::string ext = std::filesystem::path(out).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".csv") return OutKind::csv;
  if (ext == ".h5" || ext == ".hdf5") return OutKind::hdf5;
  throw input_error("-o", out, "the output must end in .csv, .h5 or .hdf5");
}

// With growth beds two more columns: growth (0 pre-growth, 1 growth) and deposition_slip (empty
// for a pre-growth bed), so that the file is a `tridem fit --traces` input as it stands.
void write_csv(const std::filesystem::path& file, const TrishearModel& m, bool growth) {
  std::ofstream f(file);
  f << (growth ? "bed,x0,y0,x,y,growth,deposition_slip\n" : "bed,x0,y0,x,y\n");
  for (Eigen::Index i = 0; i < m.in.xy.cols(); ++i)
    f << m.in.bed[static_cast<std::size_t>(i)] << ',' << fmt::shortest(m.in.xy(0, i)) << ','
      << fmt::shortest(m.in.xy(1, i)) << ',' << fmt::shortest(m.out(0, i)) << ','
      << fmt::shortest(m.out(1, i)) << (growth ? ",0,\n" : "\n");
  const trishear::GrowthStrata& g = m.growth;
  for (Eigen::Index i = 0; i < g.deposited.cols(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    f << g.bed[k] << ',' << fmt::shortest(g.deposited(0, i)) << ','
      << fmt::shortest(g.deposited(1, i)) << ',' << fmt::shortest(g.deformed(0, i)) << ','
      << fmt::shortest(g.deformed(1, i)) << ",1," << fmt::shortest(g.deposition_slip[k]) << '\n';
  }
  f.flush();
  if (!f) throw std::runtime_error("cannot write " + file.string());
}

void write_hdf5(const std::filesystem::path& file, const TrishearOptions& o,
                const trishear::Params<double>& p, const TrishearModel& m) {
  h5::File h(file.string(), h5::File::Mode::truncate);
  const trishear::GrowthStrata& g = m.growth;
  // Row r of the pre-growth points followed by the growth beds' (none without growth).
  auto row = [&](const Eigen::Matrix2Xd& pre, const Eigen::Matrix2Xd& growth, int r) {
    std::vector<double> v;
    for (Eigen::Index i = 0; i < pre.cols(); ++i) v.push_back(pre(r, i));
    for (Eigen::Index i = 0; i < growth.cols(); ++i) v.push_back(growth(r, i));
    return v;
  };
  std::vector<std::int32_t> bed(m.in.bed.begin(), m.in.bed.end());
  bed.insert(bed.end(), g.bed.begin(), g.bed.end());
  h.write("bed", bed);
  h.write("x0", row(m.in.xy, g.deposited, 0));
  h.write("y0", row(m.in.xy, g.deposited, 1));
  h.write("x", row(m.out, g.deformed, 0));
  h.write("y", row(m.out, g.deformed, 1));
  if (o.growth()) {
    std::vector<std::int8_t> growth(m.in.bed.size(), 0);
    growth.resize(bed.size(), 1);
    std::vector<double> slip(m.in.bed.size(), std::numeric_limits<double>::quiet_NaN());
    slip.insert(slip.end(), g.deposition_slip.begin(), g.deposition_slip.end());
    h.write("growth", growth);
    h.write("deposition_slip", slip);
    h.set_attr("growth_beds", growth_source(o));
  }
  h.set_attr("tridem_version", std::string(kVersion));
  h.set_attr("command", "trishear");
  h.set_attr("direction", o.backward ? "backward" : "forward");
  h.set_attr("dip_deg", o.dip_deg);
  h.set_attr("apex_deg", o.apex_deg);
  h.set_attr("ps", o.ps);
  h.set_attr("s", o.s);
  h.set_attr("slip", o.slip);
  h.set_attr("tip_x", o.tip[0]);
  h.set_attr("tip_y", o.tip[1]);
  const Eigen::Vector2d tip1 = trishear::tip_position(p, o.slip);
  h.set_attr("final_tip_x", tip1.x());
  h.set_attr("final_tip_y", tip1.y());
  h.set_attr("increments", static_cast<std::int64_t>(o.increments));
  h.set_attr("length_unit",
             "model length unit (the DEM's lattice unit; 1 unit = 250 m in Finch et al. 2003)");
  h.set_attr("points_source", o.points.empty() ? std::string("--beds ") + join(o.beds) : o.points);
}

void run_trishear(TrishearOptions& o) {
  // Everything that can be wrong with the input is checked before any output is opened.
  const trishear::Params<double> params = trishear_params(o);
  if (o.output.empty()) throw input_error("-o", "\"\"", "an output file is required");
  const OutKind kind = output_kind(o.output);
  std::unique_ptr<AtomicOutput> figure;
  if (!o.plot.empty()) {
    plot::Canvas::format_for(o.plot, "--plot");
    figure = std::make_unique<AtomicOutput>(o.plot, "--plot");
  }
  AtomicOutput data(o.output, "-o");
  const TrishearModel m = trishear_model(o, params);
  const int first_growth_bed = m.first_growth_bed;

  if (kind == OutKind::csv)
    write_csv(data.temp_path(), m, o.growth());
  else
    write_hdf5(data.temp_path(), o, params, m);
  if (figure) {
    TrishearFigure fig{params, o.slip, o.backward, m.in.xy, m.out, m.in.bed};
    if (o.growth()) {
      fig.input.conservativeResize(2, m.in.xy.cols() + m.growth.deposited.cols());
      fig.output.conservativeResize(2, fig.input.cols());
      fig.input.rightCols(m.growth.deposited.cols()) = m.growth.deposited;
      fig.output.rightCols(m.growth.deformed.cols()) = m.growth.deformed;
      fig.bed.insert(fig.bed.end(), m.growth.bed.begin(), m.growth.bed.end());
      fig.first_growth_bed = first_growth_bed;
    }
    draw_trishear_figure(fig, figure->temp_path(), o.plot);
  }
  data.commit();
  if (figure) figure->commit();
}

}  // namespace

trishear::Params<double> trishear_params(TrishearOptions& o) {
  if (o.sense) {
    if (o.slip < 0)
      throw input_error("--slip", o.slip,
                        "with --sense, give the slip's magnitude (>= 0); the sense sets its sign");
    o.slip *= dem::slip_sign(*o.sense);
  }
  return validated_params(o);
}

TrishearModel trishear_model(const TrishearOptions& o, const trishear::Params<double>& params,
                             const trishear::PointSet* given) {
  TrishearModel m;
  if (given != nullptr) {
    if (given->xy.cols() == 0) throw input_error("points", "(0 points)", "needs at least 1 point");
    for (Eigen::Index i = 0; i < given->xy.cols(); ++i)
      for (int r = 0; r < 2; ++r)
        if (!std::isfinite(given->xy(r, i)) || std::abs(given->xy(r, i)) > kMaxCoordinate)
          throw input_error("points", fmt::shortest(given->xy(r, i)),
                            "point " + std::to_string(i) + (r == 0 ? ", x" : ", y") +
                                ": must be finite and within +-1e6 length units");
    if (given->bed.size() != static_cast<std::size_t>(given->xy.cols()))
      throw input_error("bed", given->bed.size(), "needs one bed per point");
    m.in = *given;
  } else {
    m.in = input_points(o);
  }
  const std::vector<trishear::GrowthBed> growth = growth_beds(o, m.in);
  const trishear::Integration integration{o.increments};
  m.out = o.backward ? trishear::backward(params, o.slip, m.in.xy, integration)
                     : trishear::forward(params, o.slip, m.in.xy, integration);
  m.first_growth_bed = *std::max_element(m.in.bed.begin(), m.in.bed.end()) + 1;
  if (!growth.empty())
    m.growth = trishear::growth_strata(params, o.slip, m.in, growth, o.x_range[0], o.x_range[1],
                                       o.dx, integration, m.first_growth_bed);
  return m;
}

void add_trishear_command(CLI::App& root) {
  auto o = std::make_shared<TrishearOptions>();
  CLI::App* cmd = root.add_subcommand(
      "trishear", "Forward-model or restore points through a trishear fault-propagation fold");
  cmd->add_option("--dip", o->dip_deg,
                  "Fault (ramp) dip [deg], in (0, 90]; the fault rises to the right")
      ->required();
  cmd->add_option("--ps", o->ps, "Propagation-to-slip ratio p/s, >= 0")->required();
  cmd->add_option("--apex", o->apex_deg,
                  "Full apical angle of the trishear zone [deg], in (0, 180)")
      ->required();
  cmd->add_option("--slip", o->slip,
                  "Fault slip [length]; > 0 reverse, < 0 normal (with --sense: its magnitude)")
      ->required();
  cmd->add_option("--sense", o->sense,
                  "reverse or normal: --slip is then the slip's magnitude and the sense its sign")
      ->transform(sense_names())
      ->type_name("reverse|normal");
  cmd->add_option("--tip", o->tip, "Initial fault tip x,y [length]")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str();
  cmd->add_option("--s", o->s, "Concentration factor s (> 0; 1 = linear field)")
      ->capture_default_str();
  cmd->add_option("--increments", o->increments, "Slip increments (RK4 steps in the zone), >= 1")
      ->capture_default_str();
  auto* points = cmd->add_option("--points", o->points,
                                 "Input points: CSV with columns x,y and optionally bed");
  auto* beds = cmd->add_option("--beds", o->beds, "Flat beds at these elevations, e.g. 2,4,6")
                   ->delimiter(',');
  cmd->add_option("--x-range", o->x_range, "x extent of the flat beds: min,max")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str();
  cmd->add_option("--dx", o->dx, "Point spacing along the flat beds [length]")
      ->capture_default_str();
  points->excludes(beds);
  cmd->add_flag("--backward", o->backward, "Restore: the input points are deformed positions");
  cmd->add_option(
      "--growth-beds", o->growth_beds,
      "Growth beds S1:Y1,S2:Y2,...: laid flat at level Y when the slip was S, then deformed by the "
      "remaining slip (sampled over --x-range every --dx; onlap where the fold stands above Y)");
  cmd->add_option("--growth-rate", o->growth_rate,
                  "Growth beds at the level top of the pre-growth points + R |s| (level rise per "
                  "unit slip, >= 0)");
  cmd->add_option("--growth-every", o->growth_every,
                  "With --growth-rate: a growth bed every DS of |slip| (> 0)");
  cmd->add_option(
         "-o,--output", o->output,
         "Output: .csv (bed,x0,y0,x,y; growth,deposition_slip with growth beds) or .h5/.hdf5")
      ->required();
  cmd->add_option("--plot", o->plot, "Figure: .png, .svg or .pdf");
  cmd->callback([o] { run_trishear(*o); });
}

}  // namespace tridem::app
