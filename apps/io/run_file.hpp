#pragma once
// The DEM run file: one HDF5 file per `tridem simulate` run, in the layout of docs/run-file.md
// (binding for readers such as `tridem fit`). RunData is the plain in-memory image of that file:
// the simulate sink fills it as the run goes, checkpoints carry it, the writer stores it, the
// reader gives it back bit for bit. Readers that need only part of a run (one frame, the
// positions) open it with io/run_reader.hpp's RunReader, which reads frames on demand. A
// checkpoint is a run file (complete = 0) with one more group, /checkpoint, holding the DEM
// state bytes and the config hash. The code: io/run_file.cpp (writing, checkpoints, assembly
// files, XDMF), io/run_reader.cpp (reading), io/run_checks.* (what a reader checks).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "dem/params.hpp"

namespace tridem::app {

inline constexpr const char* kRunFileVersion = "tridem-run 1";
inline constexpr const char* kRunUnits = "1 length unit = 250 m (Finch et al. 2003)";
inline constexpr const char* kCheckpointMagic = "tridem-checkpoint 1";

struct RunFrameInfo {  // the attributes of /frames/<step>
  long step = 0;
  double slip = 0, time = 0;
  long broken_bonds = 0;
};

struct RunFrame : RunFrameInfo {        // /frames/<step>
  Eigen::Matrix2Xd position, velocity;  // N x 2 on disk (Matrix2Xd's memory is row-major N x 2)
  Eigen::Matrix2Xd hanging_wall_outline, footwall_outline;  // basement polygons, P x 2
  std::vector<std::uint8_t> bond_intact;  // M, 1 while the bond is intact at this step
};

struct TipTrack {  // /tip
  std::vector<std::int64_t> step;
  std::vector<double> slip, x, y;
};

struct SurfaceSample {  // /surface/<step>, K x 2 (x, y)
  std::vector<double> x, y;
  double forelimb_dip_deg = 0;  // attribute
};

// One bed of a layered cover (/layers, docs/run-file.md): its parameters and where it lies.
struct RunLayer {
  double thickness = 0, breaking_strain = 0, K = 0;  // as configured (dem::Layer)
  double base = 0,
         top = 0;  // heights above the basement top; the top layer's top is the cover top [length]
};

struct RunData {
  // root attributes
  std::string version = kRunFileVersion;
  std::string config;  // resolved config, TOML text
  std::string units = kRunUnits;
  std::uint64_t seed = 0;
  double fault_dip_deg = 0, breaking_strain = 0, slip_per_step = 0;
  // Attribute "sense" = "normal" in a normal-fault run; absent (reverse) otherwise, as in every
  // run file written before it existed. Frame and tip slips are signed by it (< 0 normal).
  dem::Sense sense = dem::Sense::reverse;
  double tip_x = 0, tip_y = 0, basement_top_y = 0, width = 0;  // basement geometry [length]
  std::int64_t particles = 0, steps = 0;
  double mean_bonds_per_particle = 0;  // of the intact network at step 0
  double gravity_number = NAN;  // dem::Simulation::gravity_number (NaN: written before it existed)
  bool complete = false;
  // A run that stopped on a blow-up (docs/run-file.md "A run that blows up"; complete = 0): the
  // root attributes stopped_at_step (the step whose state was not finite) and stop_reason (the
  // guard's message). -1 and "" in every other file (no attributes).
  std::int64_t stopped_at_step = -1;
  std::string stop_reason;
  // /particles
  Eigen::VectorXd radius, mass;
  std::vector<std::int8_t> kind;  // 0 free, 1 welded footwall, 2 welded hanging wall
  std::vector<std::int32_t> bed;
  Eigen::Matrix2Xd initial_position;
  // /bonds (original particle ids, i < j)
  std::vector<std::int32_t> bond_i, bond_j;
  std::vector<double> rest_length;
  std::vector<std::int64_t> break_step;  // -1 while intact
  // layered cover only (a homogeneous run's file has none of these): /layers (L rows, attribute
  // interface_breaking_strain, 0: none), /particles/layer (N), /bonds/breaking_strain and /bonds/K
  // (M)
  std::vector<RunLayer> layers;
  double interface_breaking_strain = 0;
  std::vector<std::int32_t> layer;
  std::vector<double> bond_breaking_strain, bond_K;
  // Growth strata (docs/run-file.md "Growth strata"); all empty, and growth_rate 0, in a run
  // without growth (no datasets, no attribute: the files of runs before growth existed).
  double growth_rate = 0;                        // root attributes, growth runs only
  std::int64_t growth_settle_steps = 0;          // deposition -> bonding (initial_position then)
  std::vector<std::int64_t> deposited_step;      // /particles/deposited_step: -1 pre-growth
  std::vector<std::int64_t> bond_formed_step;    // /bonds/formed_step: -1 initial bonds
  std::vector<std::int64_t> bed_deposited_step;  // /beds/deposited_step (B beds): -1 pre-growth
  std::vector<double> bed_deposited_slip;  // /beds/deposited_slip: signed slip, NaN pre-growth
  // observers. A RunReader's RunData (RunReader::load) holds the frames and windows asked for,
  // with the parts asked for (FrameParts): the others are not in the maps.
  std::map<long, RunFrame> frames;
  std::map<std::pair<long, long>, Eigen::Matrix2Xd> displacement;  // /displacement/<a>_<b>
  TipTrack tip;
  std::map<long, SurfaceSample> surface;
};

// "" for a complete run; else what a reader tells the user: "run.h5 is incomplete: it stopped at
// step 2001 (non-finite state at step 2001: disc ...); it holds the frames before it, the last at
// step 2000" (a blow-up), or "run.h5 is incomplete (complete = 0): ..." (a checkpoint, say).
std::string incomplete_note(const RunData& run, const std::string& file);

// Whether a run deposited growth strata (the file has /particles/deposited_step).
inline bool has_growth(const RunData& run) {
  return !run.deposited_step.empty();
}
// Whether disc i of a growth run had been deposited by `step` (always, for pre-growth discs and
// runs without growth): frames hold NaN positions and velocities for the others.
inline bool deposited_by(const RunData& run, std::size_t i, long step) {
  return run.deposited_step.empty() || run.deposited_step[i] <= step;
}

// The signed slip between steps a and b of a run: (b - a) slip_per_step, < 0 for a normal fault.
inline double slip_between(const RunData& run, long a, long b) {
  return static_cast<double>(b - a) * run.slip_per_step * dem::slip_sign(run.sense);
}

// Writes `data` to `path`, creating or truncating it. Callers write to an AtomicOutput's
// temporary path and commit.
void write_run_file(const std::filesystem::path& path, const RunData& data);

// Reads a whole run file, every frame and window (RunReader(path, field).load_all()). Throws
// InputError ("<field> = <path>: <rule>") if the file is missing, not HDF5, truncated, damaged,
// or lacks a path of the layout. `field` names the flag the path came from. Readers that use a
// frame or two take a RunReader instead.
RunData read_run_file(const std::filesystem::path& path, const std::string& field = "run file");

// True if `path` is an HDF5 file with the DEM run-file layout (root attribute version
// "tridem-run ..." and /particles); never throws. Lets `tridem plot` dispatch on the input.
bool is_run_file(const std::filesystem::path& path);

// ---- checkpoints -----------------------------------------------------------------------
struct Checkpoint {
  RunData data;                   // what the sink had gathered (complete = false)
  std::uint64_t config_hash = 0;  // fnv1a64 of the physics-only resolved config
  long step = 0;
  std::string state;  // dem::Simulation::save_checkpoint bytes
};

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);

