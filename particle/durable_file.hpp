#pragma once
// Files that are either complete or absent. A result is written to a temporary name, flushed to
// the disk (fsync) and renamed over the final name; the folder is synced so the rename survives a
// power cut. Every failure is a std::runtime_error of one line naming the path and the reason
// (e.g. "cannot write 'out/shear.h5.tmp': No space left on device"); a failed write removes its
// temporary file, so a full disk leaves no 0-byte or half file behind.
#include <string>
#include <string_view>

namespace rheoband::particle {

// Writes `bytes` to `path` (created or truncated) and syncs it; on failure removes it and throws.
void writeFileSynced(const std::string& path, std::string_view bytes);

// Renames `from` over `to` and syncs the folder of `to`; throws on failure.
void renameSynced(const std::string& from, const std::string& to);

// Writes `bytes` to `path` through `path.tmp`: writeFileSynced, then renameSynced.
void replaceFileSynced(const std::string& path, std::string_view bytes);

// "No space left on device" for errno, thread-safe.
std::string errnoText(int error);

}  // namespace rheoband::particle
