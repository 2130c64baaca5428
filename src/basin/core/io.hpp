// basin/core/io.hpp — whole-file reads and all-or-nothing writes.
//
// Every output file basin writes goes through write_file_atomic: the content is written
// to a temporary file in the same directory, flushed, and renamed over the target, so a
// reader sees either the old file or the complete new one, never half of it.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

namespace basin {

/// Reads a whole file; throws FileError if it is missing or unreadable.
std::string read_file(const std::string& path);

/// Writes `content` to `path` atomically (temporary file + rename). Throws FileError.
void write_file_atomic(const std::string& path, const std::string& content);

/// Same, streaming: `writer` fills the stream; if it throws, nothing is left behind.
void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& writer);

/// Lower-case extension with the dot (".pcd"), or "" if none.
std::string file_extension(const std::string& path);

}  // namespace basin

namespace basin {
/// The folder of basin's shipped data (hands/, demos/, ...): $BASIN_DATA_DIR if set, else
/// the installed share/basin beside the executable, else the source tree's data/.
std::string data_dir();
/// data_dir() + "/" + relative.
std::string data_path(const std::string& relative);
}  // namespace basin
