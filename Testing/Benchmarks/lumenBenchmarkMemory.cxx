// Linked into every benchmark program: freed large blocks stay in the process, as in the lumen
// command (lumenMemory.h), so a repetition reuses the memory the one before it touched instead of
// faulting it in again. Lumen and its peers in the same program get the same heap.
#include "lumenMemory.h"

namespace
{
const bool Retained = lumen::RetainFreedMemory();
} // namespace
