#pragma once
// The output folder of a command or of a call of the Python module, checked before any work: a
// run that meshes or solves for minutes must not fail at its first write because -o names a file
// or a folder it cannot write.
#include <filesystem>

namespace hymesh {

// InputError naming `dir` when it exists and is not a folder, exists and is not writable, or
// cannot be made because its nearest existing parent is a file or not writable. Creates nothing.
void check_output_folder(const std::filesystem::path& dir);

}  // namespace hymesh
