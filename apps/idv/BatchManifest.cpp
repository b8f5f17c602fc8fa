#include "BatchManifest.h"

#include <fstream>
#include <map>

#include "idv/core/Errors.h"
#include "idv/dicom/net/PacsRetrieve.h"

namespace idv::cli {

namespace {

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r");
  const std::size_t b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

std::string safeKey(const std::string& s) {
  std::string k;
  for (const char c : s) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    k += ok ? c : '_';
  }
  return k;
}

}  // namespace

std::vector<BatchStudy> readBatchManifest(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw InputError(file.string() + ": cannot read the study list");
  }
  std::vector<BatchStudy> studies;
  std::map<std::string, int> keys;
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    std::string text = trim(raw.substr(0, raw.find('#')));
    if (text.empty()) {
      continue;
    }
    BatchStudy s;
    s.line = line;
    s.text = text;
    const std::string where = file.string() + ":" + std::to_string(line) + ": ";
    if (text.rfind("pacs:", 0) == 0) {
      s.pacs_uid = trim(text.substr(5));
      if (!dicom::net::isUid(s.pacs_uid)) {
        throw InputError(where + "'" + s.pacs_uid + "' is not a Study Instance UID");
      }
      s.key = s.pacs_uid;
    } else {
      std::filesystem::path p = text;
      if (p.is_relative()) {
        p = file.parent_path() / p;
      }
      s.folder = p.lexically_normal().string();
      // The path as written (p1/CT -> p1_CT): folder names alone repeat (every export's "CT").
      std::string written = std::filesystem::path(text).lexically_normal().string();
      while (!written.empty() && (written.back() == '/' || written.back() == '.')) {
        written.pop_back();
      }
      s.key = safeKey(written);
      while (!s.key.empty() && s.key.front() == '_') {
        s.key.erase(0, 1);
      }
    }
    if (s.key.empty() || s.key == "." || s.key == "..") {
      throw InputError(where + "'" + text + "' names no study");
    }
    if (const auto it = keys.find(s.key); it != keys.end()) {
      throw InputError(where + "study '" + s.key + "' is also on line " +
                       std::to_string(it->second) + " (output folders are named by it)");
    }
    keys[s.key] = line;
    studies.push_back(s);
  }
  if (studies.empty()) {
    throw InputError(file.string() + ": no study listed");
  }
  return studies;
}

}  // namespace idv::cli
