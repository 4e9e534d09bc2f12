#pragma once
/// @file
/// @brief Replacing a file atomically: the new content is written to a temporary beside it, flushed to disk and
/// renamed over the old file (rename(2) is atomic on POSIX), so a reader, or a run killed mid-write, sees either the
/// old file whole or the new one whole, never a part.
#include <filesystem>
#include <functional>

namespace sph {

/// @brief The temporary that writeAtomically writes before renaming: `<target>.tmp.<pid>` in the same directory.
std::filesystem::path temporaryPath(const std::filesystem::path& target);

/// @brief Creates target's directory, calls write(temporary) to create the new file, fsyncs it, renames it over
/// target and fsyncs the directory. On any failure the temporary is removed and target is unchanged.
/// @param durable false skips both fsyncs: the rename still replaces the file whole for every reader and survives the
/// writing process being killed, but an OS crash or power cut may then lose (or, on some file systems, empty) the
/// files renamed shortly before it.
/// @throws Error naming the file and what failed (whatever write throws is passed on after the clean-up)
void writeAtomically(const std::filesystem::path& target,
                     const std::function<void(const std::filesystem::path&)>& write, bool durable = true);

/// @brief fsync(2) of a file or directory by path.
/// @throws Error naming the path if it cannot be opened or synced (e.g. a full disk surfacing at the flush)
void syncPath(const std::filesystem::path& path);

} // namespace sph
