// Growth-strata observations (docs/fit.md "Growth strata"), compiled apart from the pre-growth
// residuals: fit/residuals.hpp says why.
#include <cmath>

#include <ceres/jet.h>

#include <ceres/problem.h>

#include "fit/residuals.hpp"
#include "polish.hpp"

namespace tridem::fit {
namespace {

template <class T>
Eigen::Matrix<T, 2, 1> pair_misfit(const trishear::Params<T>& p, const T& slip_parameter,
                                   double start_fraction, double end_fraction,
                                   const Eigen::Matrix<T, 2, 1>& initial,
                                   const Eigen::Vector2d& observed,
                                   const trishear::Integration& integration, double blend) {
  const T start = T(start_fraction) * slip_parameter;
  const T end = T(end_fraction) * slip_parameter;
  const Eigen::Matrix<T, 2, 1> x = trishear::forward_from(p, start, end, initial, integration);
  return fault_blended_misfit(trishear::after_slip(p, start), T(end - start), x, observed, blend);
}

template <class T>
Eigen::Matrix<T, 2, 1> restored_point(const trishear::Params<T>& p, const T& slip,
                                      double deposition_slip, const Eigen::Vector2d& deformed,
                                      const trishear::Integration& integration) {
  const Eigen::Matrix<T, 2, 1> x(T(deformed.x()), T(deformed.y()));
  return trishear::backward_to(p, T(deposition_slip), slip, x, integration);
}

class GrowthPairResidual {
 public:
  GrowthPairResidual(const Eigen::Vector2d& initial, const Eigen::Vector2d& observed,
                     const Scaling& scaling, const trishear::Integration& integration,
                     double start_fraction, double end_fraction, double fault_blend,
                     const ParameterBlock& block)
      : initial_(initial),
        observed_(observed),
        scaling_(scaling),
        integration_(integration),
        start_fraction_(start_fraction),
        end_fraction_(end_fraction),
        fault_blend_(fault_blend),
        block_(block) {}

  template <class T>
  bool operator()(const T* b, T* residual) const {
    const std::array<T, kParamCount> u = block_.expand(b);
    const trishear::Params<T> p = trishear_params(scaling_, u.data());
    const Eigen::Matrix<T, 2, 1> x0(T(initial_.x()), T(initial_.y()));
    const Eigen::Matrix<T, 2, 1> r =
        pair_misfit(p, scaling_.physical(kSlip, u.data()), start_fraction_, end_fraction_, x0,
                    observed_, integration_, fault_blend_);
    residual[0] = r.x();
    residual[1] = r.y();
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& initial,
                                     const Eigen::Vector2d& observed, const Scaling& scaling,
                                     const trishear::Integration& integration,
                                     double start_fraction, double end_fraction, double fault_blend,
                                     const ParameterBlock& block = ParameterBlock::all()) {
    return autodiff_cost<GrowthPairResidual, 2>(
        new GrowthPairResidual(initial, observed, scaling, integration, start_fraction,
                               end_fraction, fault_blend, block),
        block.size);
  }

 private:
  const Eigen::Vector2d initial_;
  const Eigen::Vector2d observed_;
  const Scaling scaling_;
  const trishear::Integration integration_;
  const double start_fraction_, end_fraction_;
  const double fault_blend_;
  const ParameterBlock block_;
};

// Trace mode, a growth bed: restored by the slip after its deposition only (trishear::backward_to),
// it must lie flat at its depositional level: the known elevation (CreateKnown), or an unknown
// level, a 1-value nuisance block (CreateLevel). Residual = restored y - level [length].
class GrowthTraceResidual {
 public:
  GrowthTraceResidual(const Eigen::Vector2d& deformed, double deposition_slip, double elevation,
                      const Scaling& scaling, const trishear::Integration& integration,
                      const ParameterBlock& block)
      : deformed_(deformed),
        deposition_slip_(deposition_slip),
        elevation_(elevation),
        scaling_(scaling),
        integration_(integration),
        block_(block) {}

