// Writing a file so that it is never seen half-written.
#pragma once

#include <filesystem>
#include <functional>

namespace caustic {

// Calls write(temporary) to write a new file in path's directory, flushes it to the disk and
// renames it to `path`. A reader, a second render writing the same path, a signal, a crash
// or a full disk leave either the old file at `path` or the new one, never part of one; on
// failure the temporary file is removed and the exception passes on. If `path` is a
// symbolic link, the file it points to is replaced.
void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& temporary)>& write);

}  // namespace caustic
