#pragma once
// A study is a list of products of config-key values ("axes") plus settings shared by every
// case; expanding it gives the distinct cases, each a set of `tridem simulate` config keys
// (docs/sweep.md). Values are kept as TOML value text so any simulate key can be swept.
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace tridem::app::study {

struct Axis {
  std::string key;                  // a `tridem simulate` config key, e.g. "breaking-strain"
  std::vector<std::string> values;  // canonical TOML value text, e.g. "0.05", "\"radii\""
};

struct Product {
  std::string name;  // study-file section name ("" for the command line)
  std::vector<Axis> axes;
  int packings = 0;  // the section's `packings`; 0: the study's
};

struct StudySpec {
  std::vector<Product> products;
  std::map<std::string, std::string> fixed;  // key -> TOML value text, shared by every case
  int packings = 0;                          // independent packings per case; 0: not given (1)
};

struct Case {
  std::string name;                         // directory name, e.g. "breaking_strain=0.05,dip=45"
  std::map<std::string, std::string> axes;  // the swept keys of this case -> value text
  std::map<std::string, std::string> settings;  // every key set for the case (axes + fixed)
  int packings = 0;                             // its product's packings; 0: the study's
};

// Canonical TOML value text of a value typed by a user: numbers in shortest round-trip form
// (integral values without a decimal point, so `1e6` stays usable as an integer key), true/false,
// [arrays] and "quoted strings" as given, anything else quoted as a string. Throws InputError
// naming `field` for an empty value.
std::string canonical_value(const std::string& text, const std::string& field);

// "key=value" -> (key, canonical value); InputError naming `field` if malformed.
std::pair<std::string, std::string> parse_assignment(const std::string& text,
                                                     const std::string& field);

// Splits a comma list of values (brackets keep their commas: "[1,2],[3]" is two values).
std::vector<std::string> split_values(const std::string& text);

// Bounds of a study: its products expand to at most kMaxStudyCases cases (duplicates included;
// 140 times the paper study's 7), each run on at most kMaxPackings packings. Beyond them a study
// is a product gone wrong, which would spend minutes and gigabytes being listed (docs/sweep.md).
inline constexpr std::size_t kMaxStudyCases = 1000;
inline constexpr int kMaxPackings = 1000;

// The product of each Product's axes, in order, with duplicates (identical settings) removed;
// the first occurrence keeps its place. Throws InputError if there is no case, an axis is empty,
// a key is set twice in one product, a key is both swept and fixed, or the products expand to
// more than kMaxStudyCases cases.
std::vector<Case> expand(const StudySpec& spec);

// TOML text of the case's settings (one `key = value` line each, sorted by key), i.e. the
// `--config` file for `tridem simulate`.
std::string case_config_toml(const Case& c);

// Reads a study file (TOML, docs/sweep.md): top-level keys are fixed settings, except
// `packings` (the number of packings per case, an integer >= 1); every [section] is one product
// whose keys are axes (a scalar or an array of values), in file order, except its own `packings`
// (the number for its cases; a case in two sections takes the first's). Throws InputError naming
// file, line and column (syntax, duplicate key, nested table, bad key).
StudySpec read_study_file(const std::filesystem::path& path);

// What a sweep's command line asks for. Keys swept on the command line replace the same keys in
// the study file's products; --set wins over both (a swept key becomes a one-value axis).
struct StudyRequest {
  std::filesystem::path study_file;  // "" if none
  std::vector<std::pair<std::string, std::string>>
      lists;                      // key -> comma list of values ("" = none)
  std::vector<std::string> vary;  // key=v1,v2,...
  std::vector<std::string> set;   // key=value
  int packings = 0;               // --packings; 0: the study file's (else 1)
};
StudySpec build_study(const StudyRequest& request);

// The cases whose physics differ (a default value spelled out runs once), in order, each
// completed as `tridem simulate` resolves it: unless its frames are set, every displacement
// window's start step is stored as a frame too (the velocity figure and the transition-zone
// measure need the positions there). Throws InputError "case <name>: ..." for a bad setting.
std::vector<Case> distinct_cases(std::vector<Case> cases);

// The paper's schedule at another run length (distinct_cases stores it so, docs/sweep.md
// "Cases"): step s of the default 1,056,000-step run becomes round(s x steps / 1,056,000).
long paper_step(long step, long steps);
// The paper's frames (330,000, 660,000, 858,000, 1,056,000; figs 4-10) at a run of `steps` steps.
std::vector<long> paper_frame_steps(long steps);

// The runs of an ensemble over packings (docs/sweep.md "Packings"): packing 1 of a case is the
// case itself (its directory, its settings); packing k >= 2 lives in <case>/packing-<k> with the
// case's settings and seed = the case's seed (simulate's default 1 unless set) + k - 1, so every
// packing is an independent assembly and a study grows by adding packings. Run names are the
// directories relative to the sweep folder, cases in order, packings within each. Throws
// InputError naming --packings if packings < 1.
std::vector<Case> packing_runs(const std::vector<Case>& cases, int packings);
// "<case>" for packing 1, "<case>/packing-<k>" for k >= 2.
std::string packing_run_name(const std::string& case_name, int packing);

}  // namespace tridem::app::study
