// The files `mien serve --web DIR` answers plain HTTP GET with, on the WebSocket's own port: the
// demo page, the client library, the wasm module and the faces (web/README.md, web/stage-site).
//
// A request maps to a file under the root: the path without its query, "/" and any path ending in
// "/" to its index.html. Only GET and HEAD; only names of letters, digits, '.', '-', '_' in
// segments that do not start with '.' (so no "..", no hidden files, no escape from the root); the
// file is read per request (the site is small and may be rebuilt while the server runs).
// Plain HTTP is answered without the server's token (a browser cannot send one with a page load):
// the folder is public, like the page, library, wasm module and faces it is meant for.
#pragma once

#include <filesystem>
#include <string>

namespace mien::agent::serve {

class StaticSite {
 public:
  // Throws InputError when `root` is not a directory.
  explicit StaticSite(std::filesystem::path root);

  // The status (200; 404 not found or not allowed; 405 another method) with the file in `body`
  // and its type in `content_type` (by extension: .html, .js/.mjs, .wasm, .json, .css, .png,
  // .svg, else application/octet-stream).
  int get(const std::string& method, const std::string& resource, std::string& body,
          std::string& content_type) const;

  const std::filesystem::path& root() const { return root_; }

 private:
  std::filesystem::path root_;
};

// The content type of a file name, by its extension.
std::string contentType(const std::filesystem::path& file);

}  // namespace mien::agent::serve
