#include "idv/dicom/SeriesLoader.h"

#include "DcmtkGuard.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <set>

#include "PixelDecoder.h"
#include "idv/core/Errors.h"
#include "idv/core/Parallel.h"

namespace idv::dicom {

namespace fs = std::filesystem;

namespace {

struct FrameRef {
  std::size_t image;  // index into the stack's image list
  unsigned frame;
};

/// Whether the stack is stored as int16: integral rescale and a stored range that maps into
/// int16, or CT with integral rescale (HU are within int16; outliers are clamped and counted).
bool fitsInt16(const std::vector<const ImageHeader*>& images) {
  const bool ct = !images.empty() && images.front()->modality == "CT";
  for (const ImageHeader* h : images) {
    if (h->float_pixels || h->bits_stored > 16) {
      return false;
    }
    const double lo = h->pixel_representation == 1 ? -std::ldexp(1.0, h->bits_stored - 1) : 0.0;
    const double hi = h->pixel_representation == 1 ? std::ldexp(1.0, h->bits_stored - 1) - 1.0
                                                   : std::ldexp(1.0, h->bits_stored) - 1.0;
    for (const FrameHeader& f : h->frame_headers) {
      if (f.slope != std::round(f.slope) || f.intercept != std::round(f.intercept)) {
        return false;
      }
      const double a = lo * f.slope + f.intercept;
      const double b = hi * f.slope + f.intercept;
      if (!ct && (std::min(a, b) < -32768.0 || std::max(a, b) > 32767.0)) {
        return false;
      }
    }
  }
  return true;
}

/// Bilinear sample of a frame at continuous pixel (u, v); outside -> `outside`.
float sampleBilinear(const float* frame, std::int64_t nx, std::int64_t ny, double u, double v,
                     float outside) {
  constexpr double kEdge = 1e-6;  // positions rounded in DS strings land a hair outside
  if (u < -kEdge || v < -kEdge || u > static_cast<double>(nx - 1) + kEdge ||
      v > static_cast<double>(ny - 1) + kEdge) {
    return outside;
  }
  u = std::clamp(u, 0.0, static_cast<double>(nx - 1));
  v = std::clamp(v, 0.0, static_cast<double>(ny - 1));
  const auto i0 = static_cast<std::int64_t>(std::floor(u));
  const auto j0 = static_cast<std::int64_t>(std::floor(v));
  const std::int64_t i1 = std::min(i0 + 1, nx - 1);
  const std::int64_t j1 = std::min(j0 + 1, ny - 1);
  const double fu = u - static_cast<double>(i0);
  const double fv = v - static_cast<double>(j0);
  const double a = static_cast<double>(frame[i0 + nx * j0]) * (1 - fu) +
                   static_cast<double>(frame[i1 + nx * j0]) * fu;
  const double b = static_cast<double>(frame[i0 + nx * j1]) * (1 - fu) +
                   static_cast<double>(frame[i1 + nx * j1]) * fu;
  return static_cast<float>(a * (1 - fv) + b * fv);
}

template <typename T>
T store(float v, std::atomic<std::size_t>& clamped) {
  if constexpr (std::is_same_v<T, float>) {
    return v;
  } else {
    const long r = std::lround(v);
    if (r < -32768L || r > 32767L) {
      ++clamped;
    }
    return static_cast<T>(std::clamp(r, -32768L, 32767L));
  }
}

class StackLoader {
 public:
  StackLoader(const SeriesInfo& s, const StackSpec& stack, const LoadOptions& o,
              ProgressDelegate* p)
      : series_(s), options_(o), progress_(p), frameType_(stack.frame_type) {
    for (std::size_t i : stack.images) {
      images_.push_back(&s.images[i]);
    }
  }

  LoadedSeries run() {
    for (;;) {
      try {
        return attempt();
      } catch (const SliceFailed& f) {
        // Leave the file out and try again, unless nothing would be left.
        warnings_.push_back(f.message + "; slice left out");
        images_.erase(images_.begin() + static_cast<std::ptrdiff_t>(f.image));
        if (images_.empty()) {
          throw InputError(f.message);
        }
      }
    }
  }

 private:
  struct SliceFailed {
    std::size_t image;
    std::string message;
  };

