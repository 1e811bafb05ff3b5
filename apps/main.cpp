#include <iostream>
#include <regex>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "commands/commands.hpp"
#include "common/activity.hpp"
#include "common/errors.hpp"
#include "dem/errors.hpp"
#include "version.hpp"

namespace {

constexpr const char* kNegativeRule = "must be an integer >= 0";
using tridem::app::kValueTag;

// CLI11 turns an empty argument into 0 and wraps "-1" into a huge unsigned number; every option
// of every subcommand refuses both before the conversion.
void refuse_empty_and_negative(CLI::App& app) {
  const CLI::Validator non_empty(
      [](std::string& v) {
        return v.empty() ? std::string(kValueTag) + "\"\": must not be empty" : std::string();
      },
      "", "NONEMPTY");
  const CLI::Validator non_negative(
      [](std::string& v) {
        return v.rfind('-', 0) == 0 ? std::string(kValueTag) + v + ": " + kNegativeRule
                                    : std::string();
      },
      "", "NONNEGATIVE");
  for (CLI::Option* option : app.get_options()) {
    if (option->get_items_expected_max() == 0) continue;  // flags
    option->check(non_empty);
    if (option->get_type_name().find("UINT") != std::string::npos) option->check(non_negative);
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    refuse_empty_and_negative(*sub);
}

// The option `name` ("--steps") of the subcommand that was parsed.
const CLI::Option* parsed_option(const CLI::App& root, const std::string& name) {
  for (const CLI::App* sub : root.get_subcommands())
    if (const CLI::Option* o = sub->get_option_no_throw(name)) return o;
  return root.get_option_no_throw(name);
}

// CLI11's messages as one line, in the "<field> = <value>: <rule>" form where CLI11 knows the
// field and the value: "Could not convert: --steps = 1e308" says which rule the value breaks.
std::string parse_error_text(const CLI::App& root, const CLI::ParseError& e) {
  std::string text = e.what();
  const std::string convert = "Could not convert: ";
  if (text.rfind(convert, 0) == 0) {
    text = text.substr(convert.size());
    const auto eq = text.find(" = ");
    const CLI::Option* option =
        eq == std::string::npos ? nullptr : parsed_option(root, text.substr(0, eq));
    const std::string type = option != nullptr ? option->get_type_name() : "";
    if (type.find("UINT") != std::string::npos) return text + ": " + kNegativeRule;
    if (type.find("INT") != std::string::npos) return text + ": must be an integer";
    if (type.find("FLOAT") != std::string::npos) return text + ": must be a number";
    return text + ": not a valid value";
  }
  // A value outside a set: "--figure: nonsense not in {auto,frames}" (IsMember) or
  // "--equilibrium: Check loose value in {radii->1,settled->0} OR {1,0} FAILED"
  // (CheckedTransformer).
  static const std::regex member(
      R"(^(\S+): (?:Check )?(.*?)(?: value)? (?:not )?in \{([^}]*)\}.*$)");
  if (std::smatch m; std::regex_match(text, m, member)) {
    std::string names;
    std::stringstream items(m[3].str());
    for (std::string item; std::getline(items, item, ',');)
      names += (names.empty() ? "" : ", ") + item.substr(0, item.find("->"));
    return m[1].str() + " = " + m[2].str() + ": must be one of " + names;
  }
  // CLI11 prints a validator's message as "<option>: <message>".
  if (const auto at = text.find(std::string(": ") + kValueTag); at != std::string::npos)
    return text.substr(0, at) + " = " + text.substr(at + 2 + std::string(kValueTag).size());
  return text;
}

// std::bad_alloc: one line saying what ran out (common/activity.hpp), exit status 4.
int out_of_memory() {
  std::cerr << "tridem: error: out of memory while " << tridem::app::current_activity()
            << " (a larger address-space limit, ulimit -v, or a smaller model)\n";
  return tridem::app::kExitOutOfMemory;
}

int run_tridem(int argc, char** argv) {
  CLI::App root{"tridem: DEM fault-propagation folds, trishear kinematics and their inversion"};
  root.set_version_flag("--version", std::string(tridem::kVersion));
  root.require_subcommand(1);
  tridem::app::add_simulate_command(root);
  tridem::app::add_trishear_command(root);
  tridem::app::add_bench_command(root);
  tridem::app::add_plot_command(root);
  tridem::app::add_sweep_command(root);
  tridem::app::add_fit_command(root);
  tridem::app::add_fit_benchmark_command(root);
  tridem::app::add_report_command(root);
  tridem::app::add_export_command(root);
  tridem::app::add_import_command(root);
  tridem::app::add_lab_command(root);
  refuse_empty_and_negative(root);

  try {
    root.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return root.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "tridem: error: " << parse_error_text(root, e) << " (see tridem --help)\n";
    return tridem::app::kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "tridem: error: " << e.what() << '\n';
    return tridem::app::kExitBadInput;
  } catch (const tridem::app::WriteFailed& e) {  // a full file system, a file size limit
    std::cerr << "tridem: error: " << e.what() << '\n';
    return tridem::app::kExitWriteFailed;
  } catch (const tridem::app::Interrupted& e) {
    std::cerr << "tridem: " << e.what() << '\n';
    return e.exit_status();
  } catch (const std::bad_alloc&) {
    return out_of_memory();
  } catch (const tridem::app::RunFailed& e) {
    std::cerr << "tridem: run failed: " << e.what() << '\n';
    return tridem::app::kExitRunFailed;
  } catch (const tridem::dem::NonFiniteState& e) {  // a blow-up outside simulate (bench)
    std::cerr << "tridem: run failed: " << e.what() << '\n';
    return tridem::app::kExitRunFailed;
  } catch (const std::exception& e) {
    std::cerr << "tridem: failed: " << e.what() << '\n';
    return 1;
  }
  return 0;
}

}  // namespace

// Memory may run out before a command runs (building the command line's options).
int main(int argc, char** argv) {
  try {
    return run_tridem(argc, argv);
  } catch (const std::bad_alloc&) {
    return out_of_memory();
  }
}
