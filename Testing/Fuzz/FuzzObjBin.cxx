// ObjBIN: the byte parser on the input itself, then the file reader (length check, mesh) on the
// input written as a .objbin file.
#include "lumenFuzzSupport.h"
#include "lumenMeshIO.h"
#include "lumenObjBin.h"

#include <vtkPolyData.h>

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  lumen::fuzz::Quiet();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  try
  {
    const lumen::io::ObjBinData parsed = lumen::io::ParseObjBin(data, size, "input");
    // What was parsed writes back to the same bytes.
    const std::string again = lumen::io::SerializeObjBin(parsed);
    if (again.size() != size || std::memcmp(again.data(), data, size) != 0)
    {
      std::fprintf(stderr, "lumen-fuzz: ObjBIN does not serialize back to its bytes\n");
      std::abort();
    }
  }
  catch (const lumen::Error& e)
  {
    lumen::fuzz::CheckRefusal(e);
  }
  lumen::fuzz::ScratchFolder scratch;
  try
  {
    vtkSmartPointer<vtkPolyData> mesh =
      lumen::io::ReadMesh(scratch.Write("input.objbin", data, size));
    mesh->GetNumberOfCells();
  }
  catch (const lumen::Error& e)
  {
    lumen::fuzz::CheckRefusal(e);
  }
  return 0;
}