  LoadedSeries attempt() {
    for (const ImageHeader* h : images_) {
      detail::requireVolumeImage(*h);
    }
    std::vector<FrameInfo> frames;
    std::vector<FrameRef> refs;
    for (std::size_t i = 0; i < images_.size(); ++i) {
      for (unsigned f = 0; f < images_[i]->frame_headers.size(); ++f) {
        if (!frameType_.empty() && images_[i]->frame_headers[f].frame_type != frameType_) {
          continue;
        }
        if (!images_[i]->frame_headers[f].has_geometry) {
          throw InputError(images_[i]->file.string() + ": frame " + std::to_string(f + 1) +
                           " has no ImagePositionPatient / PlanePositionSequence");
        }
        frames.push_back(images_[i]->frame_headers[f].geometry);
        refs.push_back({i, f});
      }
    }
    const PhaseSplit split = splitPhases(frames);
    std::vector<SortedStack> stacks;
    for (const auto& phase : split.phases) {
      stacks.push_back(sortStack(frames, phase));
      if (!stacks.back().geometry.sameGrid(stacks.front().geometry, 1e-3)) {
        throw InputError(frames[phase.front()].file + ": phase " + std::to_string(stacks.size()) +
                         " has a different grid than phase 1 (" +
                         stacks.back().geometry.describe() + " vs " +
                         stacks.front().geometry.describe() + ")");
      }
    }
    const Geometry& g = stacks.front().geometry;
    const bool asInt16 = fitsInt16(images_);
    const bool anyMultiFrame =
        std::any_of(images_.begin(), images_.end(),
                    [](const ImageHeader* h) { return h->frame_headers.size() > 1; });
    // Memory estimate before any allocation: output phases, plus the decoded frames when
    // multi-frame files are cached, plus one decode buffer per thread.
    const auto voxels =
        static_cast<long double>(g.voxelCount()) * static_cast<long double>(stacks.size());
    long double bytes = voxels * (asInt16 ? 2.0L : 4.0L);
    if (anyMultiFrame) {
      bytes += static_cast<long double>(frames.size()) *
               static_cast<long double>(images_.front()->rows) *
               static_cast<long double>(images_.front()->columns) * 4.0L;
    }
    bytes += 3.0L * options_.threads * static_cast<long double>(g.size().x * g.size().y) * 4.0L;
    if (bytes > static_cast<long double>(options_.memory_limit_bytes)) {
      throw InputError(
          images_.front()->file.string() + ": series " + series_.series_uid + " needs about " +
          std::to_string(static_cast<unsigned long long>(bytes / (1024.0L * 1024.0L))) +
          " MiB, above the memory limit of " +
          std::to_string(options_.memory_limit_bytes / (1024ull * 1024ull)) + " MiB");
    }

    LoadedSeries out;
    static_cast<SeriesIdentity&>(out) = series_;
    out.sop_class_uid = images_.front()->sop_class_uid;
    out.geometry = g;
    out.phase_times_s = split.times_s;
    out.phase_key = split.key;
    out.monochrome1 = images_.front()->photometric == "MONOCHROME1";
    out.window_center = images_.front()->window_center;
    out.window_width = images_.front()->window_width;
    out.warnings = series_.warnings;
    out.warnings.insert(out.warnings.end(), warnings_.begin(), warnings_.end());
    for (const SortedStack& s : stacks) {
      for (const std::string& w : s.warnings) {
        if (std::find(out.warnings.begin(), out.warnings.end(), w) == out.warnings.end()) {
          out.warnings.push_back(w);
        }
      }
    }
    for (const SliceRecipe& r : stacks.front().recipes) {
      const ImageHeader* h = images_[refs[r.weight < 0.5 ? r.a : r.b].image];
      out.sop_instance_uids.push_back(h->sop_instance_uid);
      out.source_files.push_back(h->file.string());
    }
    const float padding = series_.modality == "CT" ? -1024.0f : 0.0f;
    clamped_ = 0;
    if (asInt16) {
      fill<std::int16_t>(stacks, refs, padding, out.int16_phases);
    } else {
      fill<float>(stacks, refs, padding, out.float_phases);
    }
    if (clamped_ > 0) {
      out.warnings.push_back(std::to_string(clamped_.load()) +
                             " voxels beyond the int16 range were clamped");
    }
    return out;
  }

