// tests/support/shared_files: what the suites' shared drives rest on. A `make` that throws
// must leave no files and no lock behind.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <stdexcept>

#include "tests/support/shared_files.hpp"

namespace rimu::test {
namespace {

namespace fs = std::filesystem;

TEST(SharedFiles, AMakeThatThrowsLeavesNeitherFilesNorItsLock) {
  const std::vector<std::string> key = {"shared-files-selftest", std::to_string(::getpid())};
  fs::path made_in;
  EXPECT_THROW(shared_files("selftest", key,
                            [&](const fs::path& dir) -> std::string {
                              made_in = dir;
                              std::ofstream(dir / "half") << "x";
                              throw std::runtime_error("make failed");
                            }),
               std::runtime_error);
  ASSERT_FALSE(made_in.empty());
  EXPECT_FALSE(fs::exists(made_in)) << "the half-made files are removed";
  // Another process asks for the same files: it must get them, not wait for this one's
  // exit. Its alarm ends a wait on a leaked lock.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::alarm(20);
    const SharedFiles f = shared_files("selftest", key, [](const fs::path& dir) {
      std::ofstream(dir / "whole") << "y";
      return std::string();
    });
    ::_exit(f.error.empty() && fs::exists(f.dir / "whole") ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_FALSE(WIFSIGNALED(status)) << "the child waited on the lock until its alarm (signal " << WTERMSIG(status) << ")";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  // This process gets what the child made.
  const SharedFiles again = shared_files("selftest", key, [](const fs::path&) { return std::string("not made again"); });
  EXPECT_EQ(again.error, "");
  EXPECT_TRUE(fs::exists(again.dir / "whole"));
  std::error_code ec;
  fs::remove_all(again.dir, ec);
}

}  // namespace
}  // namespace rimu::test
