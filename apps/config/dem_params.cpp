#include "config/dem_params.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <type_traits>
#include <utility>

#include "common/errors.hpp"
#include "common/format.hpp"
#include "dem/resolution.hpp"

namespace tridem::app {

namespace {

template <class Spec>
using FieldType =
    std::remove_cvref_t<decltype(std::declval<dem::Params&>().*std::declval<Spec>().member)>;

using Windows = std::vector<std::pair<long, long>>;

// Checked before anything reads the numbers (the schedule is clipped to --steps); their messages
// name the flag alone.
constexpr std::string_view kCheckedFirst[] = {"steps", "particles"};

std::string flag_of(std::string_view key) {
  return "--" + std::string(key);
}

std::string help_of(std::string_view help, std::string_view unit) {
  return std::string(help) + (unit.empty() ? "" : " [" + std::string(unit) + "]");
}

std::string equilibrium_name(dem::Equilibrium e) {
  for (const auto& [name, value] : dem::kEquilibriumNames)
    if (value == e) return std::string(name);
  return "?";
}

}  // namespace

std::string sense_name(dem::Sense sense) {
  for (const auto& [name, value] : dem::kSenseNames)
    if (value == sense) return std::string(name);
  return "?";
}

CLI::Validator sense_names() {
  return CLI::Validator(
      [](std::string& text) {
        for (const auto& [name, value] : dem::kSenseNames)
          if (text == name) {
            text = std::to_string(static_cast<int>(value));
            return std::string();
          }
        return std::string(kValueTag) + text + ": must be reverse or normal";
      },
      "", "SENSE");
}

namespace {

template <class T>
std::string list(const std::vector<T>& values) {
  std::ostringstream s;
  s << '[';
  for (std::size_t k = 0; k < values.size(); ++k) s << (k ? ", " : "") << values[k];
  s << ']';
  return s.str();
}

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
  if (!ok)
    throw input_error("--windows", text,
                      "each window is <start>_<end> in steps, e.g. 132000_165000");
  return {a, b};
}

// The TOML value text of one row, as the resolved config writes it.
template <class Spec>
std::string toml_value(const Spec& spec, const ParamInput& in) {
  using T = FieldType<Spec>;
  const T& v = (in.as_given ? *in.as_given : in.params).*spec.member;
  std::ostringstream t;
  if constexpr (std::is_same_v<T, bool>) {
    t << (v ? "true" : "false");
  } else if constexpr (std::is_same_v<T, dem::Equilibrium>) {
    t << toml_quoted(equilibrium_name(v));
  } else if constexpr (std::is_same_v<T, dem::Sense>) {
    t << toml_quoted(sense_name(v));
  } else if constexpr (std::is_same_v<T, std::vector<long>>) {
    t << list(v);
  } else if constexpr (std::is_same_v<T, Windows>) {
    std::vector<std::string> windows;
    for (const auto& [a, b] : v)
      windows.push_back(toml_quoted(std::to_string(a) + "_" + std::to_string(b)));
    // CLI11 cannot read an empty TOML array back: "none" stands for no windows.
    t << (windows.empty() ? std::string("\"none\"") : list(windows));
  } else if constexpr (std::is_floating_point_v<T>) {
    t << fmt::shortest(spec.in_degrees() ? in.degrees.at(std::string(spec.key)) : v);
  } else {
    t << v;
  }
  return t.str();
}

}  // namespace

ParamInput::ParamInput(const dem::Params& defaults) : params(defaults) {
  dem::for_each_param([&](const auto& spec) {
    if constexpr (std::is_floating_point_v<FieldType<decltype(spec)>>) {
      if (spec.in_degrees())
        degrees[std::string(spec.key)] = dem::degrees_from_radians(params.*spec.member);
    }
  });
}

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

std::string param_help(std::string_view key) {
  std::string help;
  dem::for_each_param([&](const auto& spec) {
    if (spec.key == key) help = help_of(spec.help, spec.unit);
  });
  return help;
}

void add_param_options(CLI::App& cmd, ParamInput& in, bool schedule) {
  dem::for_each_param([&](const auto& spec) {
    using T = FieldType<decltype(spec)>;
    if (spec.key.empty()) return;
    const std::string flag = flag_of(spec.key), help = help_of(spec.help, spec.unit);
    T& field = in.params.*spec.member;
    if constexpr (std::is_same_v<T, bool>) {
      cmd.add_flag(flag, field, help);
    } else if constexpr (std::is_same_v<T, dem::Equilibrium>) {
      std::map<std::string, dem::Equilibrium> names;
      std::string type;
      for (const auto& [name, value] : dem::kEquilibriumNames) {
        names.emplace(name, value);
        type += (type.empty() ? "" : "|") + std::string(name);
      }
      cmd.add_option(flag, field, help)
          ->transform(CLI::CheckedTransformer(names).description(""))
          ->type_name(type)
          ->default_str(equilibrium_name(field));
    } else if constexpr (std::is_same_v<T, dem::Sense>) {
      cmd.add_option(flag, field, help)
          ->transform(sense_names())
          ->type_name("reverse|normal")
          ->default_str(sense_name(field));
    } else if constexpr (std::is_same_v<T, std::vector<long>>) {
      if (schedule) cmd.add_option(flag, field, help)->delimiter(',');
    } else if constexpr (std::is_same_v<T, Windows>) {
      if (schedule) cmd.add_option(flag, in.windows, help)->delimiter(',');
    } else if (spec.in_degrees()) {
      cmd.add_option(flag, in.degrees.at(std::string(spec.key)), help)->capture_default_str();
    } else {
      cmd.add_option(flag, field, help)->capture_default_str();
    }
  });
}

