#pragma once
// A run file (docs/run-file.md) opened once and read on demand. The constructor reads and checks
// everything but the frames' and the displacement windows' arrays: the root attributes,
// /particles, /bonds, /layers, /beds, /tip, /surface, every frame's attributes and the shape of
// every frame and window dataset. A file that opens is a run file of the layout; frame(),
// window() and load() then read the arrays asked for, with the checks read_run_file makes
// (finite, bounded values; HDF5's checksums). The file stays open, read-only, until the reader
// is destroyed (HDF5 locks it against writers meanwhile).
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "io/hdf5.hpp"
#include "io/run_file.hpp"

namespace tridem::app {

// The arrays of a frame to read. The velocity is read by no figure or measure (the XDMF sidecar
// hands it to ParaView).
struct FrameParts {
  bool position = true, velocity = true, bond_intact = true, outlines = true;
};
inline constexpr FrameParts kAllFrameParts{};
inline constexpr FrameParts kPositionsOnly{true, false, false, false};
inline constexpr FrameParts kDrawnFrameParts{true, false, true, true};  // figures of a frame

using Window = std::pair<long, long>;  // displacement window a_b

class RunReader {
 public:
  // Opens `path` and reads its header; InputError ("<field> = <path>: <rule>") if the file is
  // missing, not HDF5, damaged, or not of the layout (the messages of read_run_file).
  explicit RunReader(const std::filesystem::path& path, const std::string& field = "run file");
  // The same on a file already open (read_checkpoint reads its /checkpoint group first); `what`
  // prefixes the message when the file is not of the layout ("not a tridem run file").
  RunReader(h5::File file, std::filesystem::path path, std::string field, std::string what);

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  // The run without its frames and windows (RunData::frames and ::displacement empty).
  [[nodiscard]] const RunData& header() const { return header_; }
  // Every stored frame's attributes, by step.
  [[nodiscard]] const std::map<long, RunFrameInfo>& frames() const { return frames_; }
  [[nodiscard]] std::vector<long> frame_steps() const;
  [[nodiscard]] std::string frame_list() const;  // "330000, 660000, ...", for messages
  [[nodiscard]] const std::vector<Window>& windows() const { return windows_; }  // in order
  [[nodiscard]] bool has_frame(long step) const { return frames_.count(step) > 0; }
  [[nodiscard]] bool has_window(Window w) const;

  // `frame` ("last" or a stored step, as `tridem plot --frame` takes it) as a step; InputError
  // naming `flag` (listing the stored steps) otherwise.
  [[nodiscard]] long resolve_frame(const std::string& frame,
                                   const std::string& flag = "--frame") const;

  // Frame `step` with the arrays of `parts` (the others empty). InputError naming `--frame` if
  // the run has no frame `step`; naming the file's field if a value is bad or the data damaged.
  [[nodiscard]] RunFrame frame(long step, FrameParts parts = kAllFrameParts) const;
  // /displacement/<a>_<b>; InputError as frame().
  [[nodiscard]] Eigen::Matrix2Xd window(Window w) const;

  // The header with the frames `steps` (their `parts`) and the windows `windows`: the RunData of
  // the code that takes one, holding what it uses.
  [[nodiscard]] RunData load(const std::vector<long>& steps, FrameParts parts = kAllFrameParts,
                             const std::vector<Window>& windows = {}) const;
  [[nodiscard]] RunData load_all() const;  // every frame and window, every part

  // The open file, for the other records a run file holds (/fit/<name>: io/fit_record).
  [[nodiscard]] const h5::File& file() const { return file_; }

 private:
  template <class Read>
  auto explained(Read read) const;

  h5::File file_;
  std::filesystem::path path_;
  std::string field_, what_;
  RunData header_;
  std::map<long, RunFrameInfo> frames_;
  std::map<long, std::string> frame_groups_;  // step -> its group's name under /frames
  std::vector<Window> windows_;
  std::map<Window, std::string> window_names_;  // -> its dataset's name under /displacement
};

}  // namespace tridem::app
