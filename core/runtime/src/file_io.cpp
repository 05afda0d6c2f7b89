#include "standee/runtime/file_io.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace standee {
namespace {

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};

template <class Container>
Expected<Container> readWhole(const std::filesystem::path& path, std::uint64_t maxBytes) {
  const std::string name = displayPath(path);
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return Error{name, "", "file not found"};
  if (std::filesystem::is_directory(status)) return Error{name, "", "is a folder, expected a file"};
  if (!std::filesystem::is_regular_file(status)) return Error{name, "", "is not a regular file"};
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) return Error{name, "", "cannot read the file size: " + ec.message()};
  if (size > maxBytes) {
    return Error{name, "", "file is " + std::to_string(size) + " bytes, over the limit of " + std::to_string(maxBytes)};
  }
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) return Error{name, "", std::string("cannot open: ") + std::strerror(errno)};
  Container data(static_cast<std::size_t>(size), {});
  // Read one byte past the expected size so a file that grew since stat() is caught too.
  const std::size_t got = data.empty() ? 0 : std::fread(data.data(), 1, data.size(), file.get());
  if (got != data.size()) return Error{name, "", "read failed (file truncated while reading?)"};
  if (std::fgetc(file.get()) != EOF) return Error{name, "", "file changed while it was being read"};
  if (std::ferror(file.get())) return Error{name, "", std::string("read error: ") + std::strerror(errno)};
  return data;
}

}  // namespace

std::string displayPath(const std::filesystem::path& path) { return path.generic_string(); }

Expected<std::vector<std::uint8_t>> readFileBytes(const std::filesystem::path& path, std::uint64_t maxBytes) {
  return readWhole<std::vector<std::uint8_t>>(path, maxBytes);
}

Expected<std::string> readFileText(const std::filesystem::path& path, std::uint64_t maxBytes) {
  return readWhole<std::string>(path, maxBytes);
}

}  // namespace standee