void check_param_input(ParamInput& in) {
  dem::Params& p = in.params;
  dem::for_each_param([&](const auto& spec) {
    if constexpr (std::is_floating_point_v<FieldType<decltype(spec)>>) {
      if (spec.key.empty()) return;
      const double v = spec.in_degrees() ? in.degrees.at(std::string(spec.key)) : p.*spec.member;
      if (!std::isfinite(v)) throw input_error(flag_of(spec.key), v, "must be a finite number");
    }
  });
  for (std::string_view key : kCheckedFirst)
    dem::for_each_param([&](const auto& spec) {
      if constexpr (std::is_arithmetic_v<FieldType<decltype(spec)>>) {
        if (spec.key != key) return;
        const auto v = p.*spec.member;
        if (const std::string broken = spec.broken_by(static_cast<double>(v)); !broken.empty())
          throw input_error(flag_of(spec.key), v, broken);
      }
    });
  dem::for_each_param([&](const auto& spec) {
    if constexpr (std::is_floating_point_v<FieldType<decltype(spec)>>) {
      if (spec.in_degrees())
        p.*spec.member = dem::radians_from_degrees(in.degrees.at(std::string(spec.key)));
    }
  });
}

void resolve_schedule(ParamInput& in) {
  dem::Params& p = in.params;
  std::vector<long> frames;
  for (long f : p.frame_steps) {
    if (in.frames_given && (f <= 0 || f > p.steps))
      throw input_error("--frames", f,
                        "frame steps must lie in [1, --steps = " + std::to_string(p.steps) + "]");
    if (f <= p.steps) frames.push_back(f);
  }
  frames.push_back(p.steps);  // the final state is always a frame (plot --frame last, XDMF)
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  p.frame_steps = frames;

  Windows windows;
  if (in.windows_given) {
    const bool none = in.windows.size() == 1 && in.windows[0] == "none";
    for (const std::string& w : none ? std::vector<std::string>{} : in.windows) {
      auto [a, b] = parse_window(w);
      if (a < 0 || b <= a || b > p.steps)
        throw input_error("--windows", w,
                          "need 0 <= start < end <= --steps = " + std::to_string(p.steps));
      windows.emplace_back(a, b);
    }
  } else {
    for (const auto& w : p.displacement_windows)
      if (w.second <= p.steps) windows.push_back(w);
  }
  p.displacement_windows = windows;
  if (p.resolution == 1.0 || in.as_given) {
    validate_params(p);
    return;
  }
  dem::Params standard = p;  // the model as given, checked at k = 1 (its dt, its slip per step)
  standard.resolution = 1.0;
  validate_params(standard);
  in.as_given = p;
  p = refined_params(standard, in.as_given->resolution);
  validate_params(p);
}

dem::Params refined_params(const dem::Params& standard, double k) {
  try {
    return dem::refined(standard, k);
  } catch (const std::invalid_argument& e) {
    throw InputError("--" + std::string(e.what()) + " [dem::refined]");
  }
}

void validate_params(const dem::Params& p) {
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    dem::for_each_param([&](const auto& spec) {
      const std::string field = spec.message_name();
      if (!spec.key.empty() && msg.rfind(field + " ", 0) == 0)
        throw InputError(flag_of(spec.key) + msg.substr(field.size()) + " [dem::Params::" + field +
                         "]");
    });
    throw;
  }
}

std::string params_toml(const ParamInput& in, bool physics_only) {
  std::string t;
  const dem::Params& shown = in.as_given ? *in.as_given : in.params;
  dem::for_each_param([&](const auto& spec) {
    if (spec.key.empty() || (physics_only && spec.effect == dem::Effect::none)) return;
    // growth keys in growth runs only, resolution in refined runs only
    if (!dem::listed(shown, spec.field)) return;
    // A reverse run lists no sense, so that its resolved config and config hash are those of the
    // runs made before the sense existed (the default, like theirs, is reverse).
    if constexpr (std::is_same_v<FieldType<decltype(spec)>, dem::Sense>) {
      if (shown.*spec.member == dem::Sense::reverse) return;
    }
    t += std::string(spec.key) + " = " + toml_value(spec, in) + '\n';
  });
  return t;
}

std::string assembly_key_text(const dem::Params& p) {
  std::vector<std::pair<int, std::string>> entries;
  dem::for_each_param([&](const auto& spec) {
    if constexpr (std::is_arithmetic_v<FieldType<decltype(spec)>>) {
      if (spec.assembly_key == 0 || !dem::listed(p, spec.field)) return;
      // Named by the key with '_' (the field where there is no key).
      std::string name(spec.key.empty() ? spec.field : spec.key);
      std::replace(name.begin(), name.end(), '-', '_');
      const auto v = p.*spec.member;
      std::ostringstream t;
      if constexpr (std::is_floating_point_v<decltype(v)>)
        t << name << '=' << fmt::shortest(v);
      else
        t << name << '=' << v;
      entries.emplace_back(spec.assembly_key, t.str());
    }
  });
  std::sort(entries.begin(), entries.end());
  std::string text = "tridem-assembly-v1";
  for (const auto& [position, entry] : entries) text += ' ' + entry;
  return text;
}

}  // namespace tridem::app
