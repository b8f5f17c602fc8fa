#include "idv/dicom/Scanner.h"

#include "DcmtkGuard.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <mutex>
#include <set>

#include "DcmtkSupport.h"
#include "DicomdirReader.h"
#include "idv/core/Errors.h"
#include "idv/core/Parallel.h"

namespace idv::dicom {

SeriesIdentity SeriesIdentity::of(const ImageHeader& h) {
  SeriesIdentity id;
  id.series_uid = h.series_uid;
  id.study_uid = h.study_uid;
  id.frame_of_reference_uid = h.frame_of_reference_uid;
  id.patient_id = h.patient_id;
  id.patient_name = h.patient_name;
  id.modality = h.modality;
  id.description = h.series_description;
  return id;
}

namespace fs = std::filesystem;

namespace {

bool isImageSop(const ImageHeader& h) {
  return h.has_pixel_data && h.rows > 0 && h.columns > 0 && h.modality != "SEG" &&
         h.modality != "RTSTRUCT" && h.modality != "SR";
}

bool isSecondaryCapture(const std::string& sop) {
  static const std::string kSc = "1.2.840.10008.5.1.4.1.1.7";  // and .1 to .4 (multi-frame)
  return sop == kSc || sop.rfind(kSc + ".", 0) == 0;
}

/// Why image `h` is not a slice of a volume, or empty when it may be one.
std::string notAVolumeSlice(const ImageHeader& h) {
  for (const char* token : {"SCREEN SAVE", "DOSE INFO", "DOSE_INFO", "DOSE REPORT"}) {
    if (h.image_type.find(token) != std::string::npos) {
      return std::string("ImageType ") + token + " (a screen capture, not a scan)";
    }
  }
  const bool placed = std::all_of(h.frame_headers.begin(), h.frame_headers.end(),
                                  [](const FrameHeader& f) { return f.has_geometry; });
  const bool spaced =
      std::all_of(h.frame_headers.begin(), h.frame_headers.end(),
                  [](const FrameHeader& f) { return f.geometry.row_spacing > 0.0; });
  if (isSecondaryCapture(h.sop_class_uid) && !placed) {
    return "secondary capture that has no ImagePositionPatient (no place in space)";
  }
  if (isSecondaryCapture(h.sop_class_uid) && !spaced) {
    return "secondary capture that has no PixelSpacing (no size in space)";
  }
  if (!placed) {
    return "has no ImagePositionPatient / PlanePositionSequence (no place in space)";
  }
  return "";
}

/// Layout key: Rows, Columns, PixelSpacing, orientation (rounded) and NumberOfFrames.
std::string layoutKey(const ImageHeader& h) {
  char buf[256];
  const FrameInfo& f = h.frame_headers.front().geometry;
  auto r = [](double v) { return std::llround(v * 1e4); };
  std::snprintf(buf, sizeof buf, "%u|%u|%lld|%lld|%lld,%lld,%lld,%lld,%lld,%lld|%u", h.rows,
                h.columns, r(f.row_spacing), r(f.col_spacing), r(f.row[0]), r(f.row[1]),
                r(f.row[2]), r(f.col[0]), r(f.col[1]), r(f.col[2]), h.frames);
  return buf;
}

/// Moves stacks whose frames all lie at one position, with no temporal attribute telling
/// them apart, to other_images. True when any was moved (the stacks must be grouped again).
bool setAsideImagesAtOnePosition(SeriesInfo& s) {
  std::vector<std::size_t> moved;
  for (const StackSpec& stack : s.stacks) {
    std::vector<FrameInfo> frames;
    for (std::size_t i : stack.images) {
      for (const FrameHeader& f : s.images[i].frame_headers) {
        if (stack.frame_type.empty() || f.frame_type == stack.frame_type) {
          frames.push_back(f.geometry);
        }
      }
    }
    if (frames.size() < 2 || !std::all_of(frames.begin(), frames.end(), [&](const FrameInfo& f) {
          return norm(f.position - frames.front().position) < 0.01;
        })) {
      continue;
    }
    try {
      splitPhases(frames);  // phases of one slice (a single-slice DCE) are a volume
    } catch (const InputError&) {
      moved.insert(moved.end(), stack.images.begin(), stack.images.end());
    }
  }
  if (moved.empty()) {
    return false;
  }
  std::sort(moved.begin(), moved.end());
  moved.erase(std::unique(moved.begin(), moved.end()), moved.end());
  const std::string reason = std::to_string(moved.size()) +
                             " images at one position that no temporal attribute tells apart "
                             "(a summary, not slices of a volume)";
  std::vector<ImageHeader> kept;
  for (std::size_t i = 0; i < s.images.size(); ++i) {
    if (std::binary_search(moved.begin(), moved.end(), i)) {
      s.other_images.push_back({s.images[i], reason});
    } else {
      kept.push_back(s.images[i]);
    }
  }
  s.images = std::move(kept);
  return true;
}

void groupStacks(SeriesInfo& s) {
  std::map<std::string, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < s.images.size(); ++i) {
    groups[layoutKey(s.images[i])].push_back(i);
  }
  for (auto& [key, members] : groups) {
    // Enhanced objects may hold frames of several types: one stack per type.
    std::set<std::string> types;
    for (std::size_t i : members) {
      for (const FrameHeader& f : s.images[i].frame_headers) {
        types.insert(f.frame_type);
      }
    }
    if (types.size() <= 1) {
      s.stacks.push_back({members, ""});
    } else {
      for (const std::string& t : types) {
        s.stacks.push_back({members, t});
      }
    }
  }
  std::stable_sort(s.stacks.begin(), s.stacks.end(), [](const StackSpec& a, const StackSpec& b) {
    return a.images.size() > b.images.size();
  });
  // Single images orthogonal to the main stack are scouts: list them apart.
  if (s.stacks.size() > 1 && s.stacks.front().images.size() >= 3) {
    const FrameInfo& main =
        s.images[s.stacks.front().images.front()].frame_headers.front().geometry;
    const Vec3 n = normalized(cross(main.row, main.col));
    std::vector<std::size_t> scouts;
    for (std::size_t g = 1; g < s.stacks.size(); ++g) {
      if (s.stacks[g].images.size() != 1) {
        continue;
      }
      const FrameInfo& f = s.images[s.stacks[g].images.front()].frame_headers.front().geometry;
      if (std::abs(dot(normalized(cross(f.row, f.col)), n)) < 0.1) {
        scouts.push_back(s.stacks[g].images.front());
      }
    }
    if (!scouts.empty()) {
      std::vector<ImageHeader> kept;
      for (std::size_t i = 0; i < s.images.size(); ++i) {
        if (std::find(scouts.begin(), scouts.end(), i) != scouts.end()) {
          s.localizers.push_back(s.images[i]);
        } else {
          kept.push_back(s.images[i]);
        }
      }
      s.images = std::move(kept);
      s.stacks.clear();
      groupStacks(s);
      return;
    }
  }
  if (s.stacks.size() > 1) {
    s.warnings.push_back(
        "series holds " + std::to_string(s.stacks.size()) +
        " image layouts (size, spacing, orientation or frame type); they are kept apart");
  }
}

}  // namespace

