# Writes OUTPUT, a C++ header with each of INPUTS (a ;-list of files) as a
# byte array named after the file (index.html -> granview_web::index_html).
# Run at build time (cmake -P) whenever a web file changes.
set(text "// Generated from clients/granview/web by embed_web_assets.cmake: do not edit.\n#pragma once\n\nnamespace granview_web {\n")
foreach(input IN LISTS INPUTS)
  get_filename_component(name "${input}" NAME)
  string(MAKE_C_IDENTIFIER "${name}" id)
  file(READ "${input}" hex HEX)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
  string(APPEND text "inline constexpr unsigned char ${id}[] = {${bytes}};\n")
endforeach()
string(APPEND text "}  // namespace granview_web\n")
file(WRITE "${OUTPUT}.tmp" "${text}")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")
