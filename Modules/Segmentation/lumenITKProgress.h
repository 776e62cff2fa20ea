// Maps an ITK filter's progress events to lumen::Progress and the user's cancel request to the
// filter's AbortGenerateData (never throwing through ITK). Included only by the ITK sources.
#ifndef lumenITKProgress_h
#define lumenITKProgress_h

#include "lumenError.h"
#include "lumenProgress.h"
#include "lumenSegmentation.h"

#include <itkCommand.h>
#include <itkProcessObject.h>

#include <string>

namespace lumen
{
namespace segmentation
{
namespace detail
{

/// Reports `filter`'s progress to `progress`, or, once a cancel was asked for, asks the filter to
/// abort (it throws itk::ProcessAborted at its next check); never throws.
inline void ReportFilterProgress(itk::ProcessObject* filter, const Progress& progress)
{
  if (progress.IsCancelled())
  {
    filter->AbortGenerateDataOn();
    return;
  }
  try
  {
    progress.Report(filter->GetProgress());
  }
  catch (...)
  {
    filter->AbortGenerateDataOn();
  }
}

/// Runs `filter->Update()` with progress and cancellation; ITK errors become lumen::Error naming
/// `what`, an abort becomes lumen::CancelledError.
inline void RunITKFilter(itk::ProcessObject* filter, const Progress& progress,
  const RunOptions& options, const std::string& what)
{
  if (options.Threads > 0)
  {
    filter->SetNumberOfWorkUnits(static_cast<itk::ThreadIdType>(options.Threads));
  }
  auto command = itk::CStyleCommand::New();
  struct Context
  {
    itk::ProcessObject* Filter;
    const Progress* Reporter;
  } context{ filter, &progress };
  command->SetClientData(&context);
  command->SetCallback(
    [](itk::Object*, const itk::EventObject&, void* data)
    {
      auto* c = static_cast<Context*>(data);
      ReportFilterProgress(c->Filter, *c->Reporter);
    });
  const unsigned long progressTag = filter->AddObserver(itk::ProgressEvent(), command);
  const unsigned long iterationTag = filter->AddObserver(itk::IterationEvent(), command);
  progress.CheckCancelled();
  try
  {
    filter->Update();
  }
  catch (const itk::ProcessAborted&)
  {
    filter->RemoveObserver(progressTag);
    filter->RemoveObserver(iterationTag);
    throw CancelledError();
  }
  catch (const itk::ExceptionObject& e)
  {
    filter->RemoveObserver(progressTag);
    filter->RemoveObserver(iterationTag);
    throw Error("segmentation: " + what + " failed: " + e.GetDescription());
  }
  filter->RemoveObserver(progressTag);
  filter->RemoveObserver(iterationTag);
  progress.CheckCancelled();
  progress.Report(1.0);
}

} // namespace detail
} // namespace segmentation
} // namespace lumen

#endif
