#pragma once
// Private to io/fit_record.cpp (what a fit record's HDF5 group holds) and io/fit_files.cpp (the
// files that hold such groups: -o fit.h5, a run file's /fit/<name>).
#include <string>

#include "io/fit_record.hpp"
#include "io/hdf5.hpp"

namespace tridem::app::fit_group {

// Writes `record` into the (new, empty) group `g`.
void write_fit_group(h5::Group& g, const FitRecord& record);
// The record in group `g`; `where` ("<file>:/<group>") and `field` name it in an InputError.
FitRecord read_group(const h5::Group& g, const std::string& where, const std::string& field);

}  // namespace tridem::app::fit_group
