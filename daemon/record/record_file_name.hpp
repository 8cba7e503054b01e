#pragma once
// Names of recording files: `rimu-<seq>-<UTC start>.xbus`, e.g.
// `rimu-00000042-20250314T120000Z.xbus`. The sequence comes first and continues from the
// highest one already in the directory, so sorting the names gives the recording order
// even if the clock is set back.
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rimu::record {

/// The name of file number `seq` started at `utc`.
std::string record_file_name(std::uint64_t seq, std::time_t utc);

/// The sequence number of a recording file's name; nullopt for any other name.
std::optional<std::uint64_t> record_file_seq(std::string_view name);

/// The recording files in `dir`, in recording order (empty when dir does not exist).
std::vector<std::filesystem::path> list_record_files(const std::filesystem::path& dir);

}  // namespace rimu::record
