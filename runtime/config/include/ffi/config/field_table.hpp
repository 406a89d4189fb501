#pragma once
// One table per configuration struct: for every parameter its YAML key, the struct member, unit, valid
// range and meaning. The YAML reader, the writer, range validation and the documentation rows are all
// derived from the table, so the four can never disagree (there is no second list to keep in sync).
//
//   const FieldTable<GridConfig> kGrid{
//     {"cell_m", &GridConfig::cell_m, "m", 0.01, 1.0, "grid cell"}, ...};
//   readFields(section, config.grid, kGrid);          // YAML -> struct, unknown keys refused by finish()
//   validateFields(config.grid, kGrid, "repeat.grid"); // throws ConfigError naming key, value and range
//   writeFields(node, config.grid, kGrid);            // struct -> YAML
//   markdownRows(RepeatConfig{}.grid, kGrid, "repeat.grid");  // the rows of docs/configuration.md

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "ffi/config/yaml_section.hpp"

namespace ffi::config {

template <class S>
struct Field {
  std::string key;                                            // YAML key within the section
  std::variant<double S::*, int S::*, bool S::*> member;      // where the value lives
  std::string unit;                                           // "m", "s", "rad/s", "" for none
  double min = 0.0, max = 0.0;                                // valid range, inclusive (numbers only)
  std::string doc;                                            // meaning, one sentence for people
};

template <class S>
using FieldTable = std::vector<Field<S>>;

template <class S>
void readFields(YamlSection& section, S& value, const FieldTable<S>& table) {
  for (const Field<S>& f : table) {
    std::visit([&](auto member) { section.read(f.key, value.*member); }, f.member);
  }
}

template <class S>
void writeFields(YAML::Node node, const S& value, const FieldTable<S>& table) {
  for (const Field<S>& f : table) {
    std::visit(
        [&](auto member) {
          using T = std::remove_cvref_t<decltype(value.*member)>;
          if constexpr (std::is_same_v<T, double>) {
            node[f.key] = shortDecimal(value.*member);  // 0.05, not 0.05000000000000000277
          } else {
            node[f.key] = value.*member;
          }
        },
        f.member);
  }
}

// "[0.01, 1] m"; empty for booleans.
template <class S>
std::string rangeText(const Field<S>& f) {
  if (std::holds_alternative<bool S::*>(f.member)) return "";
  std::ostringstream out;  // (streams, not operator+: GCC 12 warns falsely on "literal" + string here)
  out << "[" << shortDecimal(f.min) << ", " << shortDecimal(f.max) << "]";
  if (!f.unit.empty()) out << " " << f.unit;
  return out.str();
}

// Throws ConfigError for the first value outside its range (NaN and infinities are outside every
// range): "repeat.grid.cell_m = 0 is outside [0.01, 1] m (grid cell)".
template <class S>
void validateFields(const S& value, const FieldTable<S>& table, const std::string& prefix) {
  for (const Field<S>& f : table) {
    if (std::holds_alternative<bool S::*>(f.member)) continue;
    const double v = std::visit([&](auto member) { return static_cast<double>(value.*member); }, f.member);
    if (!(std::isfinite(v) && v >= f.min && v <= f.max)) {
      std::ostringstream what;
      what << prefix << "." << f.key << " = " << shortDecimal(v) << " is outside " << rangeText(f) << " (" << f.doc
           << "); set it within the range in the configuration file";
      throw ConfigError(what.str());
    }
  }
}

// One Markdown table row per field: | `prefix.key` | default | unit | range | meaning |
template <class S>
std::string markdownRows(const S& defaults, const FieldTable<S>& table, const std::string& prefix) {
  std::ostringstream out;
  for (const Field<S>& f : table) {
    std::string value = std::visit(
        [&](auto member) -> std::string {
          using T = std::remove_cvref_t<decltype(defaults.*member)>;
          if constexpr (std::is_same_v<T, bool>) {
            return defaults.*member ? "true" : "false";
          } else {
            return shortDecimal(static_cast<double>(defaults.*member));
          }
        },
        f.member);
    out << "| `" << prefix << "." << f.key << "` | " << value << " | " << f.unit << " | ";
    if (!std::holds_alternative<bool S::*>(f.member)) out << "[" << shortDecimal(f.min) << ", " << shortDecimal(f.max) << "]";
    out << " | " << f.doc << " |\n";
  }
  return out.str();
}

}  // namespace ffi::config
