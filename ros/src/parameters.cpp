#include "parameters.hpp"

#include <yaml-cpp/yaml.h>

namespace pathdeform::rosio {

namespace {

// A ROS parameter as YAML (structs, arrays and scalars).
YAML::Node yamlOf(XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeStruct: {
      YAML::Node n(YAML::NodeType::Map);
      for (auto& [key, value] : v) n[key] = yamlOf(value);
      return n;
    }
    case XmlRpc::XmlRpcValue::TypeArray: {
      YAML::Node n(YAML::NodeType::Sequence);
      for (int i = 0; i < v.size(); ++i) n.push_back(yamlOf(v[i]));
      return n;
    }
    case XmlRpc::XmlRpcValue::TypeBoolean: return YAML::Node(static_cast<bool>(v));
    case XmlRpc::XmlRpcValue::TypeInt: return YAML::Node(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble: return YAML::Node(static_cast<double>(v));
    case XmlRpc::XmlRpcValue::TypeString: return YAML::Node(static_cast<std::string>(v));
    default: throw io::ScenarioError("~overrides: only maps, lists, numbers, booleans and strings");
  }
}

// Every key of `extra` into `base`, maps merged key by key, anything else replaced.
void merge(YAML::Node base, const YAML::Node& extra) {
  for (const auto& kv : extra) {
    const std::string key = kv.first.as<std::string>();
    if (kv.second.IsMap() && base[key] && base[key].IsMap())
      merge(base[key], kv.second);
    else
      base[key] = kv.second;
  }
}

}  // namespace

io::Scenario loadScenario(const std::string& file, const std::string& overrides) {
  if (overrides.empty()) return io::loadScenario(file);
  YAML::Node extra, root;
  try {
    extra = YAML::Load(overrides);
  } catch (const YAML::Exception& e) {
    throw io::ScenarioError(std::string("overrides: not YAML: ") + e.what());
  }
  if (extra.IsNull() || (extra.IsMap() && extra.size() == 0)) return io::loadScenario(file);
  if (!extra.IsMap()) throw io::ScenarioError("overrides: must be a map of scenario keys");
  (void)io::loadScenario(file);  // the file's own errors (and a FIFO, a folder) first
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw io::ScenarioError(file + ": " + e.what());
  }
  merge(root, extra);
  YAML::Emitter out;
  out << root;
  return io::parseScenario(out.c_str(), file);
}

std::string overridesParam(ros::NodeHandle& pnh) {
  XmlRpc::XmlRpcValue v;
  if (!pnh.getParam("overrides", v)) return "";
  if (v.getType() == XmlRpc::XmlRpcValue::TypeString) return static_cast<std::string>(v);
  if (v.getType() != XmlRpc::XmlRpcValue::TypeStruct)
    throw io::ScenarioError("~overrides: must be a map of scenario keys, or YAML text");
  YAML::Emitter out;
  out << YAML::Flow << yamlOf(v);
  return out.c_str();
}

}  // namespace pathdeform::rosio
