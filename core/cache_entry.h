#pragma once
// Directories published whole (issue 14, point 8): the entries of the MC result cache
// (mc/run/cache.h) and of the render cache (compare/image/render_cache.h), and RunMcIntoDir's
// output.
//
// An entry is filled in a temporary sibling directory and renamed into place. rename(2) of a
// directory is atomic and fails when the target exists and is not empty, so processes filling
// one entry at once never see a half-moved one: the loser finds the winner's complete entry
// and discards its own copy. A published entry is never removed in place (a reader may be
// inside it): one that is not complete is first renamed aside, atomically, and removed there.

#include <filesystem>
#include <functional>
#include <string>

namespace sssval {

/// \brief A sibling path of dir no other process or thread uses: "DIR.TAG.<pid>.<n>".
std::filesystem::path UniqueSibling(const std::filesystem::path& dir, const char* tag);

/// \brief The text of an entry's key file (at most 16 MiB), or "" when it cannot be read: a
///        missing or damaged key is a miss, never an error.
std::string ReadEntryKey(const std::filesystem::path& path);

/// Whether an existing entry already holds a complete copy of what is being stored.
using EntryIsComplete = std::function<bool(const std::filesystem::path& entry)>;

/// \brief Fills a temporary sibling of `entry` with `fill(tmp)` and publishes it as `entry`.
///        An existing entry that `is_complete` accepts is kept (the copy is discarded); any
///        other is replaced; an empty `is_complete` always replaces.
/// \throw std::runtime_error "cannot store the WHAT in 'ENTRY': reason"; the temporary
///        directory is removed
void StoreEntry(const std::filesystem::path& entry, const std::string& what,
                const std::function<void(const std::filesystem::path& tmp)>& fill,
                const EntryIsComplete& is_complete);

}  // namespace sssval
