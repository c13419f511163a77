// Shared by the report's sources; not part of the public interface.
#pragma once

#include <string>

namespace evogait::report_internal {

// Writes through a temporary file beside `path` and renames it into place. Throws
// std::invalid_argument naming the file.
void WriteAtomically(const std::string& path, const std::string& content);

}  // namespace evogait::report_internal
