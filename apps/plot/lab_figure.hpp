#pragma once
// `tridem lab`'s figure (docs/lab.md): stress-strain curves of one seed per breaking strain, the
// resolutions in colours, tension solid and unconfined compression dashed, both axes scaled by
// the breaking strain (stress / (K eps_b), strain / eps_b) so that the panels compare.
#include <filesystem>
#include <vector>

namespace tridem::app::plot {

struct LabCurve {
  double breaking_strain = 0, resolution = 1;
  bool tension = true;
  std::vector<double> strain, stress;  // scaled by eps_b and K eps_b
};

// One panel per breaking strain, in the order of first appearance; resolutions in the order given.
void write_lab_figure(const std::filesystem::path& output, const std::vector<LabCurve>& curves,
                      const std::vector<double>& resolutions);

}  // namespace tridem::app::plot
