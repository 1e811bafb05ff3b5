#pragma once
// The HDF5 form of the fit record (docs/fit.md "Output"), written and read by walking the field
// table (io/fit_schema.hpp): a JSON object is a group, a scalar an attribute, an array a
// dataset, under the same key path ("misfit_map.minimum.ps" is attribute ps of the group
// misfit_map/minimum). For the apps/io/fit_* files: everyone else calls write_fit_file,
// store_fit_in_run_file and read_fit_group (io/fit_record.hpp).
#include <string>

#include "io/fit_record.hpp"
#include "io/hdf5.hpp"

namespace tridem::app {

// Writes `r` into the empty group `g`.
void write_fit_group(h5::Group& g, const FitRecord& r);

// The record in `g` (`where` = "<file>:/<group>" for messages). InputError naming `field` when a
// field has the wrong shape, a required one is missing, the map or profile sizes disagree, or the
// group is in the layout written before the field table (rerun tridem fit).
FitRecord read_group(const h5::Group& g, const std::string& where, const std::string& field);

}  // namespace tridem::app
