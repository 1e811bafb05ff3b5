#include "io/fit_schema.hpp"

namespace tridem::app::fit_schema {

FitRecord empty_fit_record() {
  FitRecord r;
  r.present = true;
  r.param[fit::kConcentration].value = 1.0;
  return r;
}

std::string shape_problem(const FitRecord& r, char sep) {
  auto key = [&](std::string_view object, std::string_view leaf) {
    return std::string(object) + sep + std::string(leaf);
  };
  const auto count = [](std::size_t n) { return std::to_string(n); };
  const FitMapRecord& m = r.map;
  if (!m.ps.empty() && (static_cast<std::size_t>(m.rms.rows()) != m.ps.size() ||
                        static_cast<std::size_t>(m.rms.cols()) != m.apex_deg.size()))
    return key("misfit_map", "rms") + " must be " + count(m.ps.size()) + " rows (" +
           key("misfit_map", "ps") + ") of " + count(m.apex_deg.size()) + " numbers (" +
           key("misfit_map", "apex_deg") + "), not " + count(m.rms.rows()) + " x " +
           count(m.rms.cols());
  const FitProfileRecord& p = r.profile;
  const std::size_t n = p.ps.size();
  auto per_node = [&](std::string_view leaf, std::size_t size, bool may_be_empty) {
    if (size == n || (may_be_empty && size == 0)) return std::string();
    return key("ps_profile", std::string(leaf)) + " must hold " + count(n) + " values (one per " +
           key("ps_profile", "ps") + " node), not " + count(size);
  };
  for (std::string problem :
       {per_node("rms", p.rms.size(), false), per_node("cost", p.cost.size(), false),
        per_node("refitted", p.refitted.size(), true),
        per_node("converged", p.converged.size(), true),
        per_node("iterations", p.iterations.size(), true)})
    if (!problem.empty()) return problem;
  return {};
}

namespace detail {

std::vector<std::string> free_names(const FitRecord& r) {
  std::vector<std::string> names;
  for (int i = 0; i < fit::kParamCount; ++i)
    if (r.param[i].free) names.emplace_back(fit::param_name(static_cast<fit::Param>(i)));
  return names;
}

// Names that are no parameter are left out (as before the table: a reader of older or edited
// files does not refuse them).
void set_free(FitRecord& r, std::vector<std::string> names) {
  for (const std::string& name : names)
    for (int i = 0; i < fit::kParamCount; ++i)
      if (fit::param_name(static_cast<fit::Param>(i)) == name) r.param[i].free = true;
}

std::vector<long> profile_iterations(const FitRecord& r) {
  return {r.profile.iterations.begin(), r.profile.iterations.end()};
}

void set_profile_iterations(FitRecord& r, std::vector<long> n) {
  r.profile.iterations.assign(n.begin(), n.end());
}

}  // namespace detail

}  // namespace tridem::app::fit_schema
