#pragma once
// Ensembles over packings (docs/sweep.md "Packings"): every case runs on several independent
// packings; a table row is the ensemble of the case's finished runs, a column's value the mean
// over the runs that measured it, with its sample standard deviation and count beside it. Columns
// are declared once (name, format, getter) and drive table.csv, packings.csv, velocity.csv and
// frames.csv.
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "common/format.hpp"
#include "study/measure.hpp"
#include "study/verdicts/stats.hpp"

namespace tridem::app::study {

// Mean, sample standard deviation and count of the finite values (apps/study/verdicts).
using verdicts::Stats;
using verdicts::stats_of;

// One case's finished runs, in packing order (name = the case).
struct CaseEnsemble {
  std::string name;
  int packings = 1;                // packings asked for (runs finished or not)
  std::vector<CaseMeasures> runs;  // the runs with a complete run file
};

// What a column holds and how it is written: `setting` columns (case settings, equal in every
// packing) and `text` columns carry no spread; `real` and `integer` columns are measures, written
// as the ensemble mean (an integer column as an integer while the mean is whole) with
// <name>_sd and <name>_n columns.
enum class Format { setting_real, setting_integer, text, real, integer };

template <class Row>
struct Column {
  std::string name;
  Format format;
  std::function<double(const Row&)> number;     // numeric formats
  std::function<std::string(const Row&)> text;  // Format::text
};

// A row of velocity.csv: one run's displacement window.
struct WindowRow {
  const CaseMeasures* run = nullptr;
  const VelocityWindowFit* window = nullptr;
};
// A row of frames.csv: one run's stored frame.
struct FrameRow {
  const CaseMeasures* run = nullptr;
  const FrameMeasures* frame = nullptr;
};

const std::vector<Column<CaseMeasures>>& table_columns();  // table.csv, packings.csv
// The columns of table.csv and packings.csv for these cases: table_columns(), and a text column
// `sense` after dip_deg when some run is a normal fault (a study of reverse faults keeps the
// columns it had before the sense existed).
std::vector<Column<CaseMeasures>> case_columns(const std::vector<CaseEnsemble>& cases);
const std::vector<Column<WindowRow>>& window_columns();  // velocity.csv
const std::vector<Column<FrameRow>>& frame_columns();    // frames.csv

// Texts of the tables: a fit's parameters on a bound (`;`-separated, `none`, `n/a` without a
// fit), the first displacement window (nullptr without one), the sense of a window's fitted and
// DEM-field hanging-wall boundary (`synthetic`, `antithetic`, `n/a`).
std::string bound_text(const FitRecord& f);
const VelocityWindowFit* first_window(const CaseMeasures& m);
std::string fit_sense(const VelocityWindowFit& v);
std::string dem_sense(const VelocityWindowFit& v);

// CSV numbers: 6 significant digits, "n/a" for NaN (never an invented value). The study's code
// calls fmt::general itself; this name stays for apps/plot/study_figures.cpp.
inline std::string num(double v, int digits = 6) {
  return fmt::general(v, digits);
}
std::string csv_field(const std::string& s);

// CSV of ensemble rows: each group (the rows of the packings of one output row) is written as the
// columns' ensemble values, then `packings` (the group's size), then <name>_sd, <name>_n of every
// measure column. Text columns: the value when every row agrees, else the rows' values joined by
// '/'. An empty group list gives the header alone.
template <class Row>
std::string ensemble_csv(const std::vector<Column<Row>>& columns,
                         const std::vector<std::vector<Row>>& groups);

// CSV of single rows, one per run: case, packing, seed, then every column but the first (case).
std::string packings_csv(const std::vector<CaseEnsemble>& cases);

}  // namespace tridem::app::study
