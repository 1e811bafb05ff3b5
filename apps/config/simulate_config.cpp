#include "config/simulate_config.hpp"

#include <cmath>

#include "common/errors.hpp"
#include "common/format.hpp"
#include "config/config_file.hpp"
#include "config/toml_file.hpp"

namespace tridem::app {

namespace {

namespace fs = std::filesystem;

constexpr const char* kLayerKeys = "thickness, breaking_strain and K";
// Base configs naming base configs: deeper than this is a loop.
constexpr int kMaxConfigDepth = 16;

// A layer table's number: finite and > 0.
double layer_number(const toml::node& value, const std::string& field) {
  if (!value.is_integer() && !value.is_floating_point())
    throw toml_error(value.source(), field, toml_text(value), "must be a number");
  const double v = *value.value<double>();
  if (!std::isfinite(v))
    throw toml_error(value.source(), field, toml_text(value), "must be a finite number");
  if (!(v > 0)) throw toml_error(value.source(), field, toml_text(value), "must be > 0");
  return v;
}

// `[[layer]]` tables (or `layer = [{...}, ...]`), bottom to top: thickness and breaking_strain
// required, K optional.
std::vector<LayerSetting> read_layers(const toml::key& key, const toml::node& value) {
  const toml::array* list = value.as_array();
  if (list == nullptr || !list->is_array_of_tables())
    throw toml_error(
        key.source(), "layer", toml_text(value),
        std::string("must be [[layer]] tables, bottom to top, each with ") + kLayerKeys);
  std::vector<LayerSetting> layers;
  for (std::size_t k = 0; k < list->size(); ++k) {
    const toml::table& table = *list->get(k)->as_table();
    const std::string name = "layer[" + std::to_string(k) + "]";
    LayerSetting layer;
    bool has_thickness = false, has_strain = false;
    for (const auto& [field_key, field_value] : entries_in_file_order(table)) {
      const std::string key_name(field_key->str()), field = name + "." + key_name;
      if (key_name == "thickness") {
        layer.thickness = layer_number(*field_value, field);
        has_thickness = true;
      } else if (key_name == "breaking_strain") {
        layer.breaking_strain = layer_number(*field_value, field);
        has_strain = true;
      } else if (key_name == "K") {
        layer.K = layer_number(*field_value, field);
      } else {
        throw toml_error(field_key->source(), field, toml_text(*field_value),
                         std::string("unknown key (a layer takes ") + kLayerKeys + ")");
      }
    }
    if (!has_thickness)
      throw toml_error(table.source(), name + ".thickness", "(none)",
                       "every layer needs a thickness > 0");
    if (!has_strain)
      throw toml_error(table.source(), name + ".breaking_strain", "(none)",
                       "every layer needs a breaking_strain > 0");
    layers.push_back(layer);
  }
  return layers;
}

// The file a `config = "<file>"` names, relative to `dir` (the folder of the file naming it).
fs::path base_config(const toml::node& value, const fs::path& dir, int depth) {
  const auto* name = value.as_string();
  if (name == nullptr)
    throw toml_error(value.source(), "config", toml_text(value),
                     "must be a string (a config file)");
  if (depth >= kMaxConfigDepth)
    throw toml_error(value.source(), "config", toml_text(value),
                     "base configs nest deeper than " + std::to_string(kMaxConfigDepth) +
                         " (does one name itself?)");
  const fs::path path =
      fs::path(name->get()).is_absolute() ? fs::path(name->get()) : dir / name->get();
  if (!fs::is_regular_file(path))
    throw toml_error(value.source(), "config", toml_text(value),
                     "cannot read this base config (" + path.string() +
                         "; paths are relative to the file naming it)");
  return path;
}

// The keys of a simulate config that are the run's, not its model's (apply_model_config skips
// them).
bool run_key(const std::string& name) {
  return name == "steps" || name == "threads";
}

// With model_only (apply_model_config), a key that is the run's (run_key) or that `cmd` does not
// take is checked as a simulate setting and skipped.
void apply_simulate_config_at(CLI::App& cmd, std::vector<LayerSetting>& layers,
                              const toml::table& config, const fs::path& dir, int depth,
                              bool model_only) {
  std::vector<fs::path> bases;  // applied last: this file's keys win over its bases'
  for (const auto& [key, value] : entries_in_file_order(config)) {
    const std::string name(key->str());
    if (name == "layer") {
      std::vector<LayerSetting> read = read_layers(*key, *value);
      if (layers.empty()) layers = std::move(read);
    } else if (name == "config") {
      bases.push_back(base_config(*value, dir, depth));
    } else if (model_only && (run_key(name) || cmd.get_option_no_throw("--" + name) == nullptr)) {
      check_simulate_setting(*key, *value, dir);
    } else {
      apply_config_entry(cmd, *key, *value);
    }
  }
  for (const fs::path& base : bases)
    apply_simulate_config_at(cmd, layers, read_toml_file(base), base.parent_path(), depth + 1,
                             model_only);
}

}  // namespace

// Params::layers from the [[layer]] tables (K: the run's unless set) and the interface strain's
// interface rules; the library checks the rest (dem::check_layers, the layers' cover at set-up).
void resolve_layers(CLI::App& cmd, ParamInput& input, const std::vector<LayerSetting>& layers) {
  dem::Params& p = input.params;
  p.layers.clear();
  for (const LayerSetting& l : layers)
    p.layers.push_back({l.thickness, l.breaking_strain, l.K.value_or(p.spring_constant)});
  if (cmd.count("--interface-breaking-strain") == 0) return;
  const double eps = p.interface_breaking_strain;
  if (!std::isfinite(eps) || !(eps > 0))
    throw input_error("--interface-breaking-strain", eps, "must be a finite number > 0");
  if (p.layers.empty())
    throw input_error("--interface-breaking-strain", eps,
                      "needs [[layer]] tables in the config (bonds across layer boundaries)");
}

void add_interface_strain_option(CLI::App& cmd, ParamInput& input) {
  cmd.add_option("--interface-breaking-strain", input.params.interface_breaking_strain,
                 "breaking strain of the bonds across a layer boundary ([[layer]] tables of "
                 "--config; default: the "
                 "weaker layer's)");
}

void apply_simulate_config(CLI::App& cmd, SimulateOptions& o, const toml::table& config,
                           const fs::path& dir) {
  apply_simulate_config_at(cmd, o.layers, config, dir, 0, false);
}

void apply_model_config(CLI::App& cmd, std::vector<LayerSetting>& layers,
                        const fs::path& config_file) {
  apply_simulate_config_at(cmd, layers, read_toml_file(config_file), config_file.parent_path(), 0,
                           true);
}

void add_simulate_options(CLI::App& cmd, SimulateOptions& o) {
  cmd.add_option("--config", o.config_file,
                 "TOML file; every flag is also a key (flag name without --)")
      ->configurable(false)
      ->check(CLI::ExistingFile);
  add_param_options(cmd, o.input);
  add_interface_strain_option(cmd, o.input);
  cmd.add_option("-o,--output", o.output, "run file (HDF5) to write");
  cmd.add_option("--checkpoint-every", o.checkpoint_every, "steps between checkpoints (0: none)")
      ->capture_default_str();
  cmd.add_option("--checkpoint", o.checkpoint_file, "checkpoint file (default: <output>.ckpt)");
  cmd.add_flag("--keep-checkpoint", o.keep_checkpoint,
               "keep the checkpoint after the run completes");
  cmd.add_flag("--resume", o.resume,
               "continue from the checkpoint (same command line plus --resume)");
  cmd.add_option(
      "--assembly-cache", o.assembly_cache,
      "directory of cached settled assemblies (default: $TRIDEM_ASSEMBLY_CACHE, else "
      "~/.cache/tridem/assemblies; the shipped data/assemblies is also read); none: off");
  cmd.add_option("--progress-every", o.progress_every, "steps between progress updates")
      ->capture_default_str();
  cmd.add_flag("-q,--quiet", o.quiet, "no progress line");
  cmd.add_flag("--print-config", o.print_config,
               "print the resolved config (TOML) and exit without running")
      ->configurable(false);
  // Hidden, for tests: stop (exit 0, no run file) after the first checkpoint at or past this step.
  cmd.add_option("--stop-after", o.stop_after)->group("");
}

void resolve_simulate_options(CLI::App& cmd, SimulateOptions& o) {
  if (!o.config_file.empty())
    apply_simulate_config(cmd, o, read_toml_file(o.config_file), o.config_file.parent_path());
  o.input.frames_given = cmd.count("--frames") > 0;
  o.input.windows_given = cmd.count("--windows") > 0;
  if (o.output.empty() && !o.print_config)
    throw input_error("-o", "\"\"", "an output run file (HDF5) is required");
  check_param_input(o.input);
  resolve_layers(cmd, o.input, o.layers);
  if (o.checkpoint_every < 0)
    throw input_error("--checkpoint-every", o.checkpoint_every, "must be >= 0");
  if (o.progress_every <= 0) throw input_error("--progress-every", o.progress_every, "must be > 0");
  if (o.stop_after < 0) throw input_error("--stop-after", o.stop_after, "must be >= 0");
  if (o.stop_after > 0 && o.checkpoint_every == 0)
    throw input_error("--stop-after", o.stop_after,
                      "stops at a checkpoint: needs --checkpoint-every > 0");
  resolve_schedule(o.input);
}

SimulateOptions resolve_simulate_config(const std::string& toml_text, const std::string& source) {
  const toml::table config = parse_toml_text(toml_text, source);
  CLI::App app;
  SimulateOptions o;
  add_simulate_options(app, o);
  app.parse("-o case.h5", false);
  apply_simulate_config(app, o, config, fs::path(source).parent_path());
  resolve_simulate_options(app, o);
  return o;
}

void check_simulate_setting(const toml::key& key, const toml::node& value, const fs::path& dir) {
  CLI::App app;
  SimulateOptions o;
  add_simulate_options(app, o);
  if (key.str() == "layer") {
    (void)read_layers(key, value);
  } else if (key.str() == "config") {
    const fs::path base = base_config(value, dir, 0);
    apply_simulate_config_at(app, o.layers, read_toml_file(base), base.parent_path(), 1, false);
  } else {
    apply_config_entry(app, key, value);
  }
}

std::string resolved_config_toml(const SimulateOptions& o, bool physics_only) {
  std::string t = "# tridem simulate: resolved configuration (every key's final value)\n";
  t += params_toml(o.input, physics_only);
  const dem::Params& p = o.input.params;
  if (p.interface_breaking_strain > 0)
    t += "interface-breaking-strain = " + fmt::shortest(p.interface_breaking_strain) + '\n';
  if (!physics_only) {
    t += "checkpoint-every = " + std::to_string(o.checkpoint_every) + '\n';
    t += "progress-every = " + std::to_string(o.progress_every) + '\n';
    if (!o.assembly_cache.empty()) t += "assembly-cache = " + toml_quoted(o.assembly_cache) + '\n';
    t += "output = " + toml_quoted(o.output.string()) + '\n';
  }
  for (const dem::Layer& l : p.layers)
    t += "\n[[layer]]\nthickness = " + fmt::shortest(l.thickness) +
         "\nbreaking_strain = " + fmt::shortest(l.breaking_strain) +
         "\nK = " + fmt::shortest(l.spring_constant) + '\n';
  return t;
}

}  // namespace tridem::app
