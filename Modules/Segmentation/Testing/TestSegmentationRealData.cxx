// Segmentation on real CT (skipped when the shared data is absent). Leak rule for the airway:
// the volume stays within what a trachea and main bronchi hold (10 .. 100 mL), and no mask voxel
// has a 5 mm neighbourhood that is mostly lung parenchyma (-900 .. -400 HU): airway lumen is
// surrounded by its own air and its wall, parenchyma only after a leak.
#include "lumenSegmentation.h"
#include "lumenTestSupport.h"
#include "lumenVolumeIO.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>

#include <algorithm>
#include <iostream>

using namespace lumen;
using namespace lumen::segmentation;

TEST(SegmentationRealData, ChestAirwayFromOneTracheaSeedDoesNotLeakIntoTheLungs)
{
  LUMEN_REQUIRE_SHARED_DATA("chest-ct-dicom");
  auto volume = io::ReadVolume(test::SharedDataDir() / "chest-ct-dicom");
  SegmentationParameters p;
  p.Seeds = { Seed{ { -13.67, 70.4, 35.5 }, 4.0 } }; // trachea, about 7 cm above the carina
  const SegmentationResult r = Segment(volume, p);
  const ImageGeometry g = io::GetGeometry(volume);
  std::cout << "chest airway: " << r.Statistics.ToJson().dump() << std::endl;
  EXPECT_GE(r.Statistics.VolumeMl, 10.0);
  EXPECT_LE(r.Statistics.VolumeMl, 100.0);
  EXPECT_FALSE(r.Statistics.TouchesVolumeBorder);

  vtkDataArray* hu = volume->GetPointData()->GetScalars();
  const auto* mask = static_cast<const unsigned char*>(r.Mask->GetScalarPointer());
  int reach[3];
  for (int a = 0; a < 3; ++a)
  {
    reach[a] = static_cast<int>(5.0 / g.Spacing[a]);
  }
  long long leaking = 0;
  int kMin = g.Size[2], kMax = -1;
  for (int k = 0; k < g.Size[2]; ++k)
    for (int j = 0; j < g.Size[1]; ++j)
      for (int i = 0; i < g.Size[0]; ++i)
      {
        const size_t index =
          i + static_cast<size_t>(g.Size[0]) * (j + static_cast<size_t>(g.Size[1]) * k);
        if (!mask[index])
        {
          continue;
        }
        kMin = std::min(kMin, k);
        kMax = std::max(kMax, k);
        long long n = 0, parenchyma = 0;
        for (int dk = -reach[2]; dk <= reach[2]; ++dk)
          for (int dj = -reach[1]; dj <= reach[1]; ++dj)
            for (int di = -reach[0]; di <= reach[0]; ++di)
            {
              const int x = i + di, y = j + dj, z = k + dk;
              if (x < 0 || y < 0 || z < 0 || x >= g.Size[0] || y >= g.Size[1] || z >= g.Size[2])
              {
                continue;
              }
              const double dx = di * g.Spacing[0], dy = dj * g.Spacing[1], dz = dk * g.Spacing[2];
              if (dx * dx + dy * dy + dz * dz > 25.0)
              {
                continue;
              }
              const double v = hu->GetComponent(
                x + static_cast<vtkIdType>(g.Size[0]) * (y + static_cast<vtkIdType>(g.Size[1]) * z),
                0);
              ++n;
              parenchyma += (v >= -900.0 && v <= -400.0) ? 1 : 0;
            }
        leaking += (2 * parenchyma > n) ? 1 : 0;
      }
  std::cout << "chest airway: extent " << (kMax - kMin + 1) * g.Spacing[2] << " mm, " << leaking
            << " voxels in parenchyma" << std::endl;
  EXPECT_EQ(leaking, 0);
  // The trachea alone is over 10 cm long; the extent must stay within the chest (< 25 cm).
  EXPECT_GE((kMax - kMin + 1) * g.Spacing[2], 60.0);
  EXPECT_LE((kMax - kMin + 1) * g.Spacing[2], 250.0);
}