std::size_t SeriesInfo::frameCount() const {
  std::size_t n = 0;
  for (const auto& h : images) {
    n += h.frames;
  }
  return n;
}

std::vector<const SeriesInfo*> ScanResult::allSeries() const {
  std::vector<const SeriesInfo*> out;
  for (const auto& p : patients) {
    for (const auto& st : p.studies) {
      for (const auto& se : st.series) {
        out.push_back(&se);
      }
    }
  }
  return out;
}

const SeriesInfo* ScanResult::findSeries(const std::string& uid) const {
  for (const SeriesInfo* s : allSeries()) {
    if (s->series_uid == uid) {
      return s;
    }
  }
  return nullptr;
}

const SeriesInfo* ScanResult::largestImageSeries() const {
  const SeriesInfo* best = nullptr;
  for (const SeriesInfo* s : allSeries()) {
    if (s->images.empty()) {
      continue;
    }
    if (best == nullptr || s->frameCount() > best->frameCount() ||
        (s->frameCount() == best->frameCount() && s->series_number < best->series_number)) {
      best = s;
    }
  }
  return best;
}

ScanResult scan(const fs::path& path, const ScanOptions& options, ProgressDelegate* progress) {
  detail::requireDictionary();
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    throw InputError(path.string() + ": no such file or folder");
  }
  ScanResult result;
  result.root = path;
  std::vector<fs::path> files;
  fs::path dicomdir;
  if (fs::is_regular_file(path) && path.filename() == "DICOMDIR") {
    dicomdir = path;
  } else if (fs::is_directory(path) && fs::is_regular_file(path / "DICOMDIR")) {
    dicomdir = path / "DICOMDIR";
  }
  auto walk = [&](const fs::path& dir) {
    std::error_code walkEc;
    for (auto it = fs::recursive_directory_iterator(
             dir, fs::directory_options::skip_permission_denied, walkEc);
         it != fs::recursive_directory_iterator(); it.increment(walkEc)) {
      if (walkEc) {
        result.warnings.push_back(dir.string() + ": " + walkEc.message());
        break;
      }
      // Hidden folders are not the dataset's: a PACS retrieval in progress
      // (.idv-retrieving-*), version control, a viewer's cache.
      if (it->is_directory(walkEc) && it->path().filename().string().front() == '.') {
        it.disable_recursion_pending();
        continue;
      }
      if (it->is_regular_file(walkEc)) {
        files.push_back(it->path());
      }
    }
    std::sort(files.begin(), files.end());
  };
  if (!dicomdir.empty()) {
    try {
      detail::DicomdirListing listing = detail::listDicomdir(dicomdir);
      result.from_dicomdir = true;
      files = std::move(listing.files);
      result.warnings = std::move(listing.warnings);
    } catch (const InputError& e) {
      result.warnings.push_back(std::string(e.what()) + "; its folder was scanned instead");
      walk(dicomdir.parent_path());
    }
  } else if (fs::is_directory(path)) {
    walk(path);
  } else {
    files.push_back(path);
  }
  ScanResult listed = scanFiles(files, options, progress);
  if (result.from_dicomdir && listed.largestImageSeries() == nullptr) {
    // A DICOMDIR that names no image (stale, or a layout we do not follow): scan its folder.
    result.warnings.push_back(dicomdir.string() + ": names no image file (" +
                              std::to_string(files.size()) +
                              " files listed); its folder was scanned instead");
    result.from_dicomdir = false;
    files.clear();
    walk(dicomdir.parent_path());
    listed = scanFiles(files, options, progress);
  }
  listed.root = path;
  listed.from_dicomdir = result.from_dicomdir;
  listed.warnings.insert(listed.warnings.begin(), result.warnings.begin(), result.warnings.end());
  return listed;
}

