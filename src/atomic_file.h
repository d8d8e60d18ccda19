// Outputs are written to a temporary name in the same directory, flushed to disk (fsync) and
// renamed into place, so a failure (an exception, a full disk, a killed process) leaves no
// half-written file under the final name and loses nothing already written there.
//
// Why write through symlinks: a user who links out/latest.json to a file elsewhere means that
// file; renaming over the link would replace the link by a plain file and leave the target stale.
// A path whose target is not a regular file (a FIFO, /dev/stdout) is written in place, since a
// stream cannot be replaced by a rename.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

namespace granforce {

// Calls write(stream) on a hidden temporary sibling of path's target, checks the stream, fsyncs
// the file, renames it onto the target and fsyncs the directory. Throws InputError naming path if
// the directory is not writable or any step fails (the temporary file is removed). Stray
// temporary files of this name left by killed processes are removed first.
void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// path with every symlink of its last component followed (up to 40 links); path itself if it is
// not a symlink. A dangling link gives the path it points to.
std::string follow_symlinks(const std::string& path);

// fsync of a file or directory; throws InputError naming it on failure.
void fsync_path(const std::string& path);

// True if process `pid` no longer exists (so its temporary files may be removed).
bool process_gone(long pid);

// Creates a directory (and parents); throws InputError naming it if that is impossible.
void ensure_directory(const std::string& dir);

}  // namespace granforce
