// An output set: every file a command writes into its --out directory, made in a temporary
// sibling directory and swapped into place as a whole, so a reader (or a kill at any moment)
// sees either the old set or the new one, never a mix.
//
// Why a directory swap: renaming files one by one into place leaves a window in which new
// cells.csv sits beside the old summary.json; renameat2(RENAME_EXCHANGE) swaps the staged
// directory and the old one in one step, the old one is then removed. On file systems without
// RENAME_EXCHANGE the old directory is first moved aside: a kill then leaves no set at the final
// name (and the old one beside it, which the next run removes), still never a mix.
//
// The set ends with its manifest: summary.json, written last, holds "manifest" with every file's
// size and FNV-1a 64 checksum and the figures that could not be made. read_manifest() checks it,
// so directories made by hand, by older versions or damaged later are refused by every reader
// that requires a whole set (design-cell --from, fit-table, the packing cache).
//
// Every path is checked before work starts: the nearest existing ancestor must be a writable
// directory, an existing --out must be empty or a granforce output set (it is replaced as a
// whole), no input may lie inside it and no extra output (--json) may collide with it.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "src/json_summary.h"

namespace granforce {

class OutputSet {
 public:
  // `option` names the flag in messages ("--out"). Checks only; nothing is created yet.
  // `owned`: the directory is the program's own (a cache entry named by its key), so whatever it
  // holds (an older or interrupted version) may be replaced.
  OutputSet(std::string option, const std::string& dir, bool owned = false);
  ~OutputSet();  // removes the stage unless committed
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  // Refuses an input file that lies inside the output directory (it would be replaced).
  void check_input(const std::string& path) const;
  // Refuses an extra output (e.g. --json) inside the directory or equal to another output, and
  // one whose directory is not writable. `option` names it in messages.
  void check_extra(const std::string& option, const std::string& path);

  // Path of `name` inside the stage (created, and stray stages of dead runs removed, on first use).
  std::string path(const std::string& name);
  std::string stage();
  // Atomic write of one file into the stage.
  void write(const std::string& name, const std::function<void(std::ostream&)>& fn);
  // A figure in the stage (src/figures.h); a failure is recorded in the manifest.
  bool figure(const std::string& name, const std::string& body, int width = 1200, int height = 500);

  // Adds "manifest" to summary, writes it as summary.json (last), fsyncs and swaps the stage into
  // place, then writes every extra path (--json) as a copy of the summary.
  void commit(Json summary);
  // Commits whatever the stage holds with summary {"failed": message} (e.g. dem's last-good.dump).
  void commit_failure(const std::string& message);

  const std::string& final_dir() const { return dir_; }
  const std::vector<std::string>& missing_figures() const { return missing_; }

 private:
  std::string option_, given_, dir_;  // dir_: the given path with symlinks followed
  std::string stage_;
  std::vector<std::pair<std::string, std::string>> extras_;  // (option, path)
  std::vector<std::string> missing_;
  Json figure_notes_ = Json::object();
  bool committed_ = false;
};

// summary.json of a complete output set in dir, after checking every file of its manifest
// (size and checksum). Throws InputError naming dir and the first file that does not match.
Json read_manifest(const std::string& dir);

// FNV-1a 64 of a file's bytes as 16 hex digits (a check against truncation and mixing, not a
// cryptographic hash).
std::string file_checksum(const std::string& path);

// Checks an output file path before work: non-empty, not a directory, its directory existing and
// writable (with create_parents: its nearest existing ancestor writable, the caller creates the
// rest). Throws InputError naming `option`.
void check_output_file(const std::string& option, const std::string& path, bool create_parents = false);

// A message with every stage path (".NAME.granforce-stage.PID") written as the final one (NAME),
// so errors from writers that ran inside the stage name the files the user asked for.
std::string final_paths(const std::string& message);

// Same file (symlinks and "." resolved), whether or not they exist yet.
bool same_path(const std::string& a, const std::string& b);

}  // namespace granforce
