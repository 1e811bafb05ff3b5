#pragma once
// What a fit is given: observations as plain Eigen arrays (never files; apps/ reads CSV and
// HDF5), the parameter set, and the solver options.
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fit/parameters.hpp"

namespace tridem::fit {

enum class Mode {
  pairs,     // correspondences: initial -> observed positions (DEM discs or any point set)
  traces,    // deformed horizons only; restored beds should be straight (Allmendinger 1998)
  velocity,  // an incremental displacement field against the instantaneous trishear field
};
[[nodiscard]] std::string_view mode_name(Mode m);

struct Pairs {
  Eigen::Matrix2Xd initial;   // [length] undeformed positions
  Eigen::Matrix2Xd observed;  // [length] deformed positions, same columns
  // Optional, one per column: the observation was made after slip_fraction x the slip parameter
  // (several frames of one run fitted together share p/s, apex and tip; each frame's slip is the
  // fitted slip times its known fraction). Empty: every observation at the full slip.
  Eigen::VectorXd slip_fraction;
  // Optional, one per column: growth strata (DEM discs deposited during the run, docs/fit.md
  // "Growth strata"): the point was at `initial` when the slip was slip_start_fraction x the slip
  // parameter and is modelled by the kinematics from there to slip_fraction x the slip
  // (trishear::forward_from). Empty: every observation starts at slip 0.
  Eigen::VectorXd slip_start_fraction;
  // Optional, one per column: the observation's group for a bootstrap over groups
  // (fit/bootstrap.hpp: a DEM disc, every frame of it together). Empty: each observation its own
  // group.
  std::vector<int> group;
};

struct Traces {
  Eigen::Matrix2Xd xy;              // [length] deformed points of every bed
  std::vector<int> bed;             // bed id of each column
  std::map<int, double> elevation;  // optional: known restored elevation per bed [length];
                                    // beds without one must restore to a straight line
  // Optional: growth beds, each with the (signed) slip at its deposition [length]. A growth bed
  // is restored by the slip after its deposition only (trishear::backward_to) and must restore
  // flat: horizontal at its known elevation, or at an unknown level (one nuisance parameter).
  // Beds without one are pre-growth beds, as above.
  std::map<int, double> deposition_slip;
};

struct VelocityField {
  Eigen::Matrix2Xd position;      // [length] positions at the window start
  Eigen::Matrix2Xd displacement;  // [length] displacement over the window; the model is
                                  // slip_increment * v(position) with v the unit-rate field
};

struct FitProblem {
  Mode mode = Mode::pairs;
  Pairs pairs;
  // Trace mode's observations; in pairs mode optional further observations fitted together with
  // the pairs (growth traces of a DEM run), after the pairs in the observation order.
  Traces traces;
  VelocityField velocity;
  ParameterSet parameters;

