#include "headway/io/atomic_file.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <stdexcept>

namespace headway::io {
namespace {

std::filesystem::path TempNameFor(const std::filesystem::path& target) {
  static std::atomic<unsigned> counter{0};
  // Hidden, in the same folder (so rename is atomic), unique per process and call.
  const std::string name = "." + target.filename().string() + ".tmp." + std::to_string(::getpid()) +
                           "." + std::to_string(counter++);
  return target.parent_path() / name;
}

// Live temporary files, removed by the SIGINT/SIGTERM/SIGHUP handler: fixed slots of plain
// characters so that the handler touches nothing but async-signal-safe calls (unlink, raise).
constexpr int kSlots = 256;
constexpr std::size_t kPathMax = 4096;
// Every member initialised, so the table is constant-initialised (zeros in .bss, untouched until
// used): a dynamic initialiser wrote each slot's flag at start-up, 256 pages faulted in, 4 ms of
// every command's start on a virtual machine.
struct Slot {
  std::atomic<bool> used{false};
  char path[kPathMax] = {};
};
Slot g_slots[kSlots];

extern "C" void RemoveTemporariesAndDie(int sig) {
  for (Slot& slot : g_slots) {
    if (slot.used.load()) ::unlink(slot.path);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void InstallHandlersOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      ::sigaction(sig, nullptr, &old);
      if (old.sa_handler == SIG_IGN) continue;  // e.g. nohup: keep ignoring
      struct sigaction sa {};
      sa.sa_handler = RemoveTemporariesAndDie;
      sigemptyset(&sa.sa_mask);
      ::sigaction(sig, &sa, nullptr);
    }
  });
}

int Register(const std::filesystem::path& temp) {
  InstallHandlersOnce();
  const std::string s = temp.string();
  if (s.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (g_slots[i].used.load() || !g_slots[i].used.compare_exchange_strong(expected, true))
      continue;
    // Written while `used` is already set: the handler may unlink a half-written name, which
    // names nothing.
    std::memcpy(g_slots[i].path, s.c_str(), s.size() + 1);
    return i;
  }
  return -1;  // more than kSlots at once: not removed on a signal (swept by the next run)
}

void Unregister(int slot) {
  if (slot >= 0) g_slots[slot].used.store(false);
}

// Refuses a target that exists and is not a regular file (a device, a FIFO, a folder, a symbolic
// link): renaming over it would replace it, and as root that could be /dev/null.
void CheckTarget(const std::filesystem::path& target) {
  std::error_code ec;
  const auto st = std::filesystem::symlink_status(target, ec);
  if (ec || st.type() == std::filesystem::file_type::not_found) return;
  if (st.type() != std::filesystem::file_type::regular) {
    throw std::runtime_error("refusing to replace " + target.string() +
                             ": it exists and is not a regular file");
  }
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target)
    : target_(std::move(target)), temp_(TempNameFor(target_)) {
  CheckTarget(target_);
  slot_ = Register(temp_);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
  }
  Unregister(slot_);
}

void AtomicFile::Commit() {
  CheckTarget(target_);
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) {
    throw std::runtime_error("cannot write " + target_.string() + ": " + ec.message());
  }
  committed_ = true;
}

void WriteAtomically(const std::filesystem::path& target,
                     const std::function<void(std::ostream&)>& write, bool binary) {
  AtomicFile file(target);
  {
    std::ofstream out(file.temp_path(), binary ? std::ios::binary : std::ios::out);
    if (!out) throw std::runtime_error("cannot open " + target.string() + " for writing");
    write(out);
    out.flush();
    if (!out) throw std::runtime_error("error while writing " + target.string());
  }
  file.Commit();
}

void WriteBytesAtomically(const std::filesystem::path& target,
                          const std::vector<unsigned char>& bytes) {
  WriteAtomically(
      target,
      [&](std::ostream& out) {
        out.write(reinterpret_cast<const char*>(bytes.data()),
                  static_cast<std::streamsize>(bytes.size()));
      },
      true);
}

namespace {

// The process id a temporary's name holds (all digits), when that process is gone: neither this
// one nor any running one.
bool WriterGone(const std::string& pid_text) {
  if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) {
    return false;
  }
  const long pid = std::strtol(pid_text.c_str(), nullptr, 10);
  if (pid <= 0 || pid == ::getpid()) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

// Calls remove(entry) for every entry of `dir` whose name `pid_of` maps to a gone writer's id;
// returns how many it removed.
template <typename PidOf, typename Remove>
int RemoveOfGoneWriters(const std::filesystem::path& dir, const PidOf& pid_of,
                        const Remove& remove) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return 0;
  int removed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string pid_text = pid_of(entry.path().filename().string());
    if (WriterGone(pid_text) && remove(entry)) ++removed;
  }
  return removed;
}

}  // namespace

int SweepStaleTemporaries(const std::filesystem::path& dir) {
  return RemoveOfGoneWriters(
      dir,
      [](const std::string& name) -> std::string {
        // .NAME.tmp.PID.N
        const auto at = name.rfind(".tmp.");
        if (name.empty() || name[0] != '.' || at == std::string::npos) return "";
        const std::string rest = name.substr(at + 5);
        const auto dot = rest.find('.');
        if (dot == std::string::npos || dot == 0) return "";
        const std::string n_text = rest.substr(dot + 1);
        if (n_text.empty() || n_text.find_first_not_of("0123456789") != std::string::npos) {
          return "";
        }
        return rest.substr(0, dot);
      },
      [](const std::filesystem::directory_entry& entry) {
        std::error_code ec;
        return entry.is_regular_file(ec) && std::filesystem::remove(entry.path(), ec);
      });
}

int RemoveStaleFolders(const std::filesystem::path& dir, const std::string& prefix) {
  return RemoveOfGoneWriters(
      dir,
      [&](const std::string& name) -> std::string {
        return name.rfind(prefix, 0) == 0 ? name.substr(prefix.size()) : "";
      },
      [](const std::filesystem::directory_entry& entry) {
        std::error_code ec;
        return entry.is_directory(ec) && !entry.is_symlink(ec) &&
               std::filesystem::remove_all(entry.path(), ec) > 0;
      });
}

}  // namespace headway::io
