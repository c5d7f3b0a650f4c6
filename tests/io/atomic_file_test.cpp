// What io/atomic_file.h promises about the path it is given: regular files are
// replaced whole, links followed, devices and FIFOs written through (never
// replaced), several files staged together, and nothing left behind.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "geograd/core/error.h"
#include "geograd/io/atomic_file.h"
#include "io/io_test_util.h"

using namespace geograd;
using namespace geograd::testing;
namespace fs = std::filesystem;

namespace {
std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}
}  // namespace

TEST(AtomicFile, ReplacesARegularFileAndLeavesNoTemporary) {
  ScratchDir dir;
  write_bytes(dir.file("a.txt"), "old");
  io::write_file_atomically(dir.file("a.txt"), "new contents");
  EXPECT_EQ(read_bytes(dir.file("a.txt")), "new contents");
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"a.txt"});
}

TEST(AtomicFile, AFailedWriteChangesNothing) {
  ScratchDir dir;
  write_bytes(dir.file("a.txt"), "old");
  expect_io_error([&] { io::write_atomically(dir.file("a.txt"), [](std::ostream&) { throw Error("no more"); }); },
                  {"a.txt", "no more"});
  EXPECT_EQ(read_bytes(dir.file("a.txt")), "old");
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"a.txt"});
}

TEST(AtomicFile, FollowsASymbolicLinkAndKeepsIt) {
  ScratchDir dir;
  write_bytes(dir.file("target.txt"), "old");
  fs::create_symlink("target.txt", dir.file("link.txt"));
  io::write_file_atomically(dir.file("link.txt"), "through the link");
  EXPECT_TRUE(fs::is_symlink(dir.file("link.txt")));
  EXPECT_EQ(read_bytes(dir.file("target.txt")), "through the link");
  fs::create_symlink("loop_b", dir.file("loop_a"));
  fs::create_symlink("loop_a", dir.file("loop_b"));
  expect_io_error([&] { io::write_file_atomically(dir.file("loop_a"), "x"); }, {"loop_a", "symbolic link"});
}

TEST(AtomicFile, WritesThroughAFifoInsteadOfReplacingIt) {
  ScratchDir dir;
  const std::string fifo = dir.file("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = read_bytes(fifo); });
  io::write_file_atomically(fifo, "streamed");
  reader.join();
  EXPECT_EQ(received, "streamed");
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode)) << "the FIFO was replaced by a regular file";
}

TEST(AtomicFile, ReportsADeviceThatRefusesTheBytes) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  expect_io_error([] { io::write_file_atomically("/dev/full", std::string(1 << 16, 'x')); }, {"/dev/full", "write failed"});
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
  io::write_file_atomically("/dev/null", "discarded");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST(AtomicFile, RefusesADirectory) {
  ScratchDir dir;
  expect_io_error([&] { io::write_file_atomically(dir.path().string(), "x"); }, {"is a directory"});
}

TEST(AtomicFile, StagedFilesAppearTogetherOrNotAtAll) {
  ScratchDir dir;
  write_bytes(dir.file("a.txt"), "old a");
  {
    io::StagedFiles files;
    files.add(dir.file("a.txt"), [](std::ostream& o) { o << "new a"; });
    files.add(dir.file("b.txt"), [](std::ostream& o) { o << "new b"; });
    EXPECT_EQ(read_bytes(dir.file("a.txt")), "old a") << "changed before commit";
    EXPECT_FALSE(fs::exists(dir.file("b.txt")));
  }  // not committed: discarded
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"a.txt"});
  EXPECT_EQ(read_bytes(dir.file("a.txt")), "old a");
  io::StagedFiles files;
  files.add(dir.file("a.txt"), [](std::ostream& o) { o << "new a"; });
  EXPECT_THROW(files.add(dir.file("c.txt"), [](std::ostream&) { throw Error("broken"); }), IoError);
  files.add(dir.file("b.txt"), [](std::ostream& o) { o << "new b"; });
  files.commit();
  EXPECT_EQ(read_bytes(dir.file("a.txt")), "new a");
  EXPECT_EQ(read_bytes(dir.file("b.txt")), "new b");
  EXPECT_EQ(names_in(dir.path()), (std::vector<std::string>{"a.txt", "b.txt"}));
}

