#pragma once
// Settling thousands of discs costs minutes; a settled assembly depends only on a few Params
// (assembly_key_text), so it is cached on disk as a small HDF5 file and reused bit for bit.
// Lookup order: the cache directory, then the shipped data/assemblies (read only). A cache
// that cannot be written is reported (unless quiet) and otherwise ignored.
#include <filesystem>
#include <string>

#include "dem/assembly.hpp"
#include "dem/params.hpp"

namespace tridem::app {

struct AssemblyCacheOptions {
  std::string directory;  // "" = default location, "none" = no cache at all
  bool quiet = false;     // no notes on stderr
};

// Default cache directory: $TRIDEM_ASSEMBLY_CACHE, else $XDG_CACHE_HOME/tridem/assemblies, else
// $HOME/.cache/tridem/assemblies.
std::filesystem::path default_assembly_cache_dir();
// The shipped read-only assemblies (source tree's data/assemblies).
std::filesystem::path shipped_assembly_dir();
// Fingerprint of the deposition algorithm (hash of a tiny deterministic deposition).
std::string deposition_fingerprint();
// The cache key: assembly_key_text(params) plus the deposition fingerprint.
std::string assembly_cache_key(const dem::Params& params);
// File name for these Params: assembly-n<particles>-seed<seed>-<16 hex digits of the key hash>.h5
std::string assembly_file_name(const dem::Params& params);

// Returns the cached assembly for `params`, or builds it (dem::build_assembly) and stores it.
dem::Assembly load_or_build_assembly(const dem::Params& params,
                                     const AssemblyCacheOptions& options);

// Writes `assembly` for `params` to `path` atomically (used by the cache and to regenerate
// the shipped file).
void store_assembly(const std::filesystem::path& path, const dem::Params& params,
                    const dem::Assembly& assembly);

}  // namespace tridem::app
