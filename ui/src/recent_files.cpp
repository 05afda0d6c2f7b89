#include "recent_files.h"

#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "standee/authoring/document/atomic_file.h"
#include "standee/runtime/file_io.h"

namespace standee::ui {
namespace {

std::filesystem::path xdgFolder(const char* variable, const char* fallback) {
  if (const char* value = std::getenv(variable); value && *value) return std::filesystem::path(value) / "standee";
  const char* home = std::getenv("HOME");
  return std::filesystem::path(home && *home ? home : "/tmp") / fallback / "standee";
}

constexpr std::size_t kMaxRecent = 10;

}  // namespace

std::filesystem::path configFolder() { return xdgFolder("XDG_CONFIG_HOME", ".config"); }
std::filesystem::path stateFolder() { return xdgFolder("XDG_STATE_HOME", ".local/state"); }

std::vector<std::filesystem::path> loadRecentFiles() {
  std::vector<std::filesystem::path> out;
  auto text = readFileText(configFolder() / "recent.json", 1 << 20);
  if (!text) return out;
  const auto json = nlohmann::json::parse(*text, nullptr, false);
  if (!json.is_array()) return out;
  for (const auto& entry : json) {
    if (!entry.is_string()) continue;
    std::filesystem::path path = entry.get<std::string>();
    std::error_code ec;
    if (std::filesystem::exists(path, ec) && out.size() < kMaxRecent) out.push_back(path);
  }
  return out;
}

void rememberRecentFile(const std::filesystem::path& path) {
  std::error_code ec;
  const auto absolute = std::filesystem::absolute(path, ec);
  auto recent = loadRecentFiles();
  recent.erase(std::remove(recent.begin(), recent.end(), absolute), recent.end());
  recent.insert(recent.begin(), absolute);
  if (recent.size() > kMaxRecent) recent.resize(kMaxRecent);
  nlohmann::json json = nlohmann::json::array();
  for (const auto& p : recent) json.push_back(p.string());
  std::filesystem::create_directories(configFolder(), ec);
  (void)authoring::writeFileAtomic(configFolder() / "recent.json", json.dump(2) + "\n");
}

}  // namespace standee::ui
