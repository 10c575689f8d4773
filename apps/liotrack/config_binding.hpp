#pragma once
// Binds configuration structs (the fields() protocol of liotrack/core/config.hpp) to YAML:
// apply a YAML file or `--set key=value` overrides, and dump every key with its default.
// Unknown keys and bad values are errors that name the full key (e.g. "odometry.registration_voxel").

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <concepts>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/core/errors.hpp"
#include "liotrack/geometry/types.hpp"

namespace liotrack::cli {

namespace detail {
// A visitor that does nothing, to detect whether a type has fields().
struct ProbeVisitor {
  template <class... A>
  void operator()(A&&...) {}
};
}  // namespace detail

/// A config error at a known line of a YAML document.
class YamlKeyError : public ConfigError {
 public:
  YamlKeyError(std::string key, const std::string& message, std::size_t line)
      : ConfigError(std::move(key), message), line_(line) {}
  [[nodiscard]] std::size_t line() const { return line_; }

 private:
  std::size_t line_;
};

/// 1-based line of a node (0 when the node was not read from a document).
inline std::size_t node_line(const YAML::Node& n) {
  const auto m = n.Mark();
  return m.line >= 0 ? static_cast<std::size_t>(m.line + 1) : 0;
}

template <class T>
concept HasFields = requires(T& t, detail::ProbeVisitor& v) { t.fields(v); };

std::string join_key(const std::string& prefix, std::string_view name);
/// "unknown value 'x' (expected a|b|c)" (out of line: GCC 12 warns falsely on inlined concatenation).
std::string unknown_value_message(const std::string& value, const std::vector<std::string_view>& options);
/// Closest known key for an "unknown key" message ("" when none is close).
std::string closest_key(const std::string& key, const std::set<std::string>& known);

// ---- YAML scalar conversion -------------------------------------------------------------

template <class T>
T parse_scalar_impl(const YAML::Node& n, const std::string& key);

template <class T>
T parse_scalar(const YAML::Node& n, const std::string& key) {
  try {
    return parse_scalar_impl<T>(n, key);
  } catch (const YamlKeyError&) {
    throw;
  } catch (const ConfigError& e) {
    throw YamlKeyError(key, e.reason(), node_line(n));
  }
}

template <class T>
T parse_scalar_impl(const YAML::Node& n, const std::string& key) {
  try {
    if constexpr (std::is_same_v<T, bool>) {
      return n.as<bool>();
    } else if constexpr (std::is_same_v<T, Vec3>) {
      if (!n.IsSequence() || n.size() != 3) throw ConfigError(key, "expected a list of 3 numbers");
      return Vec3(n[0].as<double>(), n[1].as<double>(), n[2].as<double>());
    } else if constexpr (std::is_same_v<T, std::vector<double>> ||
                         std::is_same_v<T, std::vector<std::string>> ||
                         std::is_same_v<T, std::vector<int>>) {
      if (!n.IsSequence()) throw ConfigError(key, "expected a list");
      return n.as<T>();
    } else if constexpr (std::is_same_v<T, std::size_t> || std::is_same_v<T, int>) {
      // Integers exactly first (a dumped SIZE_MAX, 18446744073709551615, does not survive a
      // double), then through a double for forms such as 20.0 or 1e3.
      if (n.IsScalar()) {
        const std::string& s = n.Scalar();
        using Wide = std::conditional_t<std::is_same_v<T, int>, long long, unsigned long long>;
        Wide w = 0;
        const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), w);
        if (ec == std::errc() && ptr == s.data() + s.size() && !s.empty()) {
          bool fits = w <= static_cast<Wide>(std::numeric_limits<T>::max());
          if constexpr (std::is_signed_v<T>) fits = fits && w >= static_cast<Wide>(std::numeric_limits<T>::min());
          if (!fits) throw ConfigError(key, "'" + s + "' is out of range");
          return static_cast<T>(w);
        }
      }
      const double v = n.as<double>();
      if (v != static_cast<double>(static_cast<long long>(v))) throw ConfigError(key, "expected an integer");
      if (std::is_same_v<T, std::size_t> && v < 0) throw ConfigError(key, "expected a non-negative integer");
      return static_cast<T>(v);
    } else {
      return n.as<T>();
    }
  } catch (const YAML::Exception&) {
    std::ostringstream s;
    s << "cannot read '" << YAML::Dump(n) << "' as " << (std::is_same_v<T, bool> ? "true/false"
         : std::is_floating_point_v<T> ? "a number" : std::is_integral_v<T> ? "an integer" : "the expected type");
    throw ConfigError(key, s.str());
  }
}

