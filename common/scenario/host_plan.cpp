// Loads hosts.yaml (docs/deployment.md "Several hosts") with the scenario's key-checked YAML walk.
#include "scenario/host_plan.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "scenario/scenario_loader.h"
#include "scenario/yaml_schema.h"

namespace cs {

using yaml_schema::Map;
using yaml_schema::Value;

namespace {

std::vector<std::string> split_words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

class HostPlanReader {
 public:
  HostPlanReader(std::string file, const Scenario& sc) : file_(std::move(file)), sc_(sc) {}

  HostPlan read(const std::string& text) {
    YAML::Node doc;
    try {
      doc = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      yaml_schema::fail(file_, e.mark, "", "YAML syntax error: " + e.msg);
    }
    const Value root(&file_, doc, "", doc.Mark());
    if (!doc.IsMap()) root.fail("a host plan is a mapping with hosts and place, got " + root.found());
    const Map m = root.map({"hosts", "place", "launcher_address", "shared_memory"});
    plan_.source_path = file_;
    read_hosts(m.require("hosts"));
    read_place(m.require("place"));
    if (const auto v = m.get("launcher_address")) plan_.launcher_address = v->string();
    if (const auto v = m.get("shared_memory")) plan_.shared_memory = v->boolean();
    return plan_;
  }

 private:
  void read_hosts(const Value& v) {
    if (!v.node().IsMap() || v.node().size() == 0)
      v.fail("expected a mapping of host names, got " + v.found());
    std::vector<std::string> names;
    for (const auto& kv : v.node()) names.push_back(kv.first.Scalar());
    const Map m = v.map(names);
    for (const auto& name : names) {
      const Value h = m.require(name);
      const Map hm = h.map({"address", "exec"});
      HostSpec spec;
      spec.name = name;
      spec.address = hm.require("address").string();
      if (const auto e = hm.get("exec")) {
        if (e->node().IsSequence()) {
          for (const auto& w : e->list()) spec.exec.push_back(w.string());
        } else {
          spec.exec = split_words(e->string());
        }
      }
      plan_.hosts.push_back(spec);
    }
  }

  std::string host_name(const Value& v) const {
    const std::string name = v.string();
    for (const auto& h : plan_.hosts) {
      if (h.name == name) return name;
    }
    std::string known;
    for (const auto& h : plan_.hosts) known += (known.empty() ? "" : ", ") + h.name;
    v.fail("no host '" + name + "' under hosts (there are: " + known + ")");
  }

  void read_place(const Value& v) {
    const Map m = v.map({"supervisor", "environment", "recorder", "discovery_server", "satellites"});
    for (const char* p : {"supervisor", "environment", "recorder"}) {
      plan_.host_of_process[p] = host_name(m.require(p));
    }
    if (const auto d = m.get("discovery_server")) {
      plan_.discovery_server_host = host_name(*d);
    } else {
      plan_.discovery_server_host = plan_.host_of_process["supervisor"];
    }
    const Value sats = m.require("satellites");
    std::string fallback;
    std::map<std::string, std::string> named;
    if (sats.node().IsScalar()) {
      fallback = host_name(sats);
    } else {
      std::vector<std::string> keys{"default"};
      for (const auto& s : sc_.satellites) keys.push_back(s.id);
      const Map sm = sats.map(keys);
      if (const auto d = sm.get("default")) fallback = host_name(*d);
      for (const auto& s : sc_.satellites) {
        if (const auto h = sm.get(s.id)) named[s.id] = host_name(*h);
      }
    }
    for (const auto& s : sc_.satellites) {
      auto it = named.find(s.id);
      if (it == named.end() && fallback.empty()) {
        sats.fail("satellite '" + s.id + "' of " + sc_.source_path +
                  " has no host (name it or give default)");
      }
      plan_.host_of_process["satellite/" + s.id] = it != named.end() ? it->second : fallback;
    }
  }

  std::string file_;
  const Scenario& sc_;
  HostPlan plan_;
};

}  // namespace

const HostSpec& HostPlan::host(const std::string& name) const {
  for (const auto& h : hosts) {
    if (h.name == name) return h;
  }
  throw std::out_of_range("no host " + name + " in " + source_path);
}

const HostSpec& HostPlan::host_for(const std::string& process_name) const {
  auto it = host_of_process.find(process_name);
  if (it == host_of_process.end())
    throw std::out_of_range("no host for " + process_name + " in " + source_path);
  return host(it->second);
}

HostPlan load_host_plan_text(const std::string& text, const std::string& display_name, const Scenario& sc) {
  return HostPlanReader(display_name, sc).read(text);
}

HostPlan load_host_plan(const std::string& path, const Scenario& sc) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, 0, 0, "", std::string("cannot open the file: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  return load_host_plan_text(text.str(), path, sc);
}

}  // namespace cs
