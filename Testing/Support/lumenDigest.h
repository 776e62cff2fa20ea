// Digests of a stage's exact output for the tests that prove a restructuring kept it bit for bit:
// 64-bit FNV-1a over an image's scalars or a polydata's points, lines and point-data arrays.
#ifndef lumenDigest_h
#define lumenDigest_h

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <cstdint>
#include <iomanip>
#include <sstream>
#include <string>

namespace lumen
{
namespace test
{

/// 64-bit FNV-1a, fed piece by piece.
class Fnv1a
{
public:
  void Add(const void* data, size_t bytes)
  {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; ++i)
    {
      this->Hash = (this->Hash ^ p[i]) * 0x100000001b3ULL;
    }
  }
  template <typename T>
  void AddValue(const T& value)
  {
    this->Add(&value, sizeof(T));
  }
  void AddString(const std::string& text) { this->Add(text.data(), text.size() + 1); }
  std::uint64_t Get() const { return this->Hash; }

private:
  std::uint64_t Hash = 0xcbf29ce484222325ULL;
};

inline std::string Hex(std::uint64_t value)
{
  std::ostringstream s;
  s << "0x" << std::hex << std::setw(16) << std::setfill('0') << value;
  return s.str();
}

/// The image's dimensions, scalar type and scalar bytes.
inline void AddImage(Fnv1a& hash, vtkImageData* image)
{
  int dimensions[3];
  image->GetDimensions(dimensions);
  hash.Add(dimensions, sizeof(dimensions));
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  hash.AddValue(scalars->GetDataType());
  hash.Add(scalars->GetVoidPointer(0),
    static_cast<size_t>(scalars->GetNumberOfTuples()) * scalars->GetNumberOfComponents() *
      scalars->GetDataTypeSize());
}

/// The points (as doubles), the lines' point ids and every point-data array (name, components
/// and values as doubles) in the order they are stored.
inline void AddPolyData(Fnv1a& hash, vtkPolyData* data)
{
  const vtkIdType points = data->GetNumberOfPoints();
  hash.AddValue(points);
  for (vtkIdType i = 0; i < points; ++i)
  {
    double x[3];
    data->GetPoint(i, x);
    hash.Add(x, sizeof(x));
  }
  vtkCellArray* lines = data->GetLines();
  hash.AddValue(lines ? lines->GetNumberOfCells() : vtkIdType(0));
  if (lines)
  {
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < lines->GetNumberOfCells(); ++c)
    {
      lines->GetCellAtId(c, ids);
      for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
      {
        hash.AddValue(ids->GetId(k));
      }
    }
  }
  vtkPointData* pointData = data->GetPointData();
  for (int a = 0; a < pointData->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* array = pointData->GetArray(a);
    if (!array)
    {
      continue;
    }
    hash.AddString(array->GetName() ? array->GetName() : "");
    hash.AddValue(array->GetNumberOfComponents());
    for (vtkIdType i = 0; i < array->GetNumberOfTuples(); ++i)
    {
      for (int c = 0; c < array->GetNumberOfComponents(); ++c)
      {
        hash.AddValue(array->GetComponent(i, c));
      }
    }
  }
}

} // namespace test
} // namespace lumen

#endif
