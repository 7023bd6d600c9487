#pragma once
// The output-folder policy every sagmill app follows (docs/security.md):
//
//   * a folder is named (never "", never the current folder) and is a folder;
//   * a folder holding outputs of an earlier run (the app's own file names) is refused,
//     naming them and saying how to overwrite (--force) or continue (resume) that run;
//     with force those outputs are removed first, so that old and new never mix;
//   * before any work the folder is made and shown writable (a probe file is created and
//     removed): an unwritable folder is bad input (exit code 2), not a late failure;
//   * temporary files of an atomic write killed half way (".NAME.tmp.PID.X" of a process
//     that no longer exists) are removed at the next start;
//   * folders made by prepare() are removed again when the run ends with nothing in them,
//     so an error found after the checks leaves no empty folder behind.
//
//   io::OutputFolder out(dir, {"--out", {"summary.json", "vtk/particles_*.vtk"}, force, hint});
//   out.check();    // before the work: refuses, writes nothing
//   out.prepare();  // creates, probes, cleans
//   ... write into out.path() ...
//
// Output *files* named on the command line (sag_fit --out, sag_dem mesh --out) are checked
// by check_output_file: not one of the inputs, not a folder, their folder writable.
#include <filesystem>
#include <string>
#include <vector>

namespace sagmill::io {

struct OutputPolicy {
  std::string option = "--out";  ///< the option naming the folder, for messages
  /// The files the app writes into the folder: file names, fnmatch(3) patterns, at most one
  /// folder level ("summary.json", "vtk/particles_*.vtk").
  std::vector<std::string> outputs;
  bool force = false;  ///< remove earlier outputs instead of refusing them
  /// How to overwrite (shown when refusing; empty: no way, choose another folder).
  std::string force_hint = "--force";
  /// How to continue the earlier run instead (may be empty); "DIR" is replaced by the folder.
  std::string resume_hint;
  /// The folder is the run's own (a resumed run writing where it began): its outputs are
  /// not refused and it may be the current folder; it is still probed and cleaned.
  bool own_run = false;
};

class OutputFolder {
 public:
  OutputFolder(std::filesystem::path dir, OutputPolicy policy);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// InputError, writing nothing, for an empty path, the current folder, a path that is not
  /// a folder, or (without force) a folder holding outputs of the policy.
  void check() const;
  /// check(), then: creates the folder (remembering the levels it made), proves it writable,
  /// removes stale temporary files and, with force, the earlier outputs. InputError naming
  /// the folder and the system's reason when it cannot.
  void prepare();
  const std::filesystem::path& path() const { return dir_; }
  /// What prepare() removed (stale temporaries and, with force, earlier outputs).
  const std::vector<std::filesystem::path>& removed() const { return removed_; }

 private:
  std::filesystem::path dir_;
  OutputPolicy policy_;
  std::vector<std::filesystem::path> created_;  ///< folders made by prepare(), outermost first
  std::vector<std::filesystem::path> removed_;
};

/// The files of `dir` (and of its sub-folders named by the patterns) matching `patterns`.
std::vector<std::filesystem::path> existing_outputs(const std::filesystem::path& dir,
                                                    const std::vector<std::string>& patterns);

/// Temporary files of write_file_atomically in `dir` whose writing process is gone
/// (".NAME.tmp.PID.X", PID not alive on this host).
std::vector<std::filesystem::path> stale_temporary_files(const std::filesystem::path& dir);

/// Checks an output file before the work: a path, not a folder, not one of `inputs` (however
/// spelt: the same file or the same normalised path), in a folder that exists or can be made
/// and that is writable (probed). InputError naming `option` and the reason. Creates nothing
/// that stays; removes the stale temporary of a killed earlier write of this file.
void check_output_file(const std::filesystem::path& file, const std::string& option,
                       const std::vector<std::filesystem::path>& inputs = {});

/// True when `a` and `b` name the same file or folder: the same file on disk, or the same
/// absolute, normalised path when one does not exist yet.
bool same_path(const std::filesystem::path& a, const std::filesystem::path& b);

/// "summary.json, timeseries.csv and 3 more" (names relative to `dir`, at most `max`).
std::string list_files(const std::vector<std::filesystem::path>& files,
                       const std::filesystem::path& dir, std::size_t max = 5);

}  // namespace sagmill::io
