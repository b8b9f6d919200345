// The page's files (clients/granview/web/*), compiled into granview from a
// header CMake generates at build time: no files to install, nothing fetched.
#pragma once

#include <string_view>

namespace granflow::granview {

struct WebAsset {
  std::string_view path;          ///< URL path, e.g. "/granview.js"
  std::string_view content_type;  ///< e.g. "text/javascript; charset=utf-8"
  std::string_view body;
};

/// The asset served at `path` ("/" is the page), or nullptr.
const WebAsset* find_web_asset(std::string_view path);

}  // namespace granflow::granview
