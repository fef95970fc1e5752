#pragma once
// Small filesystem helpers. Every output file goes through a temporary name and a
// rename, so an interrupted run never leaves a half-written result in place.
#include <string>

namespace gm {

// "<dir>/.<name>.tmp.<pid>" next to `path` (same filesystem, so rename is atomic).
std::string temporaryNameFor(const std::string& path);
// Renames tmp -> path (creating parent directories of path first is the caller's job).
void commitTemporary(const std::string& tmp, const std::string& path);
// Writes `content` to `path` atomically; creates parent directories.
void writeFileAtomic(const std::string& path, const std::string& content);
std::string readTextFile(const std::string& path);
void ensureDirectory(const std::string& dir);
bool fileExists(const std::string& path);

}  // namespace gm
