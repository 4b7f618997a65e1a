// The case-file schema: every key of a sidelaunch case (thesis Appendix A, Tables A.1/A.2 and
// Figure A.2, plus fluid, grid, numerics and output), declared once with its type, unit, default,
// allowed range or choices and a one-line description (DESIGN.md "Input and output").
#pragma once
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace sl::config {

class Case;

enum class Type : std::uint8_t {
  Float,       // TOML float (an integer literal is accepted and converted)
  Int,         // TOML integer
  Bool,        // TOML boolean
  String,      // free text
  Enum,        // one of `choices`
  FloatList,   // array of floats; `width` > 0 fixes its length
  VecList,     // array of arrays of `width` floats (points, boxes)
  EnumList,    // array of strings, each one of `choices`
};

// A resolved value. FloatList → vector<double>; VecList → vector<vector<double>>;
// EnumList → vector<string>.
using Value = std::variant<double, std::int64_t, bool, std::string, std::vector<double>,
                           std::vector<std::vector<double>>, std::vector<std::string>>;

// A closed or open numeric interval applying to Float, Int, and to every element of lists.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string describe() const;  // e.g. "(0, inf)", "[0, 1]"
};

// A default computed from other keys (after all given keys are known), e.g. Z0 = KG + h_s.
using DeriveFn = Value (*)(const Case&);

// The run models (run.model) a key acts in, as a bitmask: a key the user gives that does not
// act in the chosen model draws a warning ("fluid.nu has no effect with run.model = ...").
enum ModelMask : std::uint8_t {
  kHydrostatic = 1,  // the launch model with hydrostatic water forces (app/model_hydrostatic.cpp)
  kFluid = 2,        // the flow solver, hull held at its start pose (app/model_flow.cpp)
  kCoupled = 4,      // the flow and the launch model together (app/model_coupled.cpp)
  kForced = 8,       // the flow solver, hull moving on a prescribed path ([forced], motion/forced_motion.hpp)
  kAllModels = kHydrostatic | kFluid | kCoupled | kForced,
  kRunnableModels = kHydrostatic | kFluid | kForced | kCoupled,  // the models this version runs
};
// The bit of a run.model choice ("hydrostatic" -> kHydrostatic); 0 for an unknown name.
std::uint8_t model_bit(std::string_view model);

struct KeyDecl {
  std::string_view key;   // "section.name"
  Type type;
  std::string_view unit;  // SI unit, "1" for dimensionless, "" for non-numeric
  Value dflt;             // literal default (ignored when `derive` is set)
  Range range;
  std::vector<std::string_view> choices;  // Enum / EnumList
  std::string_view help;                  // one line
  DeriveFn derive = nullptr;              // derived default
  std::string_view derive_text = {};      // how it is derived, for the docs and canonical text
  int width = 0;                          // FloatList fixed length / VecList row length
  std::uint8_t models = kAllModels;       // the run models it acts in (ModelMask bits)
  std::string_view section() const { return key.substr(0, key.find('.')); }
  std::string_view name() const { return key.substr(key.find('.') + 1); }
};

// The hull's upright floating draft at vessel.m in still water (m): m/(rho l_v b_v) for a box; the
// hull's own for the wigley, barge and ship forms (an offsets table or a mesh is read only later,
// by the checks: the box's draft stands in).
double floating_draft(const Case& c);

// The table, in canonical order (sections in order of first appearance).
const std::vector<KeyDecl>& schema();
const KeyDecl* find_decl(std::string_view key);
// (alias "section.word", key) pairs: descriptive names for did-you-mean hints only.
const std::vector<std::pair<std::string_view, std::string_view>>& key_aliases();
std::vector<std::string_view> sections();
std::string_view type_name(Type t);

// Optimal-string-alignment edit distance (adjacent transpositions count 1), for did-you-mean.
int edit_distance(std::string_view a, std::string_view b);
// The closest of `candidates` to `word`, or "" if none is close enough to be a useful hint.
std::string closest(std::string_view word, const std::vector<std::string_view>& candidates);

// A human-readable listing of the whole schema (`sidelaunch keys`).
std::string schema_reference();

}  // namespace sl::config
