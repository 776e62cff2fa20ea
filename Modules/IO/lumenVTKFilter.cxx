#include "lumenVTKFilter.h"

#include "lumenError.h"

#include <vtkAlgorithm.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkExecutive.h>
#include <vtkNew.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace lumen
{
namespace io
{

namespace
{

std::string StripVTKPrefix(const char* text)
{
  std::string message = text ? text : "";
  const size_t colon = message.find("): ");
  if (colon != std::string::npos)
  {
    message = message.substr(colon + 3);
  }
  while (!message.empty() && (message.back() == '\n' || message.back() == ' '))
  {
    message.pop_back();
  }
  return message;
}

struct FilterClient
{
  vtkAlgorithm* Filter = nullptr;
  const Progress* Reporter = nullptr;
  VTKFilterMessages Messages;
};

void OnEvent(vtkObject*, unsigned long event, void* clientData, void* callData)
{
  auto* client = static_cast<FilterClient*>(clientData);
  if (event == vtkCommand::ProgressEvent)
  {
    if (client->Reporter->IsCancelled())
    {
      client->Filter->SetAbortExecute(1);
      return;
    }
    try
    {
      client->Reporter->Report(*static_cast<double*>(callData));
    }
    catch (...)
    {
      // Report throws once cancelled (a race with the check above): stop the filter instead.
      client->Filter->SetAbortExecute(1);
    }
    return;
  }
  const std::string text = StripVTKPrefix(static_cast<const char*>(callData));
  (event == vtkCommand::ErrorEvent ? client->Messages.Errors : client->Messages.Warnings)
    .push_back(text);
}

/// Sets the filter's abort flag as soon as `progress` is cancelled, until destroyed. The
/// executive clears the flag when the filter starts, so it is set again whenever it is clear.
class CancelWatcher
{
public:
  CancelWatcher(vtkAlgorithm* filter, const Progress& progress)
    : Thread(
        [this, filter, progress]
        {
          std::unique_lock<std::mutex> lock(this->Mutex);
          while (!this->Done)
          {
            if (progress.IsCancelled() && !filter->GetAbortExecute())
            {
              filter->SetAbortExecute(1);
            }
            this->Wake.wait_for(lock, std::chrono::milliseconds(10));
          }
        })
  {
  }
  ~CancelWatcher()
  {
    {
      std::lock_guard<std::mutex> lock(this->Mutex);
      this->Done = true;
    }
    this->Wake.notify_all();
    this->Thread.join();
  }
  CancelWatcher(const CancelWatcher&) = delete;
  CancelWatcher& operator=(const CancelWatcher&) = delete;

private:
  std::mutex Mutex;
  std::condition_variable Wake;
  bool Done = false;
  std::thread Thread;
};

} // namespace

VTKFilterMessages RunVTKFilter(
  vtkAlgorithm* filter, const Progress& progress, const std::string& what, bool throwOnError)
{
  progress.CheckCancelled();
  FilterClient client;
  client.Filter = filter;
  client.Reporter = &progress;
  vtkNew<vtkCallbackCommand> command;
  command->SetClientData(&client);
  command->SetCallback(&OnEvent);
  const unsigned long tags[3] = { filter->AddObserver(vtkCommand::ProgressEvent, command),
    filter->AddObserver(vtkCommand::ErrorEvent, command),
    filter->AddObserver(vtkCommand::WarningEvent, command) };
  // The executive repeats a failure as its own error; the filter's message says more, and comes
  // first.
  vtkExecutive* executive = filter->GetExecutive();
  const unsigned long executiveTags[2] = { executive->AddObserver(vtkCommand::ErrorEvent, command),
    executive->AddObserver(vtkCommand::WarningEvent, command) };
  {
    CancelWatcher watcher(filter, progress);
    filter->Update();
  }
  for (unsigned long tag : tags)
  {
    filter->RemoveObserver(tag);
  }
  for (unsigned long tag : executiveTags)
  {
    executive->RemoveObserver(tag);
  }
  if (progress.IsCancelled())
  {
    filter->SetAbortExecute(0);
    throw CancelledError();
  }
  if (throwOnError && !client.Messages.Errors.empty())
  {
    throw Error(what + ": " + client.Messages.Errors.front());
  }
  progress.Report(1.0);
  return client.Messages;
}

} // namespace io
} // namespace lumen
