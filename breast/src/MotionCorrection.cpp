#include "idv/breast/MotionCorrection.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <itkCommand.h>
#include <itkImageRegistrationMethodv4.h>
#include <itkLinearInterpolateImageFunction.h>
#include <itkMattesMutualInformationImageToImageMetricv4.h>
#include <itkRegistrationParameterScalesFromPhysicalShift.h>
#include <itkRegularStepGradientDescentOptimizerv4.h>
#include <itkResampleImageFilter.h>
#include <itkVersorRigid3DTransform.h>

#include "idv/core/Errors.h"
#include "idv/core/ItkView.h"
#include "idv/core/Parallel.h"

namespace idv::breast {
namespace {

using Image = itk::Image<float, 3>;
using Transform = itk::VersorRigid3DTransform<double>;
using Metric = itk::MattesMutualInformationImageToImageMetricv4<Image, Image>;
using Optimizer = itk::RegularStepGradientDescentOptimizerv4<double>;
using Registration = itk::ImageRegistrationMethodv4<Image, Image, Transform>;

FloatVolume asFloat(const CtVolume& v) {
  FloatVolume f(v.geometry());
  parallelFor(std::size_t{0}, f.voxelCount(),
              [&](std::size_t n) { f.data()[n] = static_cast<float>(v.data()[n]); });
  return f;
}

using PointSet = Metric::FixedSampledPointSetType;

/// Voxel centres of `fixed` on a regular lattice of about `target` points: where the metric is
/// read before and after the registration (the same points both times).
PointSet::Pointer latticePoints(const Image::Pointer& fixed, std::size_t target) {
  const auto size = fixed->GetLargestPossibleRegion().GetSize();
  const double voxels =
      static_cast<double>(size[0]) * static_cast<double>(size[1]) * static_cast<double>(size[2]);
  const auto stride = static_cast<itk::IndexValueType>(
      std::max(1.0, std::ceil(std::cbrt(voxels / static_cast<double>(target)))));
  auto points = PointSet::New();
  points->Initialize();
  itk::IdentifierType n = 0;
  Image::IndexType idx;
  for (idx[2] = 0; idx[2] < static_cast<itk::IndexValueType>(size[2]); idx[2] += stride) {
    for (idx[1] = 0; idx[1] < static_cast<itk::IndexValueType>(size[1]); idx[1] += stride) {
      for (idx[0] = 0; idx[0] < static_cast<itk::IndexValueType>(size[0]); idx[0] += stride) {
        PointSet::PointType p;
        fixed->TransformIndexToPhysicalPoint(idx, p);
        points->SetPoint(n++, p);
      }
    }
  }
  return points;
}

/// Mattes MI of moving (through t) against fixed at `points`.
double mutualInformation(const Image::Pointer& fixed, const Image::Pointer& moving,
                         const Transform::Pointer& t, const PointSet::Pointer& points, int bins) {
  auto metric = Metric::New();
  metric->SetNumberOfHistogramBins(static_cast<itk::SizeValueType>(bins));
  metric->SetFixedImage(fixed);
  metric->SetMovingImage(moving);
  metric->SetMovingTransform(t);
  metric->SetUseFixedImageGradientFilter(false);
  metric->SetUseMovingImageGradientFilter(false);
  metric->SetFixedSampledPointSet(points);
  metric->SetUseSampledPointSet(true);
  metric->Initialize();
  return metric->GetValue();
}

Vec3 toVec(const itk::Vector<double, 3>& v) {
  return {v[0], v[1], v[2]};
}

/// The optimiser's iteration observer: reports the phase's share of the bar (two levels, each up
/// to `iterations` steps) and stops the optimiser when the delegate asks to cancel.
struct IterationWatch {
  ProgressDelegate* progress;
  Optimizer* optimizer;
  Registration* registration;
  bool* cancelled;
  double phase;   ///< phases done before this one
  double phases;  ///< phases to register
  double iterations;

