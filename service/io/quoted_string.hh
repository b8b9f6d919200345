// quoted_string: a string as a double-quoted literal that is valid both as a
// JSON string and as a TOML basic string: ", \ and the control characters
// escaped (\n \r \t \b \f, the rest and DEL as \u00XX), UTF-8 passed through.
#pragma once

#include <string>
#include <string_view>

namespace granflow {

std::string quoted_string(std::string_view s);

}  // namespace granflow