TEST(AtomicFile, CheckWritableNamesTheMissingDirectory) {
  ScratchDir dir;
  io::check_writable(dir.file("new.safetensors"));
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{}) << "the probe was left behind";
  expect_io_error([&] { io::check_writable(dir.file("no/such/m.safetensors")); }, {"no/such", "does not exist"});
}

namespace {
// A process that has run and ended (its PID is free, barring reuse in the
// instant since), and one that runs until the returned pipe's write end closes.
pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  ::waitpid(pid, nullptr, 0);
  return pid;
}

// A folder this process has never written into (a process looks for stale
// temporaries once per folder, so a repeated test must not reuse one).
struct FreshDir {
  ScratchDir scratch;
  fs::path dir;
  FreshDir() {
    static int runs = 0;
    dir = scratch.path() / ("run" + std::to_string(runs++));
    fs::create_directories(dir);
  }
  std::string file(const std::string& name) const { return (dir / name).string(); }
  const fs::path& path() const { return dir; }
};

struct LiveProcess {
  pid_t pid = -1;
  int fd = -1;
  LiveProcess() {
    int p[2];
    if (::pipe(p) != 0) return;
    pid = ::fork();
    if (pid == 0) {
      ::close(p[1]);
      char c;
      while (::read(p[0], &c, 1) > 0) {
      }
      ::_exit(0);
    }
    ::close(p[0]);
    fd = p[1];
  }
  ~LiveProcess() {
    if (fd >= 0) ::close(fd);
    if (pid > 0) ::waitpid(pid, nullptr, 0);
  }
};
}  // namespace

TEST(AtomicFile, RemovesTheStaleTemporariesOfDeadProcessesOnly) {
  FreshDir dir;
  LiveProcess live;
  ASSERT_GT(live.pid, 0);
  const std::string dead = std::to_string(dead_pid());
  const std::string alive = std::to_string(live.pid);
  write_bytes(dir.file("a.txt.tmp." + dead), "stale");
  write_bytes(dir.file("a.txt.tmp." + alive), "another process is writing it");
  write_bytes(dir.file("b.txt.tmp." + dead), "stale");
  write_bytes(dir.file("c.txt.tmp." + dead), "not ours to touch until c.txt is written");
  write_bytes(dir.file("a.txt.tmp.123456789012345678901234"), "not a PID");
  io::write_file_atomically(dir.file("a.txt"), "a");
  EXPECT_EQ(names_in(dir.path()),
            (std::vector<std::string>{"a.txt", "a.txt.tmp.123456789012345678901234", "a.txt.tmp." + alive,
                                      "b.txt.tmp." + dead, "c.txt.tmp." + dead}));
  // The directory was scanned at the first write; later writes of other names in it
  // still find theirs, from threads at once as from one.
  std::vector<std::thread> writers;
  for (const char* name : {"b.txt", "d.txt", "e.txt"})
    writers.emplace_back([&, name] { io::write_file_atomically(dir.file(name), name); });
  for (std::thread& t : writers) t.join();
  EXPECT_EQ(names_in(dir.path()),
            (std::vector<std::string>{"a.txt", "a.txt.tmp.123456789012345678901234", "a.txt.tmp." + alive, "b.txt",
                                      "c.txt.tmp." + dead, "d.txt", "e.txt"}));
  EXPECT_EQ(read_bytes(dir.file("a.txt.tmp." + alive)), "another process is writing it");
}

TEST(AtomicFile, ManyWritersIntoOneFolderEachRemoveTheirStaleTemporary) {
  FreshDir dir;
  const std::string dead = std::to_string(dead_pid());
  constexpr int kFiles = 64;
  for (int i = 0; i < kFiles; ++i) write_bytes(dir.file("f" + std::to_string(i) + ".tmp." + dead), "stale");
  std::vector<std::thread> writers;
  for (int t = 0; t < 4; ++t)
    writers.emplace_back([&, t] {
      for (int i = t; i < kFiles; i += 4) io::write_file_atomically(dir.file("f" + std::to_string(i)), "x");
    });
  for (std::thread& t : writers) t.join();
  const std::vector<std::string> names = names_in(dir.path());
  EXPECT_EQ(names.size(), static_cast<size_t>(kFiles));
  for (const std::string& n : names) EXPECT_EQ(n.find(".tmp."), std::string::npos) << n;
}
