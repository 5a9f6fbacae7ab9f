#pragma once
/// \file
/// replace_file: writes a whole file so that a failure never costs the user the file that was
/// there. A regular file (or a new one) is written beside its target under a hidden temporary
/// name and renamed over it (same folder, same file system: atomic), keeping the old file's
/// permissions; a write that fails part way (a full disk) leaves the earlier file as it was and
/// removes the temporary. Anything else (/dev/stdout, a pipe, /dev/full) and a symbolic link
/// (whose target is the file meant: /dev/stdout is one) is written directly, in place.
/// Used for every result written in one piece: gait files, JUnit reports, plots.
///
///   replace_file("gait.json", text);  // throws std::runtime_error "<path>: write failed: ..."

#include <string>
#include <string_view>

namespace anguilla::model {

/// Throws std::runtime_error "<path>: write failed: <why>"; on failure an earlier regular
/// file at `path` is unchanged ("(the file is as it was)" says so).
void replace_file(const std::string& path, std::string_view bytes);
/// The same, returning why it failed ("" on success), for callers that word the error.
std::string try_replace_file(const std::string& path, std::string_view bytes);

}  // namespace anguilla::model
