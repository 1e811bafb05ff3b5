#pragma once
// dem::kParamTable -> command-line flags, config keys, resolved config text, assembly cache key
// and flag-named messages. Every keyed row of the table is a flag `--<key>` and a TOML key
// `<key>`; angles are degrees here and radians in dem::Params; displacement windows are text
// ("a_b" or "none") until resolved.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "dem/params.hpp"

namespace tridem::app {

// The DEM parameters as a user gives them. Angles are set through `degrees` (check_param_input
// converts them); their defaults are the radian defaults of `params`, in degrees.
struct ParamInput {
  explicit ParamInput(const dem::Params& defaults = {});

  dem::Params params;
  std::map<std::string, double> degrees;  // angle key -> degrees, as typed (or the default)
  std::vector<std::string> windows;       // --windows text
  bool frames_given = false;              // false: paper frames clipped to --steps
  bool windows_given = false;             // false: paper windows clipped to --steps
  // The model as given at resolution 1 plus its `resolution` k, once resolve_schedule has refined
  // `params` (dem::refined, k != 1): what the resolved config lists, so that it reads back to the
  // same run.
  std::optional<dem::Params> as_given;
};

// One flag per keyed table row, its default the value in `input` (call before parsing). With
// `schedule` false (bench), --frames and --windows are left out.
void add_param_options(CLI::App& cmd, ParamInput& input, bool schedule = true);

// The help text of a keyed row, with its unit ("" for no such key).
std::string param_help(std::string_view key);

// Interface rules, before anything reads the numbers: every real finite, and the run length and
// disc count valid (the schedule is clipped to --steps). Then angles converted to radians.
// Throws InputError naming the flag.
void check_param_input(ParamInput& input);

// Frames and windows: given ones checked against --steps, defaults clipped to it, the last step
// always a frame; then dem::Params::validate; then, for --resolution k != 1, the model refined
// (dem::refined: particles, steps, frames, dt, ... scaled; `as_given` keeps the model as given).
// Throws InputError naming flag and field.
void resolve_schedule(ParamInput& input);

// The model as given: `as_given` once refined, else `params`.
inline const dem::Params& given_params(const ParamInput& input) {
  return input.as_given ? *input.as_given : input.params;
}

// dem::refined(params, k) with its message turned into the flag's ("--resolution = ...").
dem::Params refined_params(const dem::Params& standard, double k);

// dem::Params::validate with the message's field turned into the flag:
// "--dip = 95: must lie in (0, 90) degrees [dem::Params::fault_dip_deg]".
void validate_params(const dem::Params& params);

// `key = value` lines of every keyed row in table order (doubles in shortest round-trip form,
// angles in degrees as given; `sense` only when normal); with `physics_only`, the rows that
// change results only.
std::string params_toml(const ParamInput& input, bool physics_only);

// The Params a settled assembly depends on (dem::ParamSpec::assembly_key), in key order.
std::string assembly_key_text(const dem::Params& params);

// 64-bit FNV-1a of a text (config hashes, cache keys): stable across runs and machines.
std::uint64_t fnv1a64(const std::string& text);

// "reverse" or "normal".
std::string sense_name(dem::Sense sense);
// The transform of a dem::Sense option: "reverse" or "normal", else "--sense = <value>: must be
// reverse or normal" (main.cpp's validator convention, kValueTag).
CLI::Validator sense_names();

// A TOML basic string: text in double quotes, with " and backslash escaped.
std::string toml_quoted(const std::string& text);

}  // namespace tridem::app
