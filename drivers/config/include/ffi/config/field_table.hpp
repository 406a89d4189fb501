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
//
// Members are numbers (double, float, int: range-checked), bool, std::string (free text: paths) or an
// enum named by a table of its spellings (enumMember(&S::fit, kFits): the reader refuses any other).

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "ffi/config/yaml_section.hpp"

namespace ffi::config {

// An enum member with its YAML spellings, type-erased so that one table holds enums of several types.
template <class S>
struct EnumMember {
  std::function<void(YamlSection&, const std::string&, S&)> read;
  std::function<std::string(const S&)> name;
  std::string choices;  // "`a`, `b`, `c`" for the documentation
};

template <class S, class E>
EnumMember<S> enumMember(E S::*member, const std::map<std::string, E>& names) {
  std::string choices;
  for (const auto& [name, value] : names) choices += (choices.empty() ? "`" : ", `") + name + "`";
  return {[member, names](YamlSection& section, const std::string& key, S& value) { section.readEnum(key, value.*member, names); },
          [member, names](const S& value) { return enumName(value.*member, names); }, choices};
}

template <class S>
struct Field {
  std::string key;                                            // YAML key within the section
  std::variant<double S::*, float S::*, int S::*, bool S::*, std::string S::*, EnumMember<S>> member;  // where the value lives
  std::string unit;                                           // "m", "s", "rad/s", "" for none
  double min = 0.0, max = 0.0;                                // valid range, inclusive (numbers only)
  std::string doc;                                            // meaning, one sentence for people
};

template <class S>
using FieldTable = std::vector<Field<S>>;

template <class S>
bool isNumber(const Field<S>& f) {
  return std::holds_alternative<double S::*>(f.member) || std::holds_alternative<float S::*>(f.member) || std::holds_alternative<int S::*>(f.member);
}

template <class S>
void readFields(YamlSection& section, S& value, const FieldTable<S>& table) {
  for (const Field<S>& f : table) {
    std::visit(
        [&](const auto& member) {
          if constexpr (std::is_same_v<std::remove_cvref_t<decltype(member)>, EnumMember<S>>) {
            member.read(section, f.key, value);
          } else {
            section.read(f.key, value.*member);
          }
        },
        f.member);
  }
}

template <class S>
void writeFields(YAML::Node node, const S& value, const FieldTable<S>& table) {
  for (const Field<S>& f : table) {
    std::visit(
        [&](const auto& member) {
          if constexpr (std::is_same_v<std::remove_cvref_t<decltype(member)>, EnumMember<S>>) {
            node[f.key] = member.name(value);
          } else {
            using T = std::remove_cvref_t<decltype(value.*member)>;
            if constexpr (std::is_same_v<T, double> || std::is_same_v<T, float>) {
              node[f.key] = shortDecimal(static_cast<double>(value.*member));  // 0.05, not 0.05000000000000000277
            } else {
              node[f.key] = value.*member;
            }
          }
        },
        f.member);
  }
}

// "[0.01, 1] m"; empty for booleans and text; the spellings of an enum.
template <class S>
std::string rangeText(const Field<S>& f) {
  if (const auto* e = std::get_if<EnumMember<S>>(&f.member)) return e->choices;
  if (!isNumber(f)) return "";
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
    if (!isNumber(f)) continue;  // enums are checked when read; booleans and text have no range
    double v = 0.0;
    if (const auto* d = std::get_if<double S::*>(&f.member)) v = value.**d;
    if (const auto* x = std::get_if<float S::*>(&f.member)) v = static_cast<double>(value.**x);
    if (const auto* i = std::get_if<int S::*>(&f.member)) v = static_cast<double>(value.**i);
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
        [&](const auto& member) -> std::string {
          if constexpr (std::is_same_v<std::remove_cvref_t<decltype(member)>, EnumMember<S>>) {
            return member.name(defaults);
          } else {
            using T = std::remove_cvref_t<decltype(defaults.*member)>;
            if constexpr (std::is_same_v<T, bool>) {
              return defaults.*member ? "true" : "false";
            } else if constexpr (std::is_same_v<T, std::string>) {
              return "\"" + defaults.*member + "\"";
            } else {
              return shortDecimal(static_cast<double>(defaults.*member));
            }
          }
        },
        f.member);
    out << "| `" << prefix << "." << f.key << "` | " << value << " | " << f.unit << " | ";
    if (isNumber(f)) {
      out << "[" << shortDecimal(f.min) << ", " << shortDecimal(f.max) << "]";
    } else if (const auto* e = std::get_if<EnumMember<S>>(&f.member)) {
      out << e->choices;
    }
    out << " | " << f.doc << " |\n";
  }
  return out.str();
}

}  // namespace ffi::config
