#pragma once
// Files made once per build tree and shared by the test processes that need the same ones.
// ctest runs every test in a process of its own, so a suite's SetUpTestSuite (a simulated
// drive, its replay) would otherwise be made again for each of its tests.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace rimu::test {

struct SharedFiles {
  std::filesystem::path dir;  ///< the files, to be read only
  std::string error;          ///< empty when they are there; else what `make` said
};

/// The directory RIMU_BIN_DIR/../test-cache/NAME-STAMP-KEY, made by `make` (given it empty;
/// it returns "" or what went wrong) the first time a process asks for it. KEY is a hash of
/// `key` (what the files are made from: the command lines, with the contents of any element
/// that names a file); STAMP of the programs rimu-sim, rimud, rimuctl and the calling test
/// program itself, where `make` is (size and modification time of each): a rebuilt program
/// makes the files anew. Under a lock: parallel test processes wait for the one that makes
/// them; a failed `make` leaves nothing behind. The process holds a shared lock on what it got
/// until it exits; making an entry removes the entries of NAME with another STAMP that no
/// process holds.
SharedFiles shared_files(const std::string& name, const std::vector<std::string>& key,
                         const std::function<std::string(const std::filesystem::path&)>& make);

}  // namespace rimu::test
