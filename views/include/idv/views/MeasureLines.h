// Measurement lines a slice view draws over its picture and lets the reader drag by their
// endpoints -- a nodule's long and short axis, endpoints in LPS mm. Which lines lie in a view's
// plane, which endpoint a click grabs, and where a dragged endpoint goes: no Qt, so tests drive
// it; SliceViewer maps mouse events to these and paints the lines.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "idv/core/Vec3.h"
#include "idv/views/SliceCursor.h"

namespace idv::views {

struct MeasureLine {
  Vec3 from_lps{};
  Vec3 to_lps{};
  std::array<std::uint8_t, 3> rgb{255, 220, 0};
  std::string name;  ///< e.g. "long axis"
};

/// Signed distance (mm) of an LPS point from the frame's plane, along its normal.
double distanceFromPlane(const SliceFrame& f, const Vec3& lps);

/// Whether both endpoints lie within `tolerance_mm` of the frame's plane (a line measured on
/// one slice shows on that slice only).
bool inPlane(const SliceFrame& f, const MeasureLine& line, double tolerance_mm);

struct EndpointHit {
  std::size_t line = 0;
  bool to_end = false;  ///< false: from_lps, true: to_lps
};

/// The endpoint nearest pixel (u, v) of the frame, at most `tolerance_px` away, among the lines
/// in the plane (within `plane_tolerance_mm`); nullopt when none is that near.
std::optional<EndpointHit> pickEndpoint(const SliceFrame& f, const std::vector<MeasureLine>& lines,
                                        double u, double v, double tolerance_px,
                                        double plane_tolerance_mm);

/// The endpoint dragged to pixel (u, v): moved within the plane parallel to the frame's that it
/// lies in (its distance from the frame's plane is kept), the other endpoint unchanged.
void moveEndpoint(const SliceFrame& f, MeasureLine& line, bool to_end, double u, double v);

}  // namespace idv::views
