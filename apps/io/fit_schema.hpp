#pragma once
// The one schema of the fit record (docs/fit.md "Output"): kFitFields declares every stored
// field of a FitRecord once, with its key, its shape (the C++ type of its value), its unit, what
// it means, how to get and set it, when it is written and whether a reader needs it. The JSON
// writer and reader (fit_json.cpp) and the HDF5 writer and reader (fit_hdf5.cpp) walk this table
// and nothing else, so both forms hold the same keys in the same shapes. A new field is one row.
//
// A key is a path from the record's root: "misfit_map.minimum.ps" in JSON is the attribute `ps`
// of the HDF5 group `misfit_map/minimum` below the fit group. The shapes and their two forms:
//
//   C++ value                 JSON                                HDF5
//   Object                    object                              group
//   double                    number (NaN: null)                  double attribute (NaN)
//   long                      integer                             int64 attribute
//   bool                      true | false                        int64 attribute 1 | 0
//   std::string               string                              string attribute
//   std::vector<double>       array of numbers (NaN: null)        1-D double dataset
//   std::vector<long>         array of integers                   1-D int64 dataset
//   std::vector<bool>         array of true | false               1-D int8 dataset 1 | 0
//   std::vector<std::string>  array of strings                    1-D string dataset
//   Eigen::MatrixXd           array of rows (arrays of numbers)   2-D double dataset (rows x cols)
//   ParamNodes                array of objects {<key>: number}    group of groups 0, 1, ... with
//                                                                 one double attribute per key
//
// Every array is a dataset, however short, so the rule has no exceptions.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "io/fit_record.hpp"