std::vector<fs::path> filesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) {
      files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

ScanResult scanFiles(const std::vector<fs::path>& files, const ScanOptions& options,
                     ProgressDelegate* progress) {
  detail::requireDictionary();
  ScanResult result;
  result.root = files.empty() ? fs::path() : files.front().parent_path();
  result.files_seen = files.size();

  ProgressScope scope(progress, "Scanning DICOM headers");
  std::vector<std::optional<ImageHeader>> headers(files.size());
  std::vector<std::string> errors(files.size());
  std::atomic<std::size_t> done{0};
  parallelFor(
      std::size_t{0}, files.size(),
      [&](std::size_t i) {
        try {
          headers[i] = readImageHeader(files[i]);
        } catch (const InputError& e) {
          errors[i] = e.what();
        }
        const std::size_t n = ++done;
        if (n % 32 == 0 || n == files.size()) {
          scope.update(static_cast<double>(n) / static_cast<double>(files.size()));
        }
      },
      std::max(1, options.threads));

  std::map<std::string, PatientInfo> patients;
  std::map<std::string, std::map<std::string, StudyInfo>> studies;
  std::map<std::string, SeriesInfo> series;
  std::map<std::string, std::pair<std::string, std::string>> seriesParents;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (!errors[i].empty()) {
      ++result.unreadable;
      result.warnings.push_back("skipped " + errors[i]);
      continue;
    }
    if (!headers[i]) {
      ++result.non_dicom_skipped;
      if (result.non_dicom_examples.size() < 3) {
        result.non_dicom_examples.push_back(files[i]);
      }
      continue;
    }
    ++result.dicom_files;
    ImageHeader& h = *headers[i];
    if (h.is_dicomdir) {
      continue;
    }
    const std::string pid = h.patient_id + "|" + h.patient_name;
    PatientInfo& p = patients[pid];
    p.patient_id = h.patient_id;
    p.patient_name = h.patient_name;
    StudyInfo& st = studies[pid][h.study_uid];
    st.study_uid = h.study_uid;
    st.date = h.study_date;
    st.description = h.study_description;
    SeriesInfo& se = series[h.series_uid];
    seriesParents[h.series_uid] = {pid, h.study_uid};
    if (se.series_uid.empty()) {
      static_cast<SeriesIdentity&>(se) = SeriesIdentity::of(h);
      se.date = h.study_date;
      se.series_number = h.series_number;
    }
    std::string notSlice;
    if (!isImageSop(h)) {
      se.others.push_back(std::move(h));
    } else if (notSlice = notAVolumeSlice(h); !notSlice.empty()) {
      se.other_images.push_back({std::move(h), notSlice});
    } else if (h.isLocalizer()) {
      se.localizers.push_back(std::move(h));
    } else {
      se.images.push_back(std::move(h));
    }
  }
  for (auto& [uid, se] : series) {
    groupStacks(se);
    if (setAsideImagesAtOnePosition(se)) {
      se.stacks.clear();
      se.warnings.clear();
      groupStacks(se);
    }
    const auto& [pid, suid] = seriesParents[uid];
    studies[pid][suid].series.push_back(std::move(se));
  }
  for (auto& [pid, p] : patients) {
    for (auto& [suid, st] : studies[pid]) {
      std::sort(st.series.begin(), st.series.end(), [](const SeriesInfo& a, const SeriesInfo& b) {
        return a.series_number < b.series_number;
      });
      p.studies.push_back(std::move(st));
    }
    result.patients.push_back(std::move(p));
  }
  return result;
}

}  // namespace idv::dicom