template <class T>
YAML::Node to_node(const T& v) {
  if constexpr (std::is_same_v<T, Vec3>) {
    YAML::Node n;
    n.SetStyle(YAML::EmitterStyle::Flow);
    n.push_back(v.x());
    n.push_back(v.y());
    n.push_back(v.z());
    return n;
  } else if constexpr (std::is_same_v<T, std::vector<double>> || std::is_same_v<T, std::vector<std::string>> ||
                       std::is_same_v<T, std::vector<int>>) {
    YAML::Node n(v);
    n.SetStyle(YAML::EmitterStyle::Flow);
    return n;
  } else {
    return YAML::Node(v);
  }
}

// ---- Reading ----------------------------------------------------------------------------

/// Applies a YAML mapping to a config struct through its fields(). Keys not named by fields()
/// throw ConfigError naming them.
class YamlReader {
 public:
  YamlReader(const YAML::Node& node, std::string prefix) : node_(node), prefix_(std::move(prefix)) {}

  template <class T>
  void operator()(const char* name, T& ref, const char* /*doc*/ = "") {
    known_.insert(name);
    const std::string key = join_key(prefix_, name);
    const YAML::Node child = node_[name];
    if (!child) return;
    if constexpr (HasFields<T>) {
      if (!child.IsMap()) throw YamlKeyError(key, "expected a mapping of keys", node_line(child));
      YamlReader r(child, key);
      ref.fields(r);
      r.check_unknown();
    } else {
      ref = parse_scalar<T>(child, key);
    }
  }

  template <class E, std::size_t N>
  void operator()(const char* name, E& ref, const char* /*doc*/, const EnumNames<E, N>& names) {
    known_.insert(name);
    const std::string key = join_key(prefix_, name);
    const YAML::Node child = node_[name];
    if (!child) return;
    const std::string s = parse_scalar<std::string>(child, key);
    for (const auto& [value, n] : names) {
      if (n == s) {
        ref = value;
        return;
      }
    }
    std::vector<std::string_view> options;
    for (const auto& [value, n] : names) options.push_back(n);
    throw YamlKeyError(key, unknown_value_message(s, options), node_line(child));
  }

  void check_unknown() const;

 private:
  const YAML::Node& node_;
  std::string prefix_;
  std::set<std::string> known_;
};

template <class C>
void apply_yaml(C& config, const YAML::Node& root, const std::string& prefix = "") {
  if (!root || root.IsNull()) return;
  if (!root.IsMap()) throw ConfigError(prefix.empty() ? "<root>" : prefix, "expected a mapping of keys");
  YamlReader r(root, prefix);
  config.fields(r);
  r.check_unknown();
}

/// Turns "a.b.c=value" into the YAML mapping {a: {b: {c: value}}} (the value parsed as YAML,
/// so numbers, booleans and [lists] work). Throws ConfigError on a malformed override.
YAML::Node override_to_yaml(const std::string& assignment);

/// Loads a YAML file; errors name the file and line.
YAML::Node load_yaml_file(const std::string& path);

template <class T>
concept HasValidate = requires(const T& t) { t.validate(); };

/// `field` of a validate() error of the struct at key `prefix`, as a full key. Some structs
/// already name their own section ("imu.rate" from the struct at "input.sim.imu"): the
/// section is not repeated.
std::string qualified_field(const std::string& prefix, const std::string& field);

