#include "config/config_file.hpp"

#include <string>
#include <vector>

#include "common/errors.hpp"

namespace tridem::app {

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

}  // namespace tridem::app