  static void call(itk::Object*, const itk::EventObject&, void* data) {
    auto* w = static_cast<IterationWatch*>(data);
    if (w->progress == nullptr) {
      return;
    }
    const double level = static_cast<double>(w->registration->GetCurrentLevel());
    const double step =
        std::min(1.0, static_cast<double>(w->optimizer->GetCurrentIteration()) / w->iterations);
    if (*w->cancelled || !w->progress->update((w->phase + 0.5 * (level + step)) / w->phases)) {
      *w->cancelled = true;
      w->optimizer->StopOptimization();
    }
  }
};

}  // namespace

MotionCorrected correctMotion(const DceSeries& dce, const MotionOptions& o,
                              ProgressDelegate* progress) {
  dce.validate();
  const Size3 size = dce.geometry().size();
  if (std::min({size.x, size.y, size.z}) < kMotionMinVoxels) {
    throw InputError("motion correction needs at least " + std::to_string(kMotionMinVoxels) +
                     " voxels along each axis; the study is " + std::to_string(size.x) + " x " +
                     std::to_string(size.y) + " x " + std::to_string(size.z));
  }
  ProgressScope scope(progress, "Correcting motion");
  MotionCorrected out;
  out.dce.phases.push_back(dce.phases.front());
  out.dce.times_s = dce.times_s;
  FloatVolume fixedVolume = asFloat(*dce.phases.front());
  const Image::Pointer fixed = asItkImage(fixedVolume);
  const PointSet::Pointer probe = latticePoints(fixed, o.samples);
  const Geometry& g = dce.geometry();
  const Size3 n = g.size();
  const Vec3 centre =
      g.indexToLps(Vec3{0.5 * static_cast<double>(n.x - 1), 0.5 * static_cast<double>(n.y - 1),
                        0.5 * static_cast<double>(n.z - 1)});
  for (std::size_t p = 1; p < dce.phases.size(); ++p) {
    FloatVolume movingVolume = asFloat(*dce.phases[p]);
    const Image::Pointer moving = asItkImage(movingVolume);
    auto transform = Transform::New();
    Transform::InputPointType c;
    for (unsigned a = 0; a < 3; ++a) {
      c[a] = centre[a];
    }
    transform->SetCenter(c);

    PhaseAlignment al;
    al.phase = p;
    al.metric_before = mutualInformation(fixed, moving, transform, probe, o.histogram_bins);

    auto metric = Metric::New();
    metric->SetNumberOfHistogramBins(static_cast<itk::SizeValueType>(o.histogram_bins));
    metric->SetUseFixedImageGradientFilter(false);
    metric->SetUseMovingImageGradientFilter(false);
    auto scales = itk::RegistrationParameterScalesFromPhysicalShift<Metric>::New();
    scales->SetMetric(metric);
    auto optimizer = Optimizer::New();
    optimizer->SetLearningRate(1.0);  // mm of the largest physical shift per step, at first
    optimizer->SetMinimumStepLength(o.min_step_mm);
    optimizer->SetRelaxationFactor(0.5);
    optimizer->SetNumberOfIterations(static_cast<itk::SizeValueType>(o.iterations));
    optimizer->SetReturnBestParametersAndValue(true);
    optimizer->SetScalesEstimator(scales);
    optimizer->SetDoEstimateLearningRateOnce(false);

    auto registration = Registration::New();
    registration->SetFixedImage(fixed);
    registration->SetMovingImage(moving);
    registration->SetMetric(metric);
    registration->SetOptimizer(optimizer);
    registration->SetInitialTransform(transform);
    registration->InPlaceOn();
    Registration::ShrinkFactorsArrayType shrink(2);
    shrink[0] = 2;
    shrink[1] = 1;
    Registration::SmoothingSigmasArrayType sigmas(2);
    sigmas[0] = 2.0;  // voxels; the finest level is smoothed too: noise and linear interpolation
    sigmas[1] = 1.0;  // make the unsmoothed metric rough at the scale of a voxel
    registration->SetNumberOfLevels(2);
    registration->SetShrinkFactorsPerLevel(shrink);
    registration->SetSmoothingSigmasPerLevel(sigmas);
    registration->SetSmoothingSigmasAreSpecifiedInPhysicalUnits(false);
    registration->SetMetricSamplingStrategy(Registration::RANDOM);
    registration->SetMetricSamplingPercentage(
        std::min(1.0, static_cast<double>(o.samples) / static_cast<double>(g.voxelCount())));
    registration->MetricSamplingReinitializeSeed(20261217);
    // Progress and cancel between the optimiser's iterations: a cancel stops this level and
    // every later one at its first iteration, then throws Cancelled below.
    bool cancelled = false;
    auto observer = itk::CStyleCommand::New();
    IterationWatch watch{progress,
                         optimizer.GetPointer(),
                         registration.GetPointer(),
                         &cancelled,
                         static_cast<double>(p - 1),
                         static_cast<double>(dce.phases.size() - 1),
                         static_cast<double>(o.iterations)};
    observer->SetClientData(&watch);
    observer->SetCallback(&IterationWatch::call);
    optimizer->AddObserver(itk::IterationEvent(), observer);
    try {
      registration->Update();
    } catch (const itk::ExceptionObject& e) {
      throw InputError("motion correction of phase " + std::to_string(p) +
                       " failed: " + e.GetDescription());
    }
    if (cancelled) {
      throw Cancelled();
    }
    al.iterations = static_cast<int>(optimizer->GetCurrentIteration());
    al.metric_after = mutualInformation(fixed, moving, transform, probe, o.histogram_bins);
    al.translation_mm = toVec(transform->GetTranslation());
    const auto versor = transform->GetVersor();
    const double angle = versor.GetAngle() * 180.0 / std::numbers::pi;
    al.rotation_deg = angle * toVec(versor.GetAxis());
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 q = g.indexToLps(Vec3{(corner & 1) ? static_cast<double>(n.x - 1) : 0.0,
                                       (corner & 2) ? static_cast<double>(n.y - 1) : 0.0,
                                       (corner & 4) ? static_cast<double>(n.z - 1) : 0.0});
      Transform::InputPointType x;
      for (unsigned a = 0; a < 3; ++a) {
        x[a] = q[a];
      }
      const auto y = transform->TransformPoint(x);
      al.max_displacement_mm =
          std::max(al.max_displacement_mm, norm(Vec3{y[0] - x[0], y[1] - x[1], y[2] - x[2]}));
    }

    auto resample = itk::ResampleImageFilter<Image, Image>::New();
    resample->SetInput(moving);
    resample->SetTransform(transform);
    resample->SetInterpolator(itk::LinearInterpolateImageFunction<Image, double>::New());
    resample->SetReferenceImage(fixed);
    resample->UseReferenceImageOn();
    resample->SetDefaultPixelValue(0.0F);
    resample->Update();
    const float* src = resample->GetOutput()->GetBufferPointer();
    auto corrected = std::make_shared<CtVolume>(g);
    parallelFor(std::size_t{0}, corrected->voxelCount(), [&](std::size_t v) {
      corrected->data()[v] =
          static_cast<std::int16_t>(std::clamp(std::lround(src[v]), -32768L, 32767L));
    });
    out.dce.phases.push_back(std::move(corrected));
    out.alignments.push_back(al);
    scope.update(static_cast<double>(p) / static_cast<double>(dce.phases.size() - 1));
  }
  return out;
}

}  // namespace idv::breast
