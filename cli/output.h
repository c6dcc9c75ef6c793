#pragma once
// Output files of the sssval command line: provenance lines and atomic writes
// (docs/design.md#file-contracts: every output carries the program version and git revision; never
// a half-written file).

#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace sssval::cli {

/// \brief Writes "# key: value" (one line; newlines in value become spaces).
void WriteProvenanceLine(std::ostream& out, std::string_view key, std::string_view value);

/// \brief The lines every output starts with: program, subcommand, version, git revision.
void WriteProgramProvenance(std::ostream& out, std::string_view subcommand);

/// \brief Writes content to a temporary file beside path, then renames it over path
///        (core/atomic_file.h), so a reader sees the old file or the new one, never a part.
/// \param option the option that named the file, for the message
/// \throws UsageError "--out 'path': cannot write: reason" when the file cannot be written (the
///         temporary file is removed)
void WriteFileAtomically(std::string_view option, const std::string& path,
                         const std::string& content);

/// An output directory checked before any work (issue 14, point 6): created with its missing
/// parents and proven writable by writing and removing a probe file, so a bad location is
/// exit status 2 up front instead of a lost run. The directories it created are removed again
/// (only if still empty) when it is destroyed without Keep(): a failed run leaves no empty
/// directories behind.
class OutputDirectory {
  public:
    /// \throws UsageError "OPTION 'DIR': cannot create the directory: reason",
    ///         "... not a directory" or "... the directory is not writable"
    OutputDirectory(std::string_view option, const std::string& dir);
    ~OutputDirectory();
    OutputDirectory(const OutputDirectory&) = delete;
    OutputDirectory& operator=(const OutputDirectory&) = delete;

    /// \brief The run succeeded (or wrote something): keep the directories.
    void Keep() { kept_ = true; }
    /// \brief Removes the directories created, if empty (also done by the destructor).
    void RemoveCreated();

  private:
    std::vector<std::filesystem::path> created_;  ///< deepest first
    bool kept_ = false;
};

/// \brief Checks before any work that a file can be written at path: its directory exists and
///        is writable (a probe file), and path is not a directory.
/// \throws UsageError naming the option
void CheckOutputFile(std::string_view option, const std::string& path);

}  // namespace sssval::cli
