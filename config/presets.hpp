// Built-in case files: Van Hooren's model experiments 1a-12a (box) and 1b-16b (Flynderborg)
// of the thesis Appendix A, embedded at build time from config/presets/*.toml.
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace sl::config {

struct Preset {
  std::string_view name;  // "2a"
  std::string_view text;  // the TOML case file
};

// Every preset, ordered by case number then letter (1a, 1b, 2a, ...).
const std::vector<Preset>& presets();
const Preset* find_preset(std::string_view name);
// The first comment line of a preset (its one-line description).
std::string preset_title(const Preset& p);

}  // namespace sl::config
