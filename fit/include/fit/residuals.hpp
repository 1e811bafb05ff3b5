#pragma once
// Ceres functors, one per observation (as in Ceres' curve_fitting example): the observation as
// const members, a templated operator() so that ceres::Jet flows through the templated trishear
// code, and a static Create() factory. A functor's first parameter block is a ParameterBlock:
// the scaled parameters (see Scaling) that one solve moves, so that the Jets carry only their
// derivatives (a fit with 5 of 7 parameters free differentiates 5, not 7, directions).
#include <array>
#include <stdexcept>
#include <string>

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <trishear/trishear.hpp>

#include "fit/parameters.hpp"

namespace tridem::fit {

// The scaled parameters one Ceres solve moves, in index order, and the scaled values of all the
// others (fixed parameters sit at 0; a parameter held on a bound at +-1; p/s held by the
// profile at its node).
struct ParameterBlock {
  Vector held{};                         // scaled value of every parameter outside the block
  std::array<int, kParamCount> index{};  // parameter index of each block entry
  int size = 0;

  // Every parameter in the block, in index order (the block is the full scaled vector u).
  [[nodiscard]] static ParameterBlock all() {
    ParameterBlock b;
    for (int i = 0; i < kParamCount; ++i) b.index[static_cast<std::size_t>(i)] = i;
    b.size = kParamCount;
    return b;
  }
  // The full scaled vector u from the block's values.
  template <class T>
  [[nodiscard]] std::array<T, kParamCount> expand(const T* block) const {
    std::array<T, kParamCount> u;
    for (std::size_t i = 0; i < kParamCount; ++i) u[i] = T(held[i]);
    for (int k = 0; k < size; ++k)
      u[static_cast<std::size_t>(index[static_cast<std::size_t>(k)])] = block[k];
    return u;
  }
};

// AutoDiffCostFunction with the block size chosen at run time (1 to kParamCount); `Extra` are
// the sizes of further parameter blocks.
template <class Functor, int kResiduals, int... Extra>
ceres::CostFunction* autodiff_cost(Functor* functor, int block_size) {
  switch (block_size) {
    case 1:
      return new ceres::AutoDiffCostFunction<Functor, kResiduals, 1, Extra...>(functor);
    case 2:
      return new ceres::AutoDiffCostFunction<Functor, kResiduals, 2, Extra...>(functor);
    case 3:
      return new ceres::AutoDiffCostFunction<Functor, kResiduals, 3, Extra...>(functor);
    case 4:
      return new ceres::AutoDiffCostFunction<Functor, kResiduals, 4, Extra...>(functor);
    case 5:
      return new ceres::AutoDiffCostFunction<Functor, kResiduals, 5, Extra...>(functor);
    case 6:
      return new ceres::AutoDiffCostFunction<Functor, kResiduals, 6, Extra...>(functor);
    case 7:
      return new ceres::AutoDiffCostFunction<Functor, kResiduals, 7, Extra...>(functor);
    default:
      break;
  }
  delete functor;
  throw std::invalid_argument("parameter block size = " + std::to_string(block_size) +
                              ": must be 1 to 7");
}

// Pairs mode: the misfit vector of a modelled point near the modelled fault. The trishear map
// is discontinuous across the fault behind the final tip (tip frame x < 0, y = 0): a point just
// above it rode with the hanging wall, one just below did not, and the points the separatrix
// splits (p/s > 1) end on either side of it. The least-squares misfit of such a point jumps
// when a parameter change moves the fault across it, and Levenberg-Marquardt then creeps along
// the jump for hundreds of iterations without converging. Within blend x |slip| of the fault,
// a point on the side that fits its observation worse is credited, smoothly, with the other
// side: its other-side position is the modelled one moved by the hanging-wall displacement of
// the slip R since it passed the tip (R = the whole slip for points that were always behind it;
// footwall points drift at -p/s in the tip frame, hanging-wall ones at v0 - p/s, so R = x / drift).
// The squared misfits blend as sin^2(theta) |r| ^2 + cos^2(theta) |r_other|^2, theta =
// pi/2 smoothstep(|y| / width): the other side's on the fault, its own at the width. The misfit
// is then continuous across the fault, and unchanged for a point farther from it or on its
// better side. The vector keeps the direction of the plain misfit r = modelled - observed.
// blend = 0: plain least squares.
template <class T>
[[nodiscard]] Eigen::Matrix<T, 2, 1> fault_blended_misfit(const trishear::Params<T>& p,
                                                          const T& slip,
                                                          const Eigen::Matrix<T, 2, 1>& modelled,
                                                          const Eigen::Vector2d& observed,
                                                          double blend) {
  using std::abs;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const Eigen::Matrix<T, 2, 1> r(modelled(0) - T(observed.x()), modelled(1) - T(observed.y()));
  const T total = abs(slip);
  const T width = T(blend) * total;
  if (!(width > T(0))) return r;
  const Eigen::Matrix<T, 2, 1> P = trishear::to_tip_frame(p, total, modelled);
  if (!(P(0) < T(0)) || !(abs(P(1)) < width)) return r;
  const T v0 = slip > T(0) ? T(1) : T(-1);
  const bool footwall = P(1) < T(0);
  const T drift = footwall ? T(-p.ps) : T(v0 - p.ps);
  T behind = total;
  if (drift < T(0) && P(0) / drift < total) behind = P(0) / drift;
  const Eigen::Matrix<T, 2, 1> shift(behind * v0 * cos(p.fault_angle),
                                     behind * v0 * sin(p.fault_angle));
  const Eigen::Matrix<T, 2, 1> other = footwall ? Eigen::Matrix<T, 2, 1>(modelled + shift)
                                                : Eigen::Matrix<T, 2, 1>(modelled - shift);
  const Eigen::Matrix<T, 2, 1> r_other(other(0) - T(observed.x()), other(1) - T(observed.y()));
  const T own = r.squaredNorm(), alternative = r_other.squaredNorm();
  if (!(alternative < own)) return r;
  const T q = abs(P(1)) / width;
  const T theta = T(0.5 * 3.14159265358979323846) * q * q * (T(3) - T(2) * q);
  const T s = sin(theta), c = cos(theta);
  const T factor = s * s + c * c * alternative / own;
  if (!(factor > T(0))) return r_other;  // on the fault, and the other side fits exactly
  return r * sqrt(factor);
}

template <class T>
[[nodiscard]] trishear::Params<T> trishear_params(const Scaling& scaling, const T* u) {
  trishear::Params<T> p;
  p.fault_angle = scaling.physical(kFaultAngle, u);
  p.apex_angle = scaling.physical(kApex, u);
  p.ps = scaling.physical(kPs, u);
  p.s = scaling.physical(kConcentration, u);
  p.tip_x = scaling.physical(kTipX, u);
  p.tip_y = scaling.physical(kTipY, u);
  return p;
}

// Pairs and run-file mode: forward-model the initial point with the trial parameters and
// compare with the observed point. Residual = forward(X0) - X [length], 2 components.
class PairResidual {
 public:
  PairResidual(const Eigen::Vector2d& initial, const Eigen::Vector2d& observed,
               const Scaling& scaling, const trishear::Integration& integration,
               double slip_fraction, double fault_blend, const ParameterBlock& block)
      : initial_(initial),
        observed_(observed),
        scaling_(scaling),
        integration_(integration),
        slip_fraction_(slip_fraction),
        fault_blend_(fault_blend),
        block_(block) {}

