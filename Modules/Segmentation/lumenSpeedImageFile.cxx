// A speed image brought from elsewhere (speed_image, --speed-image), as ITK-SNAP lets a user load
// a precomputed speed image: a learned model's organ probability map, say. It is read with the IO
// module's volume reader, checked, turned into a speed in [-1, 1] and resampled (ITK, linear)
// onto the volume's grid when its own grid differs.
#include "lumenError.h"
#include "lumenITKVTKBridge.h"
#include "lumenLog.h"
#include "lumenSegmentation.h"
#include "lumenVolumeIO.h"

#include <itkLinearInterpolateImageFunction.h>
#include <itkResampleImageFilter.h>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace lumen
{
namespace segmentation
{
namespace
{
using FloatImage = itk::Image<float, 3>;

/// The speed image's values as floats (one component), with their range; throws naming `file`
/// for more than one component or a value that is not finite.
vtkSmartPointer<vtkImageData> FloatValues(
  vtkImageData* image, const std::string& file, std::array<double, 2>& range)
{
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  if (!scalars || scalars->GetNumberOfTuples() == 0)
  {
    throw Error("speed image " + file + ": it has no voxel values");
  }
  if (scalars->GetNumberOfComponents() != 1)
  {
    throw Error("speed image " + file + ": it has " +
      std::to_string(scalars->GetNumberOfComponents()) +
      " components per voxel; a speed or probability image has one");
  }
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->SetDimensions(image->GetDimensions());
  io::SetGeometry(out, io::GetGeometry(image));
  out->AllocateScalars(VTK_FLOAT, 1);
  float* values = static_cast<float*>(out->GetScalarPointer());
  const vtkIdType n = scalars->GetNumberOfTuples();
  range = { std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest() };
  long long notFinite = 0;
  switch (scalars->GetDataType())
  {
    vtkTemplateMacro({
      const auto* in = static_cast<const VTK_TT*>(scalars->GetVoidPointer(0));
      for (vtkIdType i = 0; i < n; ++i)
      {
        const double x = static_cast<double>(in[i]);
        if (!std::isfinite(x))
        {
          ++notFinite;
          continue;
        }
        range[0] = std::min(range[0], x);
        range[1] = std::max(range[1], x);
        values[i] = static_cast<float>(x);
      }
    });
    default:
      throw Error("speed image " + file + ": unsupported voxel type " +
        std::string(scalars->GetDataTypeAsString()));
  }
  if (notFinite > 0)
  {
    throw Error("speed image " + file + ": " + std::to_string(notFinite) +
      " voxels are NaN or infinite; a speed image needs a finite value everywhere");
  }
  return out;
}

/// True when both grids are the same (size, spacing, origin, direction) to within a thousandth
/// of a voxel.
bool SameGrid(const ImageGeometry& a, const ImageGeometry& b)
{
  for (int i = 0; i < 3; ++i)
  {
    const double tolerance = 1e-3 * std::min(a.Spacing[i], b.Spacing[i]);
    if (a.Size[i] != b.Size[i] || std::abs(a.Spacing[i] - b.Spacing[i]) > tolerance ||
      std::abs(a.Origin[i] - b.Origin[i]) > tolerance)
    {
      return false;
    }
  }
  for (int i = 0; i < 9; ++i)
  {
    if (std::abs(a.Direction[i] - b.Direction[i]) > 1e-6)
    {
      return false;
    }
  }
  return true;
}

/// The physical box (mm, LPS) of a grid's voxel centres, as text for an error message.
std::string BoxText(const ImageGeometry& g)
{
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(std::numeric_limits<double>::lowest());
  for (int corner = 0; corner < 8; ++corner)
  {
    const Eigen::Vector3d index((corner & 1) ? g.Size[0] - 1 : 0, (corner & 2) ? g.Size[1] - 1 : 0,
      (corner & 4) ? g.Size[2] - 1 : 0);
    const Eigen::Vector3d p = g.IndexToPhysical(index);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << "x " << lo[0] << " .. " << hi[0] << ", y " << lo[1]
    << " .. " << hi[1] << ", z " << lo[2] << " .. " << hi[2] << " mm";
  return s.str();
}

/// `speed` on the grid of `volume` (ITK's resample filter, linear interpolation); voxels outside
/// the speed image are NaN.
vtkSmartPointer<vtkImageData> ResampleOntoVolume(
  vtkImageData* speed, vtkImageData* volume, const std::string& file)
{
  try
  {
    FloatImage::Pointer input = io::VTKToITK<float>(speed);
    auto grid = FloatImage::New();
    io::detail::CopyFrameToITK(volume, grid.GetPointer());
    using Resample = itk::ResampleImageFilter<FloatImage, FloatImage>;
    auto resample = Resample::New();
    resample->SetInput(input);
    resample->SetInterpolator(itk::LinearInterpolateImageFunction<FloatImage, double>::New());
    resample->SetOutputParametersFromImage(grid);
    resample->SetDefaultPixelValue(std::numeric_limits<float>::quiet_NaN());
    resample->Update();
    return io::ITKToVTK<float>(resample->GetOutput());
  }
  catch (const itk::ExceptionObject& e)
  {
    throw Error("speed image " + file +
      ": resampling onto the volume's grid failed: " + std::string(e.GetDescription()));
  }
}
} // namespace

vtkSmartPointer<vtkImageData> ReadSpeedImage(
  const std::filesystem::path& path, vtkImageData* volume, const Progress& progress)
{
  const std::string file = Quoted(path);
  vtkSmartPointer<vtkImageData> read;
  try
  {
    read = io::ReadVolume(path, {}, progress.Sub(0.0, 0.5));
  }
  catch (const CancelledError&)
  {
    throw;
  }
  catch (const Error& e)
  {
    // "cannot read 'file': why" becomes "speed image 'file': why".
    std::string message = e.what();
    const std::string prefix = "cannot read " + file + ": ";
    if (message.rfind(prefix, 0) == 0)
    {
      message.erase(0, prefix.size());
    }
    throw Error("speed image " + file + ": " + message);
  }
  std::array<double, 2> range{};
  vtkSmartPointer<vtkImageData> speed = FloatValues(read, file, range);
  // All values in [0, 1]: a probability (or a 0/1 mask), mapped to 2p - 1 so the speed is
  // positive inside, as ITK-SNAP's region speeds are. Else a speed in [-1, 1], used as it is.
  const bool probability = range[0] >= 0.0 && range[1] <= 1.0;
  if (!probability && (range[0] < -1.0 || range[1] > 1.0))
  {
    std::ostringstream s;
    s << "speed image " << file << ": its values " << range[0] << " .. " << range[1]
      << " are neither a probability map in [0, 1] nor a speed in [-1, 1]";
    throw Error(s.str());
  }
  if (probability)
  {
    float* v = static_cast<float*>(speed->GetScalarPointer());
    for (vtkIdType i = 0, n = speed->GetNumberOfPoints(); i < n; ++i)
    {
      v[i] = 2.0f * v[i] - 1.0f;
    }
  }
  progress.Report(0.6);
  const ImageGeometry own = io::GetGeometry(speed);
  const ImageGeometry target = io::GetGeometry(volume);
  const bool resampled = !SameGrid(own, target);
  long long outside = 0;
  if (resampled)
  {
    speed = ResampleOntoVolume(speed, volume, file);
    // Where the speed image does not reach, the volume is outside the organ.
    float* v = static_cast<float*>(speed->GetScalarPointer());
    const vtkIdType n = speed->GetNumberOfPoints();
    for (vtkIdType i = 0; i < n; ++i)
    {
      if (std::isnan(v[i]))
      {
        v[i] = -1.0f;
        ++outside;
      }
    }
    if (outside == n)
    {
      throw Error("speed image " + file + ": it does not overlap the volume (speed image " +
        BoxText(own) + "; volume " + BoxText(target) + ")");
    }
  }
  std::ostringstream s;
  s << std::setprecision(3) << "segmentation: speed image " << file << " ("
    << (probability ? "a probability map in [0, 1], as speed 2p - 1" : "a speed in [-1, 1]")
    << ", values " << range[0] << " .. " << range[1] << ")";
  if (resampled)
  {
    s << " resampled onto the volume's grid; "
      << 100.0 * outside / std::max<vtkIdType>(1, speed->GetNumberOfPoints())
      << " % of the volume lies outside it (speed -1 there)";
  }
  log::Info(s.str());
  progress.Report(1.0);
  return speed;
}

} // namespace segmentation
} // namespace lumen
