#include "lumenChildProcessRead.h"

#include "lumenError.h"
#include "lumenLog.h"

#include <vtkDataArray.h>
#include <vtkMatrix3x3.h>
#include <vtkPointData.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <new>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>
#if defined(__linux__)
#include <sys/prctl.h>
#endif

namespace lumen
{
namespace io
{
namespace detail
{
namespace
{

/// What the child sends: a record is its kind (one byte), its payload's length (8 bytes) and the
/// payload.
enum Record : char
{
  ProgressRecord = 'P', // a double, the fraction of the read done
  LogRecord = 'L',      // one byte of log::Level, then the message
  ErrorRecord = 'E',    // a lumen::Error's message
  ImageRecord = 'I',    // an ImageHeader, then the scalars' name
  VoxelRecord = 'V'     // the scalars' bytes
};

struct ImageHeader
{
  int Extent[6];
  double Spacing[3];
  double Origin[3];
  double Direction[9];
  int ScalarType;
  int Components;
};

// ---- the child's side ----------------------------------------------------------------------

/// Writes all of `data`; a child whose parent is gone has nothing left to do.
void WriteAll(int fd, const void* data, std::size_t size)
{
  const char* bytes = static_cast<const char*>(data);
  while (size > 0)
  {
    const ssize_t n = ::write(fd, bytes, size);
    if (n < 0 && errno == EINTR)
    {
      continue;
    }
    if (n <= 0)
    {
      ::_exit(4);
    }
    bytes += n;
    size -= static_cast<std::size_t>(n);
  }
}

void WriteRecord(int fd, Record kind, const void* payload, std::uint64_t size)
{
  char head[9];
  head[0] = kind;
  std::memcpy(head + 1, &size, sizeof size);
  WriteAll(fd, head, sizeof head);
  WriteAll(fd, payload, size);
}

void WriteImage(int fd, vtkImageData* image)
{
  vtkDataArray* scalars = image ? image->GetPointData()->GetScalars() : nullptr;
  if (!scalars)
  {
    const std::string message = "the reader gave no voxels";
    WriteRecord(fd, ErrorRecord, message.data(), message.size());
    return;
  }
  std::vector<char> header(sizeof(ImageHeader));
  ImageHeader h{};
  image->GetExtent(h.Extent);
  image->GetSpacing(h.Spacing);
  image->GetOrigin(h.Origin);
  std::memcpy(h.Direction, image->GetDirectionMatrix()->GetData(), sizeof h.Direction);
  h.ScalarType = scalars->GetDataType();
  h.Components = scalars->GetNumberOfComponents();
  std::memcpy(header.data(), &h, sizeof h);
  if (const char* name = scalars->GetName())
  {
    header.insert(header.end(), name, name + std::strlen(name));
  }
  WriteRecord(fd, ImageRecord, header.data(), header.size());
  WriteRecord(fd, VoxelRecord, scalars->GetVoidPointer(0),
    static_cast<std::uint64_t>(scalars->GetNumberOfValues()) *
      static_cast<std::uint64_t>(scalars->GetDataTypeSize()));
}

/// The child: default signal handling (an abort or a fault ends it, a Ctrl-C too), progress and
/// log messages and the result down the pipe, then _exit (no atexit handlers or destructors of
/// the parent's objects run here).
[[noreturn]] void RunChild(int fd, const ImageReadFunction& read)
{
  for (const int signal : { SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGINT, SIGTERM, SIGPIPE })
  {
    std::signal(signal, SIG_DFL);
  }
#if defined(__linux__)
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
#endif
  log::SetSink(
    [fd](log::Level level, const std::string& message)
    {
      std::string payload(1, static_cast<char>(level));
      payload += message;
      WriteRecord(fd, LogRecord, payload.data(), payload.size());
    });
  const Progress progress([fd](double fraction, const std::string&)
    { WriteRecord(fd, ProgressRecord, &fraction, sizeof fraction); });
  std::string failure;
  try
  {
    vtkSmartPointer<vtkImageData> image = read(progress);
    WriteImage(fd, image);
  }
  catch (const std::bad_alloc&)
  {
    failure = "there is not enough memory to read it";
  }
  catch (const std::exception& e)
  {
    failure = e.what();
  }
  catch (...)
  {
    failure = "unknown error";
  }
  if (!failure.empty())
  {
    WriteRecord(fd, ErrorRecord, failure.data(), failure.size());
  }
  ::close(fd);
  ::_exit(0);
}

// ---- the parent's side ---------------------------------------------------------------------

/// The child process and the pipe's read end; killed and reaped when not reaped before.
class Child
{
public:
  Child(pid_t pid, int fd)
    : Pid(pid)
    , Fd(fd)
  {
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child()
  {
    ::close(this->Fd);
    if (this->Pid > 0)
    {
      ::kill(this->Pid, SIGKILL);
      this->Reap();
    }
  }

  /// Waits for the child to end; its wait status.
  int Reap()
  {
    int status = 0;
    while (::waitpid(this->Pid, &status, 0) < 0 && errno == EINTR)
    {
    }
    this->Pid = -1;
    return status;
  }

  /// Reads `size` bytes, watching for a cancel while it waits; false at the end of the pipe (the
  /// child ended) before them.
  bool ReadExact(void* data, std::size_t size, const Progress& progress)
  {
    char* bytes = static_cast<char*>(data);
    while (size > 0)
    {
      pollfd ready{ this->Fd, POLLIN, 0 };
      const int polled = ::poll(&ready, 1, 50);
      progress.CheckCancelled(); // the destructor kills the child
      if (polled <= 0)
      {
        if (polled < 0 && errno != EINTR)
        {
          throw Error(std::string("cannot wait for the reading process: ") + std::strerror(errno));
        }
        continue;
      }
      // At most 16 MiB at a time, so a cancel is seen within a large image too.
      const ssize_t n = ::read(this->Fd, bytes, std::min<std::size_t>(size, 16u << 20));
      if (n < 0 && errno == EINTR)
      {
        continue;
      }
      if (n <= 0)
      {
        return false;
      }
      bytes += n;
      size -= static_cast<std::size_t>(n);
    }
    return true;
  }

private:
  pid_t Pid;
  int Fd;
};

/// Why the child ended without a result, from its wait status.
std::string Died(int status, const std::string& library)
{
  if (WIFSIGNALED(status))
  {
    const int signal = WTERMSIG(status);
    const char* name = ::sigabbrev_np(signal);
    const char* description = ::sigdescr_np(signal);
    return library + " crashed on it (SIG" + (name ? name : std::to_string(signal)) +
      (description ? std::string(", ") + description : std::string()) +
      "); the file is damaged or in a form " + library + " cannot read";
  }
  return library + "'s reading process ended without a result (exit code " +
    std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
}

/// The image the child described in `header` (an ImageHeader and the scalars' name), its
/// scalars not yet filled.
vtkSmartPointer<vtkImageData> MakeImage(const std::vector<char>& header, const std::string& what)
{
  ImageHeader h{};
  if (header.size() < sizeof h)
  {
    throw Error("cannot read " + what + ": the reading process sent a short image header");
  }
  std::memcpy(&h, header.data(), sizeof h);
  if (h.Components < 1 || h.Components > 4 || h.Extent[1] < h.Extent[0] ||
    h.Extent[3] < h.Extent[2] || h.Extent[5] < h.Extent[4])
  {
    throw Error("cannot read " + what + ": the reading process sent an image header out of range");
  }
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetExtent(h.Extent);
  image->SetSpacing(h.Spacing);
  image->SetOrigin(h.Origin);
  image->SetDirectionMatrix(h.Direction);
  image->AllocateScalars(h.ScalarType, h.Components);
  const std::string name(header.begin() + sizeof h, header.end());
  if (!name.empty())
  {
    image->GetPointData()->GetScalars()->SetName(name.c_str());
  }
  return image;
}

/// The parent: relays the child's records until its result (or its end).
vtkSmartPointer<vtkImageData> Receive(
  Child& child, const std::string& what, const std::string& library, const Progress& progress)
{
  vtkSmartPointer<vtkImageData> image;
  for (;;)
  {
    char head[9];
    if (!child.ReadExact(head, sizeof head, progress))
    {
      const int status = child.Reap();
      progress.CheckCancelled(); // a Ctrl-C ends the child too
      throw Error("cannot read " + what + ": " + Died(status, library));
    }
    std::uint64_t size = 0;
    std::memcpy(&size, head + 1, sizeof size);
    if (head[0] == VoxelRecord && image)
    {
      vtkDataArray* scalars = image->GetPointData()->GetScalars();
      const std::uint64_t expected = static_cast<std::uint64_t>(scalars->GetNumberOfValues()) *
        static_cast<std::uint64_t>(scalars->GetDataTypeSize());
      if (size != expected || !child.ReadExact(scalars->GetVoidPointer(0), size, progress))
      {
        throw Error("cannot read " + what + ": the reading process sent " + std::to_string(size) +
          " bytes of voxels for an image of " + std::to_string(expected));
      }
      child.Reap();
      return image;
    }
    if (size > (1u << 20))
    {
      throw Error("cannot read " + what + ": the reading process sent a record of " +
        std::to_string(size) + " bytes");
    }
    std::vector<char> payload(size);
    if (!child.ReadExact(payload.data(), payload.size(), progress))
    {
      throw Error("cannot read " + what + ": " + Died(child.Reap(), library));
    }
    switch (head[0])
    {
      case ProgressRecord:
      {
        double fraction = 0.0;
        std::memcpy(&fraction, payload.data(), std::min(payload.size(), sizeof fraction));
        progress.Report(fraction);
        break;
      }
      case LogRecord:
      {
        const std::string message(payload.begin() + (payload.empty() ? 0 : 1), payload.end());
        const auto level = payload.empty() ? log::Level::Info : log::Level(payload[0]);
        level == log::Level::Warning   ? log::Warning(message)
          : level == log::Level::Debug ? log::Debug(message)
                                       : log::Info(message);
        break;
      }
      case ErrorRecord:
        child.Reap();
        throw Error(std::string(payload.begin(), payload.end()));
      case ImageRecord:
        image = MakeImage(payload, what);
        break;
      default:
        throw Error("cannot read " + what + ": the reading process sent a record of unknown kind");
    }
  }
}

} // namespace

vtkSmartPointer<vtkImageData> ReadInChildProcess(const std::string& what,
  const std::string& library, const ImageReadFunction& read, const Progress& progress)
{
  progress.CheckCancelled();
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
  {
    return read(progress);
  }
  const pid_t pid = ::fork();
  if (pid < 0)
  {
    ::close(fds[0]);
    ::close(fds[1]);
    return read(progress);
  }
  if (pid == 0)
  {
    ::close(fds[0]);
    RunChild(fds[1], read);
  }
  ::close(fds[1]);
  Child child(pid, fds[0]);
  return Receive(child, what, library, progress);
}

} // namespace detail
} // namespace io
} // namespace lumen