  template <class T>
  bool operator()(const T* b, T* residual) const {
    const std::array<T, kParamCount> u = block_.expand(b);
    const trishear::Params<T> p = trishear_params(scaling_, u.data());
    const Eigen::Matrix<T, 2, 1> x0(T(initial_.x()), T(initial_.y()));
    const T slip = T(slip_fraction_) * scaling_.physical(kSlip, u.data());
    const Eigen::Matrix<T, 2, 1> x = trishear::forward(p, slip, x0, integration_);
    const Eigen::Matrix<T, 2, 1> r = fault_blended_misfit(p, slip, x, observed_, fault_blend_);
    residual[0] = r.x();
    residual[1] = r.y();
    return true;
  }

  // slip_fraction: the observation saw this fraction of the slip parameter (multi-frame fits);
  // fault_blend: see fault_blended_misfit (0: plain misfit).
  static ceres::CostFunction* Create(const Eigen::Vector2d& initial,
                                     const Eigen::Vector2d& observed, const Scaling& scaling,
                                     const trishear::Integration& integration,
                                     double slip_fraction = 1.0, double fault_blend = 0.0,
                                     const ParameterBlock& block = ParameterBlock::all()) {
    return autodiff_cost<PairResidual, 2>(new PairResidual(initial, observed, scaling, integration,
                                                           slip_fraction, fault_blend, block),
                                          block.size);
  }