  // Number of observations of the active mode (points, displacement vectors; pairs mode: the
  // pairs and then the traces).
  [[nodiscard]] int observation_count() const;
  // Throws std::invalid_argument naming the field: empty data, mismatched sizes, non-finite
  // values, a trace bed with fewer than 3 points (2 with a known elevation), invalid parameters.
  void validate() const;
};

// A robust loss rho(r^2) (Ceres' loss functions), scale in length units.
struct RobustLoss {
  enum class Kind { none, huber, soft_l1, cauchy, arctan, tukey } kind = Kind::none;
  double scale = 1.0;  // residual size where the loss starts to down-weight [length]
};
// Parses "none" or "<kind>:<scale>" (kinds: huber, soft_l1, cauchy, arctan, tukey); throws
// std::invalid_argument naming `field`.
[[nodiscard]] RobustLoss parse_robust_loss(const std::string& text, const std::string& field);
[[nodiscard]] std::string to_string(const RobustLoss& loss);

struct FitOptions {
  RobustLoss loss;
  // Global stage (NLopt, controlled random search CRS2 with local mutation) over the scaled box.
  int global_evaluations = 800;  // objective evaluations; 0 skips the global stage
  int global_points = 300;       // observations used by the global stage (evenly strided)
  int global_increments = 12;    // trishear slip increments in the global stage
  int starts = 3;                // distinct best global points polished by Ceres
  std::uint64_t seed = 1;        // NLopt's random seed (results are reproducible)
  // Polish (Ceres Levenberg-Marquardt, automatic differentiation), run to convergence on
  // Ceres' tolerances; the caps are safeguards (a fit that reaches one is not converged).
  int increments = 24;         // trishear slip increments in the polish and the report
  int polish_iterations = 40;  // iteration cap of the starts' polish on the subset (a
                               // descent into each start's basin, to rank them)
  int polish_points = 600;     // starts are polished on this many observations (strided); the
                               // one with the lowest cost on all the data is then finished
                               // on all of them
  int final_iterations = 200;  // iteration cap of that final polish and of the map's minimum
                               // (they run to convergence)
  int threads = 0;             // threads of Ceres' residual evaluation and of the map; 0 =
                               // OpenMP's default (OMP_NUM_THREADS, else one per core).
                               // Results do not depend on it beyond rounding.
  // Pairs mode: within fault_blend x |slip| of the modelled fault (behind the final tip), where
  // the trishear map is discontinuous, an observation on the side of the fault that fits it
  // worse is credited smoothly with the other side (fault_blended_misfit in residuals.hpp), so
  // the misfit is continuous and the polish converges; 0 = plain least squares.
  double fault_blend = 0.01;
  bool covariance = true;  // one-sigma from Ceres' covariance (converged fits only)
  // Misfit map over (ps, apex), other parameters at the best fit; 0 x 0 skips it.
  int map_ps = 21;
  int map_apex = 21;
  int map_points = 0;  // observations used per map node (evenly strided); 0 = all (was
                       // 6000: a strided subset's misfit can put its minimum far from the
                       // fit's; standard run's packing-4 history: map minimum at p/s 2.84 on
                       // 5,636 of 22,544 observations against the fit's 0.94, docs/fit.md)
  // Profile of the misfit over p/s: at each of profile_ps evenly spaced p/s values over its
  // bounds, p/s is held and every other free parameter re-fitted (Ceres, warm-started from the
  // neighbouring node) on profile_points observations; 0 skips it. Shows trade-offs (p/s against
  // the tip) that the covariance at one point cannot.
  int profile_ps = 0;
  int profile_points = 0;       // 0 = all the fit's observations (was 3000, see map_points)
  int profile_iterations = 50;  // iteration cap of each node's re-fit (a node that reaches it
                                // is reported as not converged: on a subset the misfit's
                                // residual roughness can make a node creep for hundreds)

  // Distinct local minima (FitResult::minima): two polished points are one minimum when their
  // scaled coordinates (u in [-1, 1] over the bounds) differ by at most this in every parameter.
  double minimum_separation = 0.02;
  // A fit is ambiguous when its second minimum's rms is within this factor of the best's.
  double ambiguous_rms_ratio = 1.05;