  template <typename T>
  void fill(const std::vector<SortedStack>& stacks, const std::vector<FrameRef>& refs,
            float padding, std::vector<Volume<T>>& phases) {
    const Geometry& g = stacks.front().geometry;
    const std::int64_t nx = g.size().x;
    const std::int64_t ny = g.size().y;
    const auto perSlice = static_cast<std::size_t>(nx * ny);
    // Multi-frame files are decoded once and kept; single-frame files are decoded per slice.
    std::map<std::size_t, detail::DecodedFrames> cache;
    std::mutex cacheMutex;
    auto frameData = [&](std::size_t frameIndex, std::vector<float>& scratch) -> const float* {
      const FrameRef& ref = refs[frameIndex];
      const ImageHeader& h = *images_[ref.image];
      if (h.frame_headers.size() > 1) {
        std::lock_guard<std::mutex> lock(cacheMutex);
        auto it = cache.find(ref.image);
        if (it == cache.end()) {
          it = cache.emplace(ref.image, decodeOrFail(ref.image, padding)).first;
        }
        return it->second.values.data() + static_cast<std::size_t>(ref.frame) * perSlice;
      }
      scratch = decodeOrFail(ref.image, padding).values;
      return scratch.data();
    };
    for (std::size_t p = 0; p < stacks.size(); ++p) {
      phases.emplace_back(g);
    }
    std::size_t total = 0;
    for (const auto& s : stacks) {
      total += s.recipes.size();
    }
    ProgressScope scope(progress_, "Loading " + series_.modality + " series");
    std::atomic<std::size_t> done{0};
    std::vector<std::pair<std::size_t, std::size_t>> jobs;  // (phase, k)
    for (std::size_t p = 0; p < stacks.size(); ++p) {
      for (std::size_t k = 0; k < stacks[p].recipes.size(); ++k) {
        jobs.emplace_back(p, k);
      }
    }
    parallelFor(
        std::size_t{0}, jobs.size(),
        [&](std::size_t jobIndex) {
          const auto [p, k] = jobs[jobIndex];
          const SliceRecipe& r = stacks[p].recipes[k];
          std::vector<float> sa;
          std::vector<float> sb;
          const float* a = frameData(r.a, sa);
          const float* b = (r.b == r.a) ? a : frameData(r.b, sb);
          auto dst = phases[p].slice(static_cast<std::int64_t>(k));
          const bool shifted = r.du_a != 0.0 || r.dv_a != 0.0 || r.du_b != 0.0 || r.dv_b != 0.0;
          if (!shifted && r.weight == 0.0) {
            for (std::size_t i = 0; i < perSlice; ++i) {
              dst[i] = store<T>(a[i], clamped_);
            }
          } else {
            for (std::int64_t j = 0; j < ny; ++j) {
              for (std::int64_t i = 0; i < nx; ++i) {
                const double ui = static_cast<double>(i);
                const double vj = static_cast<double>(j);
                const float va = shifted
                                     ? sampleBilinear(a, nx, ny, ui - r.du_a, vj - r.dv_a, padding)
                                     : a[i + nx * j];
                const float vb = shifted
                                     ? sampleBilinear(b, nx, ny, ui - r.du_b, vj - r.dv_b, padding)
                                     : b[i + nx * j];
                dst[static_cast<std::size_t>(i + nx * j)] =
                    store<T>(static_cast<float>((1.0 - r.weight) * static_cast<double>(va) +
                                                r.weight * static_cast<double>(vb)),
                             clamped_);
              }
            }
          }
          scope.update(static_cast<double>(++done) / static_cast<double>(total));
        },
        std::max(1, options_.threads));
  }

  detail::DecodedFrames decodeOrFail(std::size_t image, float padding) {
    try {
      return detail::guardDcmtk(images_[image]->file,
                                [&] { return detail::decodeFrames(*images_[image], padding); });
    } catch (const InputError& e) {
      // Unsupported transfer syntaxes fail the whole series (every slice shares them).
      const std::string msg = e.what();
      if (msg.find("no decoder") != std::string::npos || images_.size() == 1) {
        throw;
      }
      throw SliceFailed{image, msg};
    }
  }