 private:
  const Eigen::Vector2d initial_;
  const Eigen::Vector2d observed_;
  const Scaling scaling_;
  const trishear::Integration integration_;
  const double slip_fraction_;
  const double fault_blend_;
  const ParameterBlock block_;
};

// Trace mode, bed of unknown elevation (Allmendinger 1998): restore the deformed point with the
// trial parameters; it should lie on the bed's straight line y = a + b (x - x_ref), whose
// (a, b) is a second parameter block (the line's nuisance parameters). Residual = vertical
// departure [length].
class TraceLineResidual {
 public:
  TraceLineResidual(const Eigen::Vector2d& deformed, double x_ref, const Scaling& scaling,
                    const trishear::Integration& integration, const ParameterBlock& block)
      : deformed_(deformed),
        x_ref_(x_ref),
        scaling_(scaling),
        integration_(integration),
        block_(block) {}

  template <class T>
  bool operator()(const T* b, const T* line, T* residual) const {
    const std::array<T, kParamCount> u = block_.expand(b);
    const trishear::Params<T> p = trishear_params(scaling_, u.data());
    const Eigen::Matrix<T, 2, 1> x(T(deformed_.x()), T(deformed_.y()));
    const Eigen::Matrix<T, 2, 1> x0 =
        trishear::backward(p, scaling_.physical(kSlip, u.data()), x, integration_);
    residual[0] = x0.y() - (line[0] + line[1] * (x0.x() - T(x_ref_)));
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& deformed, double x_ref,
                                     const Scaling& scaling,
                                     const trishear::Integration& integration,
                                     const ParameterBlock& block = ParameterBlock::all()) {
    return autodiff_cost<TraceLineResidual, 1, 2>(
        new TraceLineResidual(deformed, x_ref, scaling, integration, block), block.size);
  }

 private:
  const Eigen::Vector2d deformed_;
  const double x_ref_;
  const Scaling scaling_;
  const trishear::Integration integration_;
  const ParameterBlock block_;
};

// Trace mode, bed of known restored elevation: residual = restored y - elevation [length].
class TraceElevationResidual {
 public:
  TraceElevationResidual(const Eigen::Vector2d& deformed, double elevation, const Scaling& scaling,
                         const trishear::Integration& integration, const ParameterBlock& block)
      : deformed_(deformed),
        elevation_(elevation),
        scaling_(scaling),
        integration_(integration),
        block_(block) {}