namespace tridem::app::fit_schema {

// The key of a parameter: its CLI name (fit::param_name), with the unit for the two angles.
inline constexpr std::array<std::string_view, fit::kParamCount> kParamKey = {
    "ps", "apex_deg", "tip_x", "tip_y", "slip", "fault_deg", "s"};
inline constexpr std::array<std::string_view, fit::kParamCount> kParamUnit = {
    "", "deg", "length", "length", "length", "deg", ""};
inline constexpr std::array<std::string_view, fit::kParamCount> kParamDoc = {
    "propagation-to-slip ratio p/s",
    "full apical angle of the trishear zone",
    "initial fault tip x (velocity mode: the tip during the window)",
    "initial fault tip y",
    "slip on the fault, > 0 reverse (velocity mode: the window's slip)",
    "fault (ramp) angle in the cover",
    "concentration factor s (1: linear velocity across the zone)"};
inline std::string param_key(fit::Param p) {
  return std::string(kParamKey[p]);
}

// The path of a field from the record's root, one part per level (unused parts empty).
struct Key {
  std::array<std::string_view, 3> part{};
  [[nodiscard]] constexpr std::size_t depth() const {
    std::size_t n = 0;
    while (n < part.size() && !part[n].empty()) ++n;
    return n;
  }
  [[nodiscard]] constexpr std::string_view leaf() const { return part[depth() - 1]; }
  // The first `levels` parts joined by `sep`: path('.') = "misfit_map.minimum.ps" (JSON),
  // path('/', depth() - 1) = "misfit_map/minimum" (the HDF5 group holding the leaf).
  [[nodiscard]] std::string path(char sep, std::size_t levels = 3) const {
    std::string s;
    for (std::size_t k = 0; k < std::min(levels, depth()); ++k) {
      if (k > 0) s += sep;
      s += part[k];
    }
    return s;
  }
};

// An object (JSON) or group (HDF5) that holds other fields: its row makes it exist even when
// empty (`sigma` of a fit with no free parameter is {}).
struct Object {};
// Per profile node, the other parameters' values (index fit::Param; p/s is not stored, it is
// the node's own axis): {apex_deg, tip_x, tip_y, slip, fault_deg, s}.
struct ParamNodes {
  std::vector<fit::Vector> nodes;
};

// `minima`: array of objects {ps, apex_deg, tip_x, tip_y, slip, rms, converged} (HDF5: a group
// of groups 0, 1, ... with one attribute per key, converged an integer 1 | 0).
struct Minima {
  std::vector<FitMinimumRecord> list;
};

// A reader's rule for an absent field (whose object is there): `required` refuses the record,
// `optional` leaves the FitRecord default (empty_fit_record()).
enum class Need : std::uint8_t { optional, required };

template <class T>
struct Access {
  T (*get)(const FitRecord&);
  void (*set)(FitRecord&, T);
};

template <class T>
struct FitField {
  Key key;
  std::string_view unit;  // "" (dimensionless, a count or a text), "length", "deg", "s"
  std::string_view doc;
  Access<T> access;
  bool (*stored)(const FitRecord&);  // written only when this holds
  Need need;
};

// The record a reader starts from: FitRecord's defaults, s = 1 (records written before s was a
// parameter have none), present, `source` set by the reader.
FitRecord empty_fit_record();
// What is wrong with a record's array sizes once read ("" if nothing): the map's rms must be
// misfit_map.ps x misfit_map.apex_deg; the profile's rms and cost must have one value per
// ps_profile.ps node, and refitted, converged and iterations one or none. Keys are spelt with
// `sep` ('.' JSON, '/' HDF5).
std::string shape_problem(const FitRecord& r, char sep);

namespace detail {

inline bool always(const FitRecord&) {
  return true;
}
inline bool has_map(const FitRecord& r) {
  return !r.map.ps.empty();
}
inline bool has_profile(const FitRecord& r) {
  return !r.profile.ps.empty();
}
inline bool has_minima(const FitRecord& r) {
  return !r.minima.empty();
}
inline bool has_bootstrap(const FitRecord& r) {
  return r.bootstrap.resamples > 0;
}
inline bool has_horizons(const FitRecord& r) {
  return r.observe == "horizons";
}
inline bool has_noise_floor(const FitRecord& r) {
  return std::isfinite(r.noise_floor.sigma);
}
template <fit::Param P>
bool is_free(const FitRecord& r) {
  return r.param[P].free;
}

// The member reached from `o` along the member pointers M: follow<&FitRecord::map,
// &FitMapRecord::ps>(r) is r.map.ps.
template <auto M, auto... Rest, class Whole>
constexpr auto& follow(Whole& o) {
  if constexpr (sizeof...(Rest) == 0)
    return o.*M;
  else
    return follow<Rest...>(o.*M);
}
template <auto... M>
using MemberValue = std::remove_cvref_t<decltype(follow<M...>(std::declval<FitRecord&>()))>;
template <class V>
using Stored = std::conditional_t<std::is_same_v<V, int>, long, V>;  // ints are stored as long

// Get and set of the member r.*M...
template <auto... M>
constexpr Access<Stored<MemberValue<M...>>> member() {
  using T = Stored<MemberValue<M...>>;
  return {
      [](const FitRecord& r) -> T { return follow<M...>(r); },
      [](FitRecord& r, T v) { follow<M...>(r) = static_cast<MemberValue<M...>>(std::move(v)); }};
}

template <class T>
constexpr FitField<T> row(Key key, std::string_view unit, std::string_view doc, Access<T> access,
                          bool (*stored)(const FitRecord&) = always, Need need = Need::optional) {
  return {key, unit, doc, access, stored, need};
}
constexpr FitField<Object> object(Key key, std::string_view doc,
                                  bool (*stored)(const FitRecord&) = always) {
  constexpr Access<Object> nothing = {[](const FitRecord&) { return Object{}; },
                                      [](FitRecord&, Object) {}};
  return {key, "", doc, nothing, stored, Need::optional};
}

template <fit::Param P>
constexpr FitField<double> param_value() {
  return row<double>({{kParamKey[P]}}, kParamUnit[P], kParamDoc[P],
                     {[](const FitRecord& r) { return r.param[P].value; },
                      [](FitRecord& r, double v) { r.param[P].value = v; }},
                     always, P == fit::kConcentration ? Need::optional : Need::required);
}
template <fit::Param P>
constexpr FitField<double> param_sigma() {
  return row<double>({{"sigma", kParamKey[P]}}, kParamUnit[P],
                     "one-sigma of a free parameter; NaN (null) when unavailable",
                     {[](const FitRecord& r) { return r.param[P].sigma; },
                      [](FitRecord& r, double v) { r.param[P].sigma = v; }},
                     is_free<P>);
}
template <fit::Param P>
constexpr FitField<std::vector<double>> param_bounds() {
  return row<std::vector<double>>({{"bounds", kParamKey[P]}}, kParamUnit[P],
                                  "[lower, upper] of a free parameter",
                                  {[](const FitRecord& r) {
                                     return std::vector<double>{r.param[P].lower, r.param[P].upper};
                                   },
                                   [](FitRecord& r, std::vector<double> v) {
                                     if (v.size() == 2)
                                       r.param[P].lower = v[0], r.param[P].upper = v[1];
                                   }},
                                  is_free<P>);
}

template <auto M>
bool has_interval(const FitRecord& r) {
  return r.bootstrap.resamples > 0 && !(r.bootstrap.*M).ci68.empty();
}
// The bootstrap's summary of one parameter: bootstrap.<key>.{median, ci68, ci95}.
template <auto M>
constexpr auto interval_rows(std::string_view key, std::string_view unit) {
  return std::make_tuple(
      object({{"bootstrap", key}}, "percentile summary over the resamples", has_interval<M>),
      row({{"bootstrap", key, "median"}}, unit, "median over the resamples",
          member<&FitRecord::bootstrap, M, &FitIntervalRecord::median>(), has_interval<M>),
      row({{"bootstrap", key, "ci68"}}, unit, "[16th, 84th] percentiles",
          member<&FitRecord::bootstrap, M, &FitIntervalRecord::ci68>(), has_interval<M>),
      row({{"bootstrap", key, "ci95"}}, unit, "[2.5th, 97.5th] percentiles",
          member<&FitRecord::bootstrap, M, &FitIntervalRecord::ci95>(), has_interval<M>));
}

// `free`: the fit::param_name of every free parameter, in fit::Param order.
std::vector<std::string> free_names(const FitRecord& r);
void set_free(FitRecord& r, std::vector<std::string> names);
std::vector<long> profile_iterations(const FitRecord& r);
void set_profile_iterations(FitRecord& r, std::vector<long> n);

}  // namespace detail

using detail::member;
using detail::object;
using detail::row;
using Rec = FitRecord;
using MapRec = FitMapRecord;
using ProfRec = FitProfileRecord;
using Reals = std::vector<double>;
using Integers = std::vector<long>;
using Texts = std::vector<std::string>;

// In this order the readers check (and report the first problem) and docs/fit.md lists them.
inline constexpr auto kFitFields = std::tuple_cat(
    std::make_tuple(
        // key, unit, doc, access (, written when, need)
        detail::param_value<fit::kPs>(), detail::param_value<fit::kApex>(),
        detail::param_value<fit::kTipX>(), detail::param_value<fit::kTipY>(),
        detail::param_value<fit::kSlip>(), detail::param_value<fit::kFaultAngle>(),
        detail::param_value<fit::kConcentration>(),
        row<Texts>({{"free"}}, "", "fit::param_name of the free parameters",
                   {detail::free_names, detail::set_free}),
        object({{"sigma"}}, "one-sigma per free parameter"), detail::param_sigma<fit::kPs>(),
        detail::param_sigma<fit::kApex>(), detail::param_sigma<fit::kTipX>(),
        detail::param_sigma<fit::kTipY>(), detail::param_sigma<fit::kSlip>(),
        detail::param_sigma<fit::kFaultAngle>(), detail::param_sigma<fit::kConcentration>(),
        object({{"bounds"}}, "bounds per free parameter"), detail::param_bounds<fit::kPs>(),
        detail::param_bounds<fit::kApex>(), detail::param_bounds<fit::kTipX>(),
        detail::param_bounds<fit::kTipY>(), detail::param_bounds<fit::kSlip>(),
        detail::param_bounds<fit::kFaultAngle>(), detail::param_bounds<fit::kConcentration>(),
        row({{"at_bound"}}, "",
            "free parameters whose best fit sits on a bound (their sigma is no confidence "
            "interval)",
            member<&Rec::at_bound>()),
        row({{"mode"}}, "", "pairs | traces | velocity", member<&Rec::mode>()),
        row({{"input"}}, "", "what was fitted (file, frames)", member<&Rec::input>()),
        row({{"robust"}}, "", "the robust loss", member<&Rec::robust>()),
        row({{"rms"}}, "length", "rms misfit at the best fit", member<&Rec::rms>()),
        row({{"robust_cost"}}, "", "robust cost at the best fit", member<&Rec::robust_cost>()),
        row({{"rms_plain"}}, "length", "rms without the fault blend", member<&Rec::rms_plain>()),
        row({{"n_obs"}}, "", "observations fitted", member<&Rec::n_obs>()),
        row({{"evaluations"}}, "", "global objective plus Ceres residual and Jacobian evaluations",
            member<&Rec::evaluations>()),
        row({{"covariance_ok"}}, "", "the one-sigma values could be computed",
            member<&Rec::covariance_ok>()),
        row({{"starts_polished"}}, "", "global-stage starts polished by Ceres",
            member<&Rec::starts_polished>()),
        row({{"converged"}}, "", "the final polish stopped on Ceres' tolerances",
            member<&Rec::converged>()),
        row({{"termination"}}, "", "Ceres' message for the final polish",
            member<&Rec::termination>()),
        row({{"iterations"}}, "", "Ceres iterations of the final polish",
            member<&Rec::iterations>()),
        row({{"seconds"}}, "s", "wall time of the fit", member<&Rec::seconds>()),
        row({{"global_seconds"}}, "s", "of which the global stage", member<&Rec::global_seconds>()),
        row({{"polish_seconds"}}, "s", "of which the polish", member<&Rec::polish_seconds>()),
        row({{"map_seconds"}}, "s", "of which the misfit map", member<&Rec::map_seconds>()),
        row<long>({{"frame"}}, "", "run-file modes: the fitted frame (multi-frame: the last)",
                  {[](const Rec& r) { return *r.frame; }, [](Rec& r, long v) { r.frame = v; }},
                  [](const Rec& r) { return r.frame.has_value(); }),
        row({{"frames"}}, "", "run-file modes: every fitted frame, ascending",
            member<&Rec::frames>(), [](const Rec& r) { return !r.frames.empty(); }),
        object({{"misfit_map"}}, "rms misfit over (p/s, apex), the others at the best fit",
               detail::has_map),
        row({{"misfit_map", "ps"}}, "", "the map's p/s nodes (P)", member<&Rec::map, &MapRec::ps>(),
            detail::has_map, Need::required),
        row({{"misfit_map", "apex_deg"}}, "deg", "the map's apex nodes (A)",
            member<&Rec::map, &MapRec::apex_deg>(), detail::has_map, Need::required),
        row({{"misfit_map", "rms"}}, "length", "rms misfit, P rows of A",
            member<&Rec::map, &MapRec::rms>(), detail::has_map, Need::required),
        row({{"misfit_map", "points"}}, "", "observations per node",
            member<&Rec::map, &MapRec::points>(), detail::has_map),
        row({{"misfit_map", "stride"}}, "", "every stride-th observation of the fit's",
            member<&Rec::map, &MapRec::stride>(), detail::has_map),
        object({{"misfit_map", "minimum"}},
               "the map's own minimum: p/s and apex re-fitted on its observations",
               detail::has_map),
        row({{"misfit_map", "minimum", "ps"}}, "", "p/s at the map's minimum",
            member<&Rec::map, &MapRec::minimum_ps>(), detail::has_map),
        row({{"misfit_map", "minimum", "apex_deg"}}, "deg", "apex at the map's minimum",
            member<&Rec::map, &MapRec::minimum_apex_deg>(), detail::has_map),
        row({{"misfit_map", "minimum", "rms"}}, "length", "rms at the map's minimum",
            member<&Rec::map, &MapRec::minimum_rms>(), detail::has_map),
        row({{"misfit_map", "minimum", "converged"}}, "", "the minimum's re-fit converged",
            member<&Rec::map, &MapRec::minimum_converged>(), detail::has_map),
        row({{"misfit_map", "best_fit_rms"}}, "length",
            "the best fit's rms on the map's observations",
            member<&Rec::map, &MapRec::best_fit_rms>(), detail::has_map),
        object({{"ps_profile"}}, "p/s held at each node, the other free parameters re-fitted",
               detail::has_profile),
        row({{"ps_profile", "ps"}}, "", "the profile's p/s nodes (N)",
            member<&Rec::profile, &ProfRec::ps>(), detail::has_profile, Need::required),
        row({{"ps_profile", "rms"}}, "length", "rms misfit per node",
            member<&Rec::profile, &ProfRec::rms>(), detail::has_profile),
        row({{"ps_profile", "cost"}}, "", "robust cost per node",
            member<&Rec::profile, &ProfRec::cost>(), detail::has_profile),
        row({{"ps_profile", "points"}}, "", "observations per node",
            member<&Rec::profile, &ProfRec::points>(), detail::has_profile),
        row({{"ps_profile", "stride"}}, "", "every stride-th observation of the fit's",
            member<&Rec::profile, &ProfRec::stride>(), detail::has_profile),
        row<ParamNodes>({{"ps_profile", "refitted"}}, "",
                        "per node, the other parameters' values (re-fitted or held)",
                        {[](const Rec& r) { return ParamNodes{r.profile.refitted}; },
                         [](Rec& r, ParamNodes v) { r.profile.refitted = std::move(v.nodes); }},
                        detail::has_profile),
        row({{"ps_profile", "converged"}}, "", "per node: its re-fit converged",
            member<&Rec::profile, &ProfRec::converged>(), detail::has_profile),
        row<Integers>(
            {{"ps_profile", "iterations"}}, "", "per node: Ceres iterations of its re-fit",
            {detail::profile_iterations, detail::set_profile_iterations}, detail::has_profile),
        row({{"profile_seconds"}}, "s", "wall time of the profile",
            member<&Rec::profile, &ProfRec::seconds>(), detail::has_profile),
        row({{"profile_restarted"}}, "", "a node beat the best fit, so the fit was restarted there",
            member<&Rec::profile, &ProfRec::restarted>(), detail::has_profile),
        row({{"profile_improved"}}, "", "... and the restart gave the lower cost",
            member<&Rec::profile, &ProfRec::improved>(), detail::has_profile),
        row({{"map_restarted"}}, "",
            "a map cell or the map's minimum beat the fit on all data, so the fit was restarted "
            "there",
            member<&Rec::map_restarted>(), detail::has_map),
        row({{"map_improved"}}, "", "... and the restart gave the lower cost",
            member<&Rec::map_improved>(), detail::has_map),
        row<Minima>({{"minima"}}, "",
                    "every distinct local minimum, sorted by cost (first: the fit's own): {ps, "
                    "apex_deg, tip_x, tip_y, slip, rms, converged}",
                    {[](const Rec& r) { return Minima{r.minima}; },
                     [](Rec& r, Minima v) { r.minima = std::move(v.list); }},
                    detail::has_minima),
        row({{"ambiguous"}}, "",
            "a second minimum's rms is within ambiguous_rms_ratio of the best's",
            member<&Rec::ambiguous>(), detail::has_minima),
        row({{"second_minimum_rms_ratio"}}, "",
            "sqrt(cost of the second minimum / the best's): the rms ratio for least squares; null "
            "with one minimum",
            member<&Rec::second_minimum_rms_ratio>(), detail::has_minima),
        object({{"bootstrap"}}, "bootstrap over observation groups (tridem fit --bootstrap N)",
               detail::has_bootstrap),
        row({{"bootstrap", "resamples"}}, "", "resamples drawn",
            member<&Rec::bootstrap, &FitBootstrapRecord::resamples>(), detail::has_bootstrap),
        row({{"bootstrap", "method"}}, "", "linearized | polish",
            member<&Rec::bootstrap, &FitBootstrapRecord::method>(), detail::has_bootstrap),
        row({{"bootstrap", "groups"}}, "", "observation groups resampled (discs, beds)",
            member<&Rec::bootstrap, &FitBootstrapRecord::groups>(), detail::has_bootstrap),
        row({{"bootstrap", "seed"}}, "", "the resampling's random seed",
            member<&Rec::bootstrap, &FitBootstrapRecord::seed>(), detail::has_bootstrap)),
    detail::interval_rows<&FitBootstrapRecord::ps>("ps", ""),
    detail::interval_rows<&FitBootstrapRecord::apex_deg>("apex_deg", "deg"),
    detail::interval_rows<&FitBootstrapRecord::slip>("slip", "length"),
    std::make_tuple(
        row({{"bootstrap", "ps_samples"}}, "", "each resample's p/s",
            member<&Rec::bootstrap, &FitBootstrapRecord::ps_samples>(), detail::has_bootstrap),
        row({{"bootstrap", "basin_fraction"}}, "",
            "per entry of minima: the share of resamples whose lowest-cost basin it was",
            member<&Rec::bootstrap, &FitBootstrapRecord::basin_fraction>(), detail::has_bootstrap),
        row({{"bootstrap", "seconds"}}, "s", "wall time of the bootstrap",
            member<&Rec::bootstrap, &FitBootstrapRecord::seconds>(), detail::has_bootstrap),
        row({{"observe"}}, "", "run-file frame fits: discs | horizons", member<&Rec::observe>(),
            [](const Rec& r) { return !r.observe.empty(); }),
        object({{"horizons"}}, "the pre-growth bed tops fitted (--observe horizons)",
               detail::has_horizons),
        row({{"horizons", "beds"}}, "", "beds with a fitted top",
            member<&Rec::horizons, &FitHorizonsRecord::beds>(), detail::has_horizons),
        row({{"horizons", "points"}}, "", "bed-top points fitted",
            member<&Rec::horizons, &FitHorizonsRecord::points>(), detail::has_horizons),
        object({{"noise_floor"}}, "the rigid block's scatter that scaled the robust loss",
               detail::has_noise_floor),
        row({{"noise_floor", "sigma"}}, "length", "per-component noise, rms of sigma_x and sigma_y",
            member<&Rec::noise_floor, &FitNoiseFloorRecord::sigma>(), detail::has_noise_floor),
        row({{"noise_floor", "sigma_x"}}, "length", "1.4826 MAD of the x displacements",
            member<&Rec::noise_floor, &FitNoiseFloorRecord::sigma_x>(), detail::has_noise_floor),
        row({{"noise_floor", "sigma_y"}}, "length", "1.4826 MAD of the y displacements",
            member<&Rec::noise_floor, &FitNoiseFloorRecord::sigma_y>(), detail::has_noise_floor),
        row({{"noise_floor", "discs"}}, "", "discs of the block",
            member<&Rec::noise_floor, &FitNoiseFloorRecord::discs>(), detail::has_noise_floor),
        row({{"noise_floor", "region"}}, "", "the block's rule",
            member<&Rec::noise_floor, &FitNoiseFloorRecord::region>(), detail::has_noise_floor),
        row({{"version"}}, "", "tridem version that wrote the record", member<&Rec::version>())));

// Calls f(field) for every row of kFitFields, in order.
template <class F>
void for_each_fit_field(F&& f) {
  std::apply([&](const auto&... field) { (f(field), ...); }, kFitFields);
}

}  // namespace tridem::app::fit_schema
