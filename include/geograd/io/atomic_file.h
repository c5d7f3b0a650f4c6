#pragma once
// Writing files so that a reader never sees half of one, and nothing but the
// named file is touched:
//   - a regular file (or a new one) is replaced atomically: the contents go to
//     an unnamed file in the same directory (O_TMPFILE; a named
//     NAME.tmp.PID where the file system has none), flushed and synced, and are
//     then renamed over the path, so a killed process leaves no temporary behind
//     (but for one killed between naming and renaming it, whose NAME.tmp.PID
//     a later process's write of NAME removes: each process looks for such files
//     once per directory, the first time it writes there, and removes NAME's
//     when it writes NAME, if no process of that PID runs);
//   - a symbolic link is followed: the file it names is replaced, the link stays;
//   - a device, FIFO or socket (/dev/null, /dev/stdout) is written through,
//     never replaced, and its write errors are reported (/dev/full);
//   - a directory is refused.
// Errors are geograd::IoError naming the path. StagedFiles updates several files
// together: all are written before any is put in place.
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace geograd::io {

class StagedFiles {
 public:
  StagedFiles();
  ~StagedFiles();  // discards whatever was staged and not committed
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;

  // Writes the whole contents now (an exception from `write` is rethrown as an
  // IoError naming the path); nothing at `path` changes before commit(), except
  // that a device or FIFO, which cannot be staged, is written through at once.
  void add(const std::string& path, const std::function<void(std::ostream&)>& write);
  // Puts every staged file in place, in the order added.
  void commit();

 private:
  struct File;
  std::vector<std::unique_ptr<File>> files_;
};

// One file: StagedFiles with one add() and commit().
void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);
void write_file_atomically(const std::string& path, const std::string& contents);

// Throws IoError unless a file could be created at `path` (its directory exists
// and takes new files), so a long run learns before it starts that it could not
// save its result.
void check_writable(const std::string& path);

}  // namespace geograd::io
