// h5_contents: every dataset and attribute of an HDF5 file as raw bytes (in
// the file's own types, no conversion), for bitwise comparisons of two files
// (checkpoints of two runs). Variable-length strings are read as text.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

namespace granflow::test {

/// "path" (a dataset) or "path@name" (an attribute; "/@name" for the root's)
/// -> raw bytes. Attributes named in `skip` (e.g. a creation time) are left out.
/// Throws std::runtime_error if the file cannot be read.
std::map<std::string, std::vector<unsigned char>> h5_contents(const std::string& path,
                                                              const std::set<std::string>& skip = {});

}  // namespace granflow::test