  void validate() const;  // throws std::invalid_argument naming the field
};

// Every stride-th observation (0, stride, 2 stride, ...) is in a subset of at most `limit` of n:
// stride = ceil(n / limit), 1 when limit <= 0 or limit >= n.
[[nodiscard]] int subset_stride(int n, int limit);

// rms misfit on a grid; rms(i, j) at (ps[i], apex[j]), the other parameters at the best fit,
// on the observations 0, stride, 2 stride, ... (`points` of them).
struct MisfitMap {
  std::vector<double> ps;    // [-]
  std::vector<double> apex;  // [rad]
  Eigen::MatrixXd rms;       // [length]
  int points = 0;            // observations used per node
  int stride = 1;            // ... every stride-th one, from the first
  // The map's own minimum: p/s and apex re-fitted on the map's observations with the other
  // parameters at the best fit (inside the map's lowest contour, unlike the full-data best fit,
  // whose (ps, apex) minimise the misfit of all the observations).
  double minimum_ps = 0;    // [-]
  double minimum_apex = 0;  // [rad]
  double minimum_rms = 0;   // [length], on the map's observations
  bool minimum_converged = false;
  double best_fit_rms = 0;  // the full-data best fit's rms on the map's observations
};

// rms(i) is the best rms misfit with p/s held at ps[i] and the other free parameters re-fitted
// (to convergence: converged[i] says whether that polish stopped on Ceres' tolerances).
struct PsProfile {
  std::vector<double> ps;       // [-]
  std::vector<double> rms;      // [length], on `points` observations
  std::vector<double> cost;     // the minimised objective (Ceres cost 0.5 sum rho) per
                                // observation: with a robust loss this, not rms, is what the
                                // profile minimises
  std::vector<Vector> values;   // the re-fitted physical parameters at each node
  std::vector<bool> converged;  // the node's re-fit converged (only converged nodes may
                                // restart the fit)
  std::vector<int> iterations;  // Ceres iterations of each node's re-fit
  int points = 0;
  int stride = 1;        // observations 0, stride, 2 stride, ...
  long evaluations = 0;  // Ceres residual and Jacobian evaluations of all nodes
};

// One distinct local minimum of the full-data misfit (p/s free): polished on all the
// observations from a global-stage start, a local minimum of the p/s profile or a landscape
// restart.
struct Minimum {
  Vector values{};  // physical
  double rms = 0;   // [length], all observations
  double cost = 0;  // Ceres cost 0.5 sum rho, all observations
  bool converged = false;
};

struct FitResult {
  Vector values{};  // best-fit physical values (fixed ones as given)
  Vector sigma{};   // one-sigma of free parameters; NaN for fixed or unavailable
  bool covariance_ok = false;
  double rms = 0;          // sqrt(sum of squared residual components / n_obs) [length],
                           // the fault-blended misfit the fit minimised
  double rms_plain = 0;    // the same without the fault blend (plain distances)
  double robust_cost = 0;  // Ceres cost (0.5 sum rho) at the best fit
  int n_obs = 0;
  int n_free = 0;
  long evaluations = 0;  // global objective evaluations + Ceres residual evaluations
  double seconds = 0;
  double global_seconds = 0;
  double polish_seconds = 0;  // polish and covariance
  double map_seconds = 0;
  double global_best_rms = 0;  // rms of the best global point on its subsample
  Vector global_best{};        // that point's physical values (the reference values when
                               // the global stage is skipped)
  int starts_polished = 0;
  bool converged = false;   // the final full-data polish stopped on Ceres' tolerances
                            // (function, gradient or parameter) with its active set of
                            // bounds settled; false: it hit the iteration cap or failed,
                            // and no sigma is computed
  std::string termination;  // Ceres' message for the final polish (+ bounds it holds)
  int iterations = 0;       // Ceres iterations of the final full-data polish
  MisfitMap map;
  PsProfile profile;  // computed around the first best fit, when it converged
  double profile_seconds = 0;
  bool profile_restarted = false;  // a profile node beat the best fit on the profile's subset, so
                                   // the fit was polished again on all data from that node
  bool profile_improved = false;   // ... and that restart gave the lower cost (values are its)
  bool map_restarted = false;      // a map cell or the map's minimum beat the fit on all the data,
                                   // so the fit was polished again from there (p/s free)
  bool map_improved = false;       // ... and that restart gave the lower cost (values are its)
  // Every distinct local minimum found, sorted by cost (first: the fit's own best).
  std::vector<Minimum> minima;
  double minima_seconds = 0;
  // sqrt(cost of the second minimum / cost of the best): for least squares the rms ratio; NaN
  // with one minimum. ambiguous: it is below FitOptions::ambiguous_rms_ratio.
  double second_minimum_rms_ratio = std::numeric_limits<double>::quiet_NaN();
  bool ambiguous = false;
};

[[nodiscard]] FitResult fit(const FitProblem& problem, const FitOptions& options);

// rms misfit of the full data at given physical parameters (the same measure as FitResult::rms
// for a fit with these increments and fault_blend).
[[nodiscard]] double rms_misfit(const FitProblem& problem, const Vector& values, int increments,
                                double fault_blend = FitOptions{}.fault_blend);

}  // namespace tridem::fit
