#include "vtkLumenReducedResolutionPass.h"

#include <vtkObjectFactory.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkOpenGLState.h>
#include <vtkRenderState.h>
#include <vtkRenderStepsPass.h>
#include <vtkRenderer.h>
#include <vtkTextureObject.h>
#include <vtk_glew.h>

#include <algorithm>

vtkStandardNewMacro(vtkLumenReducedResolutionPass);

vtkLumenReducedResolutionPass::vtkLumenReducedResolutionPass()
{
  vtkNew<vtkRenderStepsPass> steps;
  this->SetDelegatePass(steps);
}

vtkLumenReducedResolutionPass::~vtkLumenReducedResolutionPass()
{
  if (this->Framebuffer)
  {
    this->Framebuffer->Delete();
  }
}

void vtkLumenReducedResolutionPass::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Factor: " << this->Factor << "\n";
  os << indent << "FramebufferSize: " << this->FramebufferSize[0] << " x "
     << this->FramebufferSize[1] << "\n";
}

void vtkLumenReducedResolutionPass::Render(const vtkRenderState* s)
{
  this->NumberOfRenderedProps = 0;
  vtkRenderer* renderer = s->GetRenderer();
  auto* window = vtkOpenGLRenderWindow::SafeDownCast(renderer->GetRenderWindow());
  if (!this->DelegatePass || !window)
  {
    vtkWarningMacro("no delegate pass or no OpenGL window: nothing drawn");
    return;
  }
  vtkOpenGLState* state = window->GetState();
  int width = 0, height = 0, x = 0, y = 0;
  renderer->GetTiledSizeAndOrigin(&width, &height, &x, &y);
  const int w = std::max(1, width / this->Factor);
  const int h = std::max(1, height / this->Factor);
  if (!this->Framebuffer)
  {
    this->Framebuffer = vtkOpenGLFramebufferObject::New();
    this->Framebuffer->SetContext(window);
  }
  state->PushFramebufferBindings();
  this->Framebuffer->Bind();
  if (this->FramebufferSize[0] == 0)
  {
    this->Framebuffer->PopulateFramebuffer(w, h, true, 1, VTK_UNSIGNED_CHAR, true, 24, 0);
  }
  else if (this->FramebufferSize[0] != w || this->FramebufferSize[1] != h)
  {
    this->Framebuffer->Resize(w, h);
  }
  this->FramebufferSize[0] = w;
  this->FramebufferSize[1] = h;
  this->Framebuffer->ActivateDrawBuffer(0);

  // The camera sets its viewport from the renderer's tiled size and origin: for the delegate
  // the renderer covers the framebuffer's w x h pixels from its corner, with the same aspect.
  double viewport[4];
  renderer->GetViewport(viewport);
  int* windowSize = window->GetSize();
  renderer->SetViewport(
    0.0, 0.0, static_cast<double>(w) / windowSize[0], static_cast<double>(h) / windowSize[1]);
  vtkRenderState reduced(renderer);
  reduced.SetPropArrayAndCount(s->GetPropArray(), s->GetPropArrayCount());
  reduced.SetFrameBuffer(this->Framebuffer);
  this->DelegatePass->Render(&reduced);
  this->NumberOfRenderedProps = this->DelegatePass->GetNumberOfRenderedProps();
  renderer->SetViewport(viewport);
  state->PopFramebufferBindings();

  // Scale the picture up into the renderer's viewport of the framebuffer that was bound.
  state->PushReadFramebufferBinding();
  this->Framebuffer->Bind(vtkOpenGLFramebufferObject::GetReadMode());
  this->Framebuffer->ActivateReadBuffer(0);
  state->vtkglViewport(x, y, width, height);
  state->vtkglScissor(x, y, width, height);
  glBlitFramebuffer(0, 0, w, h, x, y, x + width, y + height, GL_COLOR_BUFFER_BIT, GL_LINEAR);
  state->PopReadFramebufferBinding();
}

void vtkLumenReducedResolutionPass::ReleaseGraphicsResources(vtkWindow* w)
{
  this->Superclass::ReleaseGraphicsResources(w);
  if (this->Framebuffer)
  {
    this->Framebuffer->Delete();
    this->Framebuffer = nullptr;
  }
  this->FramebufferSize[0] = this->FramebufferSize[1] = 0;
}

namespace lumen
{
namespace rendering
{

void SetMoving(vtkRenderer* renderer, bool moving, int factor)
{
  if (!renderer)
  {
    return;
  }
  auto* current = vtkLumenReducedResolutionPass::SafeDownCast(renderer->GetPass());
  if (!moving)
  {
    if (current)
    {
      renderer->SetPass(nullptr);
    }
    return;
  }
  if (current)
  {
    current->SetFactor(factor);
    return;
  }
  if (!renderer->GetPass())
  {
    vtkNew<vtkLumenReducedResolutionPass> pass;
    pass->SetFactor(factor);
    renderer->SetPass(pass);
  }
}

bool IsMoving(vtkRenderer* renderer)
{
  return renderer && vtkLumenReducedResolutionPass::SafeDownCast(renderer->GetPass());
}

} // namespace rendering
} // namespace lumen