template <class C>
std::optional<std::string> locate_config_error(C& config, const std::string& prefix, const ConfigError& error);

namespace detail {
struct LocateVisitor {
  const std::string& prefix;
  const ConfigError& error;
  std::optional<std::string> found;
  template <class T, class... Rest>
  void operator()(const char* name, T& ref, Rest&&...) {
    if constexpr (HasFields<T>) {
      if (!found) found = locate_config_error(ref, join_key(prefix, name), error);
    }
  }
};
}  // namespace detail

/// The full key of a validate() error of `config` (the struct at key `prefix`): the deepest
/// nested struct whose own validate() raises the same error (field and reason) names it.
/// nullopt when no struct below `prefix` raises it. (A parent validates only the parts it
/// uses, e.g. the input it reads, so the error is matched rather than every part validated.)
template <class C>
std::optional<std::string> locate_config_error(C& config, const std::string& prefix, const ConfigError& error) {
  detail::LocateVisitor v{prefix, error, std::nullopt};
  config.fields(v);
  if (v.found) return v.found;
  if constexpr (HasValidate<C>) {
    if (!prefix.empty()) {
      try {
        config.validate();
      } catch (const ConfigError& e) {
        if (e.field() == error.field() && e.reason() == error.reason()) return qualified_field(prefix, e.field());
      } catch (...) {  // another part's own trouble: not the error looked for
      }
    }
  }
  return std::nullopt;
}

/// config.validate(), with the error's field as a full key ("odometry.imu.gyro_noise: must be
/// > 0", not "gyro_noise: ...").
template <class C>
void validate_with_full_keys(C& config) {
  try {
    config.validate();
  } catch (const ConfigError& e) {
    const std::optional<std::string> key = locate_config_error(config, "", e);
    if (!key) throw;
    throw ConfigError(*key, e.reason());
  }
}

/// Applies --config files (in order) and then --set overrides (in order), then validates
/// (validate_with_full_keys: errors name the full key).
template <class C>
void load_config(C& config, const std::vector<std::string>& files, const std::vector<std::string>& sets) {
  for (const auto& f : files) {
    const YAML::Node n = load_yaml_file(f);
    try {
      apply_yaml(config, n);
    } catch (const YamlKeyError& e) {
      throw InputError(f, e.line(), e.what());
    } catch (const ConfigError& e) {
      throw InputError(f, e.what());
    }
  }
  for (const auto& s : sets) apply_yaml(config, override_to_yaml(s));
  validate_with_full_keys(config);
}

// ---- Writing ----------------------------------------------------------------------------

/// Dumps a config struct as YAML with each field's documentation as a comment.
class YamlWriter {
 public:
  explicit YamlWriter(YAML::Emitter& out) : out_(out) {}

  template <class T>
  void operator()(const char* name, T& ref, const char* doc = "") {
    out_ << YAML::Key << name << YAML::Value;
    if constexpr (HasFields<T>) {
      if (doc && *doc) out_ << YAML::Comment(doc);
      out_ << YAML::BeginMap;
      ref.fields(*this);
      out_ << YAML::EndMap;
    } else {
      out_ << to_node(ref);
      if (doc && *doc) out_ << YAML::Comment(doc);
    }
  }

  template <class E, std::size_t N>
  void operator()(const char* name, E& ref, const char* doc, const EnumNames<E, N>& names) {
    std::string s = "?";
    for (const auto& [value, n] : names) {
      if (value == ref) s = std::string(n);
    }
    out_ << YAML::Key << name << YAML::Value << s;
    if (doc && *doc) out_ << YAML::Comment(doc);
  }

 private:
  YAML::Emitter& out_;
};

template <class C>
std::string dump_yaml(C config) {
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << YAML::BeginMap;
  YamlWriter w(out);
  config.fields(w);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace liotrack::cli
