#include "config_binding.hpp"

#include <algorithm>
#include <filesystem>
#include <map>

namespace liotrack::cli {

std::string join_key(const std::string& prefix, std::string_view name) {
  return prefix.empty() ? std::string(name) : prefix + "." + std::string(name);
}

std::string qualified_field(const std::string& prefix, const std::string& field) {
  if (field.empty()) return prefix;
  const std::size_t dot = prefix.rfind('.');
  const std::string section = dot == std::string::npos ? prefix : prefix.substr(dot + 1);
  if (field.starts_with(section + ".")) {
    return dot == std::string::npos ? field : prefix.substr(0, dot) + "." + field;
  }
  return join_key(prefix, field);
}

std::string unknown_value_message(const std::string& value, const std::vector<std::string_view>& options) {
  std::string msg = "unknown value '";
  msg += value;
  msg += "' (expected ";
  for (std::size_t i = 0; i < options.size(); ++i) {
    if (i) msg += '|';
    msg += options[i];
  }
  msg += ')';
  return msg;
}

namespace {
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

std::string closest_key(const std::string& key, const std::set<std::string>& known) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(3, key.size() / 3) + 1;
  for (const auto& k : known) {
    const std::size_t d = edit_distance(key, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

void YamlReader::check_unknown() const {
  // yaml-cpp keeps a key given twice in one mapping and reads the first: the second would be
  // ignored without a word.
  std::map<std::string, std::size_t> seen;  // key -> line
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    const std::size_t line = node_line(kv.first);
    if (const auto [it, fresh] = seen.emplace(k, line); !fresh) {
      throw YamlKeyError(join_key(prefix_, k), "given twice in one mapping (first on line " + std::to_string(it->second) + ")",
                         line);
    }
    if (known_.count(k)) continue;
    std::string msg = "unknown key";
    const std::string near = closest_key(k, known_);
    if (!near.empty()) msg += " (did you mean '" + join_key(prefix_, near) + "'?)";
    throw YamlKeyError(join_key(prefix_, k), msg, node_line(kv.first));
  }
}

YAML::Node override_to_yaml(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError(assignment, "an override must look like key=value (e.g. odometry.registration_voxel=1.0)");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  YAML::Node leaf;
  try {
    leaf = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw ConfigError(key, "cannot parse value '" + value + "': " + e.msg);
  }
  if (value.empty()) leaf = YAML::Node(std::string());
  // Build the nesting from the innermost key outwards.
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const auto& p : parts) {
    if (p.empty()) throw ConfigError(key, "empty component in key");
  }
  YAML::Node node = leaf;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    YAML::Node parent(YAML::NodeType::Map);
    parent[*it] = node;
    node = parent;
  }
  return node;
}

YAML::Node load_yaml_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, "no such file");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path, static_cast<std::size_t>(e.mark.line + 1), e.msg);
  }
}

}  // namespace liotrack::cli
