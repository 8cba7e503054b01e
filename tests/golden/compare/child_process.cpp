#include "tests/golden/compare/child_process.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace rimu::golden {
namespace {

/// An anonymous file closed when it goes out of scope.
class MemoryFile {
 public:
  explicit MemoryFile(const char* name) : fd_(::memfd_create(name, MFD_CLOEXEC)) {
    if (fd_ < 0) throw std::runtime_error(std::string("memfd_create: ") + std::strerror(errno));
  }
  ~MemoryFile() { ::close(fd_); }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;

  int fd() const { return fd_; }

  /// Everything written to it so far.
  std::string contents() const {
    std::string s;
    char buf[65536];
    for (off_t at = 0;;) {
      const ssize_t got = ::pread(fd_, buf, sizeof buf, at);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) break;
      s.append(buf, static_cast<std::size_t>(got));
      at += got;
    }
    return s;
  }

 private:
  int fd_;
};

/// In the child: a message on stderr (already redirected) and exit, without touching the
/// parent's state (no allocation, no stdio).
[[noreturn]] void child_fail(const char* what, int code) {
  const char* why = std::strerror(errno);
  (void)!::write(2, what, std::strlen(what));
  (void)!::write(2, ": ", 2);
  (void)!::write(2, why, std::strlen(why));
  (void)!::write(2, "\n", 1);
  ::_exit(code);
}

}  // namespace

ChildResult run_in_directory(const std::filesystem::path& cwd, const std::string& program,
                             const std::vector<std::string>& args) {
  MemoryFile out("child-stdout"), err("child-stderr");
  std::vector<std::string> all{program};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : all) argv.push_back(s.data());
  argv.push_back(nullptr);
  const std::string dir = cwd.string();

  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    const int null_in = ::open("/dev/null", O_RDONLY);
    if (null_in < 0 || ::dup2(null_in, 0) < 0 || ::dup2(out.fd(), 1) < 0 || ::dup2(err.fd(), 2) < 0) ::_exit(125);
    if (::chdir(dir.c_str()) != 0) child_fail(dir.c_str(), 126);
    ::execv(program.c_str(), argv.data());
    child_fail(program.c_str(), 127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  }
  ChildResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = out.contents();
  r.err = err.contents();
  return r;
}

}  // namespace rimu::golden
