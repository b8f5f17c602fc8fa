// libFuzzer target: the scene JSON parser and what it feeds. A scene that parses is given a
// small volume (and labels when it asks for them), its camera is applied, and it is rendered at
// 16 x 16; every pixel must be finite and in [0, 1]. Expected outcomes: an image, or
// idv::InputError / GeometryError; anything else (crash, sanitizer report, another exception,
// a hang) is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "idv/core/Errors.h"
#include "idv/core/ResourceDir.h"
#include "idv/importance/Renderer.h"
#include "idv/importance/SceneJson.h"

namespace {

using namespace idv;

std::filesystem::path resources() {
  return idv::resourceDir();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    importance::SceneFile f = importance::parseScene(text, "fuzz.json", resources());
    const Geometry g({12, 10, 8}, {1.0, 1.2, 2.0}, {-6.0, -6.0, -8.0});
    auto v = std::make_shared<Volume<std::int16_t>>(g);
    for (std::size_t i = 0; i < v->voxelCount(); ++i) {
      v->data()[i] = static_cast<std::int16_t>(static_cast<int>(i * 37 % 3000) - 1000);
    }
    for (std::size_t n = 0; n < std::max<std::size_t>(1, f.volumes.size()); ++n) {
      f.scene.volumes.emplace_back(v);
    }
    if (!f.labels.is_null()) {
      auto l = std::make_shared<LabelVolume>(g);
      for (std::size_t i = 0; i < l->voxels().voxelCount(); ++i) {
        l->voxels().data()[i] = static_cast<std::uint16_t>(i % 5);
      }
      f.scene.labels = l;
    }
    f.scene.camera = importance::cameraFromJson(f.camera, g, 16, 16);
    importance::Renderer r(std::move(f.scene));
    const importance::RgbaImage img = r.render();
    for (const importance::Rgba& p : img.pixels) {
      for (const float c : {p.r, p.g, p.b, p.a}) {
        if (!std::isfinite(c) || c < -1e-5F || c > 1.0F + 1e-5F) {
          std::abort();  // a finding: non-finite or out-of-range pixel
        }
      }
    }
  } catch (const InputError&) {
  } catch (const GeometryError&) {
  } catch (const nlohmann::json::exception&) {
    // Must not escape parseScene: a finding if it does.
    std::abort();
  }
  return 0;
}
