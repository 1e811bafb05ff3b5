#pragma once
// Ceres functors, one per observation (as in Ceres' curve_fitting example): the observation as
// const members, a templated operator() so that ceres::Jet flows through the templated trishear
// code, and a static Create() factory. Every functor takes the full scaled parameter block u
// (kParamCount values, see Scaling); fixed parameters are held constant by a SubsetManifold.
#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <trishear/trishear.hpp>

#include "fit/parameters.hpp"

namespace tridem::fit {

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
               const Scaling& scaling, const trishear::Integration& integration, double slip_fraction)
      : initial_(initial), observed_(observed), scaling_(scaling), integration_(integration),
        slip_fraction_(slip_fraction) {}

  template <class T>
  bool operator()(const T* u, T* residual) const {
    const trishear::Params<T> p = trishear_params(scaling_, u);
    const Eigen::Matrix<T, 2, 1> x0(T(initial_.x()), T(initial_.y()));
    const Eigen::Matrix<T, 2, 1> x =
        trishear::forward(p, T(slip_fraction_) * scaling_.physical(kSlip, u), x0, integration_);
    residual[0] = x.x() - T(observed_.x());
    residual[1] = x.y() - T(observed_.y());
    return true;
  }

  // slip_fraction: the observation saw this fraction of the slip parameter (multi-frame fits).
  static ceres::CostFunction* Create(const Eigen::Vector2d& initial, const Eigen::Vector2d& observed,
                                     const Scaling& scaling, const trishear::Integration& integration,
                                     double slip_fraction = 1.0) {
    return new ceres::AutoDiffCostFunction<PairResidual, 2, kParamCount>(
        new PairResidual(initial, observed, scaling, integration, slip_fraction));
  }

 private:
  const Eigen::Vector2d initial_;
  const Eigen::Vector2d observed_;
  const Scaling scaling_;
  const trishear::Integration integration_;
  const double slip_fraction_;
};

// Trace mode, bed of unknown elevation (Allmendinger 1998): restore the deformed point with the
// trial parameters; it should lie on the bed's straight line y = a + b (x - x_ref), whose
// (a, b) is a second parameter block (the line's nuisance parameters). Residual = vertical
// departure [length].
class TraceLineResidual {
 public:
  TraceLineResidual(const Eigen::Vector2d& deformed, double x_ref, const Scaling& scaling,
                    const trishear::Integration& integration)
      : deformed_(deformed), x_ref_(x_ref), scaling_(scaling), integration_(integration) {}

  template <class T>
  bool operator()(const T* u, const T* line, T* residual) const {
    const trishear::Params<T> p = trishear_params(scaling_, u);
    const Eigen::Matrix<T, 2, 1> x(T(deformed_.x()), T(deformed_.y()));
    const Eigen::Matrix<T, 2, 1> x0 =
        trishear::backward(p, scaling_.physical(kSlip, u), x, integration_);
    residual[0] = x0.y() - (line[0] + line[1] * (x0.x() - T(x_ref_)));
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& deformed, double x_ref,
                                     const Scaling& scaling, const trishear::Integration& integration) {
    return new ceres::AutoDiffCostFunction<TraceLineResidual, 1, kParamCount, 2>(
        new TraceLineResidual(deformed, x_ref, scaling, integration));
  }

 private:
  const Eigen::Vector2d deformed_;
  const double x_ref_;
  const Scaling scaling_;
  const trishear::Integration integration_;
};

// Trace mode, bed of known restored elevation: residual = restored y - elevation [length].
class TraceElevationResidual {
 public:
  TraceElevationResidual(const Eigen::Vector2d& deformed, double elevation, const Scaling& scaling,
                         const trishear::Integration& integration)
      : deformed_(deformed), elevation_(elevation), scaling_(scaling), integration_(integration) {}

  template <class T>
  bool operator()(const T* u, T* residual) const {
    const trishear::Params<T> p = trishear_params(scaling_, u);
    const Eigen::Matrix<T, 2, 1> x(T(deformed_.x()), T(deformed_.y()));
    const Eigen::Matrix<T, 2, 1> x0 =
        trishear::backward(p, scaling_.physical(kSlip, u), x, integration_);
    residual[0] = x0.y() - T(elevation_);
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& deformed, double elevation,
                                     const Scaling& scaling, const trishear::Integration& integration) {
    return new ceres::AutoDiffCostFunction<TraceElevationResidual, 1, kParamCount>(
        new TraceElevationResidual(deformed, elevation, scaling, integration));
  }

 private:
  const Eigen::Vector2d deformed_;
  const double elevation_;
  const Scaling scaling_;
  const trishear::Integration integration_;
};

// Velocity mode (paper fig. 11): the incremental displacement over a window is the
// instantaneous trishear field (Zehnder & Allmendinger 2000) at unit slip rate times the slip
// increment; kTipX/kTipY are the tip during the window, kSlip the slip increment, ps unused.
// Residual = slip_increment * v(X) - d [length].
class VelocityResidual {
 public:
  VelocityResidual(const Eigen::Vector2d& position, const Eigen::Vector2d& displacement,
                   const Scaling& scaling)
      : position_(position), displacement_(displacement), scaling_(scaling) {}

  template <class T>
  bool operator()(const T* u, T* residual) const {
    const trishear::Params<T> p = trishear_params(scaling_, u);
    const Eigen::Matrix<T, 2, 1> x(T(position_.x()), T(position_.y()));
    const Eigen::Matrix<T, 2, 1> v = trishear::velocity(p, T(0), x, T(1));
    const T slip_increment = scaling_.physical(kSlip, u);
    residual[0] = slip_increment * v.x() - T(displacement_.x());
    residual[1] = slip_increment * v.y() - T(displacement_.y());
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& position,
                                     const Eigen::Vector2d& displacement, const Scaling& scaling) {
    return new ceres::AutoDiffCostFunction<VelocityResidual, 2, kParamCount>(
        new VelocityResidual(position, displacement, scaling));
  }

 private:
  const Eigen::Vector2d position_;
  const Eigen::Vector2d displacement_;
  const Scaling scaling_;
};

}  // namespace tridem::fit
