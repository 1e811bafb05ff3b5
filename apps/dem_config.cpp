#include "dem_config.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include "common/errors.hpp"

namespace tridem::app {

namespace {

// Paper observers (Finch et al. 2003, figs 4-11): frames and the two velocity-field windows.
const std::vector<long> kPaperFrames = {330000, 660000, 858000, 1056000};
const std::vector<std::pair<long, long>> kPaperWindows = {{132000, 165000}, {660000, 693000}};

const std::map<std::string, dem::Equilibrium> kEquilibriumNames = {
    {"settled", dem::Equilibrium::settled}, {"radii", dem::Equilibrium::radii}};

std::string equilibrium_name(dem::Equilibrium e) {
  for (const auto& [name, value] : kEquilibriumNames)
    if (value == e) return name;
  return "?";
}

// Shortest text that reads back to the same double (std::to_chars round-trip guarantee).
std::string exact(double v) {
  std::array<char, 64> buf{};
  auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), end);
}

template <class T>
std::string list(const std::vector<T>& values) {
  std::ostringstream s;
  s << '[';
  for (std::size_t k = 0; k < values.size(); ++k) s << (k ? ", " : "") << values[k];
  s << ']';
  return s.str();
}

// dem::Params::validate names struct fields; users typed flags. Both go into the message.
const std::map<std::string, std::string> kFieldToFlag = {
    {"particles", "--particles"},       {"seed", "--seed"},
    {"cover_thickness", "--cover-thickness"}, {"density", "--density"},
    {"spring_constant", "--K"},         {"breaking_strain", "--breaking-strain"},
    {"viscosity", "--viscosity"},       {"gravity", "--gravity"},
    {"bond_gap", "--bond-gap"},         {"fault_dip_deg", "--dip"},
    {"steps", "--steps"},               {"slip_per_step", "--slip-per-step"},
    {"dt", "--dt"},                     {"frame_steps", "--frames"},
    {"displacement_windows", "--windows"}, {"beds", "--beds"},
    {"tip_every", "--tip-every"},       {"threads", "--threads"},
    {"tip_band", "--tip-band"},         {"tip_link", "--tip-link"},
    {"weld_distance", "--weld-distance"}};

std::pair<long, long> parse_window(const std::string& text) {
  const auto sep = text.find('_');
  long a = 0, b = 0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  bool ok = sep != std::string::npos;
  if (ok) {
    auto ra = std::from_chars(first, first + sep, a);
    auto rb = std::from_chars(first + sep + 1, last, b);
    ok = ra.ec == std::errc{} && ra.ptr == first + sep && rb.ec == std::errc{} && rb.ptr == last;
  }
  if (!ok) throw input_error("--windows", text, "each window is <start>_<end> in steps, e.g. 132000_165000");
  return {a, b};
}

}  // namespace

std::string toml_quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}


