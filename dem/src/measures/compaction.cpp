// Gravitational compaction of a bonded cover (dem/measures.hpp; docs/dem.md, gravity).
#include <stdexcept>
#include <string>

#include "dem/measures.hpp"

namespace tridem::dem {

Compaction compaction(const Eigen::Matrix2Xd& initial_position, const Eigen::Matrix2Xd& position,
                      const Bonds& bonds, double thickness, double layer) {
  if (!(layer > 0))
    throw std::invalid_argument("layer = " + std::to_string(layer) + ": must be > 0");
  if (initial_position.cols() != position.cols())
    throw std::invalid_argument("compaction = " + std::to_string(initial_position.cols()) +
                                " initial vs " + std::to_string(position.cols()) +
                                " positions: must match");
  Compaction out;
  for (double y0 = 0; y0 < thickness; y0 += layer) {
    CompactionLayer l;
    l.y_bottom = y0;
    l.y_top = y0 + layer;
    double sum = 0;
    for (std::size_t k = 0; k < bonds.i.size(); ++k) {
      const Eigen::Vector2d mid = 0.5 * (position.col(bonds.i[k]) + position.col(bonds.j[k]));
      const Eigen::Vector2d d = position.col(bonds.j[k]) - position.col(bonds.i[k]);
      if (mid.y() < l.y_bottom || mid.y() >= l.y_top || std::abs(d.y()) < 0.7 * d.norm()) continue;
      sum += (d.norm() - bonds.rest_length[k]) / bonds.rest_length[k];
      ++l.bonds;
    }
    if (l.bonds > 0) l.strain = sum / l.bonds;
    out.layers.push_back(l);
  }
  double top0 = 0, top1 = 0;
  int top = 0;
  for (Eigen::Index i = 0; i < position.cols(); ++i)
    if (initial_position(1, i) > thickness - layer) {
      top0 += initial_position(1, i);
      top1 += position(1, i);
      ++top;
    }
  if (top > 0) {
    out.top_settlement = (top0 - top1) / top;
    out.column_strain = out.top_settlement / (top0 / top);
  }
  return out;
}

}  // namespace tridem::dem
