// A mesh file handed to a library reader through lumen::io::ReadMesh, its extension given by
// LUMEN_FUZZ_EXTENSION (".3ds": vtk3DSImporter, with Lumen's checks around it).
#include "lumenFuzzSupport.h"
#include "lumenMeshIO.h"

#include <vtkPolyData.h>

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  lumen::fuzz::Quiet();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  lumen::fuzz::ScratchFolder scratch;
  try
  {
    vtkSmartPointer<vtkPolyData> mesh =
      lumen::io::ReadMesh(scratch.Write(std::string("input") + LUMEN_FUZZ_EXTENSION, data, size));
    mesh->GetNumberOfCells();
  }
  catch (const lumen::Error& e)
  {
    lumen::fuzz::CheckRefusal(e);
  }
  return 0;
}
