#include "config/simulate_config.hpp"

#include "common/errors.hpp"
#include "config/config_file.hpp"
#include "config/toml_file.hpp"

namespace tridem::app {

void add_simulate_options(CLI::App& cmd, SimulateOptions& o) {
  cmd.add_option("--config", o.config_file, "TOML file; every flag is also a key (flag name without --)")
      ->configurable(false)
      ->check(CLI::ExistingFile);
  add_param_options(cmd, o.input);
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

void resolve_simulate_options(CLI::App& cmd, SimulateOptions& o) {
  apply_config_file(cmd, o.config_file);
  o.input.frames_given = cmd.count("--frames") > 0;
  o.input.windows_given = cmd.count("--windows") > 0;
  if (o.output.empty() && !o.print_config) throw input_error("-o", "\"\"", "an output run file (HDF5) is required");
  check_param_input(o.input);
  if (o.checkpoint_every < 0) throw input_error("--checkpoint-every", o.checkpoint_every, "must be >= 0");
  if (o.progress_every <= 0) throw input_error("--progress-every", o.progress_every, "must be > 0");
  if (o.stop_after < 0) throw input_error("--stop-after", o.stop_after, "must be >= 0");
  if (o.stop_after > 0 && o.checkpoint_every == 0)
    throw input_error("--stop-after", o.stop_after, "stops at a checkpoint: needs --checkpoint-every > 0");
  resolve_schedule(o.input);
}

SimulateOptions resolve_simulate_config(const std::string& toml_text, const std::string& source) {
  const toml::table config = parse_toml_text(toml_text, source);
  CLI::App app;
  SimulateOptions o;
  add_simulate_options(app, o);
  app.parse("-o case.h5", false);
  apply_config(app, config);
  resolve_simulate_options(app, o);
  return o;
}

void check_simulate_setting(const toml::key& key, const toml::node& value) {
  CLI::App app;
  SimulateOptions o;
  add_simulate_options(app, o);
  apply_config_entry(app, key, value);
}

std::string resolved_config_toml(const SimulateOptions& o, bool physics_only) {
  std::string t = "# tridem simulate: resolved configuration (every key's final value)\n";
  t += params_toml(o.input, physics_only);
  if (physics_only) return t;
  t += "checkpoint-every = " + std::to_string(o.checkpoint_every) + '\n';
  t += "progress-every = " + std::to_string(o.progress_every) + '\n';
  if (!o.assembly_cache.empty()) t += "assembly-cache = " + toml_quoted(o.assembly_cache) + '\n';
  t += "output = " + toml_quoted(o.output.string()) + '\n';
  return t;
}

}  // namespace tridem::app
