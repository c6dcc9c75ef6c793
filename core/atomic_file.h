#pragma once
// Output files that are either complete or absent (docs/design.md#file-contracts: never a
// half-written file).

#include <string>
#include <string_view>

namespace sssval {

/// \brief Writes text to path atomically: a temporary file in the same directory
///        ("path.tmp.<pid>.<n>"), flushed and closed, then renamed over path (rename(2) is
///        atomic within one file system).
/// \throw std::runtime_error "cannot write PATH: reason"; the temporary file is removed
void WriteFileAtomically(const std::string& path, std::string_view text);

/// \brief Removes the temporaries WriteFileAtomically left in dir when its process was killed
///        between creating and renaming them: files "NAME.tmp.<pid>.<n>" whose process no
///        longer runs (a live process may still be writing its own). Errors are ignored.
/// \return the number of files removed
int RemoveStaleTemporaries(const std::string& dir);

}  // namespace sssval