  template <class T>
  bool operator()(const T* b, T* residual) const {
    const std::array<T, kParamCount> u = block_.expand(b);
    const trishear::Params<T> p = trishear_params(scaling_, u.data());
    const Eigen::Matrix<T, 2, 1> x(T(deformed_.x()), T(deformed_.y()));
    const Eigen::Matrix<T, 2, 1> x0 =
        trishear::backward(p, scaling_.physical(kSlip, u.data()), x, integration_);
    residual[0] = x0.y() - T(elevation_);
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& deformed, double elevation,
                                     const Scaling& scaling,
                                     const trishear::Integration& integration,
                                     const ParameterBlock& block = ParameterBlock::all()) {
    return autodiff_cost<TraceElevationResidual, 1>(
        new TraceElevationResidual(deformed, elevation, scaling, integration, block), block.size);
  }

 private:
  const Eigen::Vector2d deformed_;
  const double elevation_;
  const Scaling scaling_;
  const trishear::Integration integration_;
  const ParameterBlock block_;
};

// Growth strata (docs/fit.md "Growth strata"): their functors and cost functions are compiled in
// fit/src/growth.cpp, never here: more trishear instantiations in the polish's translation unit
// change how the compiler inlines the pre-growth functors above (and, through fused
// multiply-adds, their last bits). Every number of a fit without growth observations stays as it
// was to the bit.
//  - growth_pair_misfit: a pair that starts at `initial` when the slip is start_fraction x the slip
//    parameter S (a DEM disc deposited then) and ends at end_fraction x S: the kinematics from the
//    one to the other (trishear::forward_from) and the fault-blended misfit in the fold as it stood
//    at the start (the same fault and final tip). Residual [length], 2 components.
//  - restored_growth_point: a growth bed's point restored by the slip after its deposition only
//    (trishear::backward_to).
//  - their Ceres cost functions (a growth bed's restored point must lie at its known elevation,
//    or at an unknown level, a 1-value block; residual = restored y - level [length]) are added
//    by detail::add_growth_residuals (fit/src/polish.hpp).
[[nodiscard]] Eigen::Vector2d growth_pair_misfit(
    const trishear::Params<double>& p, double slip_parameter, double start_fraction,
    double end_fraction, const Eigen::Vector2d& initial, const Eigen::Vector2d& observed,
    const trishear::Integration& integration, double blend);
[[nodiscard]] Eigen::Vector2d restored_growth_point(const trishear::Params<double>& p, double slip,
                                                    double deposition_slip,
                                                    const Eigen::Vector2d& deformed,
                                                    const trishear::Integration& integration);

// Velocity mode (paper fig. 11): the incremental displacement over a window is the
// instantaneous trishear field (Zehnder & Allmendinger 2000) at unit slip rate times the slip
// increment; kTipX/kTipY are the tip during the window, kSlip the slip increment, ps unused.
// Residual = slip_increment * v(X) - d [length].
class VelocityResidual {
 public:
  VelocityResidual(const Eigen::Vector2d& position, const Eigen::Vector2d& displacement,
                   const Scaling& scaling, const ParameterBlock& block)
      : position_(position), displacement_(displacement), scaling_(scaling), block_(block) {}

  template <class T>
  bool operator()(const T* b, T* residual) const {
    const std::array<T, kParamCount> u = block_.expand(b);
    const trishear::Params<T> p = trishear_params(scaling_, u.data());
    const Eigen::Matrix<T, 2, 1> x(T(position_.x()), T(position_.y()));
    const Eigen::Matrix<T, 2, 1> v = trishear::velocity(p, T(0), x, T(1));
    const T slip_increment = scaling_.physical(kSlip, u.data());
    residual[0] = slip_increment * v.x() - T(displacement_.x());
    residual[1] = slip_increment * v.y() - T(displacement_.y());
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& position,
                                     const Eigen::Vector2d& displacement, const Scaling& scaling,
                                     const ParameterBlock& block = ParameterBlock::all()) {
    return autodiff_cost<VelocityResidual, 2>(
        new VelocityResidual(position, displacement, scaling, block), block.size);
  }

 private:
  const Eigen::Vector2d position_;
  const Eigen::Vector2d displacement_;
  const Scaling scaling_;
  const ParameterBlock block_;
};

}  // namespace tridem::fit
