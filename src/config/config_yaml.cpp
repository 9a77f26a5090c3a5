// YAML loading and printing of the aggregate configuration (yaml-cpp), over the key table.
#include "config/config_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <sstream>
#include <variant>
#include <vector>

#include "io/file_bytes.hpp"

namespace rb5 {

namespace {

using Entry = KeyEntry;

std::string line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? " (line " + std::to_string(m.line + 1) + ")" : "";
}

void assign(const YAML::Node& node, const Entry& entry, const std::string& source) {
  const auto fail = [&](const std::string& what) {
    throw ConfigError(source, entry.key, what + line_of(node));
  };
  try {
    std::visit(
        [&](auto* target) {
          using T = std::remove_pointer_t<decltype(target)>;
          if constexpr (std::is_same_v<T, std::vector<Vec2>>) {
            if (!node.IsSequence()) fail("expected a list of [x, y] points");
            target->clear();
            for (const YAML::Node& v : node) {
              if (!v.IsSequence() || v.size() != 2) fail("expected a list of [x, y] points");
              target->emplace_back(v[0].as<double>(), v[1].as<double>());
            }
          } else {
            if (!node.IsScalar()) fail("expected a single value");
            if constexpr (std::is_same_v<T, std::size_t>) {
              const long long v = node.as<long long>();
              if (v < 0) fail("must not be negative, got " + node.Scalar());
              *target = static_cast<std::size_t>(v);
            } else {
              *target = node.as<T>();
            }
          }
        },
        entry.field);
  } catch (const YAML::BadConversion&) {
    fail("cannot read '" + (node.IsScalar() ? node.Scalar() : std::string("<non-scalar>")) +
         "' as the expected type");
  }
}

void walk(const YAML::Node& node, const std::string& prefix, const std::vector<Entry>& entries,
          const std::string& source) {
  if (!node.IsMap()) {
    throw ConfigError(source, prefix, "expected a mapping of keys" + line_of(node));
  }
  for (const auto& kv : node) {
    const std::string key =
        prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>();
    bool matched = false, is_section = false;
    for (const Entry& e : entries) {
      if (e.key == key) {
        assign(kv.second, e, source);
        matched = true;
        break;
      }
      if (e.key.rfind(key + ".", 0) == 0) is_section = true;
    }
    if (matched) continue;
    if (is_section) {
      if (!kv.second.IsNull()) walk(kv.second, key, entries, source);
      continue;
    }
    throw ConfigError(source, key, "unknown key" + line_of(kv.first));
  }
}

}  // namespace

Config load_config_yaml_string(const std::string& yaml, const std::string& source) {
  Config config;
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, "", std::string("YAML syntax error: ") + e.what());
  }
  if (!root.IsNull()) walk(root, "", key_table(config), source);
  validate(config, source);
  return config;
}

Config load_config_yaml(const std::string& path) {
  std::string text;
  try {
    text = io::read_file_text(path);  // regular files only: a FIFO would hang the reader
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    throw ConfigError(path, "",
                      what.rfind(path + ": ", 0) == 0 ? what.substr(path.size() + 2) : what);
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, "", std::string("YAML syntax error: ") + e.what());
  }
  Config config;
  if (!root.IsNull()) walk(root, "", key_table(config), path);
  validate(config, path);
  return config;
}

std::string to_yaml(const Config& config) {
  Config copy = config;
  YAML::Node root;
  for (const Entry& e : key_table(copy)) {
    std::vector<std::string> parts;
    std::stringstream ss(e.key);
    for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
    // Keys are two or three levels deep; yaml-cpp attaches new children only through
    // chained subscripts on the root.
    const auto put = [&](const YAML::Node& value) {
      if (parts.size() == 2) {
        root[parts[0]][parts[1]] = value;
      } else {
        root[parts[0]][parts[1]][parts[2]] = value;
      }
    };
    std::visit(
        [&](auto* v) {
          using T = std::remove_pointer_t<decltype(v)>;
          if constexpr (std::is_same_v<T, std::vector<Vec2>>) {
            YAML::Node list(YAML::NodeType::Sequence);
            for (const Vec2& p : *v) {
              YAML::Node xy(YAML::NodeType::Sequence);
              xy.push_back(p.x());
              xy.push_back(p.y());
              xy.SetStyle(YAML::EmitterStyle::Flow);
              list.push_back(xy);
            }
            put(list);
          } else if constexpr (std::is_same_v<T, double>) {
            // The shortest text that reads back exactly: 0.991, not 0.99099999999999999.
            char text[32];
            const auto end = std::to_chars(text, text + sizeof(text), *v).ptr;
            put(YAML::Node(std::string(text, end)));
          } else {
            put(YAML::Node(*v));
          }
        },
        e.field);
  }
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << root;
  return out.c_str();
}

}  // namespace rb5
