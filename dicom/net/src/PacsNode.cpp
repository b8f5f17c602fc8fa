#include "idv/dicom/net/PacsNode.h"

#include <cstdlib>
#include <fstream>

#include <nlohmann/json.hpp>

#include "idv/core/Errors.h"

namespace idv::dicom::net {

void checkAeTitle(const std::string& aet, const std::string& what) {
  const bool blank = aet.find_first_not_of(' ') == std::string::npos;
  bool printable = true;
  for (const char c : aet) {
    printable = printable && c >= 0x20 && c < 0x7f && c != '\\';
  }
  if (aet.empty() || aet.size() > 16 || blank || !printable) {
    throw InputError(what + " '" + aet +
                     "' is not an AE title (1-16 printable characters, no backslash)");
  }
}

std::string PacsNode::label() const {
  return called_aet + "@" + host + ":" + std::to_string(port);
}

PacsNode PacsNode::parse(const std::string& text, const std::string& calling_aet) {
  const std::size_t at = text.find('@');
  const std::size_t colon = text.rfind(':');
  if (at == std::string::npos || colon == std::string::npos || colon < at || at == 0 ||
      colon == at + 1 || colon + 1 == text.size()) {
    throw InputError("PACS node '" + text + "': expected AET@HOST:PORT");
  }
  PacsNode n;
  n.called_aet = text.substr(0, at);
  n.host = text.substr(at + 1, colon - at - 1);
  checkAeTitle(n.called_aet, "PACS node '" + text + "': AE title");
  const std::string port = text.substr(colon + 1);
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (*end != '\0' || p < 1 || p > 65535) {
    throw InputError("PACS node '" + text + "': port '" + port + "' is not 1-65535");
  }
  n.port = static_cast<int>(p);
  checkAeTitle(calling_aet, "our AE title");
  n.calling_aet = calling_aet;
  return n;
}

std::filesystem::path PacsConfig::defaultPath() {
  if (const char* e = std::getenv("IDV_PACS_CONFIG"); e != nullptr && *e != '\0') {
    return e;
  }
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x != nullptr && *x != '\0') {
    return std::filesystem::path(x) / "idv" / "pacs.json";
  }
  const char* home = std::getenv("HOME");
  return std::filesystem::path(home != nullptr ? home : ".") / ".config" / "idv" / "pacs.json";
}

namespace {

int portOf(const nlohmann::json& j, const std::string& where) {
  if (!j.is_number_integer() || j.get<int>() < 1 || j.get<int>() > 65535) {
    throw InputError(where + " is not a port (1-65535)");
  }
  return j.get<int>();
}

std::string textOf(const nlohmann::json& j, const std::string& where) {
  if (!j.is_string()) {
    throw InputError(where + " is not text");
  }
  return j.get<std::string>();
}

}  // namespace

PacsConfig PacsConfig::readFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw InputError(file.string() + ": cannot read the PACS configuration");
  }
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": not JSON (" + e.what() + ")");
  }
  const std::string f = file.string() + ": ";
  if (!j.is_object()) {
    throw InputError(f + "expected an object with \"nodes\"");
  }
  PacsConfig c;
  if (j.contains("aet")) {
    c.calling_aet = textOf(j["aet"], f + "\"aet\"");
    checkAeTitle(c.calling_aet, f + "\"aet\"");
  }
  if (j.contains("storage_port")) {
    c.storage_port = portOf(j["storage_port"], f + "\"storage_port\"");
  }
  if (!j.contains("nodes") || !j["nodes"].is_object()) {
    throw InputError(f + "\"nodes\" (an object of named nodes) is missing");
  }
  const std::filesystem::path base = file.parent_path();
  for (const auto& [name, v] : j["nodes"].items()) {
    std::string w = f;
    w += "node \"" + name + "\"";
    if (!v.is_object() || !v.contains("aet") || !v.contains("host") || !v.contains("port")) {
      throw InputError(w + " needs \"aet\", \"host\" and \"port\"");
    }
    PacsNode n;
    n.called_aet = textOf(v["aet"], w + " \"aet\"");
    checkAeTitle(n.called_aet, w + " \"aet\"");
    n.host = textOf(v["host"], w + " \"host\"");
    n.port = portOf(v["port"], w + " \"port\"");
    n.calling_aet = c.calling_aet;
    if (v.contains("timeout_s")) {
      if (!v["timeout_s"].is_number_integer() || v["timeout_s"].get<int>() < 1) {
        throw InputError(w + " \"timeout_s\" is not a positive number of seconds");
      }
      n.timeout_s = v["timeout_s"].get<int>();
    }
    if (v.contains("tls")) {
      const auto& t = v["tls"];
      if (!t.is_object() || !t.contains("ca")) {
        throw InputError(w + " \"tls\" needs \"ca\" (the PEM file of the CA to trust)");
      }
      const auto path = [&](const char* key) -> std::filesystem::path {
        if (!t.contains(key)) {
          return {};
        }
        const std::filesystem::path p = textOf(t[key], w + " tls \"" + key + "\"");
        return p.is_absolute() ? p : base / p;
      };
      n.tls = TlsFiles{path("ca"), path("certificate"), path("key")};
      if (n.tls->certificate.empty() != n.tls->private_key.empty()) {
        throw InputError(w + " tls: \"certificate\" and \"key\" go together");
      }
    }
    c.nodes.emplace_back(name, n);
  }
  return c;
}

const PacsNode& PacsConfig::node(const std::string& name) const {
  std::string names;
  for (const auto& [n, node] : nodes) {
    if (n == name) {
      return node;
    }
    names += (names.empty() ? "" : ", ") + n;
  }
  throw InputError("no PACS node \"" + name +
                   "\" in the configuration (nodes: " + (names.empty() ? "none" : names) + ")");
}

}  // namespace idv::dicom::net