std::uint64_t fnv1a64(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

void add_dem_param_options(CLI::App& cmd, dem::Params& p) {
  cmd.add_option("--particles", p.particles, "discs in the cover (paper: 5925)")->capture_default_str();
  cmd.add_option("--seed", p.seed, "assembly random seed")->capture_default_str();
  cmd.add_option("--cover-thickness", p.cover_thickness, "cover thickness [length units, 1 = 250 m]")
      ->capture_default_str();
  cmd.add_option("--density", p.density, "disc mass = density*pi*r^2")->capture_default_str();
  cmd.add_flag("--unit-mass", p.unit_mass, "every disc has mass 1");
  cmd.add_option("--K", p.spring_constant, "spring constant K (paper eq. 1)")->capture_default_str();
  cmd.add_option("--breaking-strain", p.breaking_strain, "bond breaking strain eps_b (paper eq. 1)")
      ->capture_default_str();
  cmd.add_option("--viscosity", p.viscosity, "damping nu (paper eq. 3)")->capture_default_str();
  cmd.add_option("--gravity", p.gravity, "gravitational acceleration g [length/time^2]")->capture_default_str();
  cmd.add_option("--equilibrium", p.equilibrium,
                 "bond rest length: settled (pair distance after settling, paper) | radii (r_i + r_j)")
      ->transform(CLI::CheckedTransformer(kEquilibriumNames).description(""))
      ->type_name("settled|radii")
      ->default_str(equilibrium_name(p.equilibrium));
  cmd.add_option("--bond-gap", p.bond_gap, "bond neighbours with gap < bond-gap*(r_i + r_j)")
      ->capture_default_str();
  cmd.add_option("--dip", p.fault_dip_deg, "basement fault dip [degrees], in (0, 90)")->capture_default_str();
  cmd.add_option("--steps", p.steps, "time steps to run")->capture_default_str();
  cmd.add_option("--slip-per-step", p.slip_per_step, "hanging-wall slip per step [length]")
      ->capture_default_str();
  cmd.add_option("--dt", p.dt, "time step [time units]")->capture_default_str();
  cmd.add_option("--beds", p.beds, "marker beds (visual only)")->capture_default_str();
  cmd.add_option("--tip-every", p.tip_every, "fault-tip sample interval [steps]")->capture_default_str();
  cmd.add_option("--tip-band", p.tip_band, "fault-tip tracker: half-width of the band around the fault [length]")
      ->capture_default_str();
  cmd.add_option("--tip-link", p.tip_link, "fault-tip tracker: max gap between broken bonds of one zone [length]")
      ->capture_default_str();
  cmd.add_option("--weld-distance", p.weld_distance,
                 "discs within this distance of the basement top or a side wall are welded [length]")
      ->capture_default_str();
  cmd.add_option("--threads", p.threads, "OpenMP threads (results do not depend on it)")->capture_default_str();
}

void add_simulate_options(CLI::App& cmd, SimulateOptions& o) {
  cmd.add_option("--config", o.config_file, "TOML file; every flag is also a key (flag name without --)")
      ->configurable(false)
      ->check(CLI::ExistingFile);
  add_dem_param_options(cmd, o.params);
  cmd.add_option("--frames", o.params.frame_steps,
                 "steps to store as frames, comma list (default: paper frames up to --steps; "
                 "the last step is always stored)")
      ->delimiter(',');
  cmd.add_option("--windows", o.windows,
                 "displacement windows a_b, comma list, or none (default: 132000_165000,660000_693000 up to --steps)")
      ->delimiter(',');
  cmd.add_option("-o,--output", o.output, "run file (HDF5) to write");
  cmd.add_option("--checkpoint-every", o.checkpoint_every, "steps between checkpoints (0: none)")
      ->capture_default_str();
  cmd.add_option("--checkpoint", o.checkpoint_file, "checkpoint file (default: <output>.ckpt)");
  cmd.add_flag("--keep-checkpoint", o.keep_checkpoint, "keep the checkpoint after the run completes");
  cmd.add_flag("--resume", o.resume, "continue from the checkpoint (same command line plus --resume)");
  cmd.add_option("--assembly-cache", o.assembly_cache,
                 "directory of cached settled assemblies (default: $TRIDEM_ASSEMBLY_CACHE, else "
                 "~/.cache/tridem/assemblies; the shipped data/assemblies is also read); none: off");
  cmd.add_option("--progress-every", o.progress_every, "steps between progress updates")->capture_default_str();
  cmd.add_flag("-q,--quiet", o.quiet, "no progress line");
  cmd.add_flag("--print-config", o.print_config, "print the resolved config (TOML) and exit without running")
      ->configurable(false);
  // Hidden, for tests: stop (exit 0, no run file) after the first checkpoint at or past this step.
  cmd.add_option("--stop-after", o.stop_after)->group("");
}

void apply_config_file(CLI::App& cmd, const std::filesystem::path& config_file) {
  if (config_file.empty()) return;
  CLI::ConfigTOML reader;
  const std::vector<CLI::ConfigItem> items = reader.from_file(config_file.string());
  for (const CLI::ConfigItem& item : items) {
    CLI::Option* op = nullptr;
    if (item.parents.empty()) {
      op = cmd.get_option_no_throw("--" + item.name);
      if (op == nullptr && item.name.size() == 1) op = cmd.get_option_no_throw("-" + item.name);
    }
    if (!item.parents.empty() && item.name == "++")
      throw input_error("config section", "[" + item.fullname().substr(0, item.fullname().size() - 3) + "]",
                        "sections are not used in " + config_file.string() + "; put every key at top level");
    if (op == nullptr || !op->get_configurable())
      throw input_error("config key", item.fullname(),
                        "unknown key in " + config_file.string() +
                            " (keys are the long flag names without --, at top level; see --help)");
    if (op->count() > 0) continue;  // the command line wins
    if (op->get_expected_min() == 0) {
      op->add_result(op->get_flag_value(item.name, reader.to_flag(item)));
    } else {
      op->add_result(item.inputs);
    }
    op->run_callback();
  }
}

void resolve_simulate_options(SimulateOptions& o) {
  dem::Params& p = o.params;
  const std::pair<const char*, double> reals[] = {
      {"--cover-thickness", p.cover_thickness}, {"--density", p.density},
      {"--K", p.spring_constant},               {"--breaking-strain", p.breaking_strain},
      {"--viscosity", p.viscosity},             {"--gravity", p.gravity},
      {"--bond-gap", p.bond_gap},               {"--dip", p.fault_dip_deg},
      {"--slip-per-step", p.slip_per_step},     {"--dt", p.dt},
      {"--tip-band", p.tip_band},               {"--tip-link", p.tip_link},
      {"--weld-distance", p.weld_distance}};
  for (const auto& [flag, value] : reals)
    if (!std::isfinite(value)) throw input_error(flag, value, "must be a finite number");
  if (p.steps <= 0) throw input_error("--steps", p.steps, "must be > 0");
  if (p.particles <= 0) throw input_error("--particles", p.particles, "must be > 0");
  if (o.checkpoint_every < 0) throw input_error("--checkpoint-every", o.checkpoint_every, "must be >= 0");
  if (o.progress_every <= 0) throw input_error("--progress-every", o.progress_every, "must be > 0");
  if (o.stop_after < 0) throw input_error("--stop-after", o.stop_after, "must be >= 0");
  if (o.stop_after > 0 && o.checkpoint_every == 0)
    throw input_error("--stop-after", o.stop_after, "stops at a checkpoint: needs --checkpoint-every > 0");

  std::vector<long> frames;
  if (o.frames_given) {
    for (long f : p.frame_steps)
      if (f <= 0 || f > p.steps)
        throw input_error("--frames", f, "frame steps must lie in [1, --steps = " + std::to_string(p.steps) + "]");
    frames = p.frame_steps;
  } else {
    for (long f : kPaperFrames)
      if (f <= p.steps) frames.push_back(f);
  }
  frames.push_back(p.steps);  // the final state is always a frame (plot --frame last, XDMF)
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  p.frame_steps = frames;

  std::vector<std::pair<long, long>> windows;
  const bool no_windows = o.windows.size() == 1 && o.windows[0] == "none";
  if (o.windows_given && !no_windows) {
    for (const std::string& w : o.windows) {
      auto [a, b] = parse_window(w);
      if (a < 0 || b <= a || b > p.steps)
        throw input_error("--windows", w, "need 0 <= start < end <= --steps = " + std::to_string(p.steps));
      windows.emplace_back(a, b);
    }
  } else if (!o.windows_given) {
    for (const auto& w : kPaperWindows)
      if (w.second <= p.steps) windows.push_back(w);
  }
  p.displacement_windows = windows;
  o.windows.clear();
  for (const auto& [a, b] : windows) o.windows.push_back(std::to_string(a) + "_" + std::to_string(b));

  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    std::string msg = e.what();
    for (const auto& [field, flag] : kFieldToFlag) {
      if (msg.rfind(field + " ", 0) == 0 || msg.rfind(field + "=", 0) == 0)
        throw InputError(flag + msg.substr(field.size()) + " [dem::Params::" + field + "]");
    }
    throw;
  }
}