  const SeriesInfo& series_;
  LoadOptions options_;
  ProgressDelegate* progress_;
  std::vector<const ImageHeader*> images_;
  std::vector<std::string> warnings_;
  std::string frameType_;
  std::atomic<std::size_t> clamped_{0};
};

}  // namespace

Volume<float> LoadedSeries::floatCopy(std::size_t phase) const {
  if (isFloat()) {
    return float_phases.at(phase).clone();
  }
  const auto& v = int16_phases.at(phase);
  Volume<float> out(v.geometry());
  std::transform(v.voxels().begin(), v.voxels().end(), out.voxels().begin(),
                 [](std::int16_t x) { return static_cast<float>(x); });
  return out;
}

WrittenSeries LoadedSeries::reference() const {
  WrittenSeries w;
  w.study_uid = study_uid;
  w.series_uid = series_uid;
  w.frame_of_reference_uid = frame_of_reference_uid;
  w.sop_class_uid = sop_class_uid;
  w.sop_instance_uids = sop_instance_uids;
  w.files = source_files;
  return w;
}

SeriesLayout describeLayout(const SeriesInfo& series, std::size_t stack) {
  if (stack >= series.stacks.size()) {
    throw InputError("series " + series.series_uid + " has no image stack " +
                     std::to_string(stack));
  }
  std::vector<FrameInfo> frames;
  const StackSpec& spec = series.stacks[stack];
  for (std::size_t i : spec.images) {
    for (const FrameHeader& f : series.images[i].frame_headers) {
      if (!spec.frame_type.empty() && f.frame_type != spec.frame_type) {
        continue;
      }
      if (!f.has_geometry) {
        throw InputError(series.images[i].file.string() + ": no ImagePositionPatient");
      }
      frames.push_back(f.geometry);
    }
  }
  const PhaseSplit split = splitPhases(frames);
  SeriesLayout layout;
  if (!spec.frame_type.empty()) {
    layout.warnings.push_back("frames of type " + spec.frame_type + " only");
  }
  layout.phase_times_s = split.times_s;
  layout.phase_key = split.key;
  for (std::size_t p = 0; p < split.phases.size(); ++p) {
    SortedStack sorted = sortStack(frames, split.phases[p]);
    if (p == 0) {
      layout.geometry = sorted.geometry;
      layout.warnings.insert(layout.warnings.end(), sorted.warnings.begin(), sorted.warnings.end());
    }
  }
  return layout;
}

LoadedSeries loadSeries(const SeriesInfo& series, std::size_t stack, const LoadOptions& options,
                        ProgressDelegate* progress) {
  if (series.stacks.empty()) {
    throw InputError(
        "series " + series.series_uid + " (" + series.modality + ") has no images to load" +
        (series.other_images.empty() ? std::string()
                                     : "; its " + std::to_string(series.other_images.size()) +
                                           " images are not slices of a volume (" +
                                           series.other_images.front().header.file.string() + ": " +
                                           series.other_images.front().reason + ")"));
  }
  if (stack >= series.stacks.size()) {
    throw InputError("series " + series.series_uid + " has " +
                     std::to_string(series.stacks.size()) + " stacks; stack " +
                     std::to_string(stack) + " does not exist");
  }
  StackLoader loader(series, series.stacks[stack], options, progress);
  return loader.run();
}

std::vector<std::vector<const SeriesInfo*>> findPhaseSeriesGroups(const ScanResult& scan) {
  std::map<std::string, std::vector<const SeriesInfo*>> groups;
  for (const SeriesInfo* s : scan.allSeries()) {
    if (s->images.empty() || s->stacks.size() != 1) {
      continue;
    }
    const ImageHeader& h = s->images.front();
    const FrameInfo& f = h.frame_headers.front().geometry;
    if (f.temporal_position < 0 || h.number_of_temporal_positions < 2) {
      continue;
    }
    char key[256];
    std::snprintf(key, sizeof key, "%s|%s|%u|%u|%zu|%.4f|%.4f|%d", s->study_uid.c_str(),
                  s->frame_of_reference_uid.c_str(), h.rows, h.columns, s->images.size(),
                  f.row_spacing, f.col_spacing, h.number_of_temporal_positions);
    groups[key].push_back(s);
  }
  std::vector<std::vector<const SeriesInfo*>> out;
  for (auto& [key, members] : groups) {
    if (members.size() < 2) {
      continue;
    }
    std::sort(members.begin(), members.end(), [](const SeriesInfo* a, const SeriesInfo* b) {
      return a->images.front().frame_headers.front().geometry.temporal_position <
             b->images.front().frame_headers.front().geometry.temporal_position;
    });
    out.push_back(members);
  }
  return out;
}

LoadedSeries loadPhaseSeries(const std::vector<const SeriesInfo*>& phasesIn,
                             const LoadOptions& options, ProgressDelegate* progress) {
  if (phasesIn.empty()) {
    throw InputError("no phase series given");
  }
  struct Item {
    const SeriesInfo* series;
    double tpi;
    double time;
  };
  std::vector<Item> items;
  for (const SeriesInfo* s : phasesIn) {
    const FrameInfo& f = s->images.at(0).frame_headers.front().geometry;
    double t = std::numeric_limits<double>::infinity();
    for (const auto& h : s->images) {
      t = std::min(t, h.frame_headers.front().geometry.acquisition_time_s >= 0.0
                          ? h.frame_headers.front().geometry.acquisition_time_s
                          : std::numeric_limits<double>::infinity());
    }
    items.push_back(
        {s, f.temporal_position >= 0 ? f.temporal_position : static_cast<double>(s->series_number),
         t});
  }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return a.tpi != b.tpi ? a.tpi < b.tpi : a.time < b.time;
  });
  LoadedSeries out;
  double t0 = 0.0;
  for (std::size_t n = 0; n < items.size(); ++n) {
    LoadedSeries phase = loadSeries(*items[n].series, 0, options, progress);
    if (phase.phaseCount() != 1) {
      throw InputError("series " + items[n].series->series_uid + " holds " +
                       std::to_string(phase.phaseCount()) +
                       " phases itself; cannot combine it as one phase");
    }
    // Times from AcquisitionTime when every phase has one, else the phase index.
    const bool timed = std::all_of(items.begin(), items.end(),
                                   [](const Item& it) { return std::isfinite(it.time); });
    const double t = timed ? items[n].time : static_cast<double>(n);
    if (n == 0) {
      out = std::move(phase);
      t0 = t;
      out.phase_times_s = {0.0};
      out.phase_key = "SeriesInstanceUID";
      continue;
    }
    if (!phase.geometry.sameGrid(out.geometry, 1e-3)) {
      throw InputError("DCE phase series " + items[n].series->series_uid + " (phase " +
                       std::to_string(n + 1) + ") has a different grid than phase 1: " +
                       phase.geometry.describe() + " vs " + out.geometry.describe());
    }
    if (phase.isFloat() != out.isFloat()) {
      if (!out.isFloat()) {
        for (std::size_t p = 0; p < out.int16_phases.size(); ++p) {
          out.float_phases.push_back(out.floatCopy(p));
        }
        out.int16_phases.clear();
      }
      out.float_phases.push_back(phase.floatCopy(0));
    } else if (out.isFloat()) {
      out.float_phases.push_back(std::move(phase.float_phases.front()));
    } else {
      out.int16_phases.push_back(std::move(phase.int16_phases.front()));
    }
    out.phase_times_s.push_back(t - t0);
    out.warnings.insert(out.warnings.end(), phase.warnings.begin(), phase.warnings.end());
  }
  return out;
}