  template <class T>
  [[nodiscard]] T restored_y(const T* b) const {
    const std::array<T, kParamCount> u = block_.expand(b);
    const trishear::Params<T> p = trishear_params(scaling_, u.data());
    return restored_point(p, scaling_.physical(kSlip, u.data()), deposition_slip_, deformed_,
                          integration_)
        .y();
  }
  // Known level.
  template <class T>
  bool operator()(const T* b, T* residual) const {
    residual[0] = restored_y(b) - T(elevation_);
    return true;
  }
  // Unknown level: the second block.
  template <class T>
  bool operator()(const T* b, const T* level, T* residual) const {
    residual[0] = restored_y(b) - level[0];
    return true;
  }

  static ceres::CostFunction* CreateKnown(const Eigen::Vector2d& deformed, double deposition_slip,
                                          double elevation, const Scaling& scaling,
                                          const trishear::Integration& integration,
                                          const ParameterBlock& block = ParameterBlock::all()) {
    return autodiff_cost<GrowthTraceResidual, 1>(
        new GrowthTraceResidual(deformed, deposition_slip, elevation, scaling, integration, block),
        block.size);
  }
  static ceres::CostFunction* CreateLevel(const Eigen::Vector2d& deformed, double deposition_slip,
                                          const Scaling& scaling,
                                          const trishear::Integration& integration,
                                          const ParameterBlock& block = ParameterBlock::all()) {
    return autodiff_cost<GrowthTraceResidual, 1, 1>(
        new GrowthTraceResidual(deformed, deposition_slip, 0.0, scaling, integration, block),
        block.size);
  }

 private:
  const Eigen::Vector2d deformed_;
  const double deposition_slip_;
  const double elevation_;
  const Scaling scaling_;
  const trishear::Integration integration_;
  const ParameterBlock block_;
};

}  // namespace

Eigen::Vector2d growth_pair_misfit(const trishear::Params<double>& p, double slip_parameter,
                                   double start_fraction, double end_fraction,
                                   const Eigen::Vector2d& initial, const Eigen::Vector2d& observed,
                                   const trishear::Integration& integration, double blend) {
  return pair_misfit(p, slip_parameter, start_fraction, end_fraction, initial, observed,
                     integration, blend);
}

Eigen::Vector2d restored_growth_point(const trishear::Params<double>& p, double slip,
                                      double deposition_slip, const Eigen::Vector2d& deformed,
                                      const trishear::Integration& integration) {
  return restored_point(p, slip, deposition_slip, deformed, integration);
}

namespace detail {

void add_growth_residuals(const FitProblem& fp, const Evaluator& ev, const Scaling& scaling,
                          ceres::LossFunction* loss, const ParameterBlock& block, double* b,
                          std::vector<std::array<double, 2>>& lines, ceres::Problem& problem) {
  const trishear::Integration integration{ev.increments()};
  if (fp.mode == Mode::pairs)
    for (Eigen::Index k = 0; k < ev.observed().cols(); ++k)
      if (ev.slip_start_fraction(k) != 0.0)
        problem.AddResidualBlock(
            GrowthPairResidual::Create(ev.initial().col(k), ev.observed().col(k), scaling,
                                       integration, ev.slip_start_fraction(k), ev.slip_fraction(k),
                                       ev.fault_blend(), block),
            loss, b);
  const Eigen::Matrix2Xd& traced = ev.traced();
  const auto& beds = ev.beds();
  for (std::size_t g = 0; g < beds.size(); ++g) {
    const auto& bed = beds[g];
    if (!bed.growth && fp.mode == Mode::traces) continue;  // make_problem's own
    for (int c : bed.cols) {
      if (bed.growth && bed.known)
        problem.AddResidualBlock(
            GrowthTraceResidual::CreateKnown(traced.col(c), bed.deposition_slip, bed.elevation,
                                             scaling, integration, block),
            loss, b);
      else if (bed.growth)
        problem.AddResidualBlock(
            GrowthTraceResidual::CreateLevel(traced.col(c), bed.deposition_slip, scaling,
                                             integration, block),
            loss, b, lines[g].data());
      else if (bed.known)
        problem.AddResidualBlock(TraceElevationResidual::Create(traced.col(c), bed.elevation,
                                                                scaling, integration, block),
                                 loss, b);
      else
        problem.AddResidualBlock(
            TraceLineResidual::Create(traced.col(c), bed.x_ref, scaling, integration, block), loss,
            b, lines[g].data());
    }
  }
}

}  // namespace detail

}  // namespace tridem::fit
