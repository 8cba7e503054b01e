#include "tests/support/shared_files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <mutex>

namespace rimu::test {

namespace fs = std::filesystem;

namespace {

/// FNV-1a, 64 bits: stable from one process (and build) to the next, unlike std::hash.
class Fnv {
 public:
  void add(const std::string& s) {
    for (const char c : s) {
      h_ ^= static_cast<unsigned char>(c);
      h_ *= 1099511628211ull;
    }
    add_separator();
  }
  std::string hex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
    return buf;
  }

 private:
  void add_separator() {
    h_ ^= 0xffu;
    h_ *= 1099511628211ull;
  }
  std::uint64_t h_ = 14695981039346656037ull;
};

std::string file_identity(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return path + ": none";
  return path + ": " + std::to_string(st.st_size) + " " + std::to_string(st.st_mtim.tv_sec) + "." +
         std::to_string(st.st_mtim.tv_nsec);
}

/// What made the files besides their key: the programs rimu-sim, rimud, rimuctl and this test
/// program (the code of `make`), by size and modification time.
std::string programs_stamp() {
  Fnv h;
  for (const char* program : {"rimu-sim", "rimud", "rimuctl"})
    h.add(file_identity(std::string(RIMU_BIN_DIR) + "/" + program));
  std::error_code ec;
  h.add(file_identity(fs::read_symlink("/proc/self/exe", ec).string()));
  return h.hex();
}

std::string key_hash(const std::vector<std::string>& key) {
  Fnv h;
  for (const std::string& k : key) {
    h.add(k);
    std::error_code ec;
    if (!k.empty() && fs::is_regular_file(k, ec)) {
      std::ifstream in(k, std::ios::binary);
      h.add(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()));
    }
  }
  return h.hex();
}

/// Opens `path` (created if absent) and flocks it with `op`; retries when the file was
/// removed (by another process's clean-up) between the open and the lock, so the lock held
/// is on the file the path names. -1 when LOCK_NB found it held.
int lock_file(const fs::path& path, int op) {
  for (;;) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) return -1;
    if (::flock(fd, op) != 0) {
      ::close(fd);
      return -1;
    }
    struct stat held {}, named {};
    if (::fstat(fd, &held) == 0 && ::stat(path.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev)
      return fd;
    ::close(fd);
  }
}

/// The entries of `name` made by other programs than `stamp` that no process holds: removed
/// (an entry is NAME-STAMP-KEY; the same programs' entries of other keys are kept).
void remove_stale(const fs::path& base, const std::string& name, const std::string& stamp) {
  std::error_code ec;
  const std::string suffix = ".use";
  for (const fs::directory_entry& e : fs::directory_iterator(base, ec)) {
    const std::string file = e.path().filename().string();
    if (file.rfind(name + "-", 0) != 0 || file.size() != name.size() + 1 + 16 + 1 + 16 + suffix.size() ||
        file.compare(file.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    if (file.compare(name.size() + 1, 16, stamp) == 0) continue;
    const std::string entry = file.substr(0, file.size() - suffix.size());
    const int fd = lock_file(e.path(), LOCK_EX | LOCK_NB);
    if (fd < 0) continue;  // in use
    fs::remove_all(base / entry, ec);
    fs::remove(base / (entry + ".lock"), ec);
    fs::remove(e.path(), ec);
    ::close(fd);
  }
}

}  // namespace

SharedFiles shared_files(const std::string& name, const std::vector<std::string>& key,
                         const std::function<std::string(const fs::path&)>& make) {
  static std::mutex mu;  // one thread of this process at a time (flock is per open file)
  std::lock_guard<std::mutex> guard(mu);
  const fs::path base = fs::path(RIMU_BIN_DIR).parent_path() / "test-cache";
  std::error_code ec;
  fs::create_directories(base, ec);
  const std::string stamp = programs_stamp();
  const std::string entry = name + "-" + stamp + "-" + key_hash(key);
  SharedFiles r;
  r.dir = base / entry;
  // Held until the process exits: no clean-up removes what this process reads.
  const int use = lock_file(base / (entry + ".use"), LOCK_SH);
  if (use < 0) {
    r.error = "cannot lock " + (base / (entry + ".use")).string() + ": " + std::strerror(errno);
    return r;
  }
  // Released however this returns: a `make` that throws (a failed assertion's exception, a
  // parse error) must not leave the other test processes waiting for it until this one exits.
  struct ExclusiveLock {
    int fd;
    ~ExclusiveLock() {
      if (fd >= 0) ::close(fd);
    }
  } lock{lock_file(base / (entry + ".lock"), LOCK_EX)};
  if (lock.fd < 0) {
    r.error = "cannot lock " + (base / (entry + ".lock")).string() + ": " + std::strerror(errno);
    return r;
  }
  const fs::path done = r.dir / ".complete";
  if (!fs::exists(done, ec)) {
    fs::remove_all(r.dir, ec);
    fs::create_directories(r.dir, ec);
    try {
      r.error = ec ? "cannot create " + r.dir.string() + ": " + ec.message() : make(r.dir);
    } catch (...) {
      fs::remove_all(r.dir, ec);  // a failed `make` leaves nothing behind
      throw;
    }
    if (r.error.empty()) {
      std::ofstream(done) << "made\n";
      remove_stale(base, name, stamp);
    } else {
      fs::remove_all(r.dir, ec);
    }
  }
  return r;
}

}  // namespace rimu::test
