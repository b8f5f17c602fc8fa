#include "idv/core/Finding.h"

#include <array>
#include <utility>

namespace idv {

namespace {
constexpr std::array<std::pair<FindingType, std::string_view>, 5> kTypes{{
    {FindingType::Solid, "solid"},
    {FindingType::PartSolid, "part-solid"},
    {FindingType::GroundGlass, "ground-glass"},
    {FindingType::Tumour, "tumour"},
    {FindingType::Unknown, "unknown"},
}};
constexpr std::array<std::pair<Attachment, std::string_view>, 4> kAttachments{{
    {Attachment::Isolated, "isolated"},
    {Attachment::JuxtaVascular, "juxta-vascular"},
    {Attachment::JuxtaPleural, "juxta-pleural"},
    {Attachment::Unknown, "unknown"},
}};
}  // namespace

std::string_view toString(FindingType t) {
  for (const auto& [type, name] : kTypes) {
    if (type == t) {
      return name;
    }
  }
  return "unknown";
}

std::optional<FindingType> findingTypeFromString(std::string_view s) {
  for (const auto& [type, name] : kTypes) {
    if (name == s) {
      return type;
    }
  }
  return std::nullopt;
}

std::string_view toString(BodySide s) {
  switch (s) {
    case BodySide::Left:
      return "left";
    case BodySide::Right:
      return "right";
    case BodySide::Unknown:
      break;
  }
  return "unknown";
}

std::string_view toString(Attachment a) {
  for (const auto& [attachment, name] : kAttachments) {
    if (attachment == a) {
      return name;
    }
  }
  return "unknown";
}

Attachment attachmentFromString(std::string_view s) {
  for (const auto& [attachment, name] : kAttachments) {
    if (name == s) {
      return attachment;
    }
  }
  return Attachment::Unknown;
}

}  // namespace idv