std::string resolved_config_toml(const SimulateOptions& o, bool physics_only) {
  const dem::Params& p = o.params;
  std::ostringstream t;
  t << "# tridem simulate: resolved configuration (every key's final value)\n";
  t << "particles = " << p.particles << '\n';
  t << "seed = " << p.seed << '\n';
  t << "cover-thickness = " << exact(p.cover_thickness) << '\n';
  t << "density = " << exact(p.density) << '\n';
  t << "unit-mass = " << (p.unit_mass ? "true" : "false") << '\n';
  t << "K = " << exact(p.spring_constant) << '\n';
  t << "breaking-strain = " << exact(p.breaking_strain) << '\n';
  t << "viscosity = " << exact(p.viscosity) << '\n';
  t << "gravity = " << exact(p.gravity) << '\n';
  t << "equilibrium = " << toml_quoted(equilibrium_name(p.equilibrium)) << '\n';
  t << "bond-gap = " << exact(p.bond_gap) << '\n';
  t << "dip = " << exact(p.fault_dip_deg) << '\n';
  t << "steps = " << p.steps << '\n';
  t << "slip-per-step = " << exact(p.slip_per_step) << '\n';
  t << "dt = " << exact(p.dt) << '\n';
  t << "beds = " << p.beds << '\n';
  t << "tip-every = " << p.tip_every << '\n';
  t << "tip-band = " << exact(p.tip_band) << '\n';
  t << "tip-link = " << exact(p.tip_link) << '\n';
  t << "weld-distance = " << exact(p.weld_distance) << '\n';
  t << "frames = " << list(p.frame_steps) << '\n';
  std::vector<std::string> windows;
  for (const auto& [a, b] : p.displacement_windows) windows.push_back(toml_quoted(std::to_string(a) + "_" + std::to_string(b)));
  // CLI11 cannot read an empty TOML array back: "none" stands for no windows.
  t << "windows = " << (windows.empty() ? std::string("\"none\"") : list(windows)) << '\n';
  if (physics_only) return t.str();
  t << "threads = " << p.threads << '\n';
  t << "checkpoint-every = " << o.checkpoint_every << '\n';
  t << "progress-every = " << o.progress_every << '\n';
  if (!o.assembly_cache.empty()) t << "assembly-cache = " << toml_quoted(o.assembly_cache) << '\n';
  t << "output = " << toml_quoted(o.output.string()) << '\n';
  return t.str();
}

std::string assembly_key_text(const dem::Params& p) {
  std::ostringstream t;
  t << "tridem-assembly-v1 particles=" << p.particles << " seed=" << p.seed
    << " cover_thickness=" << exact(p.cover_thickness) << " gravity=" << exact(p.gravity)
    << " density=" << exact(p.density) << " unit_mass=" << p.unit_mass
    << " K=" << exact(p.spring_constant) << " settle_gravity=" << exact(p.settle_gravity)
    << " settle_viscosity=" << exact(p.settle_viscosity)
    << " packing_fraction_estimate=" << exact(p.packing_fraction_estimate) << " dt=" << exact(p.dt);
  return t.str();
}

}  // namespace tridem::app
