// Output files that appear whole or not at all.
#pragma once

#include <functional>
#include <string>

namespace banet::stereo {

// Calls `write(file)` to write the output meant for `path` at `file`: a fresh name in
// path's folder that keeps path's extension (OpenCV picks its encoder from it), renamed
// over `path` once `write` has returned (rename is atomic within a folder). If `write`
// throws, the temporary is removed and the exception goes on: a failed write (disk full)
// leaves no partial file, and a `path` of an earlier run as it was. A symbolic link is
// followed (its target is replaced); a `path` that exists and is not a regular file
// (/dev/null, a FIFO) is written directly. Throws ToolError(kExitInput) if the rename fails.
void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write);

}  // namespace banet::stereo
