#include "cli/output.h"

#include <stdexcept>
#include <system_error>

#include "cli/parse.h"
#include "cli/subcommands.h"
#include "core/atomic_file.h"
#include "sssval/version.h"

namespace sssval::cli {

void WriteProvenanceLine(std::ostream& out, std::string_view key, std::string_view value) {
    out << "# " << key << ": ";
    for (char c : value) out << (c == '\n' || c == '\r' ? ' ' : c);
    out << '\n';
}

void WriteProgramProvenance(std::ostream& out, std::string_view subcommand) {
    WriteProvenanceLine(out, "program", "sssval " + std::string(subcommand));
    WriteProvenanceLine(out, "version", kVersion);
    WriteProvenanceLine(out, "git", kGitRevision);
}

void WriteFileAtomically(std::string_view option, const std::string& path,
                         const std::string& content) {
    try {
        sssval::WriteFileAtomically(path, content);
    } catch (const std::runtime_error& e) {
        // An unwritable output is bad input (exit status 2), named by its option.
        throw UsageError(DescribeBadValue(option, path, e.what()));
    }
}

namespace {

namespace fs = std::filesystem;

// Whether a file can be created in dir: writes and removes a probe (access(2) would answer
// for the real user id and says yes to root on a read-only bind mount).
bool CanWriteIn(const fs::path& dir) {
    const std::string probe = (dir / ".sssval-write-probe").string();
    try {
        sssval::WriteFileAtomically(probe, "");
    } catch (const std::runtime_error&) {
        return false;
    }
    std::error_code ignored;
    fs::remove(probe, ignored);
    return true;
}

}  // namespace

OutputDirectory::OutputDirectory(std::string_view option, const std::string& dir) {
    std::error_code ec;
    for (fs::path p = fs::path(dir).lexically_normal(); !p.empty() && !fs::exists(p, ec);
         p = p.parent_path()) {
        created_.push_back(p);
        if (p == p.parent_path()) break;
    }
    auto fail = [&](const std::string& reason) {
        RemoveCreated();
        throw UsageError(DescribeBadValue(option, dir, reason));
    };
    fs::create_directories(dir, ec);
    if (ec) fail("cannot create the directory: " + ec.message());
    if (!fs::is_directory(dir, ec)) fail("not a directory");
    if (!CanWriteIn(dir)) fail("the directory is not writable");
}

OutputDirectory::~OutputDirectory() {
    if (!kept_) RemoveCreated();
}

void OutputDirectory::RemoveCreated() {
    std::error_code ec;
    for (const fs::path& p : created_) fs::remove(p, ec);  // fails (and stops) on non-empty
    created_.clear();
}

void CheckOutputFile(std::string_view option, const std::string& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec))
        throw UsageError(DescribeBadValue(option, path, "is a directory"));
    const fs::path parent = fs::absolute(path, ec).parent_path();
    if (!fs::is_directory(parent, ec))
        throw UsageError(DescribeBadValue(option, path, "its directory does not exist"));
    if (!CanWriteIn(parent))
        throw UsageError(DescribeBadValue(option, path, "its directory is not writable"));
}

}  // namespace sssval::cli
