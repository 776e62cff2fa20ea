// Reading and writing volumes in every form users bring them: a DICOM series folder, NRRD,
// MetaImage (.mha/.mhd), NIfTI (.nii/.nii.gz), and a stack of 2D images (PNG, JPEG, BMP, TIFF;
// grey or RGB) with spacing given by the user — the form the Visible Human cryosections come in.
// A volume is a vtkImageData in the image's physical (LPS, mm) frame: origin, spacing and the
// direction matrix are kept exactly as ITK read them. Scalar volumes keep their pixel type
// (CT in HU after rescale slope/intercept); colour volumes have three uint8 components.
#ifndef lumenVolumeIO_h
#define lumenVolumeIO_h

#include "lumenGeometry.h"
#include "lumenProgress.h"

#include <vtkSmartPointer.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

class vtkImageData;

namespace lumen
{
namespace io
{

struct VolumeReadOptions
{
  /// Spacing (mm) of a 2D image stack: x, y within a slice, z between slices. Required for a
  /// stack; ignored for formats that store their own spacing.
  std::optional<std::array<double, 3>> StackSpacing;
  /// Origin (mm) of a 2D image stack (default 0,0,0).
  std::array<double, 3> StackOrigin{ 0.0, 0.0, 0.0 };
  /// DICOM folder with several series: the SeriesInstanceUID to read (empty: there must be one).
  std::string SeriesUid;
  /// Most bytes the voxels may take (0: the memory the system has available). A header that
  /// announces more is refused before anything is allocated.
  std::uint64_t MemoryLimit = 0;
};

/// Reads a volume from a file or a folder (DICOM series, or a folder of 2D slice images).
/// Throws lumen::Error naming the file and the reason (missing, no DICOM, mixed series, empty
/// stack, truncated or unreadable file, unknown extension, NaN/Inf is allowed but reported by
/// info). Throws lumen::ParameterError for a stack without spacing.
vtkSmartPointer<vtkImageData> ReadVolume(const std::filesystem::path& path,
  const VolumeReadOptions& options = {}, const Progress& progress = {});

/// Writes a volume by extension (.nrrd, .nhdr, .mha, .mhd, .nii, .nii.gz), atomically, keeping
/// origin, spacing and direction. Throws lumen::Error for an unknown extension or a failed write.
void WriteVolume(vtkImageData* image, const std::filesystem::path& path);

/// True when the path's extension (or folder) is one ReadVolume understands.
bool IsVolumePath(const std::filesystem::path& path);

/// The physical frame of a vtkImageData (size, spacing, origin, direction).
ImageGeometry GetGeometry(vtkImageData* image);

/// Applies a frame to a vtkImageData (dimensions must already match `geometry.Size`).
void SetGeometry(vtkImageData* image, const ImageGeometry& geometry);

} // namespace io
} // namespace lumen

#endif