namespace {

LoadedSeries loadFromScan(const ScanResult& scanned, const fs::path& path, const std::string& uid,
                          const LoadOptions& options, ProgressDelegate* progress) {
  const SeriesInfo* s = uid.empty() ? scanned.largestImageSeries() : scanned.findSeries(uid);
  if (s == nullptr) {
    std::string what;
    std::string why;  // the files that are not images, each named, so the user can find them
    for (const SeriesInfo* other : scanned.allSeries()) {
      what += (what.empty() ? "" : ", ") + other->modality;
      for (const ImageHeader& h : other->others) {
        if (why.size() < 400) {
          why += "; " + h.file.string() + ": " + h.modality + " object that is not an image" +
                 (h.has_pixel_data ? " (no usable Rows/Columns)" : " (no PixelData)");
        }
      }
      for (const OtherImage& o : other->other_images) {
        if (why.size() < 400) {
          why += "; " + o.header.file.string() + ": not a slice of a volume: " + o.reason;
        }
      }
    }
    for (const fs::path& f : scanned.non_dicom_examples) {
      why += "; " + f.string() + ": not a DICOM file (no DICM preamble or readable dataset)";
    }
    throw InputError(
        path.string() + (uid.empty() ? ": no image series found" : ": no series " + uid) + " (" +
        std::to_string(scanned.dicom_files) + " DICOM objects" + (what.empty() ? "" : ": " + what) +
        ")" + (scanned.warnings.empty() ? "" : "; " + scanned.warnings.front()) + why);
  }
  LoadedSeries out = loadSeries(*s, 0, options, progress);
  out.warnings.insert(out.warnings.begin(), scanned.warnings.begin(), scanned.warnings.end());
  return out;
}

}  // namespace

LoadedSeries loadPath(const fs::path& path, const std::string& uid, const LoadOptions& options,
                      ProgressDelegate* progress) {
  return loadFromScan(scan(path, ScanOptions{options.threads}, progress), path, uid, options,
                      progress);
}

LoadedSeries loadFiles(const std::vector<fs::path>& files, const LoadOptions& options,
                       ProgressDelegate* progress) {
  const fs::path where = files.empty() ? fs::path("(no files)") : files.front().parent_path();
  return loadFromScan(scanFiles(files, ScanOptions{options.threads}, progress), where, "", options,
                      progress);
}

}  // namespace idv::dicom