// Throws InputError naming `field` (e.g. "--resume") if the file is missing, truncated, not a
// tridem checkpoint, of a run of the other fault sense, or was written for another configuration
// (hash != expected_config_hash).
Checkpoint read_checkpoint(const std::filesystem::path& path, std::uint64_t expected_config_hash,
                           const std::string& field,
                           dem::Sense expected_sense = dem::Sense::reverse);

// ---- cached assemblies -------------------------------------------------------------------
// A settled assembly (dem::Assembly's arrays) keyed by the text of the Params it depends on.
struct AssemblyFile {
  std::string key;            // config/dem_params assembly_key_text
  Eigen::Matrix2Xd position;  // N x 2 on disk
  Eigen::VectorXd radius;
  double width = 0, thickness = 0;
  std::uint64_t seed = 0;
};
void write_assembly_file(const std::filesystem::path& path, const AssemblyFile& assembly);
// Throws InputError naming `field` if the file is unreadable or not an assembly file.
AssemblyFile read_assembly_file(const std::filesystem::path& path, const std::string& field);

// XDMF 3 sidecar text that lets ParaView open every frame of the run file (a temporal
// collection of polyvertex grids with radius, mass, bed, kind and velocity). `h5_name` is the
// HDF5 file's name as the sidecar refers to it (same directory).
std::string xdmf_text(const RunData& data, const std::string& h5_name);

}  // namespace tridem::app
