// Outputs appear complete or not at all (issue 12, cases 5 and 6): a signal removes the
// temporaries of a dying process, a later run sweeps those of a process killed hard, and a
// target that is not a regular file is never replaced.

#include "headway/io/atomic_file.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace headway::io {
namespace {
namespace fs = std::filesystem;

fs::path Scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("headway_atomic_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

int Temporaries(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string()[0] == '.';
  return n;
}

TEST(AtomicFile, SigtermRemovesTheTemporaryAndKillsTheProcess) {
  const fs::path dir = Scratch("signal");
  for (int sig : {SIGTERM, SIGINT}) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      AtomicFile file(dir / "out.txt");
      std::ofstream(file.temp_path()) << "half written";
      ::raise(sig);
      ::_exit(3);  // not reached
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status));
    EXPECT_EQ(WTERMSIG(status), sig);
    EXPECT_EQ(Temporaries(dir), 0) << "signal " << sig;
    EXPECT_FALSE(fs::exists(dir / "out.txt"));
  }
  fs::remove_all(dir);
}

TEST(AtomicFile, SweepRemovesTemporariesOfDeadProcessesOnly) {
  const fs::path dir = Scratch("sweep");
  const pid_t gone = ::fork();
  if (gone == 0) ::_exit(0);
  ::waitpid(gone, nullptr, 0);
  const std::string dead = "." + std::string("cloud.pcd.tmp.") + std::to_string(gone) + ".0";
  const std::string alive = ".cloud.pcd.tmp." + std::to_string(::getppid()) + ".1";
  for (const auto& n : {dead, alive, std::string(".notes.tmp.x.1"), std::string("cloud.pcd")})
    std::ofstream(dir / n) << "x";
  EXPECT_EQ(SweepStaleTemporaries(dir), 1);
  EXPECT_FALSE(fs::exists(dir / dead));
  EXPECT_TRUE(fs::exists(dir / alive));
  EXPECT_TRUE(fs::exists(dir / ".notes.tmp.x.1"));
  EXPECT_TRUE(fs::exists(dir / "cloud.pcd"));
  fs::remove_all(dir);
}

TEST(AtomicFile, StaleFoldersOfDeadProcessesAreRemovedOnly) {
  const fs::path dir = Scratch("folders");
  const pid_t gone = ::fork();
  if (gone == 0) ::_exit(0);
  ::waitpid(gone, nullptr, 0);
  const std::string dead = ".seq.partial." + std::to_string(gone);
  const std::string alive = ".seq.partial." + std::to_string(::getppid());
  const std::string other = ".other.partial." + std::to_string(gone);
  for (const auto& n : {dead, alive, other}) {
    fs::create_directories(dir / n / "rgb");
    std::ofstream(dir / n / "rgb" / "1.png") << "x";
  }
  std::ofstream(dir / (".seq.partial." + std::to_string(gone) + "x")) << "x";  // not a PID
  EXPECT_EQ(RemoveStaleFolders(dir, ".seq.partial."), 1);
  EXPECT_FALSE(fs::exists(dir / dead));
  EXPECT_TRUE(fs::exists(dir / alive));
  EXPECT_TRUE(fs::exists(dir / other));
  EXPECT_TRUE(fs::exists(dir / (".seq.partial." + std::to_string(gone) + "x")));
  fs::remove_all(dir);
}

TEST(AtomicFile, NeverReplacesWhatIsNotARegularFile) {
  const fs::path dir = Scratch("special");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  std::ofstream(dir / "real.txt") << "keep";
  fs::create_symlink(dir / "real.txt", dir / "link.txt");
  fs::create_directories(dir / "folder");
  for (const char* name : {"fifo", "link.txt", "folder"}) {
    EXPECT_THROW(WriteAtomically(dir / name, [](std::ostream& o) { o << "new"; }),
                 std::runtime_error)
        << name;
  }
  EXPECT_TRUE(fs::is_symlink(dir / "link.txt"));
  std::ifstream in(dir / "real.txt");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "keep");
  EXPECT_EQ(Temporaries(dir), 0);
  // A regular file is replaced as before.
  WriteAtomically(dir / "real.txt", [](std::ostream& o) { o << "new"; });
  std::ifstream again(dir / "real.txt");
  again >> text;
  EXPECT_EQ(text, "new");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace headway::io
