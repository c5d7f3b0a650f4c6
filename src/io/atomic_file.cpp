#include "geograd/io/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ext/stdio_filebuf.h>
#include <filesystem>
#include <map>
#include <mutex>
#include <utility>

#include "geograd/core/error.h"

namespace geograd::io {

namespace fs = std::filesystem;

namespace {

std::string error_text() { return std::strerror(errno); }

// Where `path` really writes: the file a chain of symbolic links ends at
// (which need not exist yet); a loop is an error.
fs::path resolve(const std::string& path) {
  constexpr int kMaxLinks = 40;  // as the kernel's own limit
  fs::path p = path;
  std::error_code ec;
  for (int links = 0; fs::is_symlink(fs::symlink_status(p, ec)); ++links) {
    GEOGRAD_CHECK_AS(IoError, links < kMaxLinks, path, ": cannot follow the symbolic link (a loop)");
    const fs::path target = fs::read_symlink(p, ec);
    GEOGRAD_CHECK_AS(IoError, !ec, path, ": cannot follow the symbolic link (", ec.message(), ")");
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  return p;
}

std::string directory_of(const fs::path& p) {
  return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

// NAME.tmp.PID files of processes that no longer run: what a process killed in
// the instant between naming its temporary and renaming it left behind. Each
// write of NAME removes NAME's; finding them takes a scan of the directory, which
// a process makes once per directory (the first time it writes there), not once
// per write: writing thousands of outputs into one folder stays linear.
bool process_is_gone(pid_t pid) { return ::kill(pid, 0) != 0 && errno == ESRCH; }

class StaleTemporaries {
 public:
  void remove_for(const fs::path& target) {
    Directory& dir = directory(target);
    std::call_once(dir.scanned, [&] { scan(directory_of(target), dir); });
    std::vector<Stale> stale;
    {
      std::lock_guard<std::mutex> lock(dir.mutex);
      const auto it = dir.by_target.find(target.filename().string());
      if (it == dir.by_target.end()) return;
      stale = std::move(it->second);
      dir.by_target.erase(it);
    }
    std::error_code ec;
    // Checked again: the PID may have been given to a new process since the scan.
    for (const Stale& s : stale)
      if (process_is_gone(s.pid)) fs::remove(s.path, ec);
  }

 private:
  struct Stale {
    fs::path path;
    pid_t pid;
  };
  struct Directory {
    std::once_flag scanned;
    std::mutex mutex;
    std::map<std::string, std::vector<Stale>> by_target;  // file name -> its stale temporaries
  };

  // One entry per (process, directory): a forked child scans for itself.
  Directory& directory(const fs::path& target) {
    std::error_code ec;
    fs::path dir = fs::absolute(directory_of(target), ec);
    if (ec) dir = directory_of(target);
    const std::pair<pid_t, std::string> key{::getpid(), dir.lexically_normal().string()};
    std::lock_guard<std::mutex> lock(mutex_);
    std::unique_ptr<Directory>& d = directories_[key];
    if (!d) d = std::make_unique<Directory>();
    return *d;  // entries are never erased, so the reference stays valid
  }

  static void scan(const std::string& dir, Directory& into) {
    std::error_code ec;
    std::map<std::string, std::vector<Stale>> found;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      const size_t at = name.rfind(".tmp.");
      if (at == std::string::npos || at == 0) continue;
      const std::string pid = name.substr(at + 5);
      if (pid.empty() || pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos) continue;
      const auto p = static_cast<pid_t>(std::stol(pid));
      if (process_is_gone(p)) found[name.substr(0, at)].push_back({it->path(), p});
    }
    std::lock_guard<std::mutex> lock(into.mutex);
    into.by_target = std::move(found);
  }

  std::mutex mutex_;
  std::map<std::pair<pid_t, std::string>, std::unique_ptr<Directory>> directories_;
};

void remove_stale_temporaries(const fs::path& target) {
  static StaleTemporaries* const stale = new StaleTemporaries;  // never destroyed: writes may run at exit
  stale->remove_for(target);
}

// A new file in `dir` that has no name yet (fd), or, where the file system
// cannot make one, a named temporary (name set).
struct Temporary {
  int fd = -1;
  std::string name;
};

Temporary create_temporary(const fs::path& target, const std::string& path) {
  Temporary t;
  t.fd = ::open(directory_of(target).c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
  if (t.fd < 0 && (errno == EOPNOTSUPP || errno == EISDIR || errno == EINVAL)) {
    t.name = target.string() + ".tmp." + std::to_string(::getpid());
    t.fd = ::open(t.name.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  }
  GEOGRAD_CHECK_AS(IoError, t.fd >= 0, path, ": cannot create a file in ", directory_of(target), " (", error_text(),
                   ")");
  return t;
}

// Runs `write` on the stream over `fd` (which it closes) and reports any failure
// against `path`; `sync` makes the bytes durable before a rename publishes them.
void write_to(int fd, const std::string& path, const std::function<void(std::ostream&)>& write, bool sync) {
  __gnu_cxx::stdio_filebuf<char> buf(fd, std::ios::out | std::ios::binary);
  std::ostream out(&buf);
  try {
    write(out);
  } catch (const std::exception& e) {
    throw IoError(path + ": " + e.what());
  }
  out.flush();
  GEOGRAD_CHECK_AS(IoError, out.good(), path, ": write failed (", error_text(), ")");
  GEOGRAD_CHECK_AS(IoError, !sync || ::fsync(fd) == 0 || errno == EINVAL, path, ": write failed (", error_text(), ")");
}

}  // namespace

struct StagedFiles::File {
  std::string path;    // as given, for messages
  fs::path target;     // where the contents go
  Temporary temporary;
  bool through = false;  // a device or FIFO: already written through

  ~File() {
    if (temporary.fd >= 0) ::close(temporary.fd);
    if (!temporary.name.empty()) std::remove(temporary.name.c_str());
  }
};

StagedFiles::StagedFiles() = default;
StagedFiles::~StagedFiles() = default;

void StagedFiles::add(const std::string& path, const std::function<void(std::ostream&)>& write) {
  auto file = std::make_unique<File>();
  file->path = path;
  file->target = resolve(path);
  std::error_code ec;
  const fs::file_status status = fs::status(file->target, ec);
  GEOGRAD_CHECK_AS(IoError, !fs::is_directory(status), path, ": is a directory");
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    // Replacing a device node or FIFO by a regular file would destroy it.
    const int fd = ::open(file->target.c_str(), O_WRONLY | O_CLOEXEC);
    GEOGRAD_CHECK_AS(IoError, fd >= 0, path, ": cannot open for writing (", error_text(), ")");
    write_to(fd, path, write, false);
    file->through = true;
  } else {
    remove_stale_temporaries(file->target);
    file->temporary = create_temporary(file->target, path);
    // write_to owns the descriptor from here; keep a duplicate to link the file by.
    const int fd = ::dup(file->temporary.fd);
    GEOGRAD_CHECK_AS(IoError, fd >= 0, path, ": ", error_text());
    write_to(fd, path, write, true);
  }
  files_.push_back(std::move(file));
}

void StagedFiles::commit() {
  for (const auto& f : files_) {
    if (f->through) continue;
    std::string name = f->temporary.name;
    if (name.empty()) {
      // Give the unnamed file a name only now, for the instant before the rename.
      name = f->target.string() + ".tmp." + std::to_string(::getpid());
      const std::string self = "/proc/self/fd/" + std::to_string(f->temporary.fd);
      ::unlink(name.c_str());
      GEOGRAD_CHECK_AS(IoError, ::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, name.c_str(), AT_SYMLINK_FOLLOW) == 0,
                       f->path, ": cannot create the file (", error_text(), ")");
      f->temporary.name = name;
    }
    GEOGRAD_CHECK_AS(IoError, std::rename(name.c_str(), f->target.c_str()) == 0, f->path,
                     ": cannot put the new file in place (", error_text(), ")");
    f->temporary.name.clear();
  }
  files_.clear();
}

void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  StagedFiles files;
  files.add(path, write);
  files.commit();
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  write_atomically(path, [&](std::ostream& out) { out.write(contents.data(), static_cast<std::streamsize>(contents.size())); });
}

void check_writable(const std::string& path) {
  const fs::path target = resolve(path);
  std::error_code ec;
  const fs::file_status status = fs::status(target, ec);
  GEOGRAD_CHECK_AS(IoError, !fs::is_directory(status), path, ": is a directory");
  if (fs::exists(status) && !fs::is_regular_file(status)) return;  // written through
  const std::string dir = directory_of(target);
  GEOGRAD_CHECK_AS(IoError, fs::is_directory(dir, ec), path, ": the directory ", dir, " does not exist");
  Temporary probe = create_temporary(target, path);
  ::close(probe.fd);
  if (!probe.name.empty()) std::remove(probe.name.c_str());
}

}  // namespace geograd::io
