// For the Mesh and Texture stages' own loops: a fixed two-way split of a loop for the dual graph
// and the lapped texture mapping, whose results must not depend on the machine or the thread
// count.
#ifndef lumenTwoHalves_h
#define lumenTwoHalves_h

#include <vtkSMPTools.h>
#include <vtkType.h>

namespace lumen
{
namespace mesh
{
namespace detail
{

/// Runs body(begin, end, half) over [0, n) in two fixed halves, as two tasks of VTK's SMP pool
/// (TBB here): an idle worker takes one, and when none is free (a loaded machine) the calling
/// thread runs both instead of waiting for a thread to be scheduled. Below `minimum` both halves
/// run on the calling thread. The split does not depend on the machine, so neither does the
/// result. body must not throw.
template <class Body>
void TwoHalves(vtkIdType n, vtkIdType minimum, Body&& body)
{
  const vtkIdType middle = n / 2;
  auto half = [&](vtkIdType h)
  {
    if (h == 0)
    {
      body(vtkIdType(0), middle, 0);
    }
    else
    {
      body(middle, n, 1);
    }
  };
  if (n < minimum)
  {
    half(0);
    half(1);
    return;
  }
  vtkSMPTools::For(0, 2, 1,
    [&half](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType h = begin; h < end; ++h)
      {
        half(h);
      }
    });
}

} // namespace detail
} // namespace mesh
} // namespace lumen

#endif
