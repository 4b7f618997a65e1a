// Built-in presets (Van Hooren's cases, thesis Appendix A): lookup and ordering of the case
// files that CMake embeds from config/presets/*.toml into presets_embedded.cpp.
#include "config/presets.hpp"

#include <algorithm>
#include <cstdlib>

namespace sl::config {
namespace detail {
// Defined in the generated presets_embedded.cpp (see config/CMakeLists.txt).
extern const Preset kEmbeddedPresets[];
extern const int kEmbeddedPresetCount;
}  // namespace detail

namespace {
// "12b" -> (12, "b"); names without a leading number sort after the numbered ones.
std::pair<long, std::string_view> sort_key(std::string_view n) {
  std::size_t k = 0;
  long num = 0;
  while (k < n.size() && n[k] >= '0' && n[k] <= '9') num = num * 10 + (n[k++] - '0');
  return {k == 0 ? 1L << 30 : num, n.substr(k)};
}
}  // namespace

const std::vector<Preset>& presets() {
  static const std::vector<Preset> all = [] {
    std::vector<Preset> v(detail::kEmbeddedPresets, detail::kEmbeddedPresets + detail::kEmbeddedPresetCount);
    std::sort(v.begin(), v.end(), [](const Preset& a, const Preset& b) { return sort_key(a.name) < sort_key(b.name); });
    return v;
  }();
  return all;
}

const Preset* find_preset(std::string_view name) {
  for (const auto& p : presets())
    if (p.name == name) return &p;
  return nullptr;
}

std::string preset_title(const Preset& p) {
  std::string_view t = p.text;
  while (!t.empty()) {
    const auto e = t.find('\n');
    std::string_view line = t.substr(0, e);
    if (line.rfind("#", 0) == 0) {
      line.remove_prefix(1);
      while (!line.empty() && line.front() == ' ') line.remove_prefix(1);
      return std::string(line);
    }
    if (e == std::string_view::npos) break;
    t.remove_prefix(e + 1);
  }
  return std::string();
}

}  // namespace sl::config
