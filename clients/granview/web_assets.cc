#include "granview/web_assets.hh"

#include <array>

#include "granview_web_assets.hh"  // generated: granview_web::index_html, granview_js, granview_css

namespace granflow::granview {

namespace {

std::string_view view(const unsigned char* bytes, std::size_t size) {
  return {reinterpret_cast<const char*>(bytes), size};
}

const std::array<WebAsset, 4>& assets() {
  static const std::array<WebAsset, 4> all{{
      {"/", "text/html; charset=utf-8", view(granview_web::index_html, sizeof granview_web::index_html)},
      {"/index.html", "text/html; charset=utf-8", view(granview_web::index_html, sizeof granview_web::index_html)},
      {"/granview.js", "text/javascript; charset=utf-8", view(granview_web::granview_js, sizeof granview_web::granview_js)},
      {"/granview.css", "text/css; charset=utf-8", view(granview_web::granview_css, sizeof granview_web::granview_css)},
  }};
  return all;
}

}  // namespace

const WebAsset* find_web_asset(std::string_view path) {
  for (const auto& asset : assets())
    if (asset.path == path) return &asset;
  return nullptr;
}

}  // namespace granflow::granview
