#include "agent/serve/static_site.h"

#include <fstream>
#include <iterator>
#include <string_view>

#include "config/error.h"

namespace mien::agent::serve {
namespace {

bool allowedSegment(std::string_view segment) {
  if (segment.empty() || segment.front() == '.') return false;
  for (char c : segment) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '-' || c == '_';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

StaticSite::StaticSite(std::filesystem::path root) : root_(std::move(root)) {
  std::error_code error;
  if (!std::filesystem::is_directory(root_, error)) {
    throw InputError(errorText("agent::serve::StaticSite", "web root", "a directory", quote(root_.string())));
  }
}

int StaticSite::get(const std::string& method, const std::string& resource, std::string& body,
                    std::string& content_type) const {
  if (method != "GET" && method != "HEAD") return 405;
  std::string path = resource.substr(0, resource.find_first_of("?#"));
  if (path.empty() || path.front() != '/') return 404;
  if (path.back() == '/') path += "index.html";
  std::filesystem::path file = root_;
  std::size_t at = 1;
  while (at <= path.size()) {
    const std::size_t end = std::min(path.find('/', at), path.size());
    const std::string_view segment(path.data() + at, end - at);
    if (!allowedSegment(segment)) return 404;
    file /= std::string(segment);
    at = end + 1;
  }
  std::ifstream in(file, std::ios::binary);
  std::error_code error;
  if (!in || !std::filesystem::is_regular_file(file, error)) return 404;
  body.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (method == "HEAD") body.clear();
  content_type = contentType(file);
  return 200;
}

std::string contentType(const std::filesystem::path& file) {
  const std::string extension = file.extension().string();
  if (extension == ".html") return "text/html; charset=utf-8";
  if (extension == ".js" || extension == ".mjs") return "text/javascript; charset=utf-8";
  if (extension == ".wasm") return "application/wasm";
  if (extension == ".json") return "application/json";
  if (extension == ".css") return "text/css; charset=utf-8";
  if (extension == ".png") return "image/png";
  if (extension == ".svg") return "image/svg+xml";
  return "application/octet-stream";
}

}  // namespace mien::agent::serve
