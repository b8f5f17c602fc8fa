# importance: the importance-driven renderer (scene, plan, ray caster, importance compositing).
# No Qt; VTK only for PNG files and the labels' text (FreeType).
idv_add_module(importance
  SOURCES
    src/BlockStats.cpp
    src/Camera.cpp
    src/BestView.cpp
    src/CutoutBuffer.cpp
    src/CutoutPass.cpp
    src/FootprintPass.cpp
    src/GeneralRay.cpp
    src/HaloPass.cpp
    src/ImportancePass.cpp
    src/LabelDrawing.cpp
    src/LabelLayout.cpp
    src/MainCast.cpp
    src/PrepareScene.cpp
    src/FindingImportance.cpp
    src/FindingScene.cpp
    src/GradientBricks.cpp
    src/VisibilityBalance.cpp
    src/PngIo.cpp
    src/RenderPlan.cpp
    src/Renderer.cpp
    src/Scene.cpp
    src/SceneJson.cpp
    src/TransferFunction.cpp
    src/VisibilityPass.cpp
    src/VpimcLocalPass.cpp
  PUBLIC_DEPS idv_core nlohmann_json::nlohmann_json
  PRIVATE_DEPS TBB::tbb VTK::IOImage VTK::CommonDataModel VTK::RenderingCore
    VTK::RenderingFreeType)
