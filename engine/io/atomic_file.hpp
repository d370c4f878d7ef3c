#pragma once
// Atomic file output: everything is written to a temporary file next to the target
// (`path + ".tmp." + pid`), flushed to disk and then renamed onto the target, so a reader
// (ParaView polling a series, a restart after a crash) sees either the old file or the
// complete new one, never a half-written one.
#include <functional>
#include <string>
#include <string_view>

namespace talus {

// The temporary path used for `path` by this process.
std::string atomic_temp_path(const std::string& path);

// Calls `write(tmp)`, which must create and close the file at `tmp` (for example an HDF5
// file), then renames it onto `path`. On any failure (an exception from `write`, a failed
// flush or rename) the temporary file is removed and a talus::Error naming `path` and the
// reason is thrown.
void write_atomically(const std::string& path,
                      const std::function<void(const std::string& tmp)>& write);

// Writes `text` to `path` atomically.
void write_text_atomically(const std::string& path, std::string_view text);

}  // namespace talus
