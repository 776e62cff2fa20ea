// The child process a DICOM series is read in: its image, error, progress and log messages come
// back whole; its abort or crash, or a cancel, leaves this process running with a one-line error
// (or CancelledError) and no child left behind.
#include "lumenChildProcessRead.h"
#include "lumenError.h"
#include "lumenLog.h"

#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkMatrix3x3.h>
#include <vtkPointData.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <sys/wait.h>

using namespace lumen;
using lumen::io::detail::ReadInChildProcess;

namespace
{

vtkSmartPointer<vtkImageData> MakeImage(int type, int components)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetExtent(0, 6, 0, 4, 0, 2);
  image->SetSpacing(0.7, 0.8, 2.5);
  image->SetOrigin(-120.0, 35.5, 7.25);
  const double direction[9] = { 0, 1, 0, -1, 0, 0, 0, 0, 1 };
  image->SetDirectionMatrix(direction);
  image->AllocateScalars(type, components);
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  scalars->SetName("DICOMImage");
  for (vtkIdType i = 0; i < scalars->GetNumberOfValues(); ++i)
  {
    scalars->SetVariantValue(i, vtkVariant(static_cast<int>((i * 37) % 251) - 100));
  }
  return image;
}

/// No child of this process is left (running or a zombie).
bool NoChildLeft()
{
  errno = 0;
  return ::waitpid(-1, nullptr, WNOHANG) < 0 && errno == ECHILD;
}

std::string ErrorOf(const io::detail::ImageReadFunction& read)
{
  try
  {
    ReadInChildProcess("the DICOM series in 'scans'", "GDCM", read, Progress());
  }
  catch (const CancelledError&)
  {
    return "cancelled";
  }
  catch (const Error& e)
  {
    return e.what();
  }
  return "(no error)";
}

} // namespace

TEST(ChildProcessRead, ImageComesBackWithItsGeometryScalarsAndName)
{
  for (const auto& [type, components] : std::vector<std::pair<int, int>>{
         { VTK_SHORT, 1 }, { VTK_UNSIGNED_CHAR, 3 }, { VTK_FLOAT, 1 }, { VTK_INT, 1 } })
  {
    const vtkSmartPointer<vtkImageData> expected = MakeImage(type, components);
    const vtkSmartPointer<vtkImageData> image = ReadInChildProcess(
      "a test image", "GDCM", [&](const Progress&) { return MakeImage(type, components); },
      Progress());
    ASSERT_TRUE(image);
    int a[6], b[6];
    image->GetExtent(a);
    expected->GetExtent(b);
    EXPECT_TRUE(std::equal(a, a + 6, b));
    for (int i = 0; i < 3; ++i)
    {
      EXPECT_EQ(image->GetSpacing()[i], expected->GetSpacing()[i]);
      EXPECT_EQ(image->GetOrigin()[i], expected->GetOrigin()[i]);
    }
    for (int i = 0; i < 9; ++i)
    {
      EXPECT_EQ(
        image->GetDirectionMatrix()->GetData()[i], expected->GetDirectionMatrix()->GetData()[i]);
    }
    vtkDataArray* got = image->GetPointData()->GetScalars();
    vtkDataArray* want = expected->GetPointData()->GetScalars();
    ASSERT_EQ(got->GetDataType(), type);
    ASSERT_EQ(got->GetNumberOfComponents(), components);
    ASSERT_EQ(got->GetNumberOfValues(), want->GetNumberOfValues());
    EXPECT_STREQ(got->GetName(), "DICOMImage");
    EXPECT_EQ(0,
      std::memcmp(got->GetVoidPointer(0), want->GetVoidPointer(0),
        static_cast<size_t>(got->GetNumberOfValues()) * got->GetDataTypeSize()));
  }
  EXPECT_TRUE(NoChildLeft());
}

TEST(ChildProcessRead, AnErrorKeepsItsMessage)
{
  EXPECT_EQ(
    ErrorOf([](const Progress&) -> vtkSmartPointer<vtkImageData>
      { throw Error("folder 'scans' holds 2 DICOM series; choose one with --series UID"); }),
    "folder 'scans' holds 2 DICOM series; choose one with --series UID");
  EXPECT_EQ(ErrorOf([](const Progress&) { return vtkSmartPointer<vtkImageData>(); }),
    "the reader gave no voxels");
  EXPECT_TRUE(NoChildLeft());
}

TEST(ChildProcessRead, AnAbortOrACrashBecomesAnErrorNamingTheInputAndTheLibrary)
{
  EXPECT_EQ(ErrorOf(
              [](const Progress&) -> vtkSmartPointer<vtkImageData>
              {
                std::abort(); // as a failed assert() in the library
              }),
    "cannot read the DICOM series in 'scans': GDCM crashed on it (SIGABRT, Aborted); the file is "
    "damaged or in a form GDCM cannot read");
  const std::string segv = ErrorOf(
    [](const Progress&) -> vtkSmartPointer<vtkImageData>
    {
      std::raise(SIGSEGV);
      return nullptr;
    });
  EXPECT_NE(segv.find("GDCM crashed on it (SIGSEGV"), std::string::npos) << segv;
  EXPECT_EQ(ErrorOf([](const Progress&) -> vtkSmartPointer<vtkImageData> { std::_Exit(3); }),
    "cannot read the DICOM series in 'scans': GDCM's reading process ended without a result (exit "
    "code 3)");
  EXPECT_TRUE(NoChildLeft());
}

TEST(ChildProcessRead, ProgressAndLogMessagesReachThisProcess)
{
  std::vector<double> fractions;
  const Progress progress([&](double f, const std::string&) { fractions.push_back(f); });
  std::vector<std::string> warnings;
  log::SetSink(
    [&](log::Level level, const std::string& message)
    {
      if (level == log::Level::Warning)
      {
        warnings.push_back(message);
      }
    });
  const vtkSmartPointer<vtkImageData> image = ReadInChildProcess(
    "a test image", "GDCM",
    [](const Progress& p)
    {
      p.Report(0.25);
      log::Warning("slice 3 has no Image Position");
      p.Report(0.75);
      return MakeImage(VTK_SHORT, 1);
    },
    progress.Sub(0.5, 1.0));
  log::SetSink(nullptr);
  ASSERT_TRUE(image);
  ASSERT_EQ(fractions.size(), 2u);
  EXPECT_DOUBLE_EQ(fractions[0], 0.625);
  EXPECT_DOUBLE_EQ(fractions[1], 0.875);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], "slice 3 has no Image Position");
}

TEST(ChildProcessRead, ACancelKillsTheChildSoon)
{
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  const Progress progress([](double, const std::string&) {}, cancel);
  std::thread canceller(
    [cancel]
    {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      *cancel = true;
    });
  const auto start = std::chrono::steady_clock::now();
  bool cancelled = false;
  try
  {
    // A child that hangs without a word, as a library in an endless loop.
    ReadInChildProcess(
      "a test image", "GDCM",
      [](const Progress&) -> vtkSmartPointer<vtkImageData>
      {
        for (;;)
        {
          std::this_thread::sleep_for(std::chrono::seconds(1));
        }
      },
      progress);
  }
  catch (const CancelledError&)
  {
    cancelled = true;
  }
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  canceller.join();
  EXPECT_TRUE(cancelled);
  EXPECT_LT(seconds, 0.3 + 0.5);
  EXPECT_TRUE(NoChildLeft());
}
