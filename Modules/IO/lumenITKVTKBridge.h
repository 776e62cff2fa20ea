// The one hand-over between ITK images and vtkImageData, both ways, keeping origin, spacing and
// direction (ITK's LPS physical frame). Debian's ITK has no ITKVtkGlue, so this is a typed buffer
// copy: the number of values copied is voxels x components and the element type is the pixel's
// component type, never a byte count guessed from another type (the classic memcpy bug).
// This is the only Lumen header that includes ITK; include it only from the .cxx files that must.
#ifndef lumenITKVTKBridge_h
#define lumenITKVTKBridge_h

#include "lumenError.h"

#include <itkImage.h>
#include <itkRGBAPixel.h>
#include <itkRGBPixel.h>
#include <itkVector.h>
#include <itkVectorImage.h>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkTypeTraits.h>

#include <algorithm>
#include <string>

namespace lumen
{
namespace io
{

/// What a pixel type is made of: its component type and how many components it has.
template <class TPixel>
struct PixelTraits
{
  using ComponentType = TPixel;
  static constexpr int Components = 1;
};
template <class T>
struct PixelTraits<itk::RGBPixel<T>>
{
  using ComponentType = T;
  static constexpr int Components = 3;
};
template <class T>
struct PixelTraits<itk::RGBAPixel<T>>
{
  using ComponentType = T;
  static constexpr int Components = 4;
};
template <class T, unsigned int N>
struct PixelTraits<itk::Vector<T, N>>
{
  using ComponentType = T;
  static constexpr int Components = static_cast<int>(N);
};

namespace detail
{
/// Copies the frame of an ITK image's buffered region into `output` (extent starts at 0; the
/// origin is the physical point of the region's first voxel).
template <class TImage>
void CopyFrameToVTK(const TImage* image, vtkImageData* output)
{
  const auto region = image->GetBufferedRegion();
  const auto size = region.GetSize();
  typename TImage::PointType first;
  image->TransformIndexToPhysicalPoint(region.GetIndex(), first);
  const auto& spacing = image->GetSpacing();
  const auto& direction = image->GetDirection();
  double elements[9];
  for (unsigned int r = 0; r < 3; ++r)
  {
    for (unsigned int c = 0; c < 3; ++c)
    {
      elements[3 * r + c] = direction(r, c);
    }
  }
  output->SetExtent(0, static_cast<int>(size[0]) - 1, 0, static_cast<int>(size[1]) - 1, 0,
    static_cast<int>(size[2]) - 1);
  output->SetSpacing(spacing[0], spacing[1], spacing[2]);
  output->SetOrigin(first[0], first[1], first[2]);
  output->SetDirectionMatrix(elements);
}

/// Copies the frame of `input` (extent start folded into the origin) into an ITK image.
template <class TImage>
void CopyFrameToITK(vtkImageData* input, TImage* image)
{
  int extent[6];
  input->GetExtent(extent);
  double first[3];
  input->TransformIndexToPhysicalPoint(extent[0], extent[2], extent[4], first);
  typename TImage::RegionType region;
  typename TImage::SizeType size;
  for (unsigned int i = 0; i < 3; ++i)
  {
    size[i] = static_cast<itk::SizeValueType>(extent[2 * i + 1] - extent[2 * i] + 1);
  }
  region.SetSize(size);
  image->SetRegions(region);
  const double* spacing = input->GetSpacing();
  typename TImage::SpacingType itkSpacing;
  typename TImage::PointType origin;
  typename TImage::DirectionType direction;
  const double* elements = input->GetDirectionMatrix()->GetData();
  for (unsigned int r = 0; r < 3; ++r)
  {
    itkSpacing[r] = spacing[r];
    origin[r] = first[r];
    for (unsigned int c = 0; c < 3; ++c)
    {
      direction(r, c) = elements[3 * r + c];
    }
  }
  image->SetSpacing(itkSpacing);
  image->SetOrigin(origin);
  image->SetDirection(direction);
}

/// Checks that `input` holds `components` values of VTK type `vtkType` per voxel.
inline vtkDataArray* CheckScalars(vtkImageData* input, int vtkType, int components)
{
  vtkDataArray* scalars = input ? input->GetPointData()->GetScalars() : nullptr;
  if (!scalars)
  {
    throw Error("image hand-over to ITK: the image has no voxel values");
  }
  if (scalars->GetDataType() != vtkType || scalars->GetNumberOfComponents() != components)
  {
    throw Error(std::string("image hand-over to ITK: the image holds ") +
      std::to_string(scalars->GetNumberOfComponents()) + " x " + scalars->GetDataTypeAsString() +
      " per voxel, expected " + std::to_string(components) + " x " +
      vtkImageScalarTypeNameMacro(vtkType));
  }
  return scalars;
}
} // namespace detail

/// itk::Image<TPixel, 3> (scalar, RGB, RGBA or fixed-length vector pixels) -> vtkImageData with
/// the same values, origin, spacing and direction. The values are copied.
template <class TPixel>
vtkSmartPointer<vtkImageData> ITKToVTK(const itk::Image<TPixel, 3>* image)
{
  using Traits = PixelTraits<TPixel>;
  using Component = typename Traits::ComponentType;
  auto output = vtkSmartPointer<vtkImageData>::New();
  detail::CopyFrameToVTK(image, output.Get());
  output->AllocateScalars(vtkTypeTraits<Component>::VTKTypeID(), Traits::Components);
  const size_t values =
    static_cast<size_t>(image->GetBufferedRegion().GetNumberOfPixels()) * Traits::Components;
  const auto* source = reinterpret_cast<const Component*>(image->GetBufferPointer());
  auto* target = static_cast<Component*>(output->GetScalarPointer());
  std::copy_n(source, values, target);
  return output;
}

/// itk::VectorImage<T, 3> (any number of components) -> vtkImageData.
template <class T>
vtkSmartPointer<vtkImageData> ITKToVTK(const itk::VectorImage<T, 3>* image)
{
  const int components = static_cast<int>(image->GetNumberOfComponentsPerPixel());
  auto output = vtkSmartPointer<vtkImageData>::New();
  detail::CopyFrameToVTK(image, output.Get());
  output->AllocateScalars(vtkTypeTraits<T>::VTKTypeID(), components);
  const size_t values =
    static_cast<size_t>(image->GetBufferedRegion().GetNumberOfPixels()) * components;
  std::copy_n(image->GetBufferPointer(), values, static_cast<T*>(output->GetScalarPointer()));
  return output;
}

/// vtkImageData -> itk::Image<TPixel, 3>. The image's scalar type and number of components must
/// match TPixel exactly (no silent conversion); throws lumen::Error otherwise.
template <class TPixel>
typename itk::Image<TPixel, 3>::Pointer VTKToITK(vtkImageData* input)
{
  using Traits = PixelTraits<TPixel>;
  using Component = typename Traits::ComponentType;
  vtkDataArray* scalars =
    detail::CheckScalars(input, vtkTypeTraits<Component>::VTKTypeID(), Traits::Components);
  using ImageType = itk::Image<TPixel, 3>;
  auto image = ImageType::New();
  detail::CopyFrameToITK(input, image.GetPointer());
  image->Allocate();
  const size_t values =
    static_cast<size_t>(image->GetBufferedRegion().GetNumberOfPixels()) * Traits::Components;
  if (static_cast<size_t>(scalars->GetNumberOfValues()) != values)
  {
    throw Error("image hand-over to ITK: the image's values do not match its dimensions");
  }
  std::copy_n(static_cast<const Component*>(scalars->GetVoidPointer(0)), values,
    reinterpret_cast<Component*>(image->GetBufferPointer()));
  return image;
}

/// vtkImageData with any number of components of type T -> itk::VectorImage<T, 3>.
template <class T>
typename itk::VectorImage<T, 3>::Pointer VTKToITKVector(vtkImageData* input)
{
  vtkDataArray* first = input ? input->GetPointData()->GetScalars() : nullptr;
  const int components = first ? first->GetNumberOfComponents() : 1;
  vtkDataArray* scalars = detail::CheckScalars(input, vtkTypeTraits<T>::VTKTypeID(), components);
  using ImageType = itk::VectorImage<T, 3>;
  auto image = ImageType::New();
  detail::CopyFrameToITK(input, image.GetPointer());
  image->SetNumberOfComponentsPerPixel(static_cast<unsigned int>(components));
  image->Allocate();
  const size_t values =
    static_cast<size_t>(image->GetBufferedRegion().GetNumberOfPixels()) * components;
  if (static_cast<size_t>(scalars->GetNumberOfValues()) != values)
  {
    throw Error("image hand-over to ITK: the image's values do not match its dimensions");
  }
  std::copy_n(static_cast<const T*>(scalars->GetVoidPointer(0)), values, image->GetBufferPointer());
  return image;
}

} // namespace io
} // namespace lumen

#endif
